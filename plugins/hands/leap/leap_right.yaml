# Semantic annotation of the LEAP Hand v1 (right). Schema: omnidex_core/hands/annotation.py.
# Frames: every point/normal below is in the frame of the link it names (the LEAP URDF link frames);
# palm vectors are in the base frame (palm_lower): fingers extend along +x, the palm faces -z, the thumb is on +y.
schema: 1
name: leap
description: LEAP Hand v1, right (16 DoF, 4 fingers); kinematics of the public LEAP URDF, Menagerie joint names
urdf: leap_right.urdf
base_link: palm_lower

# Actuator order = MuJoCo Menagerie leap_hand/right_hand.xml (index, middle, ring: mcp, rot, pip, dip; thumb).
actuated_joints: [if_mcp, if_rot, if_pip, if_dip, mf_mcp, mf_rot, mf_pip, mf_dip,
                  rf_mcp, rf_rot, rf_pip, rf_dip, th_cmc, th_axl, th_mcp, th_ipl]
couplings: []

fingers:
  index:  {links: [mcp_joint, pip, dip, fingertip], tip_point: [0.0, -0.048, 0.015]}
  middle: {links: [mcp_joint_2, pip_2, dip_2, fingertip_2], tip_point: [0.0, -0.048, 0.015]}
  ring:   {links: [mcp_joint_3, pip_3, dip_3, fingertip_3], tip_point: [0.0, -0.048, 0.015]}
  thumb:  {links: [pip_4, thumb_pip, thumb_dip, thumb_fingertip], tip_point: [0.0, -0.06, -0.015]}

palm:
  link: palm_lower
  center: [-0.050, -0.035, -0.0345]   # on the palm surface
  normal: [0.0, 0.0, -1.0]
  approach: [1.0, 0.0, 0.0]

# Shapes shared by the three long fingers (identical link frames); points lie on the collision boxes/cylinders
# of leap_right.urdf, normals point out of them.
defs:                         # YAML anchors used below (ignored by the schema)
  - &ft_pad {center: [-0.011, -0.030, 0.0145], normal: [-1, 0, 0], u: [0, 1, 0], half_extents: [0.009, 0.009], grid: [3, 3]}
  - &ft_tip {center: [-0.0005, -0.0395, 0.0145], axis: [0, 0, 1], zero_dir: [-1, -1, 0], radius: 0.0105, half_length: 0.009, half_angle_deg: 45, grid: [3, 3]}
  - &ft_side_a {center: [-0.0005, -0.030, 0.0023], normal: [0, 0, -1], u: [0, 1, 0], half_extents: [0.008, 0.007], grid: [3, 2]}
  - &ft_side_b {center: [-0.0005, -0.030, 0.0267], normal: [0, 0, 1], u: [0, 1, 0], half_extents: [0.008, 0.007], grid: [3, 2]}
  - &dip_pad_a {center: [-0.010, -0.0115, 0.015], normal: [-1, 0, 0], u: [0, 1, 0], half_extents: [0.009, 0.010], grid: [3, 3]}
  - &dip_pad_b {center: [-0.0095, -0.035, 0.015], normal: [-1, 0, 0], u: [0, 1, 0], half_extents: [0.009, 0.010], grid: [3, 3]}
  - &dip_side_a {center: [0.0, -0.0115, 0.0], normal: [0, 0, -1], u: [0, 1, 0], half_extents: [0.010, 0.008], grid: [3, 2]}
  - &dip_side_b {center: [0.0, -0.0115, 0.030], normal: [0, 0, 1], u: [0, 1, 0], half_extents: [0.010, 0.008], grid: [3, 2]}
  - &pip_pad {center: [0.0075, -0.0002, -0.022], normal: [0, 0, -1], u: [1, 0, 0], half_extents: [0.014, 0.010], grid: [3, 3]}
  - &mcp_pad {center: [0.010, 0.017, 0.0147], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.014, 0.004], grid: [3, 2]}

