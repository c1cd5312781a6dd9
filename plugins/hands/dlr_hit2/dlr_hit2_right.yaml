# Semantic annotation of the DLR/HIT Hand II (right), for OmniDex. Validated by
# omnidex_core.hands.annotation.HandAnnotation; kinematics + collision primitives are in dlr_hit2_right.urdf.
# Frames (see the URDF header): base = base_link_hithand (fingers +z, palm normal +x, thumb side +y);
# Phaprox/Phamed: x along the phalanx, +y pad; Phadist: y along the phalanx, -x pad; z = flexion axis.
schema: 1
name: dlr_hit2
description: DLR/HIT Hand II, right (5 fingers, 20 joints, 15 DoF; distal joints coupled 1:1)
urdf: dlr_hit2_right.urdf
base_link: base_link_hithand
# q layout (= MJCF actuator order): per finger thumb, index, middle, ring, little: J0 abduction, J1 MCP, J2 PIP.
actuated_joints: [Right_Thumb_0, Right_Thumb_1, Right_Thumb_2,
                  Right_Index_0, Right_Index_1, Right_Index_2,
                  Right_Middle_0, Right_Middle_1, Right_Middle_2,
                  Right_Ring_0, Right_Ring_1, Right_Ring_2,
                  Right_Little_0, Right_Little_1, Right_Little_2]
# DIP (J3) follows PIP (J2) 1:1 through the steel-wire coupling; the URDF also carries <mimic>.
couplings:
  - {joint: Right_Thumb_3, driver: Right_Thumb_2, multiplier: 1.0, offset: 0.0}
  - {joint: Right_Index_3, driver: Right_Index_2, multiplier: 1.0, offset: 0.0}
  - {joint: Right_Middle_3, driver: Right_Middle_2, multiplier: 1.0, offset: 0.0}
  - {joint: Right_Ring_3, driver: Right_Ring_2, multiplier: 1.0, offset: 0.0}
  - {joint: Right_Little_3, driver: Right_Little_2, multiplier: 1.0, offset: 0.0}
fingers:  # palm outward; tip_point = reference fingertip (DH d4 = 25 mm) in the distal frame
  thumb:
    links: [Right_Thumb_Phaprox, Right_Thumb_Phamed, Right_Thumb_Phadist]
    tip_point: [0.0, 0.025, 0.0]
  index:
    links: [Right_Index_Phaprox, Right_Index_Phamed, Right_Index_Phadist]
    tip_point: [0.0, 0.025, 0.0]
  middle:
    links: [Right_Middle_Phaprox, Right_Middle_Phamed, Right_Middle_Phadist]
    tip_point: [0.0, 0.025, 0.0]
  ring:
    links: [Right_Ring_Phaprox, Right_Ring_Phamed, Right_Ring_Phadist]
    tip_point: [0.0, 0.025, 0.0]
  little:
    links: [Right_Little_Phaprox, Right_Little_Phamed, Right_Little_Phadist]
    tip_point: [0.0, 0.025, 0.0]
palm:
  link: base_link_hithand
  center: [0.012, -0.017, 0.042]   # middle of the palmar face (below the finger bases, beside the thumb bridge)
  normal: [1.0, 0.0, 0.0]          # out of the palm
  approach: [0.0, 0.0, 1.0]        # hand long axis: wrist -> fingertips of the extended hand
