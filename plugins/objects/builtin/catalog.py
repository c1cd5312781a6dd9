"""The procedural catalogue: one generator per category, parameters drawn from a seeded generator.

Each generator gets a ``Params`` (a recorder around ``numpy.random.Generator``) and returns
``(PartBuilder, mass_kg)``. Sizes are real-world ranges in metres; masses are typical empty-object masses.
Objects are built z-up; the source re-centres them to rest on z = 0, centred in x/y.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from omnidex_core.objects.compose import PartBuilder

from .shapes import (SEG, box, capsule, cylinder_between, handle_loop, lathe, plate, radial_profile,
                     rounded_box, rounded_rect, vessel)


@dataclass
class Params:
    rng: np.random.Generator
    values: dict[str, float] = field(default_factory=dict)

    def u(self, key: str, lo: float, hi: float) -> float:
        v = round(float(self.rng.uniform(lo, hi)), 5)
        self.values[key] = v
        return v

    def i(self, key: str, choices: list[int]) -> int:
        v = int(self.rng.choice(choices))
        self.values[key] = v
        return v


Generator = Callable[[Params], tuple[PartBuilder, float]]
SEG_BODY = 32


# -- kitchen ---------------------------------------------------------------------------------------------------
def mug(p: Params):
    r = p.u("radius", 0.036, 0.045)
    h = p.u("height", 0.085, 0.110)
    taper = p.u("taper", 0.0, 0.006)
    wall = p.u("wall", 0.004, 0.006)
    outer, cavity = vessel([(r - taper, 0.0), (r, h)], wall, bottom=0.008)
    hr = p.u("handle_radius", 0.022, 0.030)
    tube = p.u("handle_tube", 0.005, 0.007)
    zc = h * p.u("handle_height", 0.48, 0.56)
    r_at = r - taper * (1 - zc / h)
    b = PartBuilder().part("body", "WrapGrasp").part("handle", "HandleGrasp")
    b.add("body", outer).add("handle", handle_loop((r_at - wall / 2, 0, zc), hr, tube, stretch=1.35))
    b.subtract("body", cavity)
    return b, p.u("mass", 0.28, 0.38)


def cup(p: Params):
    r_top = p.u("top_radius", 0.036, 0.045)
    r_bot = r_top - p.u("taper", 0.006, 0.012)
    h = p.u("height", 0.085, 0.12)
    wall = p.u("wall", 0.003, 0.0045)
    outer, cavity = vessel([(r_bot, 0.0), (r_top, h)], wall, bottom=0.006)
    import manifold3d as m3

    lip = wall * 0.75
    rim = m3.Manifold.revolve(m3.CrossSection.circle(lip, 16).translate((r_top - wall / 2, h)), SEG)
    b = PartBuilder().part("body", "WrapGrasp").part("rim", "Pour")
    b.add("body", outer).subtract("body", cavity).add("rim", rim)
    return b, p.u("mass", 0.15, 0.25)


def bowl(p: Params):
    r = p.u("radius", 0.065, 0.085)
    h = p.u("height", 0.05, 0.075)
    foot = p.u("foot_radius", 0.03, 0.04)
    wall = p.u("wall", 0.004, 0.006)
    zs = np.linspace(0.0, 1.0, 10)
    prof = [(foot + (r - foot) * np.sin(t * np.pi / 2) ** 0.8, h * t) for t in zs]
    outer, cavity = vessel(prof, wall, bottom=0.007)
    import manifold3d as m3

    rim = m3.Manifold.revolve(m3.CrossSection.circle(wall * 0.8, 16).translate((r - wall / 2, h)), SEG)
    b = PartBuilder().part("body", "WrapGrasp").part("rim", "Lift")
    b.add("body", outer).subtract("body", cavity).add("rim", rim)
    return b, p.u("mass", 0.25, 0.45)


def kettle(p: Params):
    r0 = p.u("bottom_radius", 0.080, 0.092)
    r1 = r0 - p.u("taper", 0.010, 0.022)
    h = p.u("height", 0.18, 0.23)
    body = lathe(radial_profile([(r0 - 0.008, 0.0), (r0, 0.008), (r1, h - 0.006), (r1 - 0.006, h)]))
    lid_r = r1 * p.u("lid_fraction", 0.55, 0.7)
    lid = cylinder_between((0, 0, h - 0.004), (0, 0, h + 0.012), lid_r, lid_r * 0.9, SEG)
    lid = lid + cylinder_between((0, 0, h + 0.01), (0, 0, h + 0.028), 0.010, 0.008)
    ang = np.radians(p.u("spout_angle_deg", 35, 50))
    z_s = h * p.u("spout_height", 0.45, 0.6)
    length = p.u("spout_length", 0.07, 0.10)
    d = np.array([-np.cos(ang), 0.0, np.sin(ang)])
    s0 = np.array([-(r0 - 0.02), 0.0, z_s])
    spout = cylinder_between(s0, s0 + d * (length + 0.02), 0.017, 0.008)
    hz = h * 0.55
    handle = handle_loop((r0 - 0.012, 0, hz), p.u("handle_radius", 0.045, 0.06), 0.011, stretch=1.4)
    b = (PartBuilder().part("body", "WrapGrasp").part("handle", "HandleGrasp").part("spout", "Pour")
         .part("lid", "Open"))
    b.add("body", body).add("handle", handle).add("spout", spout).add("lid", lid)
    return b, p.u("mass", 0.85, 1.3)


def teapot(p: Params):
    r = p.u("radius", 0.07, 0.085)
    h = p.u("height", 0.11, 0.14)
    ts = np.linspace(0.0, 1.0, 12)
    prof = [(0.55 * r + 0.45 * r * np.sin(np.pi * t) ** 0.7, h * t) for t in ts]
    prof[0] = (0.6 * r, 0.0)
    prof[-1] = (0.5 * r, h)
    body = lathe(radial_profile(prof))
    lid = lathe(radial_profile([(0.52 * r, h - 0.003), (0.4 * r, h + 0.015), (0.0, h + 0.022)]))
    lid = lid + capsule((0, 0, h + 0.02), (0, 0, h + 0.032), 0.009)
    ang = np.radians(p.u("spout_angle_deg", 35, 50))
    length = p.u("spout_length", 0.08, 0.11)
    s0 = np.array([-(0.8 * r), 0.0, 0.35 * h])
    spout = cylinder_between(s0, s0 + np.array([-np.cos(ang), 0, np.sin(ang)]) * length, 0.016, 0.006)
    handle = handle_loop((0.85 * r, 0, 0.5 * h), p.u("handle_radius", 0.035, 0.045), 0.008, stretch=1.2)
    b = (PartBuilder().part("body", "WrapGrasp").part("handle", "HandleGrasp").part("spout", "Pour")
         .part("lid", "Open"))
    b.add("body", body).add("handle", handle).add("spout", spout).add("lid", lid)
    return b, p.u("mass", 0.5, 0.8)


def pan(p: Params):
    r = p.u("radius", 0.11, 0.14)
    h = p.u("depth", 0.04, 0.06)
    wall = p.u("wall", 0.004, 0.006)
    outer, cavity = vessel([(r - 0.02, 0.0), (r - 0.005, h * 0.5), (r, h)], wall, bottom=0.005)
    length = p.u("handle_length", 0.16, 0.21)
    tilt = np.radians(p.u("handle_tilt_deg", 8, 15))
    a0 = np.array([r - 0.012, 0.0, h * 0.75])
    a1 = a0 + np.array([np.cos(tilt), 0.0, np.sin(tilt)]) * length
    handle = capsule(a0, a1, 0.011) + capsule(a0, a0 + (a1 - a0) * 0.25, 0.014)
    b = PartBuilder().part("body", "Support").part("handle", "HandleGrasp")
    b.add("body", outer).subtract("body", cavity).add("handle", handle)
    return b, p.u("mass", 0.8, 1.3)


def bottle(p: Params):
    r = p.u("radius", 0.03, 0.04)
    h = p.u("height", 0.19, 0.26)
    neck_r = p.u("neck_radius", 0.012, 0.016)
    shoulder = h * p.u("shoulder", 0.6, 0.72)
    neck_z = h * 0.85
    body = lathe(radial_profile([(r - 0.003, 0.0), (r, 0.004), (r, shoulder), (neck_r, neck_z),
                                 (neck_r, h)]))
    cap = cylinder_between((0, 0, h - 0.012), (0, 0, h + p.u("cap_height", 0.012, 0.02)), neck_r + 0.002,
                           seg=SEG)
    b = PartBuilder().part("body", "WrapGrasp").part("cap", "Twist")
    b.add("body", body).add("cap", cap)
    return b, p.u("mass", 0.25, 0.45)


def spray_bottle(p: Params):
    r = p.u("radius", 0.03, 0.038)
    h = p.u("height", 0.16, 0.2)
    neck_r = 0.014
    body = lathe(radial_profile([(r - 0.003, 0.0), (r, 0.004), (r, h * 0.8), (neck_r, h * 0.9),
                                 (neck_r, h)]))
    head_l = p.u("head_length", 0.05, 0.065)
    head = rounded_box((head_l, 0.03, 0.045), 0.008, center=(-head_l / 2 + 0.015, 0, h + 0.02))
    nozzle_x = -head_l + 0.015
    nozzle = cylinder_between((nozzle_x + 0.004, 0, h + 0.03), (nozzle_x - 0.014, 0, h + 0.03), 0.007, 0.006)
    trig = capsule((nozzle_x + 0.006, 0, h + 0.0), (nozzle_x - 0.002, 0, h - 0.03), 0.005)
    trig = trig + box((0.012, 0.008, 0.012), center=(nozzle_x + 0.01, 0, h + 0.003))
    b = (PartBuilder().part("body", "WrapGrasp").part("trigger", "Press").part("nozzle", "Twist"))
    b.add("body", body).add("body", head).add("trigger", trig).add("nozzle", nozzle)
    return b, p.u("mass", 0.08, 0.15)


def knife(p: Params):
    blade_l = p.u("blade_length", 0.12, 0.20)
    blade_w = p.u("blade_width", 0.022, 0.04)
    t = 0.002
    hl = p.u("handle_length", 0.10, 0.12)
    hw, hh = 0.022, 0.016
    # blade in the xy-plane from x = 0 (bolster) to the tip at x = blade_l; edge along y = 0
    poly = [(-0.005, 0.0), (blade_l * 0.7, 0.0), (blade_l, blade_w * 0.05), (blade_l * 0.75, blade_w * 0.75),
            (blade_l * 0.4, blade_w), (-0.005, blade_w)]
    poly = [(x, y - blade_w / 2) for x, y in poly]
    blade = plate(poly, t, z0=hh / 2 - t / 2)
    handle = rounded_box((hl, hw, hh), 0.006, center=(-hl / 2, 0, hh / 2))
    b = PartBuilder().part("blade", "Cut").part("handle", "HandleGrasp")
    b.add("blade", blade).add("handle", handle)
    return b, p.u("mass", 0.07, 0.16)


def spatula(p: Params):
    hl = p.u("handle_length", 0.16, 0.2)
    head_l = p.u("head_length", 0.08, 0.1)
    head_w = p.u("head_width", 0.06, 0.08)
    handle = capsule((-hl, 0, 0.012), (0, 0, 0.012), 0.011)
    neck = capsule((-0.005, 0, 0.012), (0.04, 0, 0.003), 0.006)
    head = plate([(x + 0.03 + head_l / 2, y) for x, y in rounded_rect(head_l, head_w, 0.01)], 0.003, z0=0.0)
    b = PartBuilder().part("handle", "HandleGrasp").part("head", "Lift")
    b.add("handle", handle).add("handle", neck).add("head", head)
    return b, p.u("mass", 0.05, 0.09)


# -- tools -----------------------------------------------------------------------------------------------------
def hammer(p: Params):
    hl = p.u("handle_length", 0.26, 0.32)
    head_l = p.u("head_length", 0.10, 0.13)
    head_s = p.u("head_size", 0.022, 0.028)
    handle = rounded_box((hl, 0.03, 0.024), 0.009, center=(hl / 2, 0, 0))
    head = box((head_s * 1.2, head_l * 0.7, head_s), center=(hl - head_s * 0.4, head_l * 0.1, 0))
    face = cylinder_between((hl - head_s * 0.4, -head_l * 0.25, 0), (hl - head_s * 0.4, -head_l * 0.5, 0),
                            head_s * 0.62, seg=SEG)
    claw = box((head_s * 1.1, head_l * 0.3, head_s * 0.7), center=(hl - head_s * 0.4, head_l * 0.55, 0))
    b = PartBuilder().part("head", "Hammer").part("claw", "Pry").part("handle", "HandleGrasp")
    b.add("handle", handle).add("head", head).add("head", face).add("claw", claw)
    return b, p.u("mass", 0.45, 0.7)


def screwdriver(p: Params):
    hl = p.u("handle_length", 0.09, 0.12)
    hr = p.u("handle_radius", 0.013, 0.018)
    sl = p.u("shaft_length", 0.08, 0.15)
    handle = cylinder_between((0, 0, 0), (hl, 0, 0), hr * 0.9, hr, seg=8)
    handle = handle + cylinder_between((hl - 0.002, 0, 0), (hl + 0.012, 0, 0), hr * 0.6, hr * 0.45)
    shaft = cylinder_between((hl + 0.005, 0, 0), (hl + sl, 0, 0), 0.0035, seg=16)
    tip = box((0.012, 0.006, 0.0015), center=(hl + sl + 0.004, 0, 0))
    b = PartBuilder().part("handle", "Twist").part("shaft", "Pry")
    b.add("handle", handle).add("shaft", shaft).add("shaft", tip)
    return b, p.u("mass", 0.06, 0.13)


def marker(p: Params):
    length = p.u("length", 0.12, 0.145)
    r = p.u("radius", 0.0065, 0.009)
    cap_l = p.u("cap_length", 0.04, 0.055)
    barrel = cylinder_between((0, 0, 0), (length - cap_l + 0.005, 0, 0), r, seg=SEG_BODY)
    barrel = barrel + cylinder_between((-0.004, 0, 0), (0.001, 0, 0), r * 0.8, r, seg=SEG_BODY)
    cap = cylinder_between((length - cap_l, 0, 0), (length, 0, 0), r * 1.12, r * 1.05, seg=SEG_BODY)
    clip = box((cap_l * 0.7, 0.003, 0.002), center=(length - cap_l * 0.45, 0, r * 1.12 + 0.0005))
    b = PartBuilder().part("barrel", "HandleGrasp").part("cap", "Pull")
    b.add("barrel", barrel).add("cap", cap).add("cap", clip)
    return b, p.u("mass", 0.012, 0.02)



def drill(p: Params):
    bl = p.u("body_length", 0.15, 0.19)
    br = p.u("body_radius", 0.028, 0.034)
    hz = p.u("handle_length", 0.09, 0.11)
    batt_h = 0.05
    top = batt_h + hz + br
    body = capsule((-bl / 2 + br, 0, top), (bl / 2 - br * 0.5, 0, top), br)
    chuck = cylinder_between((bl / 2 - 0.01, 0, top), (bl / 2 + 0.04, 0, top), 0.02, 0.014, seg=SEG_BODY)
    bit = cylinder_between((bl / 2 + 0.035, 0, top), (bl / 2 + 0.08, 0, top), 0.003, seg=12)
    lean = np.radians(p.u("handle_lean_deg", 8, 16))
    h0 = np.array([-0.01, 0.0, batt_h - 0.005])
    h1 = h0 + np.array([np.sin(lean), 0, np.cos(lean)]) * (hz + 0.015)
    handle = capsule(h0, h1, 0.019)
    battery = rounded_box((0.11, 0.075, batt_h), 0.008, center=(-0.005, 0, batt_h / 2))
    tz = top - br - 0.012
    trigger = rounded_box((0.018, 0.014, 0.024), 0.004, center=(h1[0] + 0.018 - 0.012 * np.sin(lean) * 0, 0, tz))
    b = (PartBuilder().part("body", "WrapGrasp").part("handle", "HandleGrasp").part("trigger", "Press")
         .part("chuck", "Twist").part("battery", "Support"))
    b.add("body", body).add("handle", handle).add("trigger", trigger).add("chuck", chuck).add("chuck", bit)
    b.add("battery", battery)
    return b, p.u("mass", 1.1, 1.6)


def box_object(p: Params):
    sx = p.u("length", 0.10, 0.25)
    sy = p.u("width", 0.08, 0.18)
    sz = p.u("height", 0.05, 0.14)
    lid_h = min(0.025, sz * 0.3)
    body = box((sx, sy, sz - lid_h * 0.5), center=(0, 0, (sz - lid_h * 0.5) / 2))
    lid = box((sx + 0.004, sy + 0.004, lid_h), center=(0, 0, sz - lid_h / 2))
    b = PartBuilder().part("body", "WrapGrasp").part("lid", "Open")
    b.add("body", body).add("lid", lid)
    return b, p.u("mass", 0.1, 0.4)



#: category -> (generator, one-line description)
CATEGORIES: dict[str, tuple[Generator, str]] = {
    "mug": (mug, "ceramic mug: body + loop handle"),
    "cup": (cup, "tapered drinking cup: body + rim"),
    "bowl": (bowl, "round bowl: body + rim"),
    "kettle": (kettle, "kettle: body + handle + spout + lid"),
    "teapot": (teapot, "teapot: body + handle + spout + lid"),
    "pan": (pan, "frying pan: body + long handle"),
    "bottle": (bottle, "bottle with screw cap: body + cap"),
    "spray_bottle": (spray_bottle, "spray bottle: body + trigger + nozzle"),
    "knife": (knife, "kitchen knife: blade + handle"),
    "spatula": (spatula, "spatula: handle + head"),
    "hammer": (hammer, "claw hammer: head + claw + handle"),
    "screwdriver": (screwdriver, "flat screwdriver: handle + shaft"),
    "marker": (marker, "marker pen: barrel + cap"),
    "drill": (drill, "cordless drill: body + handle + trigger + chuck + battery"),
    "box": (box_object, "box with lid: body + lid"),
}