contact_regions:
  # index
  - {link: fingertip, kind: pad, patch: *ft_pad}
  - {link: fingertip, kind: tip, cylinder_patch: *ft_tip}
  - {link: fingertip, kind: side, name: index.fingertip.side_radial, patch: *ft_side_a}
  - {link: fingertip, kind: side, name: index.fingertip.side_ulnar, patch: *ft_side_b}
  - {link: dip, kind: pad, patch: *dip_pad_a}
  - {link: dip, kind: pad, name: index.dip.pad_distal, patch: *dip_pad_b}
  - {link: dip, kind: side, name: index.dip.side_radial, patch: *dip_side_a}
  - {link: dip, kind: side, name: index.dip.side_ulnar, patch: *dip_side_b}
  - {link: pip, kind: pad, patch: *pip_pad}
  - {link: mcp_joint, kind: pad, patch: *mcp_pad}
  # middle
  - {link: fingertip_2, kind: pad, patch: *ft_pad}
  - {link: fingertip_2, kind: tip, cylinder_patch: *ft_tip}
  - {link: fingertip_2, kind: side, name: middle.fingertip_2.side_radial, patch: *ft_side_a}
  - {link: fingertip_2, kind: side, name: middle.fingertip_2.side_ulnar, patch: *ft_side_b}
  - {link: dip_2, kind: pad, patch: *dip_pad_a}
  - {link: dip_2, kind: pad, name: middle.dip_2.pad_distal, patch: *dip_pad_b}
  - {link: dip_2, kind: side, name: middle.dip_2.side_radial, patch: *dip_side_a}
  - {link: dip_2, kind: side, name: middle.dip_2.side_ulnar, patch: *dip_side_b}
  - {link: pip_2, kind: pad, patch: *pip_pad}
  - {link: mcp_joint_2, kind: pad, patch: *mcp_pad}
  # ring
  - {link: fingertip_3, kind: pad, patch: *ft_pad}
  - {link: fingertip_3, kind: tip, cylinder_patch: *ft_tip}
  - {link: fingertip_3, kind: side, name: ring.fingertip_3.side_radial, patch: *ft_side_a}
  - {link: fingertip_3, kind: side, name: ring.fingertip_3.side_ulnar, patch: *ft_side_b}
  - {link: dip_3, kind: pad, patch: *dip_pad_a}
  - {link: dip_3, kind: pad, name: ring.dip_3.pad_distal, patch: *dip_pad_b}
  - {link: dip_3, kind: side, name: ring.dip_3.side_radial, patch: *dip_side_a}
  - {link: dip_3, kind: side, name: ring.dip_3.side_ulnar, patch: *dip_side_b}
  - {link: pip_3, kind: pad, patch: *pip_pad}
  - {link: mcp_joint_3, kind: pad, patch: *mcp_pad}
  # thumb (its pad faces +x of the base frame at q = 0, i.e. towards the fingers)
  - {link: thumb_fingertip, kind: pad, patch: {center: [-0.011, -0.039, -0.015], normal: [-1, 0, 0], u: [0, 1, 0], half_extents: [0.010, 0.009], grid: [3, 3]}}
  - {link: thumb_fingertip, kind: tip, cylinder_patch: {center: [-0.0005, -0.0515, -0.015], axis: [0, 0, 1], zero_dir: [-1, -1, 0], radius: 0.0105, half_length: 0.009, half_angle_deg: 45, grid: [3, 3]}}
  - {link: thumb_fingertip, kind: side, name: thumb.thumb_fingertip.side_a, patch: {center: [-0.0005, -0.039, -0.027], normal: [0, 0, -1], u: [0, 1, 0], half_extents: [0.010, 0.007], grid: [3, 2]}}
  - {link: thumb_fingertip, kind: side, name: thumb.thumb_fingertip.side_b, patch: {center: [-0.0005, -0.039, -0.003], normal: [0, 0, 1], u: [0, 1, 0], half_extents: [0.010, 0.007], grid: [3, 2]}}
  - {link: thumb_dip, kind: pad, patch: {center: [0.010, 0.0105, -0.014], normal: [1, 0, 0], u: [0, 1, 0], half_extents: [0.015, 0.009], grid: [3, 3]}}
  - {link: thumb_dip, kind: side, name: thumb.thumb_dip.side_a, patch: {center: [0.0, 0.0105, -0.026], normal: [0, 0, -1], u: [0, 1, 0], half_extents: [0.015, 0.008], grid: [3, 2]}}
  - {link: thumb_dip, kind: side, name: thumb.thumb_dip.side_b, patch: {center: [0.0, 0.0105, -0.002], normal: [0, 0, 1], u: [0, 1, 0], half_extents: [0.015, 0.008], grid: [3, 2]}}
  # palm (the face z = -0.0345 of the palm boxes)
  - {link: palm_lower, kind: palm, name: palm.upper, patch: {center: [-0.040, -0.035, -0.0345], normal: [0, 0, -1], u: [1, 0, 0], half_extents: [0.017, 0.052], grid: [3, 7]}}
  - {link: palm_lower, kind: palm, name: palm.lower, patch: {center: [-0.080, -0.0605, -0.0345], normal: [0, 0, -1], u: [1, 0, 0], half_extents: [0.017, 0.027], grid: [3, 4]}}