contact_regions:
  - link: base_link_hithand
    kind: palm
    name: palm
    patch: {center: [0.012, -0.017, 0.042], normal: [1.0, 0.0, 0.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.033, 0.034], grid: [5, 5]}
  # -- thumb --
  - link: Right_Thumb_Phaprox
    kind: pad
    patch: {center: [0.0285, 0.009, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.007], grid: [4, 3]}
  - link: Right_Thumb_Phaprox
    kind: side
    name: thumb_proximal_side_z+
    patch: {center: [0.0285, 0.0, 0.010], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Thumb_Phaprox
    kind: side
    name: thumb_proximal_side_z-
    patch: {center: [0.0285, 0.0, -0.010], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Thumb_Phamed
    kind: pad
    patch: {center: [0.0125, 0.008, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.006], grid: [3, 3]}
  - link: Right_Thumb_Phamed
    kind: side
    name: thumb_middle_side_z+
    patch: {center: [0.0125, 0.0, 0.009], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Thumb_Phamed
    kind: side
    name: thumb_middle_side_z-
    patch: {center: [0.0125, 0.0, -0.009], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Thumb_Phadist
    kind: pad
    patch: {center: [-0.007, 0.008, 0.0], normal: [-1.0, 0.0, 0.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.006], grid: [3, 3]}
  - link: Right_Thumb_Phadist
    kind: tip
    sphere_cap: {center: [0.0, 0.0186, 0.0], radius: 0.008, axis: [-0.5, 0.866025, 0.0], max_angle_deg: 55,
                 rings: 2, per_ring: 8}
  - link: Right_Thumb_Phadist
    kind: side
    name: thumb_distal_side_z+
    patch: {center: [0.0, 0.009, 0.008], normal: [0.0, 0.0, 1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  - link: Right_Thumb_Phadist
    kind: side
    name: thumb_distal_side_z-
    patch: {center: [0.0, 0.009, -0.008], normal: [0.0, 0.0, -1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  # -- index --
  - link: Right_Index_Phaprox
    kind: pad
    patch: {center: [0.0285, 0.009, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.007], grid: [4, 3]}
  - link: Right_Index_Phaprox
    kind: side
    name: index_proximal_side_z+
    patch: {center: [0.0285, 0.0, 0.010], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Index_Phaprox
    kind: side
    name: index_proximal_side_z-
    patch: {center: [0.0285, 0.0, -0.010], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Index_Phamed
    kind: pad
    patch: {center: [0.0125, 0.008, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.006], grid: [3, 3]}
  - link: Right_Index_Phamed
    kind: side
    name: index_middle_side_z+
    patch: {center: [0.0125, 0.0, 0.009], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Index_Phamed
    kind: side
    name: index_middle_side_z-
    patch: {center: [0.0125, 0.0, -0.009], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Index_Phadist
    kind: pad
    patch: {center: [-0.007, 0.008, 0.0], normal: [-1.0, 0.0, 0.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.006], grid: [3, 3]}
  - link: Right_Index_Phadist
    kind: tip
    sphere_cap: {center: [0.0, 0.0186, 0.0], radius: 0.008, axis: [-0.5, 0.866025, 0.0], max_angle_deg: 55,
                 rings: 2, per_ring: 8}
  - link: Right_Index_Phadist
    kind: side
    name: index_distal_side_z+
    patch: {center: [0.0, 0.009, 0.008], normal: [0.0, 0.0, 1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  - link: Right_Index_Phadist
    kind: side
    name: index_distal_side_z-
    patch: {center: [0.0, 0.009, -0.008], normal: [0.0, 0.0, -1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  # -- middle --
  - link: Right_Middle_Phaprox
    kind: pad
    patch: {center: [0.0285, 0.009, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.007], grid: [4, 3]}
  - link: Right_Middle_Phaprox
    kind: side
    name: middle_proximal_side_z+
    patch: {center: [0.0285, 0.0, 0.010], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Middle_Phaprox
    kind: side
    name: middle_proximal_side_z-
    patch: {center: [0.0285, 0.0, -0.010], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Middle_Phamed
    kind: pad
    patch: {center: [0.0125, 0.008, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.006], grid: [3, 3]}
  - link: Right_Middle_Phamed
    kind: side
    name: middle_middle_side_z+
    patch: {center: [0.0125, 0.0, 0.009], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Middle_Phamed
    kind: side
    name: middle_middle_side_z-
    patch: {center: [0.0125, 0.0, -0.009], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Middle_Phadist
    kind: pad
    patch: {center: [-0.007, 0.008, 0.0], normal: [-1.0, 0.0, 0.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.006], grid: [3, 3]}
  - link: Right_Middle_Phadist
    kind: tip
    sphere_cap: {center: [0.0, 0.0186, 0.0], radius: 0.008, axis: [-0.5, 0.866025, 0.0], max_angle_deg: 55,
                 rings: 2, per_ring: 8}
  - link: Right_Middle_Phadist
    kind: side
    name: middle_distal_side_z+
    patch: {center: [0.0, 0.009, 0.008], normal: [0.0, 0.0, 1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  - link: Right_Middle_Phadist
    kind: side
    name: middle_distal_side_z-
    patch: {center: [0.0, 0.009, -0.008], normal: [0.0, 0.0, -1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  # -- ring --
  - link: Right_Ring_Phaprox
    kind: pad
    patch: {center: [0.0285, 0.009, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.007], grid: [4, 3]}
  - link: Right_Ring_Phaprox
    kind: side
    name: ring_proximal_side_z+
    patch: {center: [0.0285, 0.0, 0.010], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Ring_Phaprox
    kind: side
    name: ring_proximal_side_z-
    patch: {center: [0.0285, 0.0, -0.010], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Ring_Phamed
    kind: pad
    patch: {center: [0.0125, 0.008, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.006], grid: [3, 3]}
  - link: Right_Ring_Phamed
    kind: side
    name: ring_middle_side_z+
    patch: {center: [0.0125, 0.0, 0.009], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Ring_Phamed
    kind: side
    name: ring_middle_side_z-
    patch: {center: [0.0125, 0.0, -0.009], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Ring_Phadist
    kind: pad
    patch: {center: [-0.007, 0.008, 0.0], normal: [-1.0, 0.0, 0.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.006], grid: [3, 3]}
  - link: Right_Ring_Phadist
    kind: tip
    sphere_cap: {center: [0.0, 0.0186, 0.0], radius: 0.008, axis: [-0.5, 0.866025, 0.0], max_angle_deg: 55,
                 rings: 2, per_ring: 8}
  - link: Right_Ring_Phadist
    kind: side
    name: ring_distal_side_z+
    patch: {center: [0.0, 0.009, 0.008], normal: [0.0, 0.0, 1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  - link: Right_Ring_Phadist
    kind: side
    name: ring_distal_side_z-
    patch: {center: [0.0, 0.009, -0.008], normal: [0.0, 0.0, -1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  # -- little --
  - link: Right_Little_Phaprox
    kind: pad
    patch: {center: [0.0285, 0.009, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.007], grid: [4, 3]}
  - link: Right_Little_Phaprox
    kind: side
    name: little_proximal_side_z+
    patch: {center: [0.0285, 0.0, 0.010], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Little_Phaprox
    kind: side
    name: little_proximal_side_z-
    patch: {center: [0.0285, 0.0, -0.010], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.022, 0.0065], grid: [4, 2]}
  - link: Right_Little_Phamed
    kind: pad
    patch: {center: [0.0125, 0.008, 0.0], normal: [0.0, 1.0, 0.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.006], grid: [3, 3]}
  - link: Right_Little_Phamed
    kind: side
    name: little_middle_side_z+
    patch: {center: [0.0125, 0.0, 0.009], normal: [0.0, 0.0, 1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Little_Phamed
    kind: side
    name: little_middle_side_z-
    patch: {center: [0.0125, 0.0, -0.009], normal: [0.0, 0.0, -1.0], u: [1.0, 0.0, 0.0],
            half_extents: [0.010, 0.0055], grid: [3, 2]}
  - link: Right_Little_Phadist
    kind: pad
    patch: {center: [-0.007, 0.008, 0.0], normal: [-1.0, 0.0, 0.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.006], grid: [3, 3]}
  - link: Right_Little_Phadist
    kind: tip
    sphere_cap: {center: [0.0, 0.0186, 0.0], radius: 0.008, axis: [-0.5, 0.866025, 0.0], max_angle_deg: 55,
                 rings: 2, per_ring: 8}
  - link: Right_Little_Phadist
    kind: side
    name: little_distal_side_z+
    patch: {center: [0.0, 0.009, 0.008], normal: [0.0, 0.0, 1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
  - link: Right_Little_Phadist
    kind: side
    name: little_distal_side_z-
    patch: {center: [0.0, 0.009, -0.008], normal: [0.0, 0.0, -1.0], u: [0.0, 1.0, 0.0],
            half_extents: [0.0065, 0.005], grid: [3, 2]}
# Canonical poses, lists in actuated_joints order (thumb, index, middle, ring, little; J0, J1, J2 each).
# Chosen with the collision primitives: none of them is in self-contact (tests/hands/test_dlr_hit2.py).
poses:
  open: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]
  # thumb pad faces the index/middle pads ~65-75 mm away (pads opposed within ~25 deg)
  pad_pregrasp: [-0.12, 0.15, 0.05,  0.0, 0.4, 0.05,  0.0, 0.4, 0.05,  0.0, 0.5, 0.15,  0.0, 0.5, 0.15]
  # index half-curled, others curled in; thumb pad beside the index's radial side (~20 mm gap)
  side_pregrasp: [0.25, 0.15, 0.25,  0.0, 0.8, 0.6,  0.0, 1.4, 1.0,  0.0, 1.4, 1.0,  0.0, 1.4, 1.0]
  # C-shaped fingers and open thumb around a ~60 mm cylinder held against the palm
  power_pregrasp: [0.0, 0.0, 0.2,  0.0, 0.5, 0.5,  0.0, 0.5, 0.5,  0.0, 0.5, 0.5,  0.0, 0.5, 0.5]
surface_samples: {default: 64, links: {base_link_hithand: 256}, seed: 0}
# Effort limits (URDF): J1 1.15 N m, J2 0.6 N m. Gains keep a 0.3 rad error within them.
pd_gains:
  default: {kp: 2.0, kd: 0.05}
  joints:
    Right_Thumb_1: {kp: 3.0, kd: 0.05}
    Right_Index_1: {kp: 3.0, kd: 0.05}
    Right_Middle_1: {kp: 3.0, kd: 0.05}
    Right_Ring_1: {kp: 3.0, kd: 0.05}
    Right_Little_1: {kp: 3.0, kd: 0.05}
sim: {friction: [1.0, 0.005, 0.0001], armature: 0.001, damping: 0.01, frictionloss: 0.0, effort_scale: 1.0}
# The finger term pulls every finger of a palm type onto the object: this hand's thumb otherwise stays 6-15 mm
# off in power grasps (realised fingers 65 -> 88 %, KL(type) 0.054 -> 0.010 at 8 per unit; docs/experiments.md).
# The normal term as for LEAP (docs/experiments.md): optimiser benchmark set, 216 grasps,
# normal 0.5 -> 5: fc 64 -> 76 (session 13's machine); pad grasps at 30 over 5: 81 -> 84, realised fingers the same.
datagen: {weights: {finger: 1000, normal: 5.0}, weights_by_opposition: {pad: {normal: 30.0}}}
