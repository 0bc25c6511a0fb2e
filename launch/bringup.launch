<launch>
  <!-- The multi-agent system of the thesis: the simulator with both TurtleBot3 Burgers, one planner
       node per robot (RRT or PRM), and optionally Rviz. Defaults: Prueba 1's queries (fixed walls). -->
  <arg name="rviz" default="false" doc="open Rviz with rviz/path_planning.rviz"/>
  <arg name="sim" default="true" doc="start the simulator (false: use one that is already running; the r1_/r2_ poses are then not applied)"/>
  <arg name="gui" default="false" doc="open the pybullet window"/>
  <arg name="rtf" default="1.0" doc="simulator real-time factor; 0 = as fast as possible"/>
  <arg name="world" default="$(find path_planning)/worlds/mundo.world" doc="Gazebo SDF world, for the simulator, the planners, the map and the markers (model:// through GAZEBO_MODEL_PATH)"/>
  <arg name="sim_world" default="$(arg world)" doc="the simulator's world (default: the planners'); another file puts obstacles there that the planners do not know, for their laser to find"/>
  <arg name="bounds" default="" doc="planning bounds 'x_min x_max y_min y_max', m; empty: the world's (its WORLD.yaml, else its extent + 0.5 m)"/>
  <arg name="map" default="$(eval find('path_planning') + '/maps/mapa.yaml' if arg('world').endswith('/mundo.world') else '')" doc="map served on /map (map_server format); empty: the world rasterized (the default for any world but mundo.world)"/>
  <arg name="obstacles" default="prueba1" doc="virtual obstacle set for both robots (params/obstacles.yaml)"/>
  <arg name="obstacles_r1" default="$(arg obstacles)" doc="r1's obstacle set (Prueba 3 PRM: prueba3_prm_r1)"/>
  <arg name="obstacles_r2" default="$(arg obstacles)" doc="r2's obstacle set (Prueba 3 PRM: prueba3_prm_r2)"/>
  <arg name="algorithm" default="rrt" doc="rrt | prm, for both robots"/>
  <arg name="algorithm_r1" default="$(arg algorithm)" doc="r1's algorithm"/>
  <arg name="algorithm_r2" default="$(arg algorithm)" doc="r2's algorithm"/>
  <arg name="seed" default="1" doc="base seed: r1 uses it, r2 uses seed + 1"/>
  <arg name="seed_r1" default="$(arg seed)" doc="r1's planner seed"/>
  <arg name="seed_r2" default="$(eval int(arg('seed')) + 1)" doc="r2's planner seed"/>
  <arg name="sigma_r1" default="0.7" doc="r1's RRT step, m (Prueba 1 menu default 0.7)"/>
  <arg name="sigma_r2" default="0.7" doc="r2's RRT step, m"/>
  <arg name="iterations_r1" default="1000" doc="r1's sample budget"/>
  <arg name="iterations_r2" default="1000" doc="r2's sample budget"/>
  <arg name="early_stop_r1" default="" doc="r1's PRM stopping rule near the goal (false: all n samples, Prueba 3); empty: planner.yaml's"/>
  <arg name="early_stop_r2" default="" doc="r2's PRM stopping rule near the goal; empty: planner.yaml's"/>
  <arg name="extraction" default="astar" doc="astar | thesis"/>
  <arg name="smooth" default="false" doc="shortcut-smooth both paths"/>
  <arg name="retries" default="2" doc="replanning attempts with the next seed after 'no path' (0: the thesis's single attempt)"/>
  <arg name="visualize_growth" default="$(arg rviz)" doc="replay the trees growing (on when Rviz is open)"/>
  <arg name="map_source" default="world" doc="both planners plan on: world (the SDF world) | map (/map, the served map) | both (the map plus the virtual obstacles)"/>
  <arg name="map_source_r1" default="$(arg map_source)" doc="r1's map source"/>
  <arg name="map_source_r2" default="$(arg map_source)" doc="r2's map source"/>
  <arg name="allow_unknown" default="false" doc="plans may cross unknown map cells"/>
  <arg name="run_id" default="" doc="label of the run in results/runs.csv"/>
  <arg name="results_dir" default="" doc="where runs.csv goes; empty: the package's results/"/>
  <arg name="r1_x" default="3.0" doc="r1 start x (Prueba 1: 3.0)"/>
  <arg name="r1_y" default="-2.0" doc="r1 start y (Prueba 1: -2.0)"/>
  <arg name="r1_yaw" default="0.0" doc="r1 start heading, rad"/>
  <arg name="r2_x" default="2.0" doc="r2 start x (Prueba 1: 2.0)"/>
  <arg name="r2_y" default="3.0" doc="r2 start y (Prueba 1: 3.0)"/>
  <arg name="r2_yaw" default="0.0" doc="r2 start heading, rad"/>
  <arg name="goal_r1" default="-2.5 -0.5" doc="r1 goal 'X Y' (Prueba 1: -2.5 -0.5); none: wait for a 2D Nav Goal (roslaunch drops an empty goal_r1:=)"/>
  <arg name="goal_r2" default="-0.5 -4.0" doc="r2 goal 'X Y' (Prueba 1: -0.5 -4.0); none: wait for a 2D Nav Goal"/>

  <include if="$(arg sim)" file="$(find path_planning)/launch/sim.launch">
    <arg name="world" value="$(arg sim_world)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="r1_x" value="$(arg r1_x)"/>
    <arg name="r1_y" value="$(arg r1_y)"/>
    <arg name="r1_yaw" value="$(arg r1_yaw)"/>
    <arg name="r2_x" value="$(arg r2_x)"/>
    <arg name="r2_y" value="$(arg r2_y)"/>
    <arg name="r2_yaw" value="$(arg r2_yaw)"/>
  </include>

  <include file="$(find path_planning)/launch/includes/planner.launch.xml">
    <arg name="robot" value="r1"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="bounds" value="$(arg bounds)"/>
    <arg name="algorithm" value="$(arg algorithm_r1)"/>
    <arg name="map_source" value="$(arg map_source_r1)"/>
    <arg name="allow_unknown" value="$(arg allow_unknown)"/>
    <arg name="goal" value="$(arg goal_r1)"/>
    <arg name="obstacles" value="$(arg obstacles_r1)"/>
    <arg name="seed" value="$(arg seed_r1)"/>
    <arg name="sigma" value="$(arg sigma_r1)"/>
    <arg name="iterations" value="$(arg iterations_r1)"/>
    <arg name="early_stop" value="$(arg early_stop_r1)"/>
    <arg name="extraction" value="$(arg extraction)"/>
    <arg name="smooth" value="$(arg smooth)"/>
    <arg name="visualize_growth" value="$(arg visualize_growth)"/>
    <arg name="retries" value="$(arg retries)"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="results_dir" value="$(arg results_dir)"/>
  </include>
  <include file="$(find path_planning)/launch/includes/planner.launch.xml">
    <arg name="robot" value="r2"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="bounds" value="$(arg bounds)"/>
    <arg name="algorithm" value="$(arg algorithm_r2)"/>
    <arg name="map_source" value="$(arg map_source_r2)"/>
    <arg name="allow_unknown" value="$(arg allow_unknown)"/>
    <arg name="goal" value="$(arg goal_r2)"/>
    <arg name="obstacles" value="$(arg obstacles_r2)"/>
    <arg name="seed" value="$(arg seed_r2)"/>
    <arg name="sigma" value="$(arg sigma_r2)"/>
    <arg name="iterations" value="$(arg iterations_r2)"/>
    <arg name="early_stop" value="$(arg early_stop_r2)"/>
    <arg name="extraction" value="$(arg extraction)"/>
    <arg name="smooth" value="$(arg smooth)"/>
    <arg name="visualize_growth" value="$(arg visualize_growth)"/>
    <arg name="retries" value="$(arg retries)"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="results_dir" value="$(arg results_dir)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find path_planning)/rviz/path_planning.rviz"/>
</launch>
