<?xml version="1.0"?>
<!-- TurtleBot3 Burger from primitive shapes, for pybullet and for rviz's RobotModel.

     Dimensions, joint origins and masses follow ROBOTIS's turtlebot3_description
     (urdf/turtlebot3_burger.urdf.xacro): wheel radius 0.033 m, wheel separation 0.160 m, body box
     0.140 x 0.140 x 0.143 m, footprint about 0.138 x 0.178 m, height 0.192 m, LDS-01 on top.
     ROBOTIS's meshes are replaced by boxes and cylinders (their package:// paths do not exist here).
     Differences from ROBOTIS, both for a stable rigid-body simulation:
       * base_link's centre of mass sits at the body box centre (x = -0.032) instead of on the wheel
         axle, so the robot rests on wheels and caster instead of balancing on the axle;
       * the caster is a sphere touching the floor (ROBOTIS's box reaches 4 mm below it), and the
         simulator gives it no friction (Gazebo makes it a ball joint: it rolls where ours slides).
     One file for every robot: per-robot frames (r1/base_link, ...) come from the simulator, which
     publishes this file's joints under the robot's tf prefix (or robot_state_publisher's tf_prefix). -->
<robot name="turtlebot3_burger">
  <material name="dark"><color rgba="0.30 0.30 0.30 1.0"/></material>
  <material name="light_black"><color rgba="0.15 0.15 0.15 1.0"/></material>
  <material name="grey"><color rgba="0.60 0.60 0.60 1.0"/></material>

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="-0.032 0 0.0715" rpy="0 0 0"/>
      <geometry><box size="0.138 0.140 0.143"/></geometry>
      <material name="light_black"/>
    </visual>
    <collision>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <geometry><box size="0.140 0.140 0.143"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <mass value="0.82573504"/>
      <inertia ixx="2.2124416e-03" ixy="-1.2294101e-05" ixz="3.4938785e-05"
               iyy="2.1193702e-03" iyz="-5.0120904e-06" izz="2.0064271e-03"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0.0 0.08 0.023" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_left_link">
    <visual>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <inertial>
      <mass value="2.8498940e-02"/>
      <inertia ixx="1.1175580e-05" ixy="-4.2369783e-11" ixz="-5.9381719e-09"
               iyy="1.1192413e-05" iyz="-1.4400107e-11" izz="2.0712558e-05"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0.0 -0.080 0.023" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_right_link">
    <visual>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <inertial>
      <mass value="2.8498940e-02"/>
      <inertia ixx="1.1175580e-05" ixy="-4.2369783e-11" ixz="-5.9381719e-09"
               iyy="1.1192413e-05" iyz="-1.4400107e-11" izz="2.0712558e-05"/>
    </inertial>
  </link>

  <joint name="caster_back_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.081 0 -0.004" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_link">
    <visual>
      <geometry><sphere radius="0.006"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="7.2e-08" ixy="0" ixz="0" iyy="7.2e-08" iyz="0" izz="7.2e-08"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.032 0 0.068" rpy="0 0 0"/>
  </joint>

  <link name="imu_link"/>

  <joint name="scan_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_scan"/>
    <origin xyz="-0.032 0 0.172" rpy="0 0 0"/>
  </joint>

  <!-- LDS-01: a 0.055 m radius drum, 0.0315 m tall, its top at 0.192 m above the floor. -->
  <link name="base_scan">
    <visual>
      <origin xyz="0.015 0 -0.0065" rpy="0 0 0"/>
      <geometry><cylinder length="0.0315" radius="0.055"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 -0.0065" rpy="0 0 0"/>
      <geometry><cylinder length="0.0315" radius="0.055"/></geometry>
    </collision>
    <inertial>
      <mass value="0.114"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001"/>
    </inertial>
  </link>
</robot>
