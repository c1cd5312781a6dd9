"""Bad hand descriptions give errors that name the file and the element / field, and list valid names."""

from __future__ import annotations

import textwrap

import pytest
import yaml

from omnidex_core.errors import OmniDexError
from omnidex_core.hands import AnnotationError, HandDescriptionError, load_hand
from omnidex_core.hands.urdf import parse_urdf

URDF = textwrap.dedent("""\
    <?xml version="1.0"?>
    <robot name="tiny">
      <link name="base">
        <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
        <collision><geometry><box size="0.04 0.04 0.01"/></geometry></collision>
      </link>
      <link name="f1">
        <inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
        <collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision>
      </link>
      <link name="f2">
        <inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
        <collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision>
      </link>
      <joint name="j1" type="revolute">
        <origin xyz="0.015 0 0.005"/><parent link="base"/><child link="f1"/><axis xyz="0 1 0"/>
        <limit lower="-0.5" upper="1.5" effort="1" velocity="1"/>
      </joint>
      <joint name="j2" type="revolute">
        <origin xyz="-0.015 0 0.005"/><parent link="base"/><child link="f2"/><axis xyz="0 1 0"/>
        <limit lower="-1.5" upper="0.5" effort="1" velocity="1"/>
      </joint>
    </robot>
    """)


def annotation(**over):
    data = {
        "name": "tiny", "urdf": "tiny.urdf", "base_link": "base", "actuated_joints": ["j1", "j2"],
        "fingers": {"a": {"links": ["f1"], "tip_point": [0, 0, 0.04]},
                    "b": {"links": ["f2"], "tip_point": [0, 0, 0.04]}},
        "palm": {"link": "base", "center": [0, 0, 0.005], "normal": [0, 0, 1], "approach": [1, 0, 0]},
        "contact_regions": [{"link": "f1", "kind": "pad", "patch": {"center": [-0.005, 0, 0.02], "normal": [-1, 0, 0],
                                                                     "u": [0, 0, 1], "half_extents": [0.01, 0.003]}}],
        "poses": {"open": {}, "pad_pregrasp": {"j1": 0.3}, "side_pregrasp": [0.1, -0.1], "power_pregrasp": {}},
    }
    data.update(over)
    return data


@pytest.fixture
def tiny(tmp_path):
    def make(urdf=URDF, **over):
        (tmp_path / "tiny.urdf").write_text(urdf)
        path = tmp_path / "tiny.yaml"
        path.write_text(yaml.safe_dump(annotation(**over)))
        return path

    return make


def test_valid_tiny_hand_loads(tiny):
    hand = load_hand(tiny())
    assert hand.joint_names == ("j1", "j2") and hand.fingers == ("a", "b")


def test_malformed_xml_names_file_and_line(tiny, tmp_path):
    bad = URDF.replace("</link>\n  <link name=\"f1\">", "\n  <link name=\"f1\">", 1)
    with pytest.raises(HandDescriptionError) as e:
        load_hand(tiny(urdf=bad))
    msg = str(e.value)
    assert "tiny.urdf:" in msg and "malformed XML" in msg
    assert isinstance(e.value, OmniDexError)


def test_joint_with_missing_child_link_names_element_and_valid_links(tiny):
    bad = URDF.replace('<child link="f2"/>', '<child link="f9"/>')
    with pytest.raises(HandDescriptionError) as e:
        load_hand(tiny(urdf=bad))
    msg = str(e.value)
    line = bad.splitlines().index(next(ln for ln in bad.splitlines() if 'link="f9"' in ln)) + 1
    assert f"tiny.urdf:{line}" in msg and "<joint name='j2'> <child link='f9'>" in msg
    assert "does not exist; links: base, f1, f2" in msg


def test_revolute_without_limit_names_joint(tiny):
    bad = URDF.replace('<limit lower="-1.5" upper="0.5" effort="1" velocity="1"/>', "")
    with pytest.raises(HandDescriptionError, match=r"tiny\.urdf:\d+: <joint name='j2'>: a revolute joint needs <limit"):
        load_hand(tiny(urdf=bad))


