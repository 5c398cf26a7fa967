# Loop closures of the open-tree DPRA URDF (docs/geometry.md): each of the five spherical
# joints is cut; its centre is the frame leg{i}_tip on the leg and an anchor frame on
# the platform or base it attaches to. type 3D: the two points coincide, rotation free.
actuated_joints: [leg1_prismatic, leg2_prismatic, leg3_prismatic, leg4_prismatic, leg5_prismatic, theta6]
closures:
  - {name: leg1_spherical, frame1: leg1_tip, frame2: platform_1_anchor_1, type: 3D}
  - {name: leg2_spherical, frame1: leg2_tip, frame2: platform_1_anchor_2, type: 3D}
  - {name: leg3_spherical, frame1: leg3_tip, frame2: platform_1_anchor_3, type: 3D}
  - {name: leg4_spherical, frame1: leg4_tip, frame2: base_2_anchor_4, type: 3D}
  - {name: leg5_spherical, frame1: leg5_tip, frame2: base_2_anchor_5, type: 3D}
