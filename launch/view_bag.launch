<launch>
  <!-- Replay a recorded run (menuTesis.sh with its record flag) into Rviz with the package's config: the bag's
       own clock drives sim time, its latched markers, paths and tf_static are re-latched. -->
  <arg name="bag" doc="the bag to play, e.g. results/prueba1-rrt-...bag"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="loop" default="false" doc="play the bag again and again"/>
  <arg name="pause" default="false" doc="start paused (space in the play node's terminal resumes)"/>
  <arg name="rviz" default="true" doc="open Rviz (false: play only, e.g. into a running Rviz)"/>
  <arg name="urdf" default="$(find path_planning)/urdf/turtlebot3_burger.urdf" doc="robot description for the RobotModel displays"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/r1/robot_description" textfile="$(arg urdf)"/>
  <param name="/r2/robot_description" textfile="$(arg urdf)"/>
  <arg if="$(arg loop)" name="loop_flag" value="-l"/>
  <arg unless="$(arg loop)" name="loop_flag" value="-k"/>
  <arg if="$(arg pause)" name="pause_flag" value="--pause"/>
  <arg unless="$(arg pause)" name="pause_flag" value=""/>
  <node pkg="rosbag" type="play" name="play" required="true"
        args="--clock $(arg loop_flag) $(arg pause_flag) -r $(arg rate) $(arg bag)"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find path_planning)/rviz/path_planning.rviz"/>
</launch>