def test_bad_number_names_attribute(tiny):
    bad = URDF.replace('<box size="0.04 0.04 0.01"/>', '<box size="0.04 big 0.01"/>')
    with pytest.raises(HandDescriptionError, match=r"tiny\.urdf:5: <box>: attribute size='0.04 big 0.01'"):
        parse_urdf(tiny(urdf=bad).parent / "tiny.urdf")


def test_unknown_link_in_finger_names_field_and_valid_links(tiny):
    path = tiny(fingers={"a": {"links": ["f1", "nope"], "tip_point": [0, 0, 0.04]}})
    with pytest.raises(AnnotationError) as e:
        load_hand(path)
    msg = str(e.value)
    assert str(path) in msg and "fingers.a.links[1]" in msg and "'nope'" in msg and "links: base, f1, f2" in msg


def test_unknown_joint_names_field_and_valid_joints(tiny):
    path = tiny(actuated_joints=["j1", "j3"], poses={"open": {}, "pad_pregrasp": {}, "side_pregrasp": {},
                                                     "power_pregrasp": {}})
    with pytest.raises(AnnotationError) as e:
        load_hand(path)
    msg = str(e.value)
    assert str(path) in msg and "actuated_joints[1]" in msg and "'j3'" in msg and "movable joints: j1, j2" in msg


def test_unknown_region_link(tiny):
    regions = [{"link": "thumb", "kind": "tip", "points": [[0, 0, 0]], "normals": [[0, 0, 1]]}]
    with pytest.raises(AnnotationError, match=r"contact_regions\[0\]\.link: link 'thumb' is not in tiny\.urdf"):
        load_hand(tiny(contact_regions=regions))


def test_wrong_field_types_name_file_and_field(tiny):
    path = tiny(fingers={"a": {"links": ["f1"], "tip_point": "up"}})
    with pytest.raises(AnnotationError) as e:
        load_hand(path)
    msg = str(e.value)
    assert str(path) in msg and "fingers.a.tip_point" in msg
    with pytest.raises(AnnotationError, match=r"tiny\.yaml: unknown field 'colour'"):
        load_hand(tiny(colour="red"))
    with pytest.raises(AnnotationError, match=r"contact_regions\.0\.kind"):
        load_hand(tiny(contact_regions=[{"link": "f1", "kind": "knuckle", "points": [[0, 0, 0]],
                                         "normals": [[1, 0, 0]]}]))


def test_missing_required_pose_and_pose_outside_limits(tiny):
    with pytest.raises(AnnotationError, match="missing required pose.*power_pregrasp"):
        load_hand(tiny(poses={"open": {}, "pad_pregrasp": {}, "side_pregrasp": {}}))
    with pytest.raises(AnnotationError, match=r"poses\.open\.j1: 2\.0 is outside the joint limits \[-0\.5, 1\.5\]"):
        load_hand(tiny(poses={"open": {"j1": 2.0}, "pad_pregrasp": {}, "side_pregrasp": {}, "power_pregrasp": {}}))


def test_uncovered_movable_joint(tiny):
    path = tiny(actuated_joints=["j1"], poses={"open": {}, "pad_pregrasp": {}, "side_pregrasp": {},
                                                "power_pregrasp": {}})
    with pytest.raises(AnnotationError, match="j2 of tiny.urdf are neither actuated nor coupled"):
        load_hand(path)


def test_missing_urdf_file_and_bad_yaml(tiny, tmp_path):
    with pytest.raises(AnnotationError, match=r"urdf: file 'gone\.urdf' not found"):
        load_hand(_with(tiny(), urdf="gone.urdf"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(AnnotationError, match=r"bad\.yaml: not valid YAML \(line \d+"):
        load_hand(bad)


def _with(path, **over):
    data = yaml.safe_load(path.read_text())
    data.update(over)
    path.write_text(yaml.safe_dump(data))
    return path
