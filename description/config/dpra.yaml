# DPRA design parameters: the one source of truth, read by the xacro (load_yaml)
# and by dpra_pin.params. SI units: metres, radians, kilograms.
#   paper   = Lee and Park (1998), section 5
#   assumed = not published; the value fixed by docs/geometry.md or chosen here
# Every key can be overridden: `dpra urdf --set cp=0.03` or `--params my.yaml`.

# --- leg anchors (paper) ---
rB1: 0.250            # paper: radius of B1..B3 on Base-1
rP1: 0.080            # paper: radius of P1..P3 on Platform-1
rB2: 0.080            # paper: radius of B4, B5 on Base-2
rP2: 0.150            # paper: radius of P4, P5 on Platform-2
cp: 0.020             # paper: offset between the two axes of every offset universal joint
zeta1: 0.3490658503988659   # paper: 20 deg, angle of B4, B5 from x of Base-2
zeta2: 0.7853981633974483   # paper: 45 deg, angle of P4, P5 from x of Platform-2

# --- actuator ranges (paper) ---
L13_min: 0.754        # paper: stroke of linear actuators 1-3
L13_max: 1.128
L45_min: 0.630        # paper: stroke of linear actuators 4-5
L45_max: 0.800
theta6_min: -3.141592653589793   # paper: roll actuator, -180 deg
theta6_max: 3.141592653589793    # paper: +180 deg

# --- central axis (assumed, docs/geometry.md) ---
h2: 0.050             # assumed: Base-2 plate 50 mm above Platform-1 (clearance of the joint housings)
l2: 0.710             # assumed: central post O2 -> O4 along z2
d6: 0.100             # assumed: tool point O6 beyond O5, along z6

# --- passive joint limits (assumed; used by the URDF and the workspace flag) ---
theta12_limit: 1.0471975511965976   # assumed: 60 deg, |theta1|, |theta2| of the central U-joint
theta3_min: 0.700                   # assumed: travel of the central prismatic joint (reachable 0.735-1.115)
theta3_max: 1.150
theta45_limit: 1.3089969389957472   # assumed: 75 deg, |theta4|, |theta5| of the central post U-joint
leg_u_limit: 1.0471975511965976     # assumed: 60 deg, |leg{i}_u1|, |leg{i}_u2|
sph13_cone_limit: 0.5235987755982988  # assumed: 30 deg, leg 1-3 axis to the normal z3 of Platform-1
sph45_cone_limit: 0.5235987755982988  # assumed: 30 deg, leg 4-5 axis to the normal z2 of Base-2

# --- drives (paper: lead and ratio; assumed: efficiencies and the motors) ---
# Drive limits follow: leg force 2 pi eta T / lead, leg speed w lead / (2 pi),
# roll torque T ratio eta, roll speed w / ratio (the URDF's effort and velocity).
screw_lead: 0.005     # paper: ball-screw lead of actuators 1-5 (m/rev)
screw_efficiency: 0.9 # assumed
worm_ratio: 90.0      # paper: worm gear 1/90 on theta6
worm_efficiency: 0.5  # assumed
leg_motor_rated_torque: 2.39          # assumed: 750 W AC servo (N m); paper: loads < 1.6 N m
leg_motor_rated_speed: 314.1592653589793   # assumed: 3000 rpm (rad/s)
leg_motor_rotor_inertia: 1.5e-4       # assumed: rotor and screw (kg m^2)
roll_motor_rated_torque: 2.39         # assumed: the same 750 W servo (N m)
roll_motor_rated_speed: 314.1592653589793  # assumed: 3000 rpm (rad/s)
roll_motor_rotor_inertia: 1.5e-4      # assumed: rotor and worm (kg m^2)

