<?xml version="1.0"?>
<!-- SO-ARM101 (TheRobotStudio) for iknet-bench. Kinematics: joint origins, axes and limits copied
     verbatim from TheRobotStudio's published URDF (github.com/TheRobotStudio/SO-ARM100,
     Simulation/SO101/so101_new_calib.urdf, an Onshape export; the reference copy is
     robots/so101/so101.urdf of the shared reference, from example-robot-data 6.0.0), so FK equals
     the reference's. Inertials: copied from that URDF. Collision geometry: per link, the union of
     two boxes enclosing every triangle of all of the link's reference STL parts, each placed by its own
     collision origin (0.5 mm margin; the link cut by the plane normal to a link-frame axis, on a 0.1 mm
     grid, that minimises the total volume; each box also encloses the mesh section by that plane).
     Transmissions dropped. Written by scripts/write_robot_urdfs.py, which also checks containment
     and FK against the reference. -->
<robot name="so101">
  <material name="printed"><color rgba="1.0 0.82 0.12 1.0"/></material>
  <link name="base_link">  <!-- encloses 4 reference meshes base_motor_holder_so101_v1.stl, base_so101_v2.stl, sts3215_03a_v1.stl, waveshare_mounting_plate_so101_v2.stl; cut along z at 0.01520 -->
    <visual><origin xyz="0.02114 0.00000 0.00640" rpy="0 0 0"/><geometry><box size="0.08802 0.11194 0.01862"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="0.01103 -0.00019 0.04240" rpy="0 0 0"/><geometry><box size="0.08504 0.05202 0.05542"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="0.02114 0.00000 0.00640" rpy="0 0 0"/><geometry><box size="0.08802 0.11194 0.01862"/></geometry></collision>
    <collision><origin xyz="0.01103 -0.00019 0.04240" rpy="0 0 0"/><geometry><box size="0.08504 0.05202 0.05542"/></geometry></collision>
    <inertial>
      <origin xyz="0.0137179 -5.19711e-05 0.0334843" rpy="0 0 0"/>
      <mass value="0.147"/>
      <inertia ixx="0.000114686" ixy="-4.59787e-07" ixz="4.97151e-06" iyy="0.000136117" iyz="9.75275e-08" izz="0.000130364"/>
    </inertial>
  </link>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0.0388353 -8.97657e-09 0.0624" rpy="3.14159 4.18253e-17 -3.14159"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10" lower="-1.91986" upper="1.91986"/>
  </joint>
  <link name="shoulder_link">  <!-- encloses 3 reference meshes motor_holder_so101_base_v1.stl, rotation_pitch_so101_v1.stl, sts3215_03a_v1.stl; cut along x at -0.01250 -->
    <visual><origin xyz="-0.03155 0.00117 -0.00910" rpy="0 0 0"/><geometry><box size="0.03910 0.05610 0.11162"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="-0.00015 0.00002 0.01810" rpy="0 0 0"/><geometry><box size="0.02572 0.02500 0.05722"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="-0.03155 0.00117 -0.00910" rpy="0 0 0"/><geometry><box size="0.03910 0.05610 0.11162"/></geometry></collision>
    <collision><origin xyz="-0.00015 0.00002 0.01810" rpy="0 0 0"/><geometry><box size="0.02572 0.02500 0.05722"/></geometry></collision>
    <inertial>
      <origin xyz="-0.0307604 -1.66727e-05 -0.0252713" rpy="0 0 0"/>
      <mass value="0.100006"/>
      <inertia ixx="8.3759e-05" ixy="7.55525e-08" ixz="-1.16342e-06" iyy="8.10403e-05" iyz="1.54663e-07" izz="2.39783e-05"/>
    </inertial>
  </link>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="-0.0303992 -0.0182778 -0.0542" rpy="-1.5708 -1.5708 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10" lower="-1.74533" upper="1.74533"/>
  </joint>
  <link name="upper_arm_link">  <!-- encloses 2 reference meshes sts3215_03a_v1.stl, upper_arm_so101_v1.stl; cut along x at -0.10010 -->
    <visual><origin xyz="-0.11513 -0.01310 0.01821" rpy="0 0 0"/><geometry><box size="0.03108 0.05122 0.05102"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="-0.04405 -0.00025 0.02016" rpy="0 0 0"/><geometry><box size="0.11310 0.02552 0.06832"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="-0.11513 -0.01310 0.01821" rpy="0 0 0"/><geometry><box size="0.03108 0.05122 0.05102"/></geometry></collision>
    <collision><origin xyz="-0.04405 -0.00025 0.02016" rpy="0 0 0"/><geometry><box size="0.11310 0.02552 0.06832"/></geometry></collision>
    <inertial>
      <origin xyz="-0.0898471 -0.00838224 0.0184089" rpy="0 0 0"/>
      <mass value="0.103"/>
      <inertia ixx="4.08002e-05" ixy="-1.97819e-05" ixz="-4.03016e-08" iyy="0.000147318" iyz="8.97326e-09" izz="0.000142487"/>
    </inertial>
  </link>
  <joint name="elbow_flex" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="lower_arm_link"/>
    <origin xyz="-0.11257 -0.028 1.73763e-16" rpy="-3.63608e-16 8.74301e-16 1.5708"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10" lower="-1.69" upper="1.69"/>
  </joint>
  <link name="lower_arm_link">  <!-- encloses 3 reference meshes motor_holder_so101_wrist_v1.stl, sts3215_03a_v1.stl, under_arm_so101_v1.stl; cut along x at -0.09060 -->
    <visual><origin xyz="-0.11785 0.00345 0.02000" rpy="0 0 0"/><geometry><box size="0.05552 0.03792 0.05740"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="-0.03929 0.00000 0.02020" rpy="0 0 0"/><geometry><box size="0.10362 0.02502 0.06542"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="-0.11785 0.00345 0.02000" rpy="0 0 0"/><geometry><box size="0.05552 0.03792 0.05740"/></geometry></collision>
    <collision><origin xyz="-0.03929 0.00000 0.02020" rpy="0 0 0"/><geometry><box size="0.10362 0.02502 0.06542"/></geometry></collision>
    <inertial>
      <origin xyz="-0.0980701 0.00324376 0.0182831" rpy="0 0 0"/>
      <mass value="0.104"/>
      <inertia ixx="2.87438e-05" ixy="7.41152e-06" ixz="1.26409e-06" iyy="0.000159844" iyz="-4.90188e-08" izz="0.00014529"/>
    </inertial>
  </link>
  <joint name="wrist_flex" type="revolute">
    <parent link="lower_arm_link"/>
    <child link="wrist_link"/>
    <origin xyz="-0.1349 0.0052 3.62355e-17" rpy="4.02456e-15 8.67362e-16 -1.5708"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10" lower="-1.65806" upper="1.65806"/>
  </joint>
  <link name="wrist_link">  <!-- encloses 2 reference meshes sts3215_03a_no_horn_v1.stl, wrist_roll_pitch_so101_v2.stl; cut along y at -0.02380 -->
    <visual><origin xyz="-0.00217 -0.04481 0.02215" rpy="0 0 0"/><geometry><box size="0.03668 0.04304 0.06332"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="0.00001 -0.00590 0.02215" rpy="0 0 0"/><geometry><box size="0.02502 0.03682 0.06332"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="-0.00217 -0.04481 0.02215" rpy="0 0 0"/><geometry><box size="0.03668 0.04304 0.06332"/></geometry></collision>
    <collision><origin xyz="0.00001 -0.00590 0.02215" rpy="0 0 0"/><geometry><box size="0.02502 0.03682 0.06332"/></geometry></collision>
    <inertial>
      <origin xyz="-0.000103312 -0.0386143 0.0281156" rpy="0 0 0"/>
      <mass value="0.079"/>
      <inertia ixx="3.68263e-05" ixy="1.7893e-08" ixz="-5.28128e-08" iyy="2.5391e-05" iyz="3.6412e-06" izz="2.1e-05"/>
    </inertial>
  </link>
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_link"/>
    <child link="gripper_link"/>
    <origin xyz="5.55112e-17 -0.0611 0.0181" rpy="1.5708 0.0486795 3.14159"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10" lower="-2.74385" upper="2.84121"/>
  </joint>
  <link name="gripper_link">  <!-- encloses 2 reference meshes sts3215_03a_v1.stl, wrist_roll_follower_so101_v1.stl; cut along z at -0.03710 -->
    <visual><origin xyz="-0.02154 -0.00022 -0.07076" rpy="0 0 0"/><geometry><box size="0.02832 0.03286 0.06834"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="-0.00239 -0.00199 -0.01804" rpy="0 0 0"/><geometry><box size="0.06662 0.05302 0.03912"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="-0.02154 -0.00022 -0.07076" rpy="0 0 0"/><geometry><box size="0.02832 0.03286 0.06834"/></geometry></collision>
    <collision><origin xyz="-0.00239 -0.00199 -0.01804" rpy="0 0 0"/><geometry><box size="0.06662 0.05302 0.03912"/></geometry></collision>
    <inertial>
      <origin xyz="0.000213627 0.000245138 -0.025187" rpy="0 0 0"/>
      <mass value="0.087"/>
      <inertia ixx="2.75087e-05" ixy="-3.35241e-07" ixz="-5.7352e-06" iyy="4.33657e-05" iyz="-5.17847e-08" izz="3.45059e-05"/>
    </inertial>
  </link>
  <joint name="gripper_frame_joint" type="fixed">
    <parent link="gripper_link"/>
    <child link="gripper_frame_link"/>
    <origin xyz="-0.0079 -0.000218121 -0.0981274" rpy="0 3.14159 0"/>
  </joint>
  <link name="gripper_frame_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-9"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="gripper" type="revolute">
    <parent link="gripper_link"/>
    <child link="moving_jaw_so101_v1_link"/>
    <origin xyz="0.0202 0.0188 -0.0234" rpy="1.5708 -5.24284e-08 -1.41553e-15"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10" lower="-0.174533" upper="1.74533"/>
  </joint>
  <link name="moving_jaw_so101_v1_link">  <!-- encloses reference mesh moving_jaw_so101_v1.stl; cut along y at -0.02770 -->
    <visual><origin xyz="-0.00258 -0.05485 0.01890" rpy="0 0 0"/><geometry><box size="0.02044 0.05532 0.02160"/></geometry><material name="printed"/></visual>
    <visual><origin xyz="0.00000 -0.00885 0.01890" rpy="0 0 0"/><geometry><box size="0.02100 0.03872 0.04902"/></geometry><material name="printed"/></visual>
    <collision><origin xyz="-0.00258 -0.05485 0.01890" rpy="0 0 0"/><geometry><box size="0.02044 0.05532 0.02160"/></geometry></collision>
    <collision><origin xyz="0.00000 -0.00885 0.01890" rpy="0 0 0"/><geometry><box size="0.02100 0.03872 0.04902"/></geometry></collision>
    <inertial>
      <origin xyz="-0.00157495 -0.0300244 0.0192755" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="6.61427e-06" ixy="-3.19807e-07" ixz="-5.90717e-09" iyy="1.89032e-06" iyz="-1.09945e-07" izz="5.28738e-06"/>
    </inertial>
  </link>
</robot>
