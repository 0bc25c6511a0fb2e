<launch>
  <!-- pybullet simulator standing in for Gazebo: a world and the fleet's TurtleBot3 Burgers (default
       params/fleet_mapping.yaml: r1 at (0, 0) and r2 at (2.11, 2.44), as the thesis's launch), each
       with /ROBOT/{odom,scan,joint_states,ground_truth,cmd_vel,initialpose}, tf map -> ROBOT/odom ->
       ROBOT/base_footprint -> ROBOT/base_link -> ROBOT/base_scan, and /clock (sim time). map ->
       ROBOT/odom is perfect localization (ground truth), not a localization node. The fleet's generated
       launch file (bringup.launch's, without planners) runs under this launch; spawn overrides are
       x_ROBOT, y_ROBOT, yaw_ROBOT (on the command line as they are, from an include in `args`). -->
  <arg name="fleet" default="$(find path_planning)/params/fleet_mapping.yaml" doc="the fleet file: robot names and spawn poses"/>
  <arg name="args" default="" doc="per-robot overrides for an include: args:=&quot;x_r1:=1.0 yaw_r2:=3.14&quot;"/>
  <arg name="world" default="" doc="Gazebo SDF world; its collision elements (boxes, cylinders, spheres, meshes) become the simulator's static bodies; default the fleet file's, else worlds/mundo.world"/>
  <arg name="gui" default="false" doc="open the pybullet window (needs a display)"/>
  <arg name="rtf" default="" doc="real-time factor the simulator paces to; 0 = as fast as possible (default 1)"/>
  <arg name="seed" default="" doc="seed of the lidar and odometry noise (default 0)"/>
  <arg name="lidar_noise" default="" doc="std of the Gaussian noise on each laser range, m (default 0)"/>
  <arg name="odom_noise" default="" doc="std of the relative error of each wheel increment (slip), e.g. 0.01 (default 0)"/>
  <arg name="map_tf" default="true" doc="publish map -> ROBOT/odom from ground truth (perfect localization); false when the mapper localizes"/>
  <arg name="serve_map" default="true" doc="serve a map on /map and static_map (map_server format), as the thesis's map_server"/>
  <arg name="map" default="" doc="the map_server YAML to serve (made by mapping.launch); default maps/mapa.yaml for mundo.world, else the world rasterized over its bounds"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="path_planning" type="fleet" name="fleet" output="screen" required="true"
        args="$(arg fleet) --launch $(find path_planning)/launch/sim.launch planners:=none world:='$(arg world)' gui:=$(arg gui) rtf:=$(arg rtf) seed_sim:=$(arg seed) lidar_noise:=$(arg lidar_noise) odom_noise:=$(arg odom_noise) map_tf:=$(arg map_tf) serve_map:=$(arg serve_map) map:='$(arg map)' $(arg args)"/>
</launch>
