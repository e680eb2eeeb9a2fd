<?xml version="1.0"?>
<!--
  Franka Emika Panda, 7 revolute joints, fixed base, no hand: the kinematics and the link inertial
  parameters identified by
    C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic Identification of the
    Franka Emika Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization",
    IEEE Robotics and Automation Letters 4(4), 2019, pp. 4147-4154,
  as the authors publish them in https://github.com/marcocognetti/FrankaEmikaPandaDynModel:
    - masses, centres of mass and inertia tensors: matlab/ConvertDynPars2VREP/DynPars2VREP.m (the
      variables m, CoM_l and Il; the file says they are tables VIII and IX of the paper's
      supplementary material). Il's rows are (Ixx, Ixy, Ixz, Iyy, Iyz, Izz) about the link's centre
      of mass, axes parallel to the link frame ("barycentral", as the script's comment says);
      CoM_l is in the link frame. Copied digit for digit below. (The script's vec2sm is not in the
      repository; the other common order, xx yy zz xy xz yz, would give link 1 a negative Iyy,
      while the paper's point is that its parameters are physically feasible: every tensor below
      is positive definite and obeys the triangle inequality, which the parser checks.)
    - kinematics: matlab/utils/Load_Franka_DH.m, Franka's modified (Craig) Denavit-Hartenberg table,
      also published by Franka Emika in the FCI documentation ("Robot and interface
      specifications"). Joint origin of link i in link i-1, as in puma560-5dof.urdf:
          xyz = (a_{i-1}, -d_i sin(alpha_{i-1}), d_i cos(alpha_{i-1})), rpy = (alpha_{i-1}, 0, 0),
      axis +z; link frames are the DH frames, so the paper's link-frame data apply unchanged.
  Not modelled (and not in this file): the paper's identified joint friction (its own model, not a
  rigid-body term), a separate motor-rotor inertia (the published parameter set has no such entry;
  the arm file sets no armature), the gripper. Link 1's centre-of-mass z and Ixx, Iyy do not enter any joint torque (link
  1 only turns about its own z axis); they are the published values anyway.
  Joint limits: Franka's published position, velocity and torque limits (FCI documentation,
  "Robot and interface specifications"), for information: no plant of this project enforces them.
  Visuals: cylinders along the DH offsets, drawing only. World z is up; at q = 0 the arm stands
  straight up (d1 + d3 + d5 = 1.033 m to link 5, the flange 0.107 m out along link 7's z).
-->
<robot name="panda">
  <link name="panda_link0">
    <visual>
      <origin xyz="0 0 0.1665" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.333"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link1">
    <inertial>
      <origin xyz="3.875e-03 2.081e-03 0" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="7.0337e-01" ixy="-1.3900e-04" ixz="6.7720e-03" iyy="7.0661e-01" iyz="1.9169e-02" izz="9.1170e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-3.141e-03 -2.872e-02 3.495e-03" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="7.9620e-03" ixy="-3.9250e-03" ixz="1.0254e-02" iyy="2.8110e-02" iyz="7.0400e-04" izz="2.5995e-02"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.158 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.316"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link3">
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="3.7242e-02" ixy="-4.7610e-03" ixz="-1.1396e-02" iyy="3.6155e-02" iyz="-1.2805e-02" izz="1.0830e-02"/>
    </inertial>
    <visual>
      <origin xyz="0.04125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.0825"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="2.5853e-02" ixy="7.7960e-03" ixz="-1.3320e-03" iyy="1.9552e-02" iyz="8.6410e-03" izz="2.8323e-02"/>
    </inertial>
    <visual>
      <origin xyz="-0.0825 0.192 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.384"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="3.5549e-02" ixy="-2.1170e-03" ixz="-4.0370e-03" iyy="2.9474e-02" iyz="2.2900e-04" izz="8.6270e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="1.9640e-03" ixy="1.0900e-04" ixz="-1.1580e-03" iyy="4.3540e-03" iyz="3.4100e-04" izz="5.4330e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.088"/></geometry>
      <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
    </visual>
  </link>
  <link name="panda_link7">
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="7.35522e-01"/>
      <inertia ixx="1.2516e-02" ixy="-4.2800e-04" ixz="-1.1960e-03" iyy="1.0027e-02" iyz="-7.4100e-04" izz="4.8150e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.107"/></geometry>
      <material name="dark"><color rgba="0.3 0.3 0.32 1"/></material>
    </visual>
  </link>
  <!-- The flange: a massless frame welded to link 7 (DH row 8: d = 0.107, fixed). -->
  <link name="panda_link8">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
      <material name="dark"><color rgba="0.3 0.3 0.32 1"/></material>
    </visual>
  </link>

  <!-- alpha0 = 0, a0 = 0, d1 = 0.333 -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>
  <!-- alpha1 = -pi/2, a1 = 0, d2 = 0 -->
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.1750"/>
  </joint>
  <!-- alpha2 = +pi/2, a2 = 0, d3 = 0.316 -->
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>
  <!-- alpha3 = +pi/2, a3 = 0.0825, d4 = 0 -->
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.1750"/>
  </joint>
  <!-- alpha4 = -pi/2, a4 = -0.0825, d5 = 0.384 -->
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>
  <!-- alpha5 = +pi/2, a5 = 0, d6 = 0 -->
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.6100"/>
  </joint>
  <!-- alpha6 = +pi/2, a6 = 0.088, d7 = 0 -->
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>
  <!-- alpha7 = 0, a7 = 0, d8 = 0.107: the flange, welded -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
