# Semantic annotation of the Allegro hand (right) for OmniDex. Schema: omnidex_core/hands/annotation.py.
# The URDF is NOT in this package: the plugin passes the path of allegro_right_hand.urdf inside the installed
# example-robot-data to load_hand(..., urdf=...); the `urdf` value below only names that file.
# Frames (example-robot-data's URDF): base palm_link, fingers extend along +z, the palm faces +x, the index is on
# +y. In every finger link z runs along the link, +x is the pad side, y is the flexion axis; the tip links are
# the centres of the 12 mm fingertip spheres.
schema: 1
name: allegro
description: Allegro hand, right (16 DoF, 4 fingers); URDF and meshes from example-robot-data (BSD)
urdf: allegro_right_hand.urdf
base_link: palm_link

# The URDF's joint order, which is also the Allegro driver's order: index 0-3, middle 4-7, ring 8-11, thumb 12-15.
actuated_joints: [joint_0.0, joint_1.0, joint_2.0, joint_3.0, joint_4.0, joint_5.0, joint_6.0, joint_7.0,
                  joint_8.0, joint_9.0, joint_10.0, joint_11.0, joint_12.0, joint_13.0, joint_14.0, joint_15.0]
couplings: []

fingers:   # palm outward: proximal, middle, distal, tip sphere; tip_point = the sphere's end along the link
  index:  {links: [link_1.0, link_2.0, link_3.0, link_3.0_tip], tip_point: [0.0, 0.0, 0.012]}
  middle: {links: [link_5.0, link_6.0, link_7.0, link_7.0_tip], tip_point: [0.0, 0.0, 0.012]}
  ring:   {links: [link_9.0, link_10.0, link_11.0, link_11.0_tip], tip_point: [0.0, 0.0, 0.012]}
  thumb:  {links: [link_13.0, link_14.0, link_15.0, link_15.0_tip], tip_point: [0.0, 0.0, 0.012]}

palm:
  link: palm_link
  center: [0.0111, 0.0, -0.0475]   # on the palmar face of the palm box
  normal: [1.0, 0.0, 0.0]
  approach: [0.0, 0.0, 1.0]        # wrist -> fingertips of the extended hand

# Points lie on the URDF's collision boxes/spheres, normals point out of them. Box cross-section of every finger
# link: x +-9.8 mm (pad +x), y +-13.75 mm (sides); lengths 54 / 38.4 / 26.7 mm (thumb 17.7 / 51.4 / 42.3 mm).
defs:
  - &prox_pad   {center: [0.0098, 0.0, 0.027], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.022, 0.011], grid: [4, 3]}
  - &prox_ya    {center: [0.0, 0.01375, 0.027], normal: [0, 1, 0], u: [0, 0, 1], half_extents: [0.022, 0.008], grid: [4, 2]}
  - &prox_yb    {center: [0.0, -0.01375, 0.027], normal: [0, -1, 0], u: [0, 0, 1], half_extents: [0.022, 0.008], grid: [4, 2]}
  - &mid_pad    {center: [0.0098, 0.0, 0.0192], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.015, 0.011], grid: [3, 3]}
  - &mid_ya     {center: [0.0, 0.01375, 0.0192], normal: [0, 1, 0], u: [0, 0, 1], half_extents: [0.015, 0.008], grid: [3, 2]}
  - &mid_yb     {center: [0.0, -0.01375, 0.0192], normal: [0, -1, 0], u: [0, 0, 1], half_extents: [0.015, 0.008], grid: [3, 2]}
  - &dist_pad   {center: [0.0098, 0.0, 0.010], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.0085, 0.010], grid: [3, 3]}
  - &dist_ya    {center: [0.0, 0.01375, 0.0125], normal: [0, 1, 0], u: [0, 0, 1], half_extents: [0.011, 0.008], grid: [3, 2]}
  - &dist_yb    {center: [0.0, -0.01375, 0.0125], normal: [0, -1, 0], u: [0, 0, 1], half_extents: [0.011, 0.008], grid: [3, 2]}
  - &tip_cap    {center: [0.0, 0.0, 0.0], radius: 0.012, axis: [0.5, 0.0, 0.866025], max_angle_deg: 55, rings: 2, per_ring: 8}
  - &th13_pad   {center: [0.0098, 0.0, 0.00885], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.006, 0.011], grid: [2, 3]}
  - &th14_pad   {center: [0.0098, 0.0, 0.0257], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.021, 0.011], grid: [4, 3]}
  - &th14_ya    {center: [0.0, 0.01375, 0.0257], normal: [0, 1, 0], u: [0, 0, 1], half_extents: [0.021, 0.008], grid: [4, 2]}
  - &th14_yb    {center: [0.0, -0.01375, 0.0257], normal: [0, -1, 0], u: [0, 0, 1], half_extents: [0.021, 0.008], grid: [4, 2]}
  - &th15_pad   {center: [0.0098, 0.0, 0.017], normal: [1, 0, 0], u: [0, 0, 1], half_extents: [0.015, 0.010], grid: [3, 3]}
  - &th15_ya    {center: [0.0, 0.01375, 0.0211], normal: [0, 1, 0], u: [0, 0, 1], half_extents: [0.017, 0.008], grid: [3, 2]}
  - &th15_yb    {center: [0.0, -0.01375, 0.0211], normal: [0, -1, 0], u: [0, 0, 1], half_extents: [0.017, 0.008], grid: [3, 2]}

