<?xml version="1.0"?>
<!-- Double Parallel Robot Arm (Lee and Park, 1998): open-tree description.
     Frames, axes and names follow docs/geometry.md. The five spherical joints are cut open:
     each leg ends at leg{i}_tip, which the loop closures of ../config/closures.yaml
     attach to platform_1_anchor_{1,2,3} or base_2_anchor_{4,5}.
     Parameters come from ../config/dpra.yaml, or from the file given as params:=FILE.
     Allowed contacts (jointed neighbours) are listed in ../srdf/dpra.srdf. -->
<robot name="dpra" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:arg name="params" default=""/>
  <xacro:if value="${'$(arg params)' == ''}">
    <xacro:property name="p" value="${xacro.load_yaml('../config/dpra.yaml')}"/>
  </xacro:if>
  <xacro:unless value="${'$(arg params)' == ''}">
    <xacro:property name="p" value="${xacro.load_yaml('$(arg params)')}"/>
  </xacro:unless>

  <xacro:include filename="macros.xacro"/>

  <material name="base_grey"><color rgba="0.45 0.45 0.48 1"/></material>
  <material name="joint_grey"><color rgba="0.25 0.25 0.25 1"/></material>
  <material name="platform_1_blue"><color rgba="0.15 0.35 0.85 1"/></material>
  <material name="base_2_cyan"><color rgba="0.10 0.70 0.75 1"/></material>
  <material name="platform_2_orange"><color rgba="0.95 0.55 0.10 1"/></material>
  <material name="tool_red"><color rgba="0.85 0.10 0.10 1"/></material>
  <material name="leg_green"><color rgba="0.20 0.70 0.25 1"/></material>
  <material name="leg_purple"><color rgba="0.55 0.25 0.75 1"/></material>
  <material name="rod_silver"><color rgba="0.80 0.80 0.82 1"/></material>

  <xacro:property name="t" value="${p.visual_disc_thickness}"/>
  <xacro:property name="r_leg" value="${p.visual_leg_radius}"/>
  <xacro:property name="r_post" value="${p.visual_post_radius}"/>
  <xacro:property name="r_rod" value="${p.visual_rod_radius}"/>
  <xacro:property name="r_sph" value="${p.spherical_housing_radius}"/>

  <!-- The anchors (docs/geometry.md, Eq. 6): the drawing's plus the calibration
       deviations leg{i}_{base,platform}_d{x,y,z} of ../config/dpra.yaml, each in the frame
       of the body that carries it (docs/calibration.md). B_i on Base-1 and p_i on
       Platform-1 at 120, 240, 0 deg (legs 1-3); b_i on Base-2 at +-zeta1 and p_i on
       Platform-2 at +-zeta2 (legs 4, 5). The z components are the deviations alone. -->
  <xacro:property name="b1x1" value="${p.rB1 * cos(radians(120)) + p.leg1_base_dx}"/>
  <xacro:property name="b1y1" value="${p.rB1 * sin(radians(120)) + p.leg1_base_dy}"/>
  <xacro:property name="b1x2" value="${p.rB1 * cos(radians(240)) + p.leg2_base_dx}"/>
  <xacro:property name="b1y2" value="${p.rB1 * sin(radians(240)) + p.leg2_base_dy}"/>
  <xacro:property name="b1x3" value="${p.rB1 + p.leg3_base_dx}"/>
  <xacro:property name="b1y3" value="${p.leg3_base_dy}"/>
  <xacro:property name="p1x1" value="${p.rP1 * cos(radians(120)) + p.leg1_platform_dx}"/>
  <xacro:property name="p1y1" value="${p.rP1 * sin(radians(120)) + p.leg1_platform_dy}"/>
  <xacro:property name="p1x2" value="${p.rP1 * cos(radians(240)) + p.leg2_platform_dx}"/>
  <xacro:property name="p1y2" value="${p.rP1 * sin(radians(240)) + p.leg2_platform_dy}"/>
  <xacro:property name="p1x3" value="${p.rP1 + p.leg3_platform_dx}"/>
  <xacro:property name="p1y3" value="${p.leg3_platform_dy}"/>
  <xacro:property name="b2x4" value="${p.rB2 * cos(p.zeta1) + p.leg4_base_dx}"/>
  <xacro:property name="b2y4" value="${p.rB2 * sin(p.zeta1) + p.leg4_base_dy}"/>
  <xacro:property name="b2x5" value="${p.rB2 * cos(p.zeta1) + p.leg5_base_dx}"/>
  <xacro:property name="b2y5" value="${-p.rB2 * sin(p.zeta1) + p.leg5_base_dy}"/>
  <xacro:property name="p2x4" value="${p.rP2 * cos(p.zeta2) + p.leg4_platform_dx}"/>
  <xacro:property name="p2y4" value="${p.rP2 * sin(p.zeta2) + p.leg4_platform_dy}"/>
  <xacro:property name="p2x5" value="${p.rP2 * cos(p.zeta2) + p.leg5_platform_dx}"/>
  <xacro:property name="p2y5" value="${-p.rP2 * sin(p.zeta2) + p.leg5_platform_dy}"/>

  <!-- MuJoCo: keep the massless frame links (leg tips, anchors, tool) as bodies; other
       URDF readers ignore this element. -->
  <mujoco>
    <compiler fusestatic="false" discardvisual="false" balanceinertia="true"/>
  </mujoco>

  <!-- Base-1, the world frame {0}: origin O0, z up. -->
  <link name="base_1">
    <xacro:cylinder_inertial mass="${p.mass_base_1}" radius="${p.rB1 + r_leg}" length="${t}"
        z="${-t / 2}"/>
    <xacro:cylinder_shape radius="${p.rB1 + r_leg}" length="${t}" z="${-t / 2}"
        material="base_grey"/>
  </link>

  <!-- Central axis, first part: universal joint U1 (theta1 about x0, offset cp,
       theta2 about the moving y) and the prismatic joint theta3 to O3 (Eq. 7). U1's
       cross is its housing, a capsule from the theta1 axis to the theta2 axis; the guide
       rises from central_guide_start beyond the theta2 axis (so that Base-1 and the guide
       are checked against each other, docs/geometry.md section 8); Platform-1's sliding
       rod stays in it over all of theta3. -->
  <joint name="theta1" type="revolute">
    <parent link="base_1"/>
    <child link="central_u1_cross"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="${-p.theta12_limit}" upper="${p.theta12_limit}" effort="0" velocity="10"/>
  </joint>
  <link name="central_u1_cross">
    <xacro:sphere_inertial mass="${p.mass_central_u}" radius="${r_post}"/>
    <xacro:capsule_shape radius="${r_post}" z0="0" z1="${p.cp}" material="joint_grey"/>
  </link>
  <joint name="theta2" type="revolute">
    <parent link="central_u1_cross"/>
    <child link="central_guide"/>
    <origin xyz="0 0 ${p.cp}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="${-p.theta12_limit}" upper="${p.theta12_limit}" effort="0" velocity="10"/>
  </joint>
  <link name="central_guide">
    <xacro:cylinder_inertial mass="${p.mass_central_u}" radius="${r_post}"
        length="${p.central_guide_length}" z="${p.central_guide_length / 2}"/>
    <xacro:capsule_shape radius="${r_post}" z0="${p.central_guide_start}"
        z1="${p.central_guide_length}" material="joint_grey"/>
  </link>
  <joint name="theta3" type="prismatic">
    <parent link="central_guide"/>
    <child link="platform_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${p.theta3_min}" upper="${p.theta3_max}" effort="0" velocity="1"/>
  </joint>

  <!-- Platform-1, frame {3} at O3: a plate, the sliding rod of the central prismatic
       joint and the housings of the spherical joints of legs 1-3. -->
  <link name="platform_1">
    <xacro:cylinder_inertial mass="${p.mass_platform_1}" radius="${p.rP1 + r_leg}" length="${t}"
        z="0"/>
    <xacro:cylinder_shape radius="${p.rP1 + r_leg}" length="${t}" z="0"
        material="platform_1_blue"/>
    <xacro:capsule_shape radius="${r_rod}" z0="${-p.central_rod_length}" z1="0"
        material="rod_silver"/>
    <xacro:sphere_shape radius="${r_sph}" x="${p1x1}" y="${p1y1}" z="${p.leg1_platform_dz}"
        material="joint_grey"/>
    <xacro:sphere_shape radius="${r_sph}" x="${p1x2}" y="${p1y2}" z="${p.leg2_platform_dz}"
        material="joint_grey"/>
    <xacro:sphere_shape radius="${r_sph}" x="${p1x3}" y="${p1y3}" z="${p.leg3_platform_dz}"
        material="joint_grey"/>
  </link>
  <xacro:fixed_frame name="platform_1_anchor_1" parent="platform_1"
      xyz="${p1x1} ${p1y1} ${p.leg1_platform_dz}"/>
  <xacro:fixed_frame name="platform_1_anchor_2" parent="platform_1"
      xyz="${p1x2} ${p1y2} ${p.leg2_platform_dz}"/>
  <xacro:fixed_frame name="platform_1_anchor_3" parent="platform_1"
      xyz="${p1x3} ${p1y3} ${p.leg3_platform_dz}"/>

  <!-- Base-2, frame {2} at O2 = O3 + h2 z3, rigid with Platform-1: a plate with the
       housings of the spherical joints of legs 4-5, and the central post towards O4 (its
       end sphere reaches cp / 2 into U3's housing, its yoke). -->
  <joint name="base_2_joint" type="fixed">
    <parent link="platform_1"/>
    <child link="base_2"/>
    <origin xyz="0 0 ${p.h2}" rpy="0 0 0"/>
  </joint>
  <link name="base_2">
    <xacro:cylinder_inertial mass="${p.mass_base_2}" radius="${r_post}"
        length="${p.l2}" z="${p.l2 / 2}"/>
    <xacro:cylinder_shape radius="${p.rB2 + r_leg}" length="${t}" z="0"
        material="base_2_cyan"/>
    <xacro:capsule_shape radius="${r_post}" z0="0" z1="${p.l2 - 2 * r_post + p.cp / 2}"
        material="base_2_cyan"/>
    <xacro:sphere_shape radius="${r_sph}" x="${b2x4}" y="${b2y4}" z="${p.leg4_base_dz}"
        material="joint_grey"/>
    <xacro:sphere_shape radius="${r_sph}" x="${b2x5}" y="${b2y5}" z="${p.leg5_base_dz}"
        material="joint_grey"/>
  </link>
  <xacro:fixed_frame name="base_2_anchor_4" parent="base_2"
      xyz="${b2x4} ${b2y4} ${p.leg4_base_dz}"/>
  <xacro:fixed_frame name="base_2_anchor_5" parent="base_2"
      xyz="${b2x5} ${b2y5} ${p.leg5_base_dz}"/>

  <!-- Central axis, second part: universal joint U3 at O4 (theta4 about y2, offset cp,
       theta5 about the moving x) to Platform-2 {5} (Eq. 14), then the roll theta6, whose
       effort and velocity are the drive limits (T ratio eta, w / ratio). U3's cross is
       its housing, a capsule from the theta4 axis to the theta5 axis (O5). -->
  <joint name="theta4" type="revolute">
    <parent link="base_2"/>
    <child link="central_u3_cross"/>
    <origin xyz="0 0 ${p.l2}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="${-p.theta45_limit}" upper="${p.theta45_limit}" effort="0" velocity="10"/>
  </joint>
  <link name="central_u3_cross">
    <xacro:sphere_inertial mass="${p.mass_central_u}" radius="${r_post}"/>
    <xacro:capsule_shape radius="${r_post}" z0="0" z1="${p.cp}" material="joint_grey"/>
  </link>
  <joint name="theta5" type="revolute">
    <parent link="central_u3_cross"/>
    <child link="platform_2"/>
    <origin xyz="0 0 ${p.cp}" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="${-p.theta45_limit}" upper="${p.theta45_limit}" effort="0" velocity="10"/>
  </joint>
  <link name="platform_2">
    <xacro:cylinder_inertial mass="${p.mass_platform_2}" radius="${p.rP2 + r_leg}" length="${t}"
        z="0"/>
    <xacro:cylinder_shape radius="${p.rP2 + r_leg}" length="${t}" z="0"
        material="platform_2_orange"/>
  </link>
  <joint name="theta6" type="revolute">
    <parent link="platform_2"/>
    <child link="tool_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${p.theta6_min}" upper="${p.theta6_max}"
        effort="${p.roll_motor_rated_torque * p.worm_ratio * p.worm_efficiency}"
        velocity="${p.roll_motor_rated_speed / p.worm_ratio}"/>
  </joint>
  <!-- The roll drive and tool holder, from O5 (seated in Platform-2) to the tool point. -->
  <link name="tool_flange">
    <xacro:cylinder_inertial mass="${p.mass_tool}" radius="${r_rod * 2}"
        length="${p.d6 + t}" z="${p.d6 / 2}"/>
    <xacro:cylinder_shape radius="${r_rod * 2}" length="${p.d6}" z="${p.d6 / 2}"
        material="tool_red"/>
    <visual>
      <origin xyz="${p.rP2 / 2} 0 ${t}" rpy="0 0 0"/>
      <geometry><box size="${p.rP2} ${t} ${t}"/></geometry>
      <material name="tool_red"/>
    </visual>
  </link>
  <xacro:fixed_frame name="tool" parent="tool_flange" xyz="0 0 ${p.d6}"/>

  <!-- Legs 1-3 from Base-1 at B_i (Eq. 6a, 8); legs 4-5 from Platform-2 at p_i (Eq. 15). -->
  <xacro:leg i="1" parent="base_1" xyz="${b1x1} ${b1y1} ${p.leg1_base_dz}"
      sign="1" lower="${p.L13_min}" upper="${p.L13_max}" offset="${p.leg1_offset}"
      material="leg_green"/>
  <xacro:leg i="2" parent="base_1" xyz="${b1x2} ${b1y2} ${p.leg2_base_dz}"
      sign="1" lower="${p.L13_min}" upper="${p.L13_max}" offset="${p.leg2_offset}"
      material="leg_green"/>
  <xacro:leg i="3" parent="base_1" xyz="${b1x3} ${b1y3} ${p.leg3_base_dz}"
      sign="1" lower="${p.L13_min}" upper="${p.L13_max}" offset="${p.leg3_offset}"
      material="leg_green"/>
  <xacro:leg i="4" parent="platform_2" xyz="${p2x4} ${p2y4} ${p.leg4_platform_dz}"
      sign="-1" lower="${p.L45_min}" upper="${p.L45_max}" offset="${p.leg4_offset}"
      material="leg_purple"/>
  <xacro:leg i="5" parent="platform_2" xyz="${p2x5} ${p2y5} ${p.leg5_platform_dz}"
      sign="-1" lower="${p.L45_min}" upper="${p.L45_max}" offset="${p.leg5_offset}"
      material="leg_purple"/>

</robot>