poses:                        # pregrasps found by pad/side opposition of the contact regions (see README.md)
  open: {}
  pad_pregrasp: {if_mcp: 1.07, if_pip: 0.3, if_dip: 0.3, mf_mcp: 1.08, mf_pip: 0.3, mf_dip: 0.3,
                 rf_mcp: 1.08, rf_pip: 0.3, rf_dip: 0.3, th_cmc: 1.7, th_axl: 0.0, th_mcp: 0.29, th_ipl: -0.11}
  side_pregrasp: {if_mcp: 0.8, if_pip: 1.2, if_dip: 1.0, mf_mcp: 1.3, mf_pip: 1.2, mf_dip: 1.0,
                  rf_mcp: 1.3, rf_pip: 1.2, rf_dip: 1.0, th_cmc: 0.32, th_axl: 0.27, th_mcp: 1.09, th_ipl: -0.2}
  power_pregrasp: {if_mcp: 0.7, if_pip: 0.6, if_dip: 0.4, mf_mcp: 0.7, mf_pip: 0.6, mf_dip: 0.4,
                   rf_mcp: 0.7, rf_pip: 0.6, rf_dip: 0.4, th_cmc: 1.74, th_axl: 0.05, th_mcp: 0.3, th_ipl: 0.49}

self_collision: {}            # spheres derived from the collision boxes
surface_samples: {default: 64, links: {palm_lower: 256, fingertip: 96, fingertip_2: 96, fingertip_3: 96, thumb_fingertip: 96}, seed: 0}

# Menagerie's position actuators: kp 3.0, kv 0.01; joint damping 0.03, frictionloss 0.001.
pd_gains: {default: {kp: 3.0, kd: 0.01}}
limits: {}                    # thumb limits are already the chosen ones in the URDF (README.md)
sim:
  friction: [1.0, 0.005, 0.0001]
  armature: 0.001
  damping: 0.03
  frictionloss: 0.001
  exclude_pairs:              # as in Menagerie: the palm never collides with the finger bases
    - [palm_lower, mcp_joint]
    - [palm_lower, mcp_joint_2]
    - [palm_lower, mcp_joint_3]
    - [palm_lower, pip_4]
    - [palm_lower, pip]
    - [palm_lower, pip_2]
    - [palm_lower, pip_3]
    - [palm_lower, thumb_pip]
    - [palm_lower, dip]
    - [palm_lower, dip_2]
    - [palm_lower, dip_3]
    - [palm_lower, thumb_dip]
    - [mcp_joint, mcp_joint_2]
    - [mcp_joint, mcp_joint_3]
    - [mcp_joint_2, mcp_joint_3]
    - [pip_4, mcp_joint]
    - [pip_4, mcp_joint_2]
    - [pip_4, mcp_joint_3]
# The normal term turns the designated pads to face the object: LEAP's fingertips otherwise touch with their sides
# in pinches and roll the object past the fc test's 15 degrees while squeezing (optimiser benchmark set, 200 grasps:
# normal 0.5 / 5 / 15 / 30 -> fc 59 / 62.5 / 64 / 69.5 %, realised fingers 93 / 92 / 85 / 82 %). Above 5 only the
# pad types gain while palm and side types lose fingers, so pad grasps get 30 (pad 5 / 15 / 30 / 60 / 100 -> pad fc
# 70 / 73 / 76 / 78 / 73 of 120, realised fingers 102 / 104 / 106 / 103 / 77; docs/experiments.md).
datagen: {weights: {normal: 5.0}, weights_by_opposition: {pad: {normal: 30.0}}}
