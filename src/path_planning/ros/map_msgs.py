"""Conversions between mapio's :class:`OccupancyGrid` and ``nav_msgs/OccupancyGrid`` / ``MapMetaData``."""
from __future__ import annotations


import numpy as np
import rospy
from nav_msgs.msg import MapMetaData
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from path_planning.mapio import OccupancyGrid
from path_planning.ros.conversions import set_yaw, yaw_of


def metadata(grid: OccupancyGrid, stamp=None) -> MapMetaData:
    m = MapMetaData()
    m.map_load_time = stamp if stamp is not None else rospy.Time(0)
    m.resolution = grid.resolution
    m.width, m.height = grid.width, grid.height
    x, y, yaw = grid.origin
    m.origin.position.x, m.origin.position.y = x, y
    set_yaw(m.origin.orientation, yaw)
    return m


def to_msg(grid: OccupancyGrid, stamp=None, frame_id: str = None) -> OccupancyGridMsg:
    """``data[j, i]`` (row 0 at the bottom) → the message's row-major ``data[i + j·width]``."""
    msg = OccupancyGridMsg()
    msg.header.frame_id = frame_id or grid.frame_id
    msg.header.stamp = stamp if stamp is not None else rospy.Time(0)
    msg.info = metadata(grid, msg.header.stamp)
    msg.data = grid.flat().tolist()
    return msg


def from_msg(msg: OccupancyGridMsg) -> OccupancyGrid:
    yaw = yaw_of(msg.info.origin.orientation)
    data = np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)
    p = msg.info.origin.position
    return OccupancyGrid(data=data, resolution=float(msg.info.resolution), origin=(p.x, p.y, yaw),
                         frame_id=msg.header.frame_id)
