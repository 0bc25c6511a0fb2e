<launch>
  <!-- pybullet simulator standing in for Gazebo: the thesis's world and two TurtleBot3 Burgers,
       r1 and r2, with /rX/{odom,scan,joint_states,ground_truth,cmd_vel,initialpose}, tf
       map -> rX/odom -> rX/base_footprint -> rX/base_link -> rX/base_scan, and /clock (sim time).
       map -> rX/odom is perfect localization (ground truth), not a localization node. -->
  <arg name="world" default="$(find path_planning)/worlds/mundo.world"
       doc="Gazebo SDF world; its collision elements (boxes, cylinders, spheres, meshes) become the simulator's static bodies"/>
  <arg name="gui" default="false" doc="open the pybullet window (needs a display)"/>
  <arg name="rtf" default="1.0" doc="real-time factor the simulator paces to; 0 = as fast as possible"/>
  <arg name="seed" default="0" doc="seed of the lidar and odometry noise"/>
  <arg name="lidar_noise" default="0.0" doc="std of the Gaussian noise on each laser range, m"/>
  <arg name="odom_noise" default="0.0" doc="std of the relative error of each wheel increment (slip), e.g. 0.01"/>
  <arg name="odom_rate" default="30.0" doc="odometry, ground truth, joint states and tf rate, Hz (sim time)"/>
  <arg name="lidar_rate" default="5.0" doc="laser scan rate, Hz (sim time); the LDS-01 turns at 5 Hz"/>
  <arg name="r1_x" default="0.0" doc="r1 spawn x in map, m (thesis launch: 0)"/>
  <arg name="r1_y" default="0.0" doc="r1 spawn y in map, m (thesis launch: 0)"/>
  <arg name="r1_yaw" default="0.0" doc="r1 spawn heading in map, rad (thesis launch: 0)"/>
  <arg name="r2_x" default="2.11" doc="r2 spawn x in map, m (thesis launch: 2.11)"/>
  <arg name="r2_y" default="2.44" doc="r2 spawn y in map, m (thesis launch: 2.44)"/>
  <arg name="r2_yaw" default="0.0" doc="r2 spawn heading in map, rad (thesis launch: 0)"/>

  <arg name="map_tf" default="true" doc="publish map -> rX/odom from ground truth (perfect localization); false when the mapper localizes"/>
  <arg name="serve_map" default="true" doc="serve a map on /map and static_map (map_server format), as the thesis's map_server"/>
  <arg name="map" default="$(eval find('path_planning') + '/maps/mapa.yaml' if arg('world').endswith('/mundo.world') else '')"
       doc="the map_server YAML to serve (made by mapping.launch); empty: the world rasterized over its bounds (the default for any world but mundo.world, whose map is maps/mapa.yaml)"/>

  <param name="/use_sim_time" value="true"/>

  <group if="$(arg serve_map)">
    <node if="$(eval arg('map') != '')" pkg="path_planning" type="map_server" name="map_server" args="$(arg map)"/>
    <node if="$(eval arg('map') == '')" pkg="path_planning" type="map_server" name="map_server" args="--world $(arg world)"/>
  </group>

  <node pkg="path_planning" type="sim_node" name="sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="urdf" value="$(find path_planning)/urdf/turtlebot3_burger.urdf"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="rtf" value="$(arg rtf)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lidar_noise" value="$(arg lidar_noise)"/>
    <param name="odom_noise" value="$(arg odom_noise)"/>
    <param name="odom_rate" value="$(arg odom_rate)"/>
    <param name="lidar_rate" value="$(arg lidar_rate)"/>
    <param name="publish_map_tf" value="$(arg map_tf)"/>
    <rosparam subst_value="true">
      robots:
        - {name: r1, x: $(arg r1_x), y: $(arg r1_y), yaw: $(arg r1_yaw)}
        - {name: r2, x: $(arg r2_x), y: $(arg r2_y), yaw: $(arg r2_yaw)}
    </rosparam>
  </node>

  <include file="$(find path_planning)/launch/includes/robot.launch.xml">
    <arg name="robot" value="r1"/>
  </include>
  <include file="$(find path_planning)/launch/includes/robot.launch.xml">
    <arg name="robot" value="r2"/>
  </include>
</launch>