# --- masses (assumed; the paper gives 150 kg for the whole robot) ---
mass_base_1: 40.0     # assumed (fixed, carries no load in statics)
mass_central_u: 2.0   # assumed: each cross of the central universal joints
mass_platform_1: 25.0 # assumed: Platform-1 with the sleeve of the central prismatic
mass_base_2: 15.0     # assumed: Base-2 with the central post
mass_platform_2: 12.0 # assumed
mass_tool: 8.0        # assumed: roll drive and tool holder
mass_leg_cross: 0.5   # assumed: each leg universal-joint cross
mass_leg_cylinder: 5.0 # assumed: each leg cylinder (motor, screw housing)
mass_leg_rod: 2.0     # assumed: each leg rod

# --- link geometry (assumed): visual and collision shapes, inertias of simple solids ---
visual_leg_radius: 0.030        # leg cylinders (capsules) and the leg U-joint crosses
visual_rod_radius: 0.018        # leg rods (capsules), Platform-1's sliding rod
visual_post_radius: 0.040       # central guide, central post, central U-joint crosses
visual_disc_thickness: 0.020    # Base-1, Platform-1, Base-2 and Platform-2 plates
visual_cylinder_length: 0.500   # length of each leg cylinder, from its universal joint
spherical_housing_radius: 0.025 # housing of each spherical joint, at its anchor
ujoint_housing_radius: 0.027    # housing of each leg universal joint: a capsule from its first axis to its second
leg_cylinder_start: 0.055       # leg cylinder capsule starts this far beyond the u2 axis (its yoke spans the gap)
central_guide_start: 0.075      # central guide capsule starts this far beyond the theta2 axis
central_guide_length: 0.650     # guide of the central prismatic joint, from U1 up
central_rod_length: 0.600       # Platform-1's sliding rod, from O3 down into the guide

# --- calibration: deviations of the built robot from the drawing (docs/calibration.md) ---
# Each anchor's deviation is given in the frame of the body that carries it: Base-1 {0}
# and Platform-1 {3} for legs 1-3, Base-2 {2} and Platform-2 {5} for legs 4-5. The
# offset of leg i: its true length is the actuator reading plus the offset. All 0 for
# the drawing; `dpra calibrate` identifies them from measured tool poses.
leg1_base_dx: 0.0       # leg 1: base anchor, in Base-1 {0} (m)
leg1_base_dy: 0.0
leg1_base_dz: 0.0
leg1_platform_dx: 0.0   # leg 1: platform anchor, in Platform-1 {3} (m)
leg1_platform_dy: 0.0
leg1_platform_dz: 0.0
leg1_offset: 0.0        # leg 1: true length - reading (m)

leg2_base_dx: 0.0       # leg 2: base anchor, in Base-1 {0} (m)
leg2_base_dy: 0.0
leg2_base_dz: 0.0
leg2_platform_dx: 0.0   # leg 2: platform anchor, in Platform-1 {3} (m)
leg2_platform_dy: 0.0
leg2_platform_dz: 0.0
leg2_offset: 0.0        # leg 2: true length - reading (m)

leg3_base_dx: 0.0       # leg 3: base anchor, in Base-1 {0} (m)
leg3_base_dy: 0.0
leg3_base_dz: 0.0
leg3_platform_dx: 0.0   # leg 3: platform anchor, in Platform-1 {3} (m)
leg3_platform_dy: 0.0
leg3_platform_dz: 0.0
leg3_offset: 0.0        # leg 3: true length - reading (m)

leg4_base_dx: 0.0       # leg 4: base anchor, in Base-2 {2} (m)
leg4_base_dy: 0.0
leg4_base_dz: 0.0
leg4_platform_dx: 0.0   # leg 4: platform anchor, in Platform-2 {5} (m)
leg4_platform_dy: 0.0
leg4_platform_dz: 0.0
leg4_offset: 0.0        # leg 4: true length - reading (m)

leg5_base_dx: 0.0       # leg 5: base anchor, in Base-2 {2} (m)
leg5_base_dy: 0.0
leg5_base_dz: 0.0
leg5_platform_dx: 0.0   # leg 5: platform anchor, in Platform-2 {5} (m)
leg5_platform_dy: 0.0
leg5_platform_dz: 0.0
leg5_offset: 0.0        # leg 5: true length - reading (m)
