"""The ROS layer: node classes and message conversions. The only part of the package that imports rospy."""
