<?xml version="1.0"?>
<!--
  DLR/HIT Hand II, right hand: 5 identical fingers, 20 revolute joints, 15 actuated DoF.
  Authored for OmniDex (MIT). Kinematic parameters are facts taken from the reference
  (reference/hands/dlr_hit_ii_kinematics.json: HIT parameter sheet DH lengths 55/25/25 mm, finger-base
  transforms, joint limits). Collision geometry is authored primitives (no licensed mesh exists).
  See README.md next to this file for how it was derived.

  Frames (all fingers alike):
    base_link_hithand       wrist flange at the origin; fingers point +z, palm normal +x, thumb on +y.
    Right_<F>_Basecover     after J0 (abduction, axis = palm normal at q = 0).
    Right_<F>_Phaprox/Phamed  x along the phalanx, +y toward the pad, z = flexion axis.
    Right_<F>_Phadist       y along the phalanx, -x toward the pad, z = flexion axis.
    Right_<F>_Fingertip     fixed at the reference tip point (0, 0.025, 0) in Phadist.
  Right_<F>_3 (DIP) mimics Right_<F>_2 (PIP) with multiplier 1 (the annotation's couplings say the same).
-->
<robot name="dlr_hit2_right">

  <link name="base_link_hithand">
    <inertial>
      <origin xyz="-0.007 -0.003 0.045" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="8.670e-04" ixy="0" ixz="0" iyy="4.374e-04" iyz="0" izz="5.619e-04"/>
    </inertial>
    <!-- palm body: wrist flange at z = 0, palmar face at x = +12 mm, dorsal face at x = -26 mm -->
    <!-- palm -->
    <collision>
      <origin xyz="-0.007 -0.004 0.04" rpy="0 0 0"/>
      <geometry><box size="0.038 0.104 0.08"/></geometry>
    </collision>
    <!-- finger-base blocks under each finger, topping out 12.5 mm below its joint-0 origin (clears the
         proximal phalanx over the full J0/J1 range) -->
    <!-- index_base -->
    <collision>
      <origin xyz="-0.007 0.03680013 0.087141772" rpy="0 0 0"/>
      <geometry><box size="0.034 0.024 0.016283545"/></geometry>
    </collision>
    <!-- middle_base -->
    <collision>
      <origin xyz="-0.007 0.01 0.092141772" rpy="0 0 0"/>
      <geometry><box size="0.034 0.024 0.026283545"/></geometry>
    </collision>
    <!-- ring_base -->
    <collision>
      <origin xyz="-0.007 -0.01680013 0.08954177" rpy="0 0 0"/>
      <geometry><box size="0.034 0.024 0.02108354"/></geometry>
    </collision>
    <!-- thumb base: block behind the thumb joint (axes of the thumb proximal frame at q = 0) + bridge -->
    <collision>
      <origin xyz="0.052205797 0.040512064 0.054404985" rpy="1.79661 -1.083656 0.411355"/>
      <geometry><box size="0.027 0.02 0.022"/></geometry>
    </collision>
    <!-- thumb_bridge -->
    <collision>
      <origin xyz="0.031 0.038 0.028" rpy="0 0 0"/>
      <geometry><box size="0.038 0.032 0.04"/></geometry>
    </collision>
  </link>

  <!-- virtual grasp frame of the reference model (used by FFHNet / grasp-pipeline); no geometry -->
  <link name="palm_link_hithand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-09" ixy="0" ixz="0" iyy="1.000e-09" iyz="0" izz="1.000e-09"/>
    </inertial>
  </link>
  <joint name="hithand_palm_joint" type="fixed">
    <parent link="base_link_hithand"/>
    <child link="palm_link_hithand"/>
    <origin xyz="0.02 0 0.06" rpy="-0.15 -1.3 0"/>
  </joint>

  <!-- ======================= thumb ======================= -->
  <link name="Right_Thumb_Basecover">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.600e-06" ixy="0" ixz="0" iyy="1.600e-06" iyz="0" izz="1.600e-06"/>
    </inertial>
  </link>
  <link name="Right_Thumb_Phaprox">
    <inertial>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.827e-06" ixy="0" ixz="0" iyy="2.139e-05" iyz="0" izz="2.089e-05"/>
    </inertial>
    <!-- thumb_proximal -->
    <collision>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <geometry><box size="0.053 0.018 0.02"/></geometry>
    </collision>
  </link>
  <link name="Right_Thumb_Phamed">
    <inertial>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.450e-06" ixy="0" ixz="0" iyy="2.373e-06" iyz="0" izz="2.203e-06"/>
    </inertial>
    <!-- thumb_middle -->
    <collision>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.016 0.018"/></geometry>
    </collision>
  </link>
  <link name="Right_Thumb_Phadist">
    <inertial>
      <origin xyz="0 0.011 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.233e-06" ixy="0" ixz="0" iyy="7.533e-07" iyz="0" izz="1.133e-06"/>
    </inertial>
    <!-- thumb_distal -->
    <collision>
      <origin xyz="0 0.0093 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.0186 0.016"/></geometry>
    </collision>
    <!-- thumb_tip -->
    <collision>
      <origin xyz="0 0.0186 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <link name="Right_Thumb_Fingertip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-09" ixy="0" ixz="0" iyy="1.000e-09" iyz="0" izz="1.000e-09"/>
    </inertial>
  </link>
  <!-- J0: abduction/adduction -->
  <joint name="Right_Thumb_0" type="revolute">
    <parent link="base_link_hithand"/>
    <child link="Right_Thumb_Basecover"/>
    <origin xyz="0.06217593 0.044372912 0.078734808" rpy="0.22581 -1.083656 0.411355"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799" upper="0.261799" effort="15" velocity="3.14"/>
  </joint>
  <!-- J1: MCP flexion -->
  <joint name="Right_Thumb_1" type="revolute">
    <parent link="Right_Thumb_Basecover"/>
    <child link="Right_Thumb_Phaprox"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.48353" effort="1.15" velocity="3.14"/>
  </joint>
  <!-- J2: PIP flexion (drives J3) -->
  <joint name="Right_Thumb_2" type="revolute">
    <parent link="Right_Thumb_Phaprox"/>
    <child link="Right_Thumb_Phamed"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.6" velocity="3.14"/>
  </joint>
  <!-- J3: DIP flexion, coupled 1:1 to J2 (steel-wire coupling) -->
  <joint name="Right_Thumb_3" type="revolute">
    <parent link="Right_Thumb_Phamed"/>
    <child link="Right_Thumb_Phadist"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.35" velocity="3.14"/>
    <mimic joint="Right_Thumb_2" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: reference tip point (0, 25 mm, 0) in the distal link -->
  <joint name="Right_Thumb_Fingertip_joint" type="fixed">
    <parent link="Right_Thumb_Phadist"/>
    <child link="Right_Thumb_Fingertip"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
  </joint>

  <!-- ======================= index ======================= -->
  <link name="Right_Index_Basecover">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.600e-06" ixy="0" ixz="0" iyy="1.600e-06" iyz="0" izz="1.600e-06"/>
    </inertial>
  </link>
  <link name="Right_Index_Phaprox">
    <inertial>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.827e-06" ixy="0" ixz="0" iyy="2.139e-05" iyz="0" izz="2.089e-05"/>
    </inertial>
    <!-- index_proximal -->
    <collision>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <geometry><box size="0.053 0.018 0.02"/></geometry>
    </collision>
  </link>
  <link name="Right_Index_Phamed">
    <inertial>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.450e-06" ixy="0" ixz="0" iyy="2.373e-06" iyz="0" izz="2.203e-06"/>
    </inertial>
    <!-- index_middle -->
    <collision>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.016 0.018"/></geometry>
    </collision>
  </link>
  <link name="Right_Index_Phadist">
    <inertial>
      <origin xyz="0 0.011 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.233e-06" ixy="0" ixz="0" iyy="7.533e-07" iyz="0" izz="1.133e-06"/>
    </inertial>
    <!-- index_distal -->
    <collision>
      <origin xyz="0 0.0093 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.0186 0.016"/></geometry>
    </collision>
    <!-- index_tip -->
    <collision>
      <origin xyz="0 0.0186 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <link name="Right_Index_Fingertip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-09" ixy="0" ixz="0" iyy="1.000e-09" iyz="0" izz="1.000e-09"/>
    </inertial>
  </link>
  <!-- J0: abduction/adduction -->
  <joint name="Right_Index_0" type="revolute">
    <parent link="base_link_hithand"/>
    <child link="Right_Index_Basecover"/>
    <origin xyz="-0.002529881 0.03680013 0.107783545" rpy="3.054326 -1.570796 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799" upper="0.261799" effort="15" velocity="3.14"/>
  </joint>
  <!-- J1: MCP flexion -->
  <joint name="Right_Index_1" type="revolute">
    <parent link="Right_Index_Basecover"/>
    <child link="Right_Index_Phaprox"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.48353" effort="1.15" velocity="3.14"/>
  </joint>
  <!-- J2: PIP flexion (drives J3) -->
  <joint name="Right_Index_2" type="revolute">
    <parent link="Right_Index_Phaprox"/>
    <child link="Right_Index_Phamed"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.6" velocity="3.14"/>
  </joint>
  <!-- J3: DIP flexion, coupled 1:1 to J2 (steel-wire coupling) -->
  <joint name="Right_Index_3" type="revolute">
    <parent link="Right_Index_Phamed"/>
    <child link="Right_Index_Phadist"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.35" velocity="3.14"/>
    <mimic joint="Right_Index_2" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: reference tip point (0, 25 mm, 0) in the distal link -->
  <joint name="Right_Index_Fingertip_joint" type="fixed">
    <parent link="Right_Index_Phadist"/>
    <child link="Right_Index_Fingertip"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
  </joint>

  <!-- ======================= middle ======================= -->
  <link name="Right_Middle_Basecover">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.600e-06" ixy="0" ixz="0" iyy="1.600e-06" iyz="0" izz="1.600e-06"/>
    </inertial>
  </link>
  <link name="Right_Middle_Phaprox">
    <inertial>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.827e-06" ixy="0" ixz="0" iyy="2.139e-05" iyz="0" izz="2.089e-05"/>
    </inertial>
    <!-- middle_proximal -->
    <collision>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <geometry><box size="0.053 0.018 0.02"/></geometry>
    </collision>
  </link>
  <link name="Right_Middle_Phamed">
    <inertial>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.450e-06" ixy="0" ixz="0" iyy="2.373e-06" iyz="0" izz="2.203e-06"/>
    </inertial>
    <!-- middle_middle -->
    <collision>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.016 0.018"/></geometry>
    </collision>
  </link>
  <link name="Right_Middle_Phadist">
    <inertial>
      <origin xyz="0 0.011 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.233e-06" ixy="0" ixz="0" iyy="7.533e-07" iyz="0" izz="1.133e-06"/>
    </inertial>
    <!-- middle_distal -->
    <collision>
      <origin xyz="0 0.0093 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.0186 0.016"/></geometry>
    </collision>
    <!-- middle_tip -->
    <collision>
      <origin xyz="0 0.0186 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <link name="Right_Middle_Fingertip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-09" ixy="0" ixz="0" iyy="1.000e-09" iyz="0" izz="1.000e-09"/>
    </inertial>
  </link>
  <!-- J0: abduction/adduction -->
  <joint name="Right_Middle_0" type="revolute">
    <parent link="base_link_hithand"/>
    <child link="Right_Middle_Basecover"/>
    <origin xyz="-0.0037 0.01 0.117783545" rpy="-3.141593 -1.570796 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799" upper="0.261799" effort="15" velocity="3.14"/>
  </joint>
  <!-- J1: MCP flexion -->
  <joint name="Right_Middle_1" type="revolute">
    <parent link="Right_Middle_Basecover"/>
    <child link="Right_Middle_Phaprox"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.48353" effort="1.15" velocity="3.14"/>
  </joint>
  <!-- J2: PIP flexion (drives J3) -->
  <joint name="Right_Middle_2" type="revolute">
    <parent link="Right_Middle_Phaprox"/>
    <child link="Right_Middle_Phamed"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.6" velocity="3.14"/>
  </joint>
  <!-- J3: DIP flexion, coupled 1:1 to J2 (steel-wire coupling) -->
  <joint name="Right_Middle_3" type="revolute">
    <parent link="Right_Middle_Phamed"/>
    <child link="Right_Middle_Phadist"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.35" velocity="3.14"/>
    <mimic joint="Right_Middle_2" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: reference tip point (0, 25 mm, 0) in the distal link -->
  <joint name="Right_Middle_Fingertip_joint" type="fixed">
    <parent link="Right_Middle_Phadist"/>
    <child link="Right_Middle_Fingertip"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
  </joint>

  <!-- ======================= ring ======================= -->
  <link name="Right_Ring_Basecover">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.600e-06" ixy="0" ixz="0" iyy="1.600e-06" iyz="0" izz="1.600e-06"/>
    </inertial>
  </link>
  <link name="Right_Ring_Phaprox">
    <inertial>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.827e-06" ixy="0" ixz="0" iyy="2.139e-05" iyz="0" izz="2.089e-05"/>
    </inertial>
    <!-- ring_proximal -->
    <collision>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <geometry><box size="0.053 0.018 0.02"/></geometry>
    </collision>
  </link>
  <link name="Right_Ring_Phamed">
    <inertial>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.450e-06" ixy="0" ixz="0" iyy="2.373e-06" iyz="0" izz="2.203e-06"/>
    </inertial>
    <!-- ring_middle -->
    <collision>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.016 0.018"/></geometry>
    </collision>
  </link>
  <link name="Right_Ring_Phadist">
    <inertial>
      <origin xyz="0 0.011 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.233e-06" ixy="0" ixz="0" iyy="7.533e-07" iyz="0" izz="1.133e-06"/>
    </inertial>
    <!-- ring_distal -->
    <collision>
      <origin xyz="0 0.0093 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.0186 0.016"/></geometry>
    </collision>
    <!-- ring_tip -->
    <collision>
      <origin xyz="0 0.0186 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <link name="Right_Ring_Fingertip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-09" ixy="0" ixz="0" iyy="1.000e-09" iyz="0" izz="1.000e-09"/>
    </inertial>
  </link>
  <!-- J0: abduction/adduction -->
  <joint name="Right_Ring_0" type="revolute">
    <parent link="base_link_hithand"/>
    <child link="Right_Ring_Basecover"/>
    <origin xyz="0 -0.01680013 0.11258354" rpy="-3.054326 -1.570796 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799" upper="0.261799" effort="15" velocity="3.14"/>
  </joint>
  <!-- J1: MCP flexion -->
  <joint name="Right_Ring_1" type="revolute">
    <parent link="Right_Ring_Basecover"/>
    <child link="Right_Ring_Phaprox"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.48353" effort="1.15" velocity="3.14"/>
  </joint>
  <!-- J2: PIP flexion (drives J3) -->
  <joint name="Right_Ring_2" type="revolute">
    <parent link="Right_Ring_Phaprox"/>
    <child link="Right_Ring_Phamed"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.6" velocity="3.14"/>
  </joint>
  <!-- J3: DIP flexion, coupled 1:1 to J2 (steel-wire coupling) -->
  <joint name="Right_Ring_3" type="revolute">
    <parent link="Right_Ring_Phamed"/>
    <child link="Right_Ring_Phadist"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.35" velocity="3.14"/>
    <mimic joint="Right_Ring_2" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: reference tip point (0, 25 mm, 0) in the distal link -->
  <joint name="Right_Ring_Fingertip_joint" type="fixed">
    <parent link="Right_Ring_Phadist"/>
    <child link="Right_Ring_Fingertip"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
  </joint>

  <!-- ======================= little ======================= -->
  <link name="Right_Little_Basecover">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.600e-06" ixy="0" ixz="0" iyy="1.600e-06" iyz="0" izz="1.600e-06"/>
    </inertial>
  </link>
  <link name="Right_Little_Phaprox">
    <inertial>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.827e-06" ixy="0" ixz="0" iyy="2.139e-05" iyz="0" izz="2.089e-05"/>
    </inertial>
    <!-- little_proximal -->
    <collision>
      <origin xyz="0.0285 0 0" rpy="0 0 0"/>
      <geometry><box size="0.053 0.018 0.02"/></geometry>
    </collision>
  </link>
  <link name="Right_Little_Phamed">
    <inertial>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.450e-06" ixy="0" ixz="0" iyy="2.373e-06" iyz="0" izz="2.203e-06"/>
    </inertial>
    <!-- little_middle -->
    <collision>
      <origin xyz="0.0125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.016 0.018"/></geometry>
    </collision>
  </link>
  <link name="Right_Little_Phadist">
    <inertial>
      <origin xyz="0 0.011 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.233e-06" ixy="0" ixz="0" iyy="7.533e-07" iyz="0" izz="1.133e-06"/>
    </inertial>
    <!-- little_distal -->
    <collision>
      <origin xyz="0 0.0093 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.0186 0.016"/></geometry>
    </collision>
    <!-- little_tip -->
    <collision>
      <origin xyz="0 0.0186 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <link name="Right_Little_Fingertip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-09" ixy="0" ixz="0" iyy="1.000e-09" iyz="0" izz="1.000e-09"/>
    </inertial>
  </link>
  <!-- J0: abduction/adduction -->
  <joint name="Right_Little_0" type="revolute">
    <parent link="base_link_hithand"/>
    <child link="Right_Little_Basecover"/>
    <origin xyz="0.000971571 -0.0433963 0.093583545" rpy="-2.96706 -1.570796 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799" upper="0.261799" effort="15" velocity="3.14"/>
  </joint>
  <!-- J1: MCP flexion -->
  <joint name="Right_Little_1" type="revolute">
    <parent link="Right_Little_Basecover"/>
    <child link="Right_Little_Phaprox"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.48353" effort="1.15" velocity="3.14"/>
  </joint>
  <!-- J2: PIP flexion (drives J3) -->
  <joint name="Right_Little_2" type="revolute">
    <parent link="Right_Little_Phaprox"/>
    <child link="Right_Little_Phamed"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.6" velocity="3.14"/>
  </joint>
  <!-- J3: DIP flexion, coupled 1:1 to J2 (steel-wire coupling) -->
  <joint name="Right_Little_3" type="revolute">
    <parent link="Right_Little_Phamed"/>
    <child link="Right_Little_Phadist"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.13446" effort="0.35" velocity="3.14"/>
    <mimic joint="Right_Little_2" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: reference tip point (0, 25 mm, 0) in the distal link -->
  <joint name="Right_Little_Fingertip_joint" type="fixed">
    <parent link="Right_Little_Phadist"/>
    <child link="Right_Little_Fingertip"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
  </joint>

</robot>
