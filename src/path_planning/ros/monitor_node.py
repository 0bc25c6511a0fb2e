"""Waits for every robot's final result of a run, writes them to ``~output`` (JSON) and exits.

Started as a required node by ``launch/prueba.launch``: when it exits the whole run shuts down, so a
script (menuTesis.sh) can start a run and wait for ``roslaunch`` to return. Gives up after
``~sim_timeout`` seconds of sim time after its start (or ``~wall_timeout`` of wall clock) and writes what it has.
"""
from __future__ import annotations

import json
import sys
import time

import rospy
from std_msgs.msg import String

from path_planning.errors import ParamError, PathPlanningError, report
from path_planning.metrics import RunRecord, write_json
from path_planning.ros.fleet_peers import fleet_names
from path_planning.ros.faults import init_node


class MonitorNode:
    def __init__(self):
        self.robots = fleet_names()
        self.output = rospy.get_param("~output")
        self.meta = dict(rospy.get_param("~meta", {}) or {})
        self.sim_timeout = float(rospy.get_param("~sim_timeout", 600.0))
        self.wall_timeout = float(rospy.get_param("~wall_timeout", 900.0))
        self.results = {}
        for r in self.robots:
            rospy.Subscriber(f"/{r}/planner/result", String, self._on_result, callback_args=r)

    def _on_result(self, msg, robot):
        try:
            data = json.loads(msg.data)
            RunRecord.from_dict(data, f"/{robot}/planner/result")   # the one row type, or an error naming it
        except (ValueError, PathPlanningError) as exc:
            rospy.logerr("monitor: %s", exc)
            return
        if data.get("final"):
            self.results[robot] = data

    def run(self) -> int:
        t0 = time.time()
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() == 0.0 and time.time() - t0 < self.wall_timeout:
            time.sleep(0.05)   # sim time starts with the first /clock
        sim0 = rospy.Time.now().to_sec()
        timed_out = False
        while not rospy.is_shutdown() and len(self.results) < len(self.robots):
            if rospy.Time.now().to_sec() - sim0 > self.sim_timeout or time.time() - t0 > self.wall_timeout:
                timed_out = True
                break
            time.sleep(0.1)
        if rospy.is_shutdown() and len(self.results) < len(self.robots):
            return 1
        out = {"meta": self.meta, "timed_out": timed_out, "sim_time": rospy.Time.now().to_sec() - sim0,
               "records": [self.results[r] for r in self.robots if r in self.results],
               "missing": [r for r in self.robots if r not in self.results]}
        write_json(self.output, out)
        rospy.loginfo("monitor: results of %s written to %s%s", sorted(self.results), self.output,
                      " (timed out)" if timed_out else "")
        return 0 if not timed_out else 3


def main():
    init_node("monitor")
    if not rospy.has_param("~output"):
        sys.exit(report("monitor", ParamError("~output (the JSON file to write) is required"), rospy.logfatal))
    try:
        node = MonitorNode()
    except PathPlanningError as exc:
        sys.exit(report("monitor", exc, rospy.logfatal))
    sys.exit(node.run())
