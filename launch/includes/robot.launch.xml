<launch>
  <!-- One TurtleBot3 Burger's ROS side: its description and robot_state_publisher, in namespace
       $(arg robot) with tf prefix $(arg robot). The simulator node publishes its odometry, scan,
       joint states and tf; this adds base_footprint -> base_link -> base_scan and the wheels.
       Included once per robot by sim.launch. -->
  <arg name="robot" doc="robot name: its namespace (/r1/...) and tf prefix (r1/base_link)"/>
  <arg name="urdf" default="$(find path_planning)/urdf/turtlebot3_burger.urdf"
       doc="robot description (plain URDF, the same file for every robot)"/>

  <group ns="$(arg robot)">
    <param name="robot_description" textfile="$(arg urdf)"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="tf_prefix" value="$(arg robot)"/>
      <param name="publish_frequency" value="30.0"/>
    </node>
  </group>
</launch>
