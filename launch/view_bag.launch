<launch>
  <!-- Replay a recorded run (menuTesis.sh with its record flag) into Rviz with the fleet's generated
       config: the bag's own clock drives sim time, its latched markers, paths and tf_static are
       re-latched. The fleet file names the robots the bag recorded (their displays and descriptions). -->
  <arg name="bag" doc="the bag to play, e.g. results/prueba1-rrt-...bag"/>
  <arg name="fleet" default="$(find path_planning)/params/fleet.yaml" doc="the fleet file of the recorded run"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="loop" default="false" doc="play the bag again and again"/>
  <arg name="pause" default="false" doc="start paused (space in the play node's terminal resumes)"/>
  <arg name="rviz" default="true" doc="open Rviz (false: play only, e.g. into a running Rviz)"/>

  <param name="/use_sim_time" value="true"/>
  <arg if="$(arg loop)" name="loop_flag" value="-l"/>
  <arg unless="$(arg loop)" name="loop_flag" value="-k"/>
  <arg if="$(arg pause)" name="pause_flag" value="--pause"/>
  <arg unless="$(arg pause)" name="pause_flag" value=""/>
  <node pkg="rosbag" type="play" name="play" required="true"
        args="--clock $(arg loop_flag) $(arg pause_flag) -r $(arg rate) $(arg bag)"/>
  <node pkg="path_planning" type="fleet" name="fleet" output="screen"
        args="$(arg fleet) --launch $(find path_planning)/launch/view_bag.launch sim:=false planners:=none rviz:=$(arg rviz)"/>
</launch>
