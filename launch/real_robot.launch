<launch>
  <!-- The planner node for a real TurtleBot3 (no simulator): the robot's own drivers publish
       /ROBOT/odom, /ROBOT/scan, /ROBOT/imu and tf ROBOT/odom -> ROBOT/base_footprint (turtlebot3_bringup
       with multi_robot_name:=ROBOT), localization comes from outside the planner:
       map:=FILE.yaml  - this map is served on /map and something else publishes map -> ROBOT/odom
                         (amcl where installed, or any localizer);
       map:=""         - the package's mapper maps with the robot's laser and localizes it
                         (map -> ROBOT/odom), and the planner plans on that growing map.
       The robot is then driven through /ROBOT/move_base (action), /ROBOT/move_base/make_plan and
       /ROBOT/move_base_simple/goal. See README "On a real TurtleBot3". -->
  <arg name="robot" doc="the robot's name: its namespace and tf prefix"/>
  <arg name="robots" default="" doc="every robot's name by priority when several run, '[r1, r2]' (its peers); empty: /fleet/robots, else this one alone"/>
  <arg name="map" default="" doc="map_server YAML of the robot's surroundings; empty: map and localize with the package's mapper"/>
  <arg name="algorithm" default="rrt" doc="rrt | prm"/>
  <arg name="obstacles" default="none" doc="virtual obstacles (params/obstacles.yaml) on top of the map"/>

  <node if="$(eval map != '')" pkg="path_planning" type="map_server" name="map_server" args="$(arg map)"/>
  <node if="$(eval map == '')" pkg="path_planning" type="mapper" name="mapper" output="screen">
    <rosparam param="robots" subst_value="true">[$(arg robot)]</rosparam>
    <param name="publish_tf" value="true"/>
    <param name="missing_data_ray_length" value="3.5"/>
  </node>
  <include file="$(find path_planning)/launch/includes/planner.launch.xml">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="obstacles" value="$(arg obstacles)"/>
    <arg name="map_source" value="$(eval 'both' if obstacles != 'none' else 'map')"/>
    <arg name="allow_unknown" value="$(eval map == '')"/>
    <arg name="run_id" value="real-$(arg robot)"/>
    <arg name="robots" value="$(arg robots)"/>
  </include>
</launch>
