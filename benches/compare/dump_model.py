"""Dump the Pinocchio model of a URDF (free-flyer root) as plain numbers for pinocchio_bench.cpp,
which rebuilds it with ModelTpl::addJoint / appendBodyToJoint, so that the benchmark links none
of the `pin` wheel's shared libraries (its URDF parser included).

    python dump_model.py ROBOT.urdf OUT.txt

The armature comes from our `<dynamics armature="...">` URDF extension (Pinocchio's parser ignores
it), per joint name, as in tests/pinocchio/crosscheck.py.  Format (whitespace-separated):

    pinocchio-model 1
    nq nv njoints            (njoints without the universe)
    per joint: name type parent axis_x axis_y axis_z  R (9, row-major) p (3)  mass  lever (3)  I_com (9)
    armature (nv values)

type is one of FreeFlyer RX RY RZ RevoluteUnaligned PX PY PZ PrismaticUnaligned.
"""
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

TYPES = {
    "JointModelFreeFlyer": "FreeFlyer",
    "JointModelRX": "RX",
    "JointModelRY": "RY",
    "JointModelRZ": "RZ",
    "JointModelRevoluteUnaligned": "RevoluteUnaligned",
    "JointModelPX": "PX",
    "JointModelPY": "PY",
    "JointModelPZ": "PZ",
    "JointModelPrismaticUnaligned": "PrismaticUnaligned",
}


def main() -> int:
    urdf, out = sys.argv[1], sys.argv[2]
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    armature_by_name = {}
    for j in ET.parse(urdf).getroot().iter("joint"):
        d = j.find("dynamics")
        if d is not None and d.get("armature") is not None:
            armature_by_name[j.get("name")] = float(d.get("armature"))
    armature = np.zeros(model.nv)
    lines = ["pinocchio-model 1", f"{model.nq} {model.nv} {model.njoints - 1}"]
    fmt = lambda xs: " ".join(repr(float(x)) for x in np.asarray(xs).ravel())
    for i in range(1, model.njoints):
        jm = model.joints[i]
        kind = TYPES.get(jm.shortname())
        if kind is None:
            print(f"dump_model: joint {model.names[i]}: unsupported type {jm.shortname()}", file=sys.stderr)
            return 1
        axis = np.zeros(3)
        if kind.endswith("Unaligned"):
            axis = np.asarray(jm.extract().axis).ravel()
        if model.names[i] in armature_by_name and jm.nv == 1:
            armature[jm.idx_v] = armature_by_name[model.names[i]]
        M = model.jointPlacements[i]
        Y = model.inertias[i]
        lines.append(
            f"{model.names[i]} {kind} {model.parents[i]} {fmt(axis)}  {fmt(M.rotation)} {fmt(M.translation)}"
            f"  {float(Y.mass)!r} {fmt(Y.lever)} {fmt(Y.inertia)}"
        )
    lines.append(fmt(armature))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