contact_regions:
  # palm: the palmar face above the thumb base, and its ulnar part beside it
  - {link: palm_link, kind: palm, name: palm.upper, patch: {center: [0.0111, 0.0, -0.0225], normal: [1, 0, 0], u: [0, 1, 0], half_extents: [0.045, 0.0175], grid: [5, 3]}}
  - {link: palm_link, kind: palm, name: palm.lower_ulnar, patch: {center: [0.0111, -0.035, -0.065], normal: [1, 0, 0], u: [0, 1, 0], half_extents: [0.018, 0.020], grid: [3, 3]}}
  # index
  - {link: link_1.0, kind: pad, patch: *prox_pad}
  - {link: link_1.0, kind: side, name: index.link_1.0.side_y+, patch: *prox_ya}
  - {link: link_1.0, kind: side, name: index.link_1.0.side_y-, patch: *prox_yb}
  - {link: link_2.0, kind: pad, patch: *mid_pad}
  - {link: link_2.0, kind: side, name: index.link_2.0.side_y+, patch: *mid_ya}
  - {link: link_2.0, kind: side, name: index.link_2.0.side_y-, patch: *mid_yb}
  - {link: link_3.0, kind: pad, patch: *dist_pad}
  - {link: link_3.0, kind: side, name: index.link_3.0.side_y+, patch: *dist_ya}
  - {link: link_3.0, kind: side, name: index.link_3.0.side_y-, patch: *dist_yb}
  - {link: link_3.0_tip, kind: tip, sphere_cap: *tip_cap}
  # middle
  - {link: link_5.0, kind: pad, patch: *prox_pad}
  - {link: link_5.0, kind: side, name: middle.link_5.0.side_y+, patch: *prox_ya}
  - {link: link_5.0, kind: side, name: middle.link_5.0.side_y-, patch: *prox_yb}
  - {link: link_6.0, kind: pad, patch: *mid_pad}
  - {link: link_6.0, kind: side, name: middle.link_6.0.side_y+, patch: *mid_ya}
  - {link: link_6.0, kind: side, name: middle.link_6.0.side_y-, patch: *mid_yb}
  - {link: link_7.0, kind: pad, patch: *dist_pad}
  - {link: link_7.0, kind: side, name: middle.link_7.0.side_y+, patch: *dist_ya}
  - {link: link_7.0, kind: side, name: middle.link_7.0.side_y-, patch: *dist_yb}
  - {link: link_7.0_tip, kind: tip, sphere_cap: *tip_cap}
  # ring
  - {link: link_9.0, kind: pad, patch: *prox_pad}
  - {link: link_9.0, kind: side, name: ring.link_9.0.side_y+, patch: *prox_ya}
  - {link: link_9.0, kind: side, name: ring.link_9.0.side_y-, patch: *prox_yb}
  - {link: link_10.0, kind: pad, patch: *mid_pad}
  - {link: link_10.0, kind: side, name: ring.link_10.0.side_y+, patch: *mid_ya}
  - {link: link_10.0, kind: side, name: ring.link_10.0.side_y-, patch: *mid_yb}
  - {link: link_11.0, kind: pad, patch: *dist_pad}
  - {link: link_11.0, kind: side, name: ring.link_11.0.side_y+, patch: *dist_ya}
  - {link: link_11.0, kind: side, name: ring.link_11.0.side_y-, patch: *dist_yb}
  - {link: link_11.0_tip, kind: tip, sphere_cap: *tip_cap}
  # thumb
  - {link: link_13.0, kind: pad, patch: *th13_pad}
  - {link: link_14.0, kind: pad, patch: *th14_pad}
  - {link: link_14.0, kind: side, name: thumb.link_14.0.side_y+, patch: *th14_ya}
  - {link: link_14.0, kind: side, name: thumb.link_14.0.side_y-, patch: *th14_yb}
  - {link: link_15.0, kind: pad, patch: *th15_pad}
  - {link: link_15.0, kind: side, name: thumb.link_15.0.side_y+, patch: *th15_ya}
  - {link: link_15.0, kind: side, name: thumb.link_15.0.side_y-, patch: *th15_yb}
  - {link: link_15.0_tip, kind: tip, sphere_cap: *tip_cap}

