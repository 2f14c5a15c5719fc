#!/usr/bin/env python3
"""Derive robots/humanoid.urdf from the released MIT Humanoid, robots/mit_humanoid/humanoid_full_sf.urdf.

Usage:
    python3 robots/make_humanoid.py > robots/humanoid.urdf   # write the derived file
    python3 robots/make_humanoid.py --check                  # exit 1 if robots/humanoid.urdf is stale

Python 3 standard library only; the output is deterministic (byte for byte).

What is kept from the released file, value for value: every link's mass, CoM origin and full inertia
tensor; every joint's name, type, parent, child, origin, axis and limits; every <collision> element.
Numbers are re-written in Python's shortest round-trip form (repr), so each parses to the same double.

What is dropped: <visual> elements (they name meshes that are not shipped), comments, and the joints'
`rotor_inertia` attribute (the released training code does not read it; it sets armature in Python).

What this project adds:
  * <dynamics damping="0" friction="0" armature="..."/> on every revolute joint, armature = rotor inertia
    x gear ratio^2 per joint group, as the released Python environment config sets it (table ARMATURE);
  * the massless contact-marker links right_toe, right_heel, left_toe, left_heel, on fixed joints from
    *_foot (table MARKERS): the two ends of the foot cylinder's bottom line.
"""

import os
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.join(HERE, "mit_humanoid", "humanoid_full_sf.urdf")
LICENSE = os.path.join(HERE, "mit_humanoid", "LICENSE")
TARGET = os.path.join(HERE, "humanoid.urdf")

# Armature per joint group: (rotor inertia [kg m^2], gear ratio, armature = rotor * gear^2 [kg m^2]).
# The armature is written as the decimal given here; the script asserts it equals rotor * gear^2.
ARMATURE = {
    "hip_yaw":        (1.6841e-4, 6,  0.00606276),
    "hip_abad":       (1.6841e-4, 6,  0.00606276),
    "hip_pitch":      (5.548e-4,  6,  0.0199728),
    "knee":           (5.548e-4,  12, 0.0798912),
    "ankle":          (1.6841e-4, 12, 0.02425104),
    "shoulder_pitch": (1.6841e-4, 6,  0.00606276),
    "shoulder_abad":  (1.6841e-4, 6,  0.00606276),
    "shoulder_yaw":   (1.6841e-4, 6,  0.00606276),
    "elbow":          (1.6841e-4, 9,  0.01364121),
}

# Contact markers (ours): massless links on fixed joints, origin in the foot frame. The foot's collision
# cylinder (r 0.01, length 0.15, axis along x, centred at (0.03, 0, -0.03)) has its bottom line at
# z = -0.04 from x = -0.045 (heel) to x = 0.105 (toe).
MARKERS = [("toe", (0.105, 0.0, -0.04)), ("heel", (-0.045, 0.0, -0.04))]

SIDES = ("right", "left")


def fmt(text_or_value):
    """Shortest round-trip form of a double ('-0' becomes '0', integral values lose their '.0')."""
    v = float(text_or_value)
    if v == 0.0:
        return "0"
    s = repr(v)
    if s.endswith(".0"):
        s = s[:-2]
    return s


def vec(text, n=3):
    parts = text.split()
    assert len(parts) == n, text
    return " ".join(fmt(p) for p in parts)


def origin_xml(node, indent):
    """<origin> of an element; URDF's defaults (zero) where absent."""
    o = node.find("origin")
    xyz = o.get("xyz", "0 0 0") if o is not None else "0 0 0"
    rpy = o.get("rpy", "0 0 0") if o is not None else "0 0 0"
    return '%s<origin xyz="%s" rpy="%s"/>' % (indent, vec(xyz), vec(rpy))


def geometry_xml(geom):
    (shape,) = list(geom)
    if shape.tag == "box":
        return '<box size="%s"/>' % vec(shape.get("size"))
    if shape.tag == "cylinder":
        return '<cylinder radius="%s" length="%s"/>' % (fmt(shape.get("radius")), fmt(shape.get("length")))
    if shape.tag == "sphere":
        return '<sphere radius="%s"/>' % fmt(shape.get("radius"))
    raise ValueError("unexpected collision geometry <%s>" % shape.tag)


