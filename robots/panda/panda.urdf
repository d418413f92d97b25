<?xml version="1.0"?>
<!-- Franka Emika Panda for iknet-bench. Kinematics: Franka's published (modified) DH (d1 0.333,
     d3 0.316, a4 0.0825, a5 -0.0825, d5 0.384, a7 0.088, flange d 0.107; alphas +-pi/2 to 17
     digits), the hand at -pi/4 about z on the flange, TCP 0.1034 along the hand's z, prismatic
     fingers at 0.0584 (franka_description hand.xacro; the second finger mimics the first).
     Limits, efforts, velocities: Franka's datasheet (= the reference URDF). Same tree, names, frames
     and axes as franka_ros franka_description's panda.urdf (the shared reference's
     robots/panda/panda.urdf, from example-robot-data 6.0.0); inertials copied from it. Collision
     geometry: per link, the union of two boxes enclosing every triangle of the reference collision STL;
     for the fingers, of finger.stl (placed as the reference visual) and the reference's four finger
     collision boxes (0.5 mm margin; the link cut by the plane normal to a link-frame axis, on a 0.1 mm
     grid, that minimises the total volume; each box also encloses the mesh section by that plane).
     safety_controller and dynamics dropped. Written by scripts/write_robot_urdfs.py, which also
     checks containment and FK against the reference. -->
