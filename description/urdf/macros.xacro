<?xml version="1.0"?>
<!-- Macros of the DPRA description: inertias of simple solids, one leg, one anchor. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:macro name="cylinder_inertial" params="mass radius length z">
    <inertial>
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${mass * (3 * radius**2 + length**2) / 12}" ixy="0" ixz="0"
               iyy="${mass * (3 * radius**2 + length**2) / 12}" iyz="0"
               izz="${mass * radius**2 / 2}"/>
    </inertial>
  </xacro:macro>

  <xacro:macro name="sphere_inertial" params="mass radius">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${0.4 * mass * radius**2}" ixy="0" ixz="0"
               iyy="${0.4 * mass * radius**2}" iyz="0" izz="${0.4 * mass * radius**2}"/>
    </inertial>
  </xacro:macro>

  <!-- A solid cylinder along z, centred at z, as visual and collision. -->
  <xacro:macro name="cylinder_shape" params="radius length z material">
    <visual>
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
      <material name="${material}"/>
    </visual>
    <collision>
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
    </collision>
  </xacro:macro>

  <!-- A fixed, massless frame (anchor of a loop closure, the tool point). -->
  <xacro:macro name="fixed_frame" params="name parent xyz">
    <joint name="${name}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
    <link name="${name}"/>
  </xacro:macro>

  <!-- Leg i: offset universal joint (u1 about the parent's x, offset cp along the
       moving sign*z, u2 about the moving y) and the actuated prismatic joint along the
       moving sign*z, whose value is the leg length L_i. sign = +1 for legs 1-3 (from
       Base-1 up), -1 for legs 4-5 (from Platform-2 down). The leg ends at leg{i}_tip,
       the centre of the spherical joint that the loop closure attaches to its anchor. -->
  <xacro:macro name="leg" params="i parent xyz sign lower upper material">
    <joint name="leg${i}_u1" type="revolute">
      <parent link="${parent}"/>
      <child link="leg${i}_cross"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <axis xyz="1 0 0"/>
      <limit lower="${-p.leg_u_limit}" upper="${p.leg_u_limit}" effort="0" velocity="10"/>
    </joint>
    <link name="leg${i}_cross">
      <xacro:sphere_inertial mass="${p.mass_leg_cross}" radius="${p.visual_leg_radius}"/>
      <visual>
        <geometry><sphere radius="${p.visual_leg_radius}"/></geometry>
        <material name="joint_grey"/>
      </visual>
    </link>
    <joint name="leg${i}_u2" type="revolute">
      <parent link="leg${i}_cross"/>
      <child link="leg${i}_cylinder"/>
      <origin xyz="0 0 ${sign * p.cp}" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${-p.leg_u_limit}" upper="${p.leg_u_limit}" effort="0" velocity="10"/>
    </joint>
    <link name="leg${i}_cylinder">
      <xacro:cylinder_inertial mass="${p.mass_leg_cylinder}" radius="${p.visual_leg_radius}"
          length="${p.visual_cylinder_length}" z="${sign * p.visual_cylinder_length / 2}"/>
      <xacro:cylinder_shape radius="${p.visual_leg_radius}" length="${p.visual_cylinder_length}"
          z="${sign * p.visual_cylinder_length / 2}" material="${material}"/>
    </link>
    <joint name="leg${i}_prismatic" type="prismatic">
      <parent link="leg${i}_cylinder"/>
      <child link="leg${i}_rod"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="0 0 ${sign}"/>
      <limit lower="${lower}" upper="${upper}" effort="5000" velocity="0.5"/>
    </joint>
    <link name="leg${i}_rod">
      <xacro:cylinder_inertial mass="${p.mass_leg_rod}" radius="${p.visual_rod_radius}"
          length="${lower}" z="${-sign * lower / 2}"/>
      <xacro:cylinder_shape radius="${p.visual_rod_radius}" length="${lower}"
          z="${-sign * lower / 2}" material="rod_silver"/>
    </link>
    <xacro:fixed_frame name="leg${i}_tip" parent="leg${i}_rod" xyz="0 0 0"/>
  </xacro:macro>

</robot>
