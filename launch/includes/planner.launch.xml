<launch>
  <!-- One robot's planner node, in the robot's namespace, by launch args (real_robot.launch; a
       simulated fleet's planners come from its generated launch file, bringup.launch). -->
  <arg name="robot" doc="robot namespace, e.g. r1"/>
  <arg name="world" default="$(find path_planning)/worlds/mundo.world" doc="Gazebo SDF world planned in"/>
  <arg name="bounds" default="" doc="planning bounds 'x_min x_max y_min y_max', m; empty: the world's"/>
  <arg name="algorithm" default="rrt" doc="rrt | prm"/>
  <arg name="goal" default="" doc="goal 'X Y' in map, m; none (or empty): wait for a 2D Nav Goal on /ROBOT/move_base_simple/goal"/>
  <arg name="obstacles" default="prueba1" doc="virtual obstacle set of params/obstacles.yaml (prueba1, prueba2:4,1,7, prueba3, prueba3_prm_r1, ...)"/>
  <arg name="seed" default="1" doc="planner seed (the same seed repeats the run exactly)"/>
  <arg name="sigma" default="0.8" doc="RRT step length, m, [0.1, 0.9]"/>
  <arg name="iterations" default="1000" doc="sample budget n"/>
  <arg name="early_stop" default="" doc="PRM: stop sampling near the goal (false: all n samples, the thesis's Prueba 3); empty: params/planner.yaml's"/>
  <arg name="extraction" default="astar" doc="astar | thesis (greedy KD-tree walk)"/>
  <arg name="smooth" default="false" doc="shortcut-smooth the extracted path (stays in free space)"/>
  <arg name="retries" default="2" doc="on 'no path' after sampling, plan again with the next seed this many times (0: the thesis's single attempt)"/>
  <arg name="visualize_growth" default="false" doc="replay the tree growing in Rviz (10 Hz, after planning)"/>
  <arg name="map_source" default="world" doc="what to plan on: world (the SDF world) | map (the OccupancyGrid on /map, updates included) | both (the map plus the virtual obstacles)"/>
  <arg name="allow_unknown" default="false" doc="plans may cross unknown map cells (exploration)"/>
  <arg name="run_id" default="" doc="label of this run in results/runs.csv"/>
  <arg name="results_dir" default="" doc="where runs.csv goes; empty: the package's results/"/>
  <arg name="robots" default="" doc="the fleet's robot names by priority, '[r1, r2]'; empty: /fleet/robots, else this robot alone"/>

  <group ns="$(arg robot)">
    <node pkg="path_planning" type="planner_node" name="planner" output="screen">
      <param name="robot" value="$(arg robot)"/>
      <param name="world" value="$(arg world)"/>
      <param name="bounds" value="$(arg bounds)"/>
      <param name="algorithm" value="$(arg algorithm)"/>
      <param name="goal" value="$(arg goal)"/>
      <param name="obstacles" value="$(arg obstacles)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="sigma" value="$(arg sigma)"/>
      <param name="iterations" value="$(arg iterations)"/>
      <param name="early_stop" value="$(arg early_stop)" unless="$(eval arg('early_stop') == '')"/>
      <param name="extraction" value="$(arg extraction)"/>
      <param name="smooth" value="$(arg smooth)"/>
      <param name="visualize_growth" value="$(arg visualize_growth)"/>
      <param name="retries" value="$(arg retries)"/>
      <param name="map_source" value="$(arg map_source)"/>
      <param name="allow_unknown" value="$(arg allow_unknown)"/>
      <param name="run_id" value="$(arg run_id)"/>
      <param name="results_dir" value="$(arg results_dir)"/>
      <rosparam if="$(eval arg('robots') != '')" param="robots" subst_value="true">$(arg robots)</rosparam>
      <rosparam param="controller" command="load" file="$(find path_planning)/params/controller.yaml"/>
    </node>
  </group>
</launch>
