<?xml version="1.0"?>
<!-- OpenManipulator-X for iknet-bench, written from the arm's published kinematics (joint origins,
     axes, limits) and the ROBOTIS reference masses/inertias. Collision geometry: per link, the union of
     two boxes enclosing every triangle of the reference STL mesh (0.5 mm margin, cut along the axis that
     minimises total volume, each box also enclosing the mesh section by the cut), written by
     scripts/write_robot_urdfs.py; tests/robot_geometry.rs checks containment and reports volume ratios.
     Finger inertias are 1e-6 kg m^2 (the reference 1e-3 is unphysically large for a 1 g body). -->
<robot name="open_manipulator_x">
  <material name="grey"><color rgba="0.2 0.2 0.2 1.0"/></material>
  <material name="red"><color rgba="0.8 0.0 0.0 1.0"/></material>
  <link name="world"/>
  <joint name="world_fixed" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="world"/><child link="link1"/></joint>
  <link name="link1">  <!-- encloses reference mesh chain_link1.stl -->
    <visual><origin xyz="0.00000 0.00000 0.01705" rpy="0 0 0"/><geometry><box size="0.04750 0.02950 0.03510"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.01201 0.00000 0.03726" rpy="0 0 0"/><geometry><box size="0.02052 0.02050 0.00732"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.00000 0.00000 0.01705" rpy="0 0 0"/><geometry><box size="0.04750 0.02950 0.03510"/></geometry></collision>
    <collision><origin xyz="0.01201 0.00000 0.03726" rpy="0 0 0"/><geometry><box size="0.02052 0.02050 0.00732"/></geometry></collision>
    <inertial>
      <origin xyz="3.0876154e-04 0.0000000e+00 -1.2176461e-04" rpy="0 0 0"/>
      <mass value="7.9119962e-02"/>
      <inertia ixx="1.2505234e-05" ixy="0.0" ixz="-1.7855208e-07" iyy="2.1898364e-05" iyz="0.0" izz="1.9267361e-05"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.012 0.0 0.017" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="4.8" effort="4.1" lower="-2.8274333882" upper="2.8274333882"/>
  </joint>
  <link name="link2">  <!-- encloses reference mesh chain_link2.stl -->
    <visual><origin xyz="-0.00266 0.00000 0.03121" rpy="0 0 0"/><geometry><box size="0.03482 0.03800 0.02542"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.00000 0.00220 0.06311" rpy="0 0 0"/><geometry><box size="0.04800 0.04340 0.04044"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.00266 0.00000 0.03121" rpy="0 0 0"/><geometry><box size="0.03482 0.03800 0.02542"/></geometry></collision>
    <collision><origin xyz="0.00000 0.00220 0.06311" rpy="0 0 0"/><geometry><box size="0.04800 0.04340 0.04044"/></geometry></collision>
    <inertial>
      <origin xyz="-3.0184870e-04 5.4043684e-04 0.047433464" rpy="0 0 0"/>
      <mass value="9.8406837e-02"/>
      <inertia ixx="3.4543422e-05" ixy="-1.6031095e-08" ixz="-3.8375155e-07" iyy="3.2689329e-05" iyz="2.8511935e-08" izz="1.8850320e-05"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.0 0.0 0.0595" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit velocity="4.8" effort="4.1" lower="-1.7907078125" upper="1.5707963268"/>
  </joint>
  <link name="link3">  <!-- encloses reference mesh chain_link3.stl -->
    <visual><origin xyz="0.00000 0.00000 0.04411" rpy="0 0 0"/><geometry><box size="0.04100 0.05302 0.12920"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.01805 0.00220 0.12985" rpy="0 0 0"/><geometry><box size="0.05960 0.04340 0.04430"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.00000 0.00000 0.04411" rpy="0 0 0"/><geometry><box size="0.04100 0.05302 0.12920"/></geometry></collision>
    <collision><origin xyz="0.01805 0.00220 0.12985" rpy="0 0 0"/><geometry><box size="0.05960 0.04340 0.04430"/></geometry></collision>
    <inertial>
      <origin xyz="1.0308393e-02 3.7743363e-04 1.0170197e-01" rpy="0 0 0"/>
      <mass value="1.3850917e-01"/>
      <inertia ixx="3.3055381e-04" ixy="-9.7940978e-08" ixz="-3.8505711e-05" iyy="3.4290447e-04" iyz="-1.5717516e-06" izz="6.0346498e-05"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.024 0 0.128" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit velocity="4.8" effort="4.1" lower="-0.9424777961" upper="1.3823007676"/>
  </joint>
  <link name="link4">  <!-- encloses reference mesh chain_link4.stl -->
    <visual><origin xyz="0.00426 0.00000 0.00000" rpy="0 0 0"/><geometry><box size="0.04950 0.05360 0.04100"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.08792 0.00220 0.00000" rpy="0 0 0"/><geometry><box size="0.11984 0.04340 0.04800"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.00426 0.00000 0.00000" rpy="0 0 0"/><geometry><box size="0.04950 0.05360 0.04100"/></geometry></collision>
    <collision><origin xyz="0.08792 0.00220 0.00000" rpy="0 0 0"/><geometry><box size="0.11984 0.04340 0.04800"/></geometry></collision>
    <inertial>
      <origin xyz="9.0909590e-02 3.8929816e-04 2.2413279e-04" rpy="0 0 0"/>
      <mass value="1.3274562e-01"/>
      <inertia ixx="3.0654178e-05" ixy="-1.2764155e-06" ixz="-2.6874417e-07" iyy="2.4230292e-04" iyz="1.1559550e-08" izz="2.5155057e-04"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.124 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit velocity="4.8" effort="4.1" lower="-1.7907078125" upper="2.0420352248"/>
  </joint>
  <link name="link5">  <!-- encloses reference mesh chain_link5.stl -->
    <visual><origin xyz="0.01106 0.00000 0.00988" rpy="0 0 0"/><geometry><box size="0.06310 0.05302 0.06076"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.05526 0.00000 0.00740" rpy="0 0 0"/><geometry><box size="0.02732 0.12962 0.06180"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.01106 0.00000 0.00988" rpy="0 0 0"/><geometry><box size="0.06310 0.05302 0.06076"/></geometry></collision>
    <collision><origin xyz="0.05526 0.00000 0.00740" rpy="0 0 0"/><geometry><box size="0.02732 0.12962 0.06180"/></geometry></collision>
    <inertial>
      <origin xyz="4.4206755e-02 3.6839985e-07 8.9142216e-03" rpy="0 0 0"/>
      <mass value="1.4327573e-01"/>
      <inertia ixx="8.0870749e-05" ixy="0.0" ixz="-1.0157896e-06" iyy="7.5980465e-05" iyz="0.0" izz="9.3127351e-05"/>
    </inertial>
  </link>
  <joint name="gripper" type="prismatic">
    <parent link="link5"/>
    <child link="gripper_link"/>
    <origin xyz="0.0817 0.021 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit velocity="4.8" effort="4.1" lower="-0.010" upper="0.019"/>
  </joint>
  <link name="gripper_link">  <!-- encloses reference mesh chain_link_grip_l.stl -->
    <visual><origin xyz="-0.00210 0.00773 0.00000" rpy="0 0 0"/><geometry><box size="0.04302 0.04076 0.05900"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.04195 0.00916 0.00000" rpy="0 0 0"/><geometry><box size="0.04710 0.02302 0.03552"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.00210 0.00773 0.00000" rpy="0 0 0"/><geometry><box size="0.04302 0.04076 0.05900"/></geometry></collision>
    <collision><origin xyz="0.04195 0.00916 0.00000" rpy="0 0 0"/><geometry><box size="0.04710 0.02302 0.03552"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0e-03"/>
      <inertia ixx="1.0e-06" ixy="0.0" ixz="0.0" iyy="1.0e-06" iyz="0.0" izz="1.0e-06"/>
    </inertial>
  </link>
  <joint name="gripper_sub" type="prismatic">
    <parent link="link5"/>
    <child link="gripper_link_sub"/>
    <origin xyz="0.0817 -0.021 0.0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit velocity="4.8" effort="4.1" lower="-0.010" upper="0.019"/>
    <mimic joint="gripper" multiplier="1"/>
  </joint>
  <link name="gripper_link_sub">  <!-- encloses reference mesh chain_link_grip_r.stl -->
    <visual><origin xyz="-0.00210 -0.00773 0.00000" rpy="0 0 0"/><geometry><box size="0.04302 0.04076 0.05900"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.04195 -0.00916 0.00000" rpy="0 0 0"/><geometry><box size="0.04710 0.02302 0.03552"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.00210 -0.00773 0.00000" rpy="0 0 0"/><geometry><box size="0.04302 0.04076 0.05900"/></geometry></collision>
    <collision><origin xyz="0.04195 -0.00916 0.00000" rpy="0 0 0"/><geometry><box size="0.04710 0.02302 0.03552"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0e-03"/>
      <inertia ixx="1.0e-06" ixy="0.0" ixz="0.0" iyy="1.0e-06" iyz="0.0" izz="1.0e-06"/>
    </inertial>
  </link>
  <joint name="end_effector_joint" type="fixed"><origin xyz="0.126 0.0 0.0" rpy="0 0 0"/><parent link="link5"/><child link="end_effector_link"/></joint>
  <link name="end_effector_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0e-04"/><inertia ixx="1.0e-09" ixy="0.0" ixz="0.0" iyy="1.0e-09" iyz="0.0" izz="1.0e-09"/></inertial>
  </link>
</robot>
