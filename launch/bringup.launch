<launch>
  <!-- The multi-agent system: the simulator with the fleet's TurtleBot3 Burgers, one planner node per
       robot, and optionally Rviz, from one fleet file (default params/fleet.yaml: the thesis's two
       robots with Prueba 1's queries). roslaunch has no loops: the fleet node writes the per-robot
       launch file and rviz config (path_planning.fleet) and runs them under this launch; it ends with
       it. Empty args take the generated file's defaults (the fleet command's print flag shows them).
       Per-robot overrides are <key>_<robot> (goal_r1:=none, x_r3:=1.5, seed_r2:=7, algorithm_r1:=prm,
       obstacles_r2:=..., map_source_r1:=map, sigma_, iterations_, early_stop_, y_, yaw_): on the
       command line as they are; from an include in `args`. An arg the fleet does not know is an error. -->
  <arg name="fleet" default="$(find path_planning)/params/fleet.yaml" doc="the fleet file (robots, spawns, goals, colours, planner parameters)"/>
  <arg name="args" default="" doc="per-robot overrides for an include: args:=&quot;goal_r1:=none x_r2:=1.5&quot;"/>
  <arg name="rviz" default="false" doc="open Rviz with the fleet's generated config"/>
  <arg name="sim" default="" doc="start the simulator (false: use one that is already running; spawn poses are then not applied)"/>
  <arg name="gui" default="" doc="open the pybullet window"/>
  <arg name="rtf" default="" doc="simulator real-time factor; 0 = as fast as possible, in lockstep with the planners (default 1)"/>
  <arg name="planners" default="" doc="the robots whose planner this launch starts, e.g. 'r1' (the others run on another host); default all"/>
  <arg name="world" default="" doc="Gazebo SDF world, for the simulator, the planners, the map and the markers (model:// through GAZEBO_MODEL_PATH); default the fleet file's, else worlds/mundo.world"/>
  <arg name="sim_world" default="" doc="the simulator's world (default: the planners'); another file puts obstacles there that the planners do not know, for their laser to find"/>
  <arg name="map" default="" doc="map served on /map (map_server format); default maps/mapa.yaml for mundo.world, else the world rasterized"/>
  <arg name="bounds" default="" doc="planning bounds 'x_min x_max y_min y_max', m; empty: the world's (its WORLD.yaml, else its extent + 0.5 m)"/>
  <arg name="obstacles" default="" doc="virtual obstacle set for every robot (params/obstacles.yaml); default the fleet file's (prueba1)"/>
  <arg name="algorithm" default="" doc="rrt | prm | ..., for every robot; default the fleet file's"/>
  <arg name="seed" default="" doc="base seed: the fleet file's i-th robot uses seed + i (r1: seed, r2: seed + 1); default the fleet file's seeds"/>
  <arg name="extraction" default="" doc="astar | thesis"/>
  <arg name="smooth" default="" doc="shortcut-smooth every path"/>
  <arg name="retries" default="" doc="replanning attempts with the next seed after 'no path' (0: the thesis's single attempt; default 2)"/>
  <arg name="visualize_growth" default="$(arg rviz)" doc="replay the trees growing (on when Rviz is open)"/>
  <arg name="map_source" default="" doc="every planner plans on: world (the SDF world) | map (/map, the served map) | both (the map plus the virtual obstacles)"/>
  <arg name="allow_unknown" default="" doc="plans may cross unknown map cells"/>
  <arg name="run_id" default="" doc="label of the run in results/runs.csv"/>
  <arg name="results_dir" default="" doc="where runs.csv goes; empty: the package's results/"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="path_planning" type="fleet" name="fleet" output="screen" required="true"
        args="$(arg fleet) --launch $(find path_planning)/launch/bringup.launch rviz:=$(arg rviz) sim:=$(arg sim) gui:=$(arg gui) rtf:=$(arg rtf) planners:='$(arg planners)' world:='$(arg world)' sim_world:='$(arg sim_world)' map:='$(arg map)' bounds:='$(arg bounds)' obstacles:='$(arg obstacles)' algorithm:=$(arg algorithm) seed:=$(arg seed) extraction:=$(arg extraction) smooth:=$(arg smooth) retries:=$(arg retries) visualize_growth:=$(arg visualize_growth) map_source:=$(arg map_source) allow_unknown:=$(arg allow_unknown) run_id:='$(arg run_id)' results_dir:='$(arg results_dir)' $(arg args)"/>
</launch>
