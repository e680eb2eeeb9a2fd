<?xml version="1.0"?>
<!--
  A planar two-link arm in a vertical plane: the textbook "planar elbow manipulator" of Spong,
  Hutchinson & Vidyasagar, Robot Modeling and Control (Wiley, 2006), section 7.4.2, with round
  numbers. crates/exo_rigid/tests/planar_2link.rs writes that book's closed-form M(q), C(q, q_dot)
  (Christoffel symbols) and G(q) and checks the rigid-body model of this file against them.

  The plane is world x-z, z up; both joints turn about -y, so q1 is the angle of link 1 above the
  horizontal +x axis and q2 the angle of link 2 relative to link 1, both counter-clockwise seen from
  -y (the book's convention). At q = 0 both links lie along +x.

      link   length l_i   COM on the link axis lc_i   mass m_i   inertia about the COM, y axis I_i
      1      1.0 m        0.5 m                        2.0 kg     0.2 kg m^2
      2      0.8 m        0.4 m                        1.0 kg     0.05 kg m^2

  The other principal moments (about the link axis x and about z) take no part in planar motion; they
  are set to make each link a valid rigid body (the triangle inequality: I_zz = I_yy, I_xx small).
  No armature (the arm file beside this one, planar-2link.toml, sets none). The joint limits are
  round figures for information (docs/own-arm.md): no plant of this project enforces them.
-->
<robot name="planar_2link">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="1.0"/></geometry>
      <material name="blue"><color rgba="0.25 0.45 0.8 1"/></material>
    </visual>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.8"/></geometry>
      <material name="orange"><color rgba="0.9 0.55 0.2 1"/></material>
    </visual>
  </link>
  <!-- The tip of link 2 (l2 = 0.8 m): a massless frame, welded. -->
  <link name="tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="dark"><color rgba="0.3 0.3 0.32 1"/></material>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <!-- At the end of link 1, l1 = 1.0 m along its axis. -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="50" velocity="10"/>
  </joint>
  <joint name="tip_welded" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>
</robot>
