"""Regenerate ``leap_right.urdf`` from the LEAP kinematics facts (maintainer tool; not used at run time).

    python plugins/hands/leap/derive_urdf.py /path/to/reference/hands/leap_kinematics.json

Kinematics (joint origins, axes, limits, tip points) are taken from the facts table of the public LEAP Hand v1
URDF; joints are renamed to the MuJoCo Menagerie names; thumb limits are the intersection of the two sources
(see README.md). Collision geometry, masses and inertias are authored here (boxes and cylinders sized to the
real links: Dynamixel XC330 servo bodies and the printed finger parts).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).parent

# Thumb limits: intersection of the LEAP URDF and Menagerie ranges (README.md explains why).
LIMIT_OVERRIDE = {"th_axl": (-0.349, 2.094), "th_mcp": (-0.47, 1.9)}

# Authored collision geometry per link, in the link frame (the LEAP URDF link frames).
# ("box", (cx, cy, cz), (sx, sy, sz)) full sizes; ("cyl", (cx, cy, cz), radius, length, axis) axis in {"z"}.
FINGER = {
    "mcp_joint": [  # MCP bracket + the abduction servo (sits on the back of the hand)
        ("box", (0.0, 0.017, 0.0147), (0.020, 0.010, 0.034)),
        ("box", (-0.027, 0.042, 0.015), (0.028, 0.040, 0.020)),
    ],
    "pip": [  # abduction housing: one XC330 servo body
        ("box", (0.0075, -0.0002, -0.011), (0.034, 0.026, 0.022)),
    ],
    "dip": [  # proximal phalanx: bracket + DIP servo
        ("box", (0.0, -0.0115, 0.015), (0.020, 0.025, 0.030)),
        ("box", (0.0075, -0.035, 0.015), (0.034, 0.022, 0.026)),
    ],
    "fingertip": [  # distal phalanx with a rounded tip (reaches y = -0.050 like the real tip)
        ("box", (-0.0005, -0.01975, 0.0145), (0.021, 0.0395, 0.0244)),
        ("cyl", (-0.0005, -0.0395, 0.0145), 0.0105, 0.0243, "z"),  # caps 0.05 mm inside the box faces
    ],
}
THUMB = {
    "pip_4": [("box", (-0.0075, -0.0002, -0.011), (0.034, 0.026, 0.022))],
    "thumb_pip": [  # U bracket
        ("box", (0.0, 0.0, -0.0015), (0.018, 0.033, 0.004)),
        ("box", (0.0, -0.015, -0.013), (0.014, 0.004, 0.020)),
        ("box", (0.0, 0.015, -0.013), (0.014, 0.004, 0.020)),
    ],
    "thumb_dip": [  # thumb proximal: servo + bracket
        ("box", (0.0, 0.0105, -0.014), (0.020, 0.040, 0.024)),
        ("box", (0.0, 0.038, -0.014), (0.016, 0.016, 0.032)),
    ],
    "thumb_fingertip": [  # servo + rounded tip (reaches y = -0.062 like the real tip)
        ("box", (0.0, -0.0085, -0.015), (0.020, 0.036, 0.024)),
        ("box", (-0.0005, -0.039, -0.015), (0.021, 0.025, 0.024)),
        ("cyl", (-0.0005, -0.0515, -0.015), 0.0105, 0.0239, "z"),  # (no coplanar faces)
    ],
}
PALM = [  # palm_lower, axis-aligned in the base frame; the palm surface is z = -0.0345 (normal -z)
    ("box", (-0.009, -0.037, -0.011), (0.022, 0.116, 0.034)),    # MCP servo block
    ("box", (-0.040, -0.033, -0.0115), (0.040, 0.116, 0.046)),   # mid palm
    ("box", (-0.080, -0.0605, -0.0115), (0.040, 0.061, 0.046)),  # lower palm, ulnar side
    ("box", (-0.080, -0.0025, 0.009), (0.040, 0.055, 0.006)),    # back plate behind the thumb servos
]
MASS = {"palm_lower": 0.237, "mcp_joint": 0.044, "pip": 0.032, "dip": 0.037, "fingertip": 0.016, "pip_4": 0.032,
        "thumb_pip": 0.003, "thumb_dip": 0.038, "thumb_fingertip": 0.049}
TIPS = {"fingertip": "index_tip", "fingertip_2": "middle_tip", "fingertip_3": "ring_tip",
        "thumb_fingertip": "thumb_tip"}


def _fmt(v) -> str:
    return " ".join(f"{x:.10g}" for x in v)


def _geoms(spec) -> tuple[list[str], tuple[float, float, float], tuple[float, float, float]]:
    lines = []
    lo = [1e9] * 3
    hi = [-1e9] * 3
    for g in spec:
        if g[0] == "box":
            _, c, s = g
            shape = f'<box size="{_fmt(s)}"/>'
            half = [x / 2 for x in s]
        else:
            _, c, r, length, _axis = g
            shape = f'<cylinder radius="{r:.10g}" length="{length:.10g}"/>'
            half = [r, r, length / 2]
        lines.append(f'    <collision>\n      <origin xyz="{_fmt(c)}" rpy="0 0 0"/>\n'
                     f'      <geometry>{shape}</geometry>\n    </collision>')
        lo = [min(a, ci - h) for a, ci, h in zip(lo, c, half)]
        hi = [max(a, ci + h) for a, ci, h in zip(hi, c, half)]
    com = tuple((a + b) / 2 for a, b in zip(lo, hi))
    ext = tuple(b - a for a, b in zip(lo, hi))
    return lines, com, ext


def _link(name: str, spec, mass: float) -> str:
    lines, com, (x, y, z) = _geoms(spec)
    ixx, iyy, izz = (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)
    inertial = (f'    <inertial>\n      <origin xyz="{_fmt(com)}" rpy="0 0 0"/>\n      <mass value="{mass}"/>\n'
                f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>\n'
                f'    </inertial>')
    return f'  <link name="{name}">\n{inertial}\n' + "\n".join(lines) + "\n  </link>"


def main(facts_path: str) -> None:
    facts = json.loads(Path(facts_path).read_text())
    links = [_link("palm_lower", PALM, MASS["palm_lower"])]
    joints = []
    order = [f"{f}_{k}" for f in ("if", "mf", "rf") for k in ("mcp", "rot", "pip", "dip")]
    order += ["th_cmc", "th_axl", "th_mcp", "th_ipl"]  # Menagerie actuator order
    for j in sorted(facts["joints"], key=lambda j: order.index(j["menagerie_mjcf_name"])):
        child = j["child"]
        base = child.rstrip("_0123456789") if child not in THUMB else child
        spec = THUMB.get(child) or FINGER[base if base in FINGER else child]
        links.append(_link(child, spec, MASS[child if child in MASS else base]))
        name = j["menagerie_mjcf_name"]
        lo, hi = LIMIT_OVERRIDE.get(name, (j["limit"]["lower"], j["limit"]["upper"]))
        joints.append(
            f'  <joint name="{name}" type="revolute">\n'
            f'    <origin xyz="{_fmt(j["origin_xyz"])}" rpy="{_fmt(j["origin_rpy"])}"/>\n'
            f'    <parent link="{j["parent"]}"/>\n    <child link="{child}"/>\n'
            f'    <axis xyz="{_fmt(j["axis"])}"/>\n'
            f'    <limit lower="{lo}" upper="{hi}" effort="{j["limit"]["effort"]}" '
            f'velocity="{j["limit"]["velocity"]}"/>\n'
            f'  </joint>')
    for finger in facts["fingers"].values():
        tip_link = finger["tip_link"]
        tip = TIPS[tip_link]
        links.append(f'  <link name="{tip}">\n    <inertial>\n      <mass value="1e-05"/>\n'
                     f'      <inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/>\n'
                     f'    </inertial>\n  </link>')
        joints.append(f'  <joint name="{tip}_joint" type="fixed">\n'
                      f'    <origin xyz="{_fmt(finger["tip_offset_in_tip_link"])}" rpy="0 0 0"/>\n'
                      f'    <parent link="{tip_link}"/>\n    <child link="{tip}"/>\n  </joint>')
    header = ("<?xml version=\"1.0\"?>\n<!-- LEAP Hand v1, right. GENERATED by derive_urdf.py from the kinematics "
              "facts of the public LEAP Hand URDF\n     (leap-hand/LEAP_Hand_Sim, MIT); joint names from MuJoCo "
              "Menagerie; collision geometry authored for OmniDex.\n     See README.md. -->\n")
    text = header + '<robot name="leap_right">\n' + "\n".join(links + joints) + "\n</robot>\n"
    (HERE / "leap_right.urdf").write_text(text)
    print(f"wrote {HERE / 'leap_right.urdf'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/work/shared/reference/hands/leap_kinematics.json")
