<?xml version="1.0"?>
<!-- Universal Robots UR5 for iknet-bench. Kinematics: UR's published DH for the UR5 (d1 0.089159,
     a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823) with the ur_description offsets
     (shoulder_offset 0.13585, elbow_offset -0.1197, wrist_1_length = d4 - elbow_offset -
     shoulder_offset = 0.093), arranged as ros-industrial universal_robot (kinetic-devel)
     ur_description's ur5_robot.urdf (same tree, names, frames and axes; pi/2 to 17 digits).
     Limits, efforts and velocities: as that URDF. Inertials: copied from it (the shared reference's
     robots/ur5/ur5_robot.urdf, from example-robot-data 6.0.0). Collision geometry: per link, the
     union of two boxes enclosing every triangle of the reference collision STL (0.5 mm margin; the link
     cut by the plane normal to a link-frame axis, on a 0.1 mm grid, that minimises the total volume;
     each box also encloses the mesh section by that plane); ee_link's reference 1 cm collision cube (inside
     wrist_3's mesh) is dropped. Dynamics, transmissions, gazebo tags dropped. Written by
     scripts/write_robot_urdfs.py, which also checks containment and FK against the reference. -->
<robot name="ur5">
  <material name="grey"><color rgba="0.7 0.7 0.7 1.0"/></material>
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">  <!-- encloses reference mesh base.stl; cut along y at -0.07360 -->
    <visual><origin xyz="-0.00004 -0.09180 0.00554" rpy="0 0 0"/><geometry><box size="0.01138 0.03742 0.01144"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.00003 -0.00002 0.00900" rpy="0 0 0"/><geometry><box size="0.14822 0.14816 0.02502"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.00004 -0.09180 0.00554" rpy="0 0 0"/><geometry><box size="0.01138 0.03742 0.01144"/></geometry></collision>
    <collision><origin xyz="0.00003 -0.00002 0.00900" rpy="0 0 0"/><geometry><box size="0.14822 0.14816 0.02502"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443333156" ixy="0.0" ixz="0.0" iyy="0.00443333156" iyz="0.0" izz="0.0072"/>
    </inertial>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150.0" velocity="3.15" lower="-6.28318530718" upper="6.28318530718"/>
  </joint>
  <link name="shoulder_link">  <!-- encloses reference mesh shoulder.stl; cut along y at -0.03800 -->
    <visual><origin xyz="-0.00006 -0.04887 -0.00433" rpy="0 0 0"/><geometry><box size="0.09260 0.02276 0.12276"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.00005 0.01625 0.00163" rpy="0 0 0"/><geometry><box size="0.11992 0.10952 0.13468"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.00006 -0.04887 -0.00433" rpy="0 0 0"/><geometry><box size="0.09260 0.02276 0.12276"/></geometry></collision>
    <collision><origin xyz="0.00005 0.01625 0.00163" rpy="0 0 0"/><geometry><box size="0.11992 0.10952 0.13468"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.010267495893" ixy="0.0" ixz="0.0" iyy="0.010267495893" iyz="0.0" izz="0.00666"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" velocity="3.15" lower="-6.28318530718" upper="6.28318530718"/>
  </joint>
  <link name="upper_arm_link">  <!-- encloses reference mesh upperarm.stl; cut along x at -0.05810 -->
    <visual><origin xyz="-0.05900 0.03633 0.21278" rpy="0 0 0"/><geometry><box size="0.00280 0.01488 0.45030"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.00069 0.00170 0.21258" rpy="0 0 0"/><geometry><box size="0.11858 0.13480 0.54566"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.05900 0.03633 0.21278" rpy="0 0 0"/><geometry><box size="0.00280 0.01488 0.45030"/></geometry></collision>
    <collision><origin xyz="0.00069 0.00170 0.21258" rpy="0 0 0"/><geometry><box size="0.11858 0.13480 0.54566"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.28" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.22689067591" ixy="0.0" ixz="0.0" iyy="0.22689067591" iyz="0.0" izz="0.0151074"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" velocity="3.15" lower="-3.14159265359" upper="3.14159265359"/>
  </joint>
  <link name="forearm_link">  <!-- encloses reference mesh forearm.stl; cut along z at 0.07410 -->
    <visual><origin xyz="0.00031 0.00743 0.00806" rpy="0 0 0"/><geometry><box size="0.11746 0.09518 0.13310"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.00002 -0.00484 0.25269" rpy="0 0 0"/><geometry><box size="0.07882 0.10568 0.35818"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.00031 0.00743 0.00806" rpy="0 0 0"/><geometry><box size="0.11746 0.09518 0.13310"/></geometry></collision>
    <collision><origin xyz="-0.00002 -0.00484 0.25269" rpy="0 0 0"/><geometry><box size="0.07882 0.10568 0.35818"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.25" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.049443313556" ixy="0.0" ixz="0.0" iyy="0.049443313556" iyz="0.0" izz="0.004095"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28.0" velocity="3.2" lower="-6.28318530718" upper="6.28318530718"/>
  </joint>
  <link name="wrist_1_link">  <!-- encloses reference mesh wrist1.stl; cut along y at 0.12300 -->
    <visual><origin xyz="0.00014 0.08525 -0.00484" rpy="0 0 0"/><geometry><box size="0.07850 0.07652 0.10568"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.00002 0.12776 -0.00330" rpy="0 0 0"/><geometry><box size="0.05112 0.01052 0.10260"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.00014 0.08525 -0.00484" rpy="0 0 0"/><geometry><box size="0.07850 0.07652 0.10568"/></geometry></collision>
    <collision><origin xyz="-0.00002 0.12776 -0.00330" rpy="0 0 0"/><geometry><box size="0.05112 0.01052 0.10260"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.111172755531" ixy="0.0" ixz="0.0" iyy="0.111172755531" iyz="0.0" izz="0.21942"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="28.0" velocity="3.2" lower="-6.28318530718" upper="6.28318530718"/>
  </joint>
  <link name="wrist_2_link">  <!-- encloses reference mesh wrist2.stl; cut along z at 0.12410 -->
    <visual><origin xyz="-0.00009 -0.00484 0.08662" rpy="0 0 0"/><geometry><box size="0.07860 0.10570 0.07596"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.00002 -0.00325 0.12875" rpy="0 0 0"/><geometry><box size="0.05114 0.10250 0.01030"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.00009 -0.00484 0.08662" rpy="0 0 0"/><geometry><box size="0.07860 0.10570 0.07596"/></geometry></collision>
    <collision><origin xyz="0.00002 -0.00325 0.12875" rpy="0 0 0"/><geometry><box size="0.05114 0.10250 0.01030"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.111172755531" ixy="0.0" ixz="0.0" iyy="0.111172755531" iyz="0.0" izz="0.21942"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28.0" velocity="3.2" lower="-6.28318530718" upper="6.28318530718"/>
  </joint>
  <link name="wrist_3_link">  <!-- encloses reference mesh wrist3.stl; cut along z at 0.03160 -->
    <visual><origin xyz="0.00000 0.06458 -0.00295" rpy="0 0 0"/><geometry><box size="0.07604 0.03552 0.07014"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.00007 0.06108 0.03730" rpy="0 0 0"/><geometry><box size="0.04168 0.02852 0.01240"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.00000 0.06458 -0.00295" rpy="0 0 0"/><geometry><box size="0.07604 0.03552 0.07014"/></geometry></collision>
    <collision><origin xyz="-0.00007 0.06108 0.03730" rpy="0 0 0"/><geometry><box size="0.04168 0.02852 0.01240"/></geometry></collision>
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.0171364731454" ixy="0.0" ixz="0.0" iyy="0.0171364731454" iyz="0.0" izz="0.033822"/>
    </inertial>
  </link>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0.0823 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="ee_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="tool0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 -3.1415926535897931"/>
  </joint>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
