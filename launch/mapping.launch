<launch>
  <!-- The thesis's gmapping step (ejecutar_gmapping) for any world: the simulator, the mapper fusing
       the robots' lasers with scan-to-map pose correction, one planner node per robot serving
       move_base on the growing map (unknown cells allowed), and the frontier explorer sending them
       MoveBase goals until no frontier is left; then the map is saved (map_saver format) and the
       launch ends. explore:=routes drives mundo.world's fixed waypoint routes instead (the earlier
       explorer, until the map stops growing). Watch it with rviz:=true (/map and the robots).
       The robots are the fleet's (fleet:=FILE, any number): the simulator and the planners come
       from its generated launch file, as in bringup.launch. -->
  <arg name="world" default="$(find path_planning)/worlds/mundo.world" doc="Gazebo SDF world to map"/>
  <arg name="explore" default="frontiers" doc="frontiers (any world) | routes (mundo.world's waypoint routes)"/>
  <arg name="fleet" default="$(find path_planning)/params/fleet_mapping.yaml" doc="the fleet file: the robots and their spawns (default: the thesis's two, where its launch spawns them)"/>
  <arg name="args" default="" doc="per-robot overrides for an include: args:=&quot;x_r1:=1.0 y_r1:=2.0&quot;; on the command line as they are (x_r2:=30 parks r2 out of the way)"/>
  <arg name="robots" default="" doc="the robots that explore and map, e.g. [r1] (the others stay parked); empty: all of the fleet's"/>
  <arg name="map_file" default="$(find path_planning)/maps/mapa"
       doc="where the explorer saves the map at the end (mapname: writes MAPNAME.pgm + MAPNAME.yaml); empty: do not save"/>
  <arg name="ground_truth" default="false" doc="map at the simulator's true poses (tf map -> scan), no correction: mapping with known poses"/>
  <arg name="correct" default="$(eval not ground_truth)" doc="scan-to-map pose correction (false: insert scans at the raw odometry pose)"/>
  <arg name="relocalize" default="true" doc="a robot without a trusted scan match is lost: its scans go in provisionally until the mapper relocalizes it against the map (false: every scan is mapped at its matched pose)"/>
  <arg name="odom_noise" default="0.0" doc="simulator odometry noise: std of the relative error of each wheel increment, e.g. 0.05"/>
  <arg name="mapper_params" default="" doc="a YAML file of the mapper's parameters (its MapperConfig fields; matcher: {...} the scan matcher's); the args correct, relocalize and imu override it; an unknown key stops the mapper"/>
  <arg name="imu" default="true" doc="the mapper turns its predictions by each robot's gyro (/rX/imu) instead of its wheels (false: by the wheels, as without an IMU)"/>
  <arg name="rtf" default="1.0" doc="simulator real-time factor; 0 = as fast as possible, in lockstep with the planners"/>
  <arg name="seed" default="0" doc="simulator noise seed"/>
  <arg name="map_update_interval" default="2.0" doc="s of sim time between /map publications"/>
  <arg name="max_time" default="1800.0" doc="s of sim time after which exploration ends regardless"/>
  <arg name="publish_tf" default="$(eval not ground_truth)"
       doc="the mapper publishes the corrected map -> rX/odom (the simulator's perfect one is then off); false: the simulator's ground truth"/>
  <arg name="algorithm" default="rrt" doc="the planners' algorithm (rrt | prm)"/>
  <arg name="potential_scale" default="3.0" doc="frontier cost = potential_scale * distance - gain_scale * size (explore_lite)"/>
  <arg name="gain_scale" default="1.0" doc="see potential_scale"/>
  <arg name="min_frontier_size" default="0.5" doc="m: smaller frontiers are ignored"/>
  <arg name="return_when_lost" default="" doc="m a robot has driven lost by the mapper (its matches untrusted) before the explorer sends it back, once per loss, to where its scans last matched the map (empty or 0: never, FrontierParams' default), e.g. 8"/>
  <arg name="progress_timeout" default="30.0" doc="s of sim time without getting closer to a goal (along the map's free cells or in a straight line) before it is blacklisted"/>
  <arg name="region" default="[-6.0, 6.0, -6.0, 6.0]" doc="explore only inside [x_min, x_max, y_min, y_max] (the planners' bounds)"/>
  <arg name="growth_window" default="30.0" doc="explore:=routes: s; ends when the map grew less than min_growth over this window"/>
  <arg name="min_growth" default="0.5" doc="explore:=routes: m² (see growth_window)"/>
  <arg name="missing_ray_length" default="3.5" doc="m: with explore:=frontiers a beam that returned nothing clears this far (the LDS-01's range), so open space gets known"/>
  <arg name="rviz" default="false" doc="start rviz showing /map"/>
  <arg name="frontiers" value="$(eval explore == 'frontiers')"/>

  <param name="/use_sim_time" value="true"/>
  <arg name="map_tf" value="$(eval not publish_tf)"/>
  <arg name="planners" value="$(eval 'none' if not frontiers else robots.strip('[]').replace(',', ' '))"/>
  <!-- await_mapper: at rtf 0 the simulator's first scans wait until the mapper listens (it may take
       seconds to start) -->
  <node pkg="path_planning" type="fleet" name="fleet" output="screen" required="true"
        args="$(arg fleet) --launch $(find path_planning)/launch/mapping.launch world:='$(arg world)' rtf:=$(arg rtf) seed_sim:=$(arg seed) odom_noise:=$(arg odom_noise) await_mapper:=true serve_map:=false map_tf:=$(arg map_tf) planners:='$(arg planners)' goals:=false algorithm:=$(arg algorithm) obstacles:=none map_source:=map allow_unknown:=true run_id:=mapping $(arg args)"/>

  <node pkg="path_planning" type="mapper" name="mapper" output="screen">
    <rosparam if="$(eval mapper_params != '')" command="load" file="$(arg mapper_params)"/>
    <rosparam if="$(eval robots != '')" param="robots" subst_value="true">$(arg robots)</rosparam>
    <param name="correct" value="$(arg correct)"/>
    <param name="relocalize" value="$(arg relocalize)"/>
    <param name="use_imu" value="$(arg imu)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="pose_frame" value="$(eval 'map' if ground_truth else 'odom')"/>
    <param name="missing_data_ray_length" value="$(eval arg('missing_ray_length') if arg('frontiers') else 0.0)"/>
    <param name="map_update_interval" value="$(arg map_update_interval)"/>
  </node>

  <group if="$(arg frontiers)">
    <node pkg="path_planning" type="frontier_explorer" name="explorer" output="screen" required="true">
      <rosparam if="$(eval robots != '')" param="robots" subst_value="true">$(arg robots)</rosparam>
      <rosparam param="region" subst_value="true">$(arg region)</rosparam>
      <param name="map_file" value="$(arg map_file)"/>
      <param name="max_time" value="$(arg max_time)"/>
      <param name="potential_scale" value="$(arg potential_scale)"/>
      <param name="gain_scale" value="$(arg gain_scale)"/>
      <param name="min_frontier_size" value="$(arg min_frontier_size)"/>
      <param name="progress_timeout" value="$(arg progress_timeout)"/>
      <param if="$(eval return_when_lost != '')" name="return_when_lost" value="$(arg return_when_lost)"/>
    </node>
  </group>

  <node unless="$(arg frontiers)" pkg="path_planning" type="explorer" name="explorer" output="screen" required="true">
    <rosparam if="$(eval robots != '')" param="robots" subst_value="true">$(arg robots)</rosparam>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="growth_window" value="$(arg growth_window)"/>
    <param name="min_growth" value="$(arg min_growth)"/>
    <param name="max_time" value="$(arg max_time)"/>
  </node>

  <group if="$(arg rviz)">
    <node pkg="rviz" type="rviz" name="rviz" args="-f map"/>
  </group>
</launch>