<robot name="panda">
  <material name="white"><color rgba="0.9 0.9 0.9 1.0"/></material>
  <link name="panda_link0">  <!-- encloses reference mesh link0.stl; cut along z at 0.07400 -->
    <visual><origin xyz="-0.04125 0.00003 0.03699" rpy="0 0 0"/><geometry><box size="0.22666 0.19030 0.07506"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.02438 0.00001 0.10701" rpy="0 0 0"/><geometry><box size="0.17542 0.15196 0.06702"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.04125 0.00003 0.03699" rpy="0 0 0"/><geometry><box size="0.22666 0.19030 0.07506"/></geometry></collision>
    <collision><origin xyz="-0.02438 0.00001 0.10701" rpy="0 0 0"/><geometry><box size="0.17542 0.15196 0.06702"/></geometry></collision>
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904e-07" ixz="0.00015" iyy="0.00388" iyz="8.2299e-06" izz="0.004285"/>
    </inertial>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87.0" velocity="2.175" lower="-2.8973" upper="2.8973"/>
  </joint>
  <link name="panda_link1">  <!-- encloses reference mesh link1.stl; cut along z at -0.07330 -->
    <visual><origin xyz="0.00010 -0.02421 -0.13265" rpy="0 0 0"/><geometry><box size="0.11114 0.15982 0.11972"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.00003 -0.04520 -0.00916" rpy="0 0 0"/><geometry><box size="0.11104 0.16936 0.12930"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.00010 -0.02421 -0.13265" rpy="0 0 0"/><geometry><box size="0.11114 0.15982 0.11972"/></geometry></collision>
    <collision><origin xyz="0.00003 -0.04520 -0.00916" rpy="0 0 0"/><geometry><box size="0.11104 0.16936 0.12930"/></geometry></collision>
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87.0" velocity="2.175" lower="-1.7628" upper="1.7628"/>
  </joint>
  <link name="panda_link2">  <!-- encloses reference mesh link2.stl; cut along y at -0.07380 -->
    <visual><origin xyz="-0.00009 -0.13390 0.02438" rpy="0 0 0"/><geometry><box size="0.11114 0.12122 0.15996"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.00001 -0.00929 0.04523" rpy="0 0 0"/><geometry><box size="0.11100 0.13004 0.16952"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.00009 -0.13390 0.02438" rpy="0 0 0"/><geometry><box size="0.11114 0.12122 0.15996"/></geometry></collision>
    <collision><origin xyz="-0.00001 -0.00929 0.04523" rpy="0 0 0"/><geometry><box size="0.11100 0.13004 0.16952"/></geometry></collision>
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87.0" velocity="2.175" lower="-2.8973" upper="2.8973"/>
  </joint>
  <link name="panda_link3">  <!-- encloses reference mesh link3.stl; cut along x at 0.02340 -->
    <visual><origin xyz="-0.01562 0.01499 -0.04900" rpy="0 0 0"/><geometry><box size="0.07906 0.14082 0.14504"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.08048 0.03072 -0.03292" rpy="0 0 0"/><geometry><box size="0.11518 0.16200 0.17718"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.01562 0.01499 -0.04900" rpy="0 0 0"/><geometry><box size="0.07906 0.14082 0.14504"/></geometry></collision>
    <collision><origin xyz="0.08048 0.03072 -0.03292" rpy="0 0 0"/><geometry><box size="0.11518 0.16200 0.17718"/></geometry></collision>
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87.0" velocity="2.175" lower="-3.0718" upper="-0.0698"/>
  </joint>
  <link name="panda_link4">  <!-- encloses reference mesh link4.stl; cut along x at -0.06070 -->
    <visual><origin xyz="-0.09915 0.05112 0.01425" rpy="0 0 0"/><geometry><box size="0.07792 0.14678 0.13992"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.00278 0.03443 0.03039" rpy="0 0 0"/><geometry><box size="0.11684 0.18016 0.16236"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.09915 0.05112 0.01425" rpy="0 0 0"/><geometry><box size="0.07792 0.14678 0.13992"/></geometry></collision>
    <collision><origin xyz="-0.00278 0.03443 0.03039" rpy="0 0 0"/><geometry><box size="0.11684 0.18016 0.16236"/></geometry></collision>
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12.0" velocity="2.61" lower="-2.8973" upper="2.8973"/>
  </joint>
  <link name="panda_link5">  <!-- encloses reference mesh link5.stl; cut along z at -0.11050 -->
    <visual><origin xyz="0.00004 0.02560 -0.18752" rpy="0 0 0"/><geometry><box size="0.11112 0.16246 0.15508"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.00007 0.05252 -0.02917" rpy="0 0 0"/><geometry><box size="0.10590 0.15580 0.16368"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.00004 0.02560 -0.18752" rpy="0 0 0"/><geometry><box size="0.11112 0.16246 0.15508"/></geometry></collision>
    <collision><origin xyz="0.00007 0.05252 -0.02917" rpy="0 0 0"/><geometry><box size="0.10590 0.15580 0.16368"/></geometry></collision>
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12.0" velocity="2.61" lower="-0.0175" upper="3.7525"/>
  </joint>
  <link name="panda_link6">  <!-- encloses reference mesh link6.stl; cut along x at 0.00860 -->
    <visual><origin xyz="-0.01970 0.00446 0.01412" rpy="0 0 0"/><geometry><box size="0.05762 0.10664 0.08412"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.07040 0.01515 0.00616" rpy="0 0 0"/><geometry><box size="0.12462 0.13408 0.10130"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.01970 0.00446 0.01412" rpy="0 0 0"/><geometry><box size="0.05762 0.10664 0.08412"/></geometry></collision>
    <collision><origin xyz="0.07040 0.01515 0.00616" rpy="0 0 0"/><geometry><box size="0.12462 0.13408 0.10130"/></geometry></collision>
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12.0" velocity="2.61" lower="-2.8973" upper="2.8973"/>
  </joint>
  <link name="panda_link7">  <!-- encloses reference mesh link7.stl; cut along x at 0.05570 -->
    <visual><origin xyz="0.00583 0.01858 0.07942" rpy="0 0 0"/><geometry><box size="0.10074 0.12622 0.05586"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.06851 0.03519 0.08068" rpy="0 0 0"/><geometry><box size="0.02662 0.06752 0.04182"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.00583 0.01858 0.07942" rpy="0 0 0"/><geometry><box size="0.10074 0.12622 0.05586"/></geometry></collision>
    <collision><origin xyz="0.06851 0.03519 0.08068" rpy="0 0 0"/><geometry><box size="0.02662 0.06752 0.04182"/></geometry></collision>
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
  </link>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.78539816339744828"/>
  </joint>
  <link name="panda_hand">  <!-- encloses reference mesh hand.stl; cut along z at -0.01400 -->
    <visual><origin xyz="-0.00002 -0.03308 -0.01996" rpy="0 0 0"/><geometry><box size="0.03664 0.13716 0.01294"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.00001 -0.00178 0.02598" rpy="0 0 0"/><geometry><box size="0.06426 0.20542 0.08098"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.00002 -0.03308 -0.01996" rpy="0 0 0"/><geometry><box size="0.03664 0.13716 0.01294"/></geometry></collision>
    <collision><origin xyz="-0.00001 -0.00178 0.02598" rpy="0 0 0"/><geometry><box size="0.06426 0.20542 0.08098"/></geometry></collision>
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
  </link>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="panda_hand_tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="0.2" lower="0.0" upper="0.04"/>
  </joint>
  <link name="panda_leftfinger">  <!-- encloses reference mesh finger.stl and the 4 reference collision boxes; cut along z at 0.03150 -->
    <visual><origin xyz="0.00000 0.01336 0.01582" rpy="0 0 0"/><geometry><box size="0.02300 0.02712 0.03238"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.00004 0.01060 0.04300" rpy="0 0 0"/><geometry><box size="0.02060 0.02248 0.02400"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.00000 0.01336 0.01582" rpy="0 0 0"/><geometry><box size="0.02300 0.02712 0.03238"/></geometry></collision>
    <collision><origin xyz="-0.00004 0.01060 0.04300" rpy="0 0 0"/><geometry><box size="0.02060 0.02248 0.02400"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.3749999999999997e-06" ixy="0" ixz="0" iyy="2.3749999999999997e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="100" velocity="0.2" lower="0.0" upper="0.04"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>
  <link name="panda_rightfinger">  <!-- encloses reference mesh finger.stl and the 4 reference collision boxes; cut along z at 0.03150 -->
    <visual><origin xyz="0.00000 -0.01335 0.01582" rpy="0 0 0"/><geometry><box size="0.02300 0.02712 0.03238"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.00004 -0.01060 0.04300" rpy="0 0 0"/><geometry><box size="0.02060 0.02248 0.02400"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.00000 -0.01335 0.01582" rpy="0 0 0"/><geometry><box size="0.02300 0.02712 0.03238"/></geometry></collision>
    <collision><origin xyz="0.00004 -0.01060 0.04300" rpy="0 0 0"/><geometry><box size="0.02060 0.02248 0.02400"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.3749999999999997e-06" ixy="0" ixz="0" iyy="2.3749999999999997e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
</robot>