# joint_12.0 (thumb rotation) has limits [0.263, 1.396], so every pose names it.
poses:
  open: {joint_12.0: 0.263}
  # thumb opposed to the index/middle tips, ~80 mm apart, pads facing each other
  pad_pregrasp: {joint_1.0: 1.0, joint_2.0: 0.4, joint_3.0: 0.3, joint_5.0: 1.0, joint_6.0: 0.4, joint_7.0: 0.3,
                 joint_9.0: 1.1, joint_10.0: 0.4, joint_11.0: 0.3,
                 joint_12.0: 1.39, joint_13.0: 0.15, joint_14.0: 0.4, joint_15.0: 0.2}
  # index half-curled, middle/ring curled in, thumb pad facing the index's radial side
  side_pregrasp: {joint_1.0: 1.2, joint_2.0: 0.6, joint_3.0: 0.4, joint_5.0: 1.3, joint_6.0: 1.2, joint_7.0: 1.0,
                  joint_9.0: 1.3, joint_10.0: 1.2, joint_11.0: 1.0,
                  joint_12.0: 0.3, joint_13.0: 0.66, joint_14.0: 1.2, joint_15.0: 0.2}
  # C-shaped fingers over the palm, thumb opposed to the palm
  power_pregrasp: {joint_1.0: 0.5, joint_2.0: 0.5, joint_3.0: 0.4, joint_5.0: 0.5, joint_6.0: 0.5, joint_7.0: 0.4,
                   joint_9.0: 0.5, joint_10.0: 0.5, joint_11.0: 0.4,
                   joint_12.0: 1.39, joint_13.0: 0.0, joint_14.0: 0.8, joint_15.0: 0.3}

self_collision: {}            # spheres derived from the URDF's collision boxes
surface_samples: {default: 64, links: {palm_link: 256}, seed: 0}
pd_gains:
  default: {kp: 3.0, kd: 0.1}
sim:
  friction: [1.0, 0.005, 0.0001]
  armature: 0.001
  damping: 0.05
  frictionloss: 0.0
  # The URDF's palm box overlaps the finger bases and encloses part of the thumb's second link. MuJoCo's
  # parent-child filter does not apply to a body welded to the world (a fixed palm), so list the pairs.
  exclude_pairs: [[palm_link, link_0.0], [palm_link, link_4.0], [palm_link, link_8.0], [palm_link, link_12.0],
                  [palm_link, link_13.0]]
