<launch>
  <!-- One run of a thesis test (menuTesis.sh starts it): bringup + a monitor that writes both
       robots' results to $(arg output) and then ends the run; optionally a bag of everything shown.
       The thesis's menu: its two robots r1 and r2 (params/fleet.yaml) and its per-robot args, which
       this file hands to bringup.launch's fleet as <key>_<robot> overrides. -->
  <arg name="output" doc="JSON file the monitor writes (results/RUN.json)"/>
  <arg name="prueba" default="1" doc="1 | 2 | 3 (recorded in the output)"/>
  <arg name="record" default="false" doc="record a bag next to the output (markers, paths, map, tf, odom, scan, results)"/>
  <arg name="bag" default="$(arg output).bag" doc="bag file when record:=true"/>
  <arg name="sim_timeout" default="600" doc="give up after this many seconds of sim time"/>
  <arg name="rviz" default="false" doc="open Rviz"/>
  <arg name="sim" default="true" doc="start the simulator (false: a running one, robots teleported to their starts beforehand)"/>
  <arg name="end_with_monitor" default="true" doc="end the whole run when the monitor has written the results"/>
  <arg name="rtf" default="0" doc="simulator real-time factor (0: as fast as possible, in lockstep with the planners)"/>
  <arg name="algorithm" default="rrt" doc="rrt | prm"/>
  <arg name="obstacles_r1" default="prueba1" doc="r1's obstacle set"/>
  <arg name="obstacles_r2" default="prueba1" doc="r2's obstacle set"/>
  <arg name="seed" default="1" doc="base seed (r1: seed, r2: seed + 1)"/>
  <arg name="sigma_r1" default="0.7" doc="r1's RRT step, m"/>
  <arg name="sigma_r2" default="0.7" doc="r2's RRT step, m"/>
  <arg name="iterations_r1" default="1000" doc="r1's sample budget"/>
  <arg name="iterations_r2" default="1000" doc="r2's sample budget"/>
  <arg name="early_stop_r1" default="" doc="r1's PRM stopping rule near the goal (false: all n samples, Prueba 3); empty: planner.yaml's"/>
  <arg name="early_stop_r2" default="" doc="r2's PRM stopping rule near the goal; empty: planner.yaml's"/>
  <arg name="retries" default="2" doc="replanning attempts after 'no path' (0: the thesis's single attempt)"/>
  <arg name="run_id" default="" doc="label in results/runs.csv"/>
  <arg name="results_dir" default="" doc="where runs.csv goes"/>
  <arg name="r1_x" doc="r1 start x"/>
  <arg name="r1_y" doc="r1 start y"/>
  <arg name="r2_x" doc="r2 start x"/>
  <arg name="r2_y" doc="r2 start y"/>
  <arg name="goal_r1" doc="r1 goal 'X Y'"/>
  <arg name="goal_r2" doc="r2 goal 'X Y'"/>

  <include file="$(find path_planning)/launch/bringup.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="sim" value="$(arg sim)"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="retries" value="$(arg retries)"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="args" value="x_r1:=$(arg r1_x) y_r1:=$(arg r1_y) x_r2:=$(arg r2_x) y_r2:=$(arg r2_y) goal_r1:='$(arg goal_r1)' goal_r2:='$(arg goal_r2)' obstacles_r1:='$(arg obstacles_r1)' obstacles_r2:='$(arg obstacles_r2)' sigma_r1:=$(arg sigma_r1) sigma_r2:=$(arg sigma_r2) iterations_r1:=$(arg iterations_r1) iterations_r2:=$(arg iterations_r2) early_stop_r1:=$(arg early_stop_r1) early_stop_r2:=$(arg early_stop_r2)"/>
  </include>

  <node pkg="path_planning" type="run_monitor" name="monitor" required="$(arg end_with_monitor)" output="screen">
    <param name="output" value="$(arg output)"/>
    <param name="sim_timeout" value="$(arg sim_timeout)"/>
    <rosparam subst_value="true">
      meta: {prueba: $(arg prueba), algorithm: $(arg algorithm), obstacles_r1: "$(arg obstacles_r1)",
             obstacles_r2: "$(arg obstacles_r2)", seed: $(arg seed), run_id: "$(arg run_id)"}
    </rosparam>
  </node>

  <!-- every robot's topics, whatever the fleet (a regex, not a list of names) -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-O $(arg bag) -e '/(tf|tf_static|map|map_metadata|sim/contacts)|/[A-Za-z][A-Za-z0-9_]*/(planner/markers|planner/result|plan|odom|scan|joint_states)'"/>
</launch>
