<?xml version="1.0"?>
<!--
  The 5-DOF arm of the paper as a rigid-body chain: PUMA 560 joints 1-5 (waist, shoulder, elbow,
  forearm roll, wrist bend), joint 6 welded at q6 = 0.

  Kinematics: Craig modified DH of Armstrong, Khatib & Burdick (1986) as in P. Corke's
  mdl_puma560akb.m. Joint origin of link i in link i-1:
      xyz = (a_{i-1}, -d_i sin(alpha_{i-1}), d_i cos(alpha_{i-1})),  rpy = (alpha_{i-1}, 0, 0),  axis +z.
  Inertias: the "calibrated" column of shared/design/model.md section 7 (link-2 Ixx 0.35186, link-1
  Izz 0.001, link-3 Izz 0.08526 with Ixx/Iyy shifted equally, link-2 Izz 0.54089), which reproduces
  Armstrong's closed-form constants to < 1 %. Principal moments about the COM, link-frame axes.
  Link 1 has no mass in the AKB table; 1 g on the joint-1 axis with Ixx = Iyy = Izz/2 makes it a
  valid rigid body and changes no joint torque (it only ever turns about its own z axis).

  Not in URDF, and so in the arm files beside this one (puma560-5dof-*.toml): the motor inertias
  (armature) and the direction of joint 1.
  Joint limits are the PUMA 560's, for information: no plant of this project enforces them.
  Visuals (drawing only, `exofmu view`): cylinders and boxes sized from the link lengths and offsets
  above (a2 = 0.4318 upper arm, d4 = 0.4331 forearm, d2 = 0.2435 shoulder offset, d3 = -0.0934 elbow
  offset), a 0.6 m pedestal, and a 0.0562 m flange on link 6. No consumer reads them for dynamics.
  World z is up; zero pose: upper arm along +x, forearm vertical.
-->
<robot name="puma560_5dof">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 -0.3350" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.6"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.6600" rpy="0 0 0"/>
      <geometry><box size="0.4 0.4 0.06"/></geometry>
      <material name="dark"><color rgba="0.3 0.3 0.32 1"/></material>
    </visual>
  </link>

  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.07"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.1218 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.2435"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 -0.016" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.35186" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.54089"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.2"/></geometry>
      <material name="blue"><color rgba="0.25 0.45 0.8 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.2159 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.4318"/></geometry>
      <material name="blue"><color rgba="0.25 0.45 0.8 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.4318 0 -0.0467" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.0934"/></geometry>
      <material name="blue"><color rgba="0.25 0.45 0.8 1"/></material>
    </visual>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 -0.070 0.014" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.06988" ixy="0" ixz="0" iyy="0.01638" iyz="0" izz="0.08526"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
      <material name="orange"><color rgba="0.9 0.55 0.2 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0203 -0.2166 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.4331"/></geometry>
      <material name="orange"><color rgba="0.9 0.55 0.2 1"/></material>
    </visual>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.8e-3" iyz="0" izz="1.3e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
      <material name="dark"><color rgba="0.3 0.3 0.32 1"/></material>
    </visual>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.3e-3" ixy="0" ixz="0" iyy="0.3e-3" iyz="0" izz="0.4e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038" length="0.07"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.15e-3" ixy="0" ixz="0" iyy="0.15e-3" iyz="0" izz="0.04e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0281" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.0562"/></geometry>
      <material name="orange"><color rgba="0.9 0.55 0.2 1"/></material>
    </visual>
  </link>

  <!-- alpha0 = 0, a0 = 0, d1 = 0 -->
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7925" upper="2.7925" effort="97.6" velocity="8"/>
  </joint>
  <!-- alpha1 = -pi/2, a1 = 0, d2 = 0.2435 -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.2435 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9270" upper="0.7854" effort="186.4" velocity="10"/>
  </joint>
  <!-- alpha2 = 0, a2 = 0.4318, d3 = -0.0934 -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 -0.0934" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="3.9270" effort="89.4" velocity="10"/>
  </joint>
  <!-- alpha3 = +pi/2, a3 = -0.0203, d4 = 0.4331 -->
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.0203 -0.4331 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9199" upper="2.9671" effort="24.2" velocity="10"/>
  </joint>
  <!-- alpha4 = -pi/2, a4 = 0, d5 = 0 -->
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453" upper="1.7453" effort="20.1" velocity="10"/>
  </joint>
  <!-- alpha5 = +pi/2, a5 = 0, d6 = 0; welded at q6 = 0 -->
  <joint name="joint6_welded" type="fixed">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
</robot>