def emit_link(out, link):
    name = link.get("name")
    inertial = link.find("inertial")
    collisions = link.findall("collision")
    if inertial is None and not collisions:
        out.append('  <link name="%s"/>' % name)
        return
    out.append('  <link name="%s">' % name)
    if inertial is not None:
        t = inertial.find("inertia")
        out.append("    <inertial>")
        out.append(origin_xml(inertial, "      "))
        out.append('      <mass value="%s"/>' % fmt(inertial.find("mass").get("value")))
        out.append(
            '      <inertia %s/>'
            % " ".join('%s="%s"' % (k, fmt(t.get(k))) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
        )
        out.append("    </inertial>")
    for c in collisions:
        out.append("    <collision>")
        out.append(origin_xml(c, "      "))
        out.append("      <geometry>")
        out.append("        %s" % geometry_xml(c.find("geometry")))
        out.append("      </geometry>")
        out.append("    </collision>")
    out.append("  </link>")


def joint_group(name):
    """'a03_right_hip_pitch' -> 'hip_pitch'."""
    number, side, group = name.split("_", 2)
    assert number[0] == "a" and number[1:].isdigit() and side in SIDES, name
    return group


def emit_joint(out, joint):
    name, kind = joint.get("name"), joint.get("type")
    out.append('  <joint name="%s" type="%s">' % (name, kind))
    out.append('    <parent link="%s"/>' % joint.find("parent").get("link"))
    out.append('    <child link="%s"/>' % joint.find("child").get("link"))
    out.append(origin_xml(joint, "    "))
    if kind == "fixed":
        out.append("  </joint>")
        return
    assert kind == "revolute", (name, kind)
    out.append('    <axis xyz="%s"/>' % vec(joint.find("axis").get("xyz")))
    lim = joint.find("limit")
    out.append(
        '    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
        % tuple(fmt(lim.get(k)) for k in ("lower", "upper", "effort", "velocity"))
    )
    dyn = joint.find("dynamics")
    damping = fmt(dyn.get("damping", "0")) if dyn is not None else "0"
    friction = fmt(dyn.get("friction", "0")) if dyn is not None else "0"
    rotor, gear, armature = ARMATURE[joint_group(name)]
    assert abs(rotor * gear * gear - armature) < 1e-15, (name, rotor, gear, armature)
    out.append('    <dynamics damping="%s" friction="%s" armature="%s"/>' % (damping, friction, fmt(armature)))
    out.append("  </joint>")


def emit_markers(out, side):
    foot = "%s_foot" % side
    for what, xyz in MARKERS:
        out.append('  <joint name="%s_%s_joint" type="fixed">' % (side, what))
        out.append('    <parent link="%s"/>' % foot)
        out.append('    <child link="%s_%s"/>' % (side, what))
        out.append('    <origin xyz="%s" rpy="0 0 0"/>' % " ".join(fmt(x) for x in xyz))
        out.append("  </joint>")
        out.append('  <link name="%s_%s"/>' % (side, what))


def derive():
    with open(LICENSE, encoding="utf-8") as f:
        licence = f.read().strip("\n")
    assert "--" not in licence
    robot = ET.parse(SOURCE).getroot()
    assert robot.tag == "robot"
    out = [
        '<?xml version="1.0"?>',
        "<!--",
        "  humanoid.urdf - GENERATED by robots/make_humanoid.py; do not edit by hand",
        "  (regenerate: python3 robots/make_humanoid.py > robots/humanoid.urdf).",
        "",
        "  The MIT Humanoid of the RA-L 2025 paper, derived from robots/mit_humanoid/humanoid_full_sf.urdf",
        "  of the paper's code release: masses, CoMs, full inertia tensors, joint origins, axes, limits and",
        "  collision geometry as released; visuals and the unused rotor_inertia attribute dropped. Added by",
        "  this project: <dynamics armature=\"...\"/> (rotor inertia * gear^2, as the released Python code",
        "  sets it; our loader reads it, standard URDF parsers ignore it) and the massless contact markers",
        "  right_toe, right_heel, left_toe, left_heel. See robots/README.md. Units SI.",
        "",
        "  The released URDF's licence, which covers this derived file:",
        "",
    ]
    out += [("  " + line).rstrip() for line in licence.split("\n")]
    out += ["-->", '<robot name="%s">' % robot.get("name")]
    seen_feet = set()
    for el in robot:
        if el.tag == "link":
            emit_link(out, el)
            for side in SIDES:
                if el.get("name") == "%s_foot" % side:
                    emit_markers(out, side)
                    seen_feet.add(side)
        elif el.tag == "joint":
            emit_joint(out, el)
        elif el.tag is ET.Comment:
            pass
        else:
            raise ValueError("unexpected element <%s>" % el.tag)
    assert seen_feet == set(SIDES), seen_feet
    out.append("</robot>")
    return "\n".join(out) + "\n"


def main(argv):
    text = derive()
    if argv == ["--check"]:
        with open(TARGET, encoding="utf-8") as f:
            if f.read() != text:
                sys.stderr.write("robots/humanoid.urdf is stale: run "
                                 "'python3 robots/make_humanoid.py > robots/humanoid.urdf'\n")
                return 1
        return 0
    if argv:
        sys.stderr.write(__doc__)
        return 2
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
