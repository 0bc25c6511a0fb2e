<launch>
  <!-- The thesis's gmapping step (ejecutar_gmapping): the simulator, the mapper fusing both robots'
       lasers with scan-to-map pose correction, and the explorer that drives r1 and r2 along their
       routes until the mapped area stops growing, then saves the map (map_saver format) and ends
       the launch. Watch it with rviz:=true (the /map display and both robots). -->
  <arg name="map_file" default="$(find path_planning)/maps/mapa"
       doc="where the explorer saves the map at the end (mapname: writes MAPNAME.pgm + MAPNAME.yaml); empty: do not save"/>
  <arg name="correct" default="true" doc="scan-to-map pose correction (false: insert scans at the raw odometry pose)"/>
  <arg name="odom_noise" default="0.0" doc="simulator odometry noise: std of the relative error of each wheel increment, e.g. 0.05"/>
  <arg name="rtf" default="1.0" doc="simulator real-time factor; 0 = as fast as possible"/>
  <arg name="seed" default="0" doc="simulator noise seed"/>
  <arg name="map_update_interval" default="2.0" doc="s of sim time between /map publications"/>
  <arg name="growth_window" default="30.0" doc="s: exploration ends when the map grew less than min_growth over this window"/>
  <arg name="min_growth" default="0.5" doc="m² (see growth_window)"/>
  <arg name="max_time" default="600.0" doc="s of sim time after which exploration ends regardless"/>
  <arg name="publish_tf" default="true"
       doc="the mapper publishes the corrected map -> rX/odom (the simulator's perfect one is then off); false: the simulator's ground truth"/>
  <arg name="rviz" default="false" doc="start rviz showing /map"/>
  <arg name="world" default="$(find path_planning)/worlds/mundo.world" doc="Gazebo SDF world to map"/>

  <include file="$(find path_planning)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="odom_noise" value="$(arg odom_noise)"/>
    <arg name="serve_map" value="false"/>
    <arg name="map_tf" value="$(eval not publish_tf)"/>
  </include>

  <node pkg="path_planning" type="mapper" name="mapper" output="screen">
    <rosparam param="robots">[r1, r2]</rosparam>
    <param name="correct" value="$(arg correct)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="map_update_interval" value="$(arg map_update_interval)"/>
  </node>

  <node pkg="path_planning" type="explorer" name="explorer" output="screen" required="true">
    <rosparam param="robots">[r1, r2]</rosparam>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="growth_window" value="$(arg growth_window)"/>
    <param name="min_growth" value="$(arg min_growth)"/>
    <param name="max_time" value="$(arg max_time)"/>
  </node>

  <group if="$(arg rviz)">
    <node pkg="rviz" type="rviz" name="rviz" args="-f map"/>
  </group>
</launch>
