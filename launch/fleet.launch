<launch>
  <!-- A fleet of N robots from one file: generates the per-robot launch file and rviz config from
       $(arg fleet) (path_planning.fleet) and runs them under this launch; ends with it. Pass any
       arg of the generated file through `args`, e.g. args:="rtf:=0 rviz:=true goal_r1:='1 2'". -->
  <arg name="fleet" default="$(find path_planning)/params/fleet.yaml" doc="the fleet file (params/fleet.yaml: the thesis's two robots)"/>
  <arg name="args" default="" doc="overrides for the generated launch file: rtf:=0 rviz:=true planners:='r1' ..."/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="path_planning" type="fleet" name="fleet" args="$(arg fleet) $(arg args)" output="screen" required="true"/>
</launch>
