<?xml version="1.0"?>
<!-- Macros of the DPRA description: inertias of simple solids, shapes (visual and
     collision alike), one leg, one frame. Shapes are sized by parameters of
     ../config/dpra.yaml; a capsule is a cylinder with a sphere at each end (URDF has no
     capsule), so that every engine sees the same solid. -->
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

  <!-- A massless body: frames carry an explicit zero inertial, so that no engine
       invents a default mass for them. -->
  <xacro:macro name="zero_inertial">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </xacro:macro>

  <!-- A solid cylinder along z, centred at (x, y, z), as visual and collision. -->
  <xacro:macro name="cylinder_shape" params="radius length z material x:=0 y:=0">
    <visual>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
      <material name="${material}"/>
    </visual>
    <collision>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
    </collision>
  </xacro:macro>

  <!-- A sphere at (x, y, z), as visual and collision. -->
  <xacro:macro name="sphere_shape" params="radius material x:=0 y:=0 z:=0">
    <visual>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><sphere radius="${radius}"/></geometry>
      <material name="${material}"/>
    </visual>
    <collision>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><sphere radius="${radius}"/></geometry>
    </collision>
  </xacro:macro>

  <!-- A capsule along z from z0 to z1: its axis segment, radius and end spheres. -->
  <xacro:macro name="capsule_shape" params="radius z0 z1 material">
    <xacro:cylinder_shape radius="${radius}" length="${fabs(z1 - z0)}" z="${(z0 + z1) / 2}"
        material="${material}"/>
    <xacro:sphere_shape radius="${radius}" z="${z0}" material="${material}"/>
    <xacro:sphere_shape radius="${radius}" z="${z1}" material="${material}"/>
  </xacro:macro>

  <!-- A fixed, massless frame (anchor of a loop closure, leg tip, tool point). -->
  <xacro:macro name="fixed_frame" params="name parent xyz">
    <joint name="${name}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
    <link name="${name}">
      <xacro:zero_inertial/>
    </link>
  </xacro:macro>

  <!-- Leg i: offset universal joint (u1 about the parent's x, offset cp along the
       moving sign*z, u2 about the moving y) and the actuated prismatic joint along the
       moving sign*z, whose value is the leg length L_i. sign = +1 for legs 1-3 (from
       Base-1 up), -1 for legs 4-5 (from Platform-2 down). The leg ends at leg{i}_tip,
       the centre of the spherical joint that the loop closure attaches to its anchor.
       The joint value is the actuator reading; the leg's true length, from the u2 axis
       to the tip, is the reading plus offset (leg{i}_offset, docs/calibration.md): the
       joint's origin lies offset along its axis. The cross is the universal joint's
       housing, a capsule from the u1 axis to the u2 axis (ujoint_housing_radius); the
       cylinder a capsule from leg_cylinder_start beyond the u2 axis (its yoke, within the
       housing's reach, is not modelled apart), so that it is checked against the plate
       (docs/geometry.md, section 8); the rod a capsule from the tip back by L_min +
       offset - visual_leg_radius - visual_rod_radius, so that it stops short of the
       housing (by visual_leg_radius - ujoint_housing_radius at L_min). effort and
       velocity of the prismatic joint: the drive limits at the motor's rated torque and speed
       (2 pi eta T / lead, w lead / (2 pi)). -->
  <xacro:macro name="leg" params="i parent xyz sign lower upper offset material">
    <joint name="leg${i}_u1" type="revolute">
      <parent link="${parent}"/>
      <child link="leg${i}_cross"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <axis xyz="1 0 0"/>
      <limit lower="${-p.leg_u_limit}" upper="${p.leg_u_limit}" effort="0" velocity="10"/>
    </joint>
    <link name="leg${i}_cross">
      <xacro:sphere_inertial mass="${p.mass_leg_cross}" radius="${p.visual_leg_radius}"/>
      <xacro:capsule_shape radius="${p.ujoint_housing_radius}" z0="0" z1="${sign * p.cp}"
          material="joint_grey"/>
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
      <xacro:capsule_shape radius="${p.visual_leg_radius}" z0="${sign * p.leg_cylinder_start}"
          z1="${sign * p.visual_cylinder_length}" material="${material}"/>
    </link>
    <joint name="leg${i}_prismatic" type="prismatic">
      <parent link="leg${i}_cylinder"/>
      <child link="leg${i}_rod"/>
      <origin xyz="0 0 ${sign * offset}" rpy="0 0 0"/>
      <axis xyz="0 0 ${sign}"/>
      <limit lower="${lower}" upper="${upper}"
          effort="${2 * pi * p.screw_efficiency * p.leg_motor_rated_torque / p.screw_lead}"
          velocity="${p.leg_motor_rated_speed * p.screw_lead / (2 * pi)}"/>
    </joint>
    <xacro:property name="rod"
        value="${lower + offset - p.visual_leg_radius - p.visual_rod_radius}"/>
    <link name="leg${i}_rod">
      <xacro:cylinder_inertial mass="${p.mass_leg_rod}" radius="${p.visual_rod_radius}"
          length="${rod}" z="${-sign * rod / 2}"/>
      <xacro:capsule_shape radius="${p.visual_rod_radius}" z0="${-sign * rod}" z1="0"
          material="rod_silver"/>
    </link>
    <xacro:fixed_frame name="leg${i}_tip" parent="leg${i}_rod" xyz="0 0 0"/>
  </xacro:macro>

</robot>
