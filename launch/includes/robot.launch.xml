<launch>
  <!-- One TurtleBot3 Burger's ROS side: its description in namespace $(arg robot), for rviz's
       RobotModel. The simulator node publishes its odometry, scan, joint states and all its tf
       (base_footprint -> base_link -> base_scan and the wheels, under the tf prefix $(arg robot)), as
       robot_state_publisher would; a robot without the simulator (a stand-in, or a real one without
       turtlebot3_bringup) needs state_publisher:=true. Included once per robot by sim.launch and
       the fleet launch. -->
  <arg name="robot" doc="robot name: its namespace (/r1/...) and tf prefix (r1/base_link)"/>
  <arg name="urdf" default="$(find path_planning)/urdf/turtlebot3_burger.urdf"
       doc="robot description (plain URDF, the same file for every robot)"/>
  <arg name="state_publisher" default="false"
       doc="start robot_state_publisher for the robot's links (not with the simulator, which publishes them)"/>

  <group ns="$(arg robot)">
    <param name="robot_description" textfile="$(arg urdf)"/>
    <node if="$(arg state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="tf_prefix" value="$(arg robot)"/>
      <param name="publish_frequency" value="30.0"/>
    </node>
  </group>
</launch>
