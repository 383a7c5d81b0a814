"""PrepareBone's side from a Reference bone (optional port Reference, ReferenceSide,
SideRatioThreshold), on the real OpenSim bones of Data/bones/opensim (metres;
r_* and arm_r_* are right bones, l_* the r_ ones mirrored, arm_r_* come from another model):
- a right bone (arm_r_) against a right reference (r_) is right, its copy mirrored here
  (vtkTransformFilter, x -> -x) is left, with the two RMS distances about exchanged; checked
  for the radius and the ulna;
- the reference's side from its own field data Side (a PrepareBone output with Side given);
  a raw reference without Side is refused unless ReferenceSide is given;
- a given Side overrides the reference (SideMethod "given"; SideFromReference still reported);
- two mirror-symmetric shapes (cylinders of different size) give "unknown", "undetermined";
- deformed real radii of the demo cohort (both sides, mirrored and not, three source models)
  get their own side against the right reference.
"""

import json
import os

from vtkmodules.vtkFiltersCore import vtkCleanPolyData, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkCylinderSource

import ligament_modeling as lm
from ligament_modeling.realbones import mirror_x as mirrored  # PrepareBone re-orients it outward
from ligament_testing import BONE_DATA, check, producer, run_main, setup

THRESHOLD = 1.2  # the default SideRatioThreshold


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    return a.GetValue(0)


def opensim(simple, name):
    return simple.OpenDataFile(os.path.join(BONE_DATA, "opensim", name))


def cylinder(radius, height):
    src = vtkCylinderSource()
    src.SetRadius(radius)
    src.SetHeight(height)
    src.SetResolution(64)
    tri = vtkTriangleFilter()
    tri.SetInputConnection(src.GetOutputPort())
    clean = vtkCleanPolyData()
    clean.SetInputConnection(tri.GetOutputPort())
    clean.Update()
    return clean.GetOutput()


def side_of(simple, what, bone, reference, **props):
    out = lm.fetch(simple.PrepareBone(Input=bone, Reference=reference, **props),
                   "PrepareBone %s" % what)
    print("%s: Side %s, %s" % (what, field(out, "Side"), field(out, "SideMethod")))
    return out


def main():
    simple = setup()
    for bone, btype in (("radius", 0), ("ulna", 1)):
        ref = opensim(simple, "r_%s.vtp" % bone)       # right, metres: converted
        raw = opensim(simple, "arm_r_%s.vtp" % bone)   # another right bone
        right = side_of(simple, "arm_r_%s vs r_%s" % (bone, bone), raw, ref, BoneType=btype,
                        ReferenceSide=2)
        check(field(right, "Side") == "right", "%s: %s" % (bone, field(right, "SideMethod")))
        check(field(right, "SideMethod").startswith("reference (RMS mirrored"), "SideMethod")
        check(field(right, "ReferenceSide") == "right", "ReferenceSide")
        check(field(right, "SideFromReference") == "right", "SideFromReference")
        direct, mirror = field(right, "SideRMSDirect"), field(right, "SideRMSMirrored")
        check(abs(field(right, "SideRatio") - mirror / direct) < 1e-9, "SideRatio")
        check(mirror > THRESHOLD * direct, "%s: RMS %.3f vs %.3f" % (bone, mirror, direct))
        check(field(right, "SideRatioThreshold") == THRESHOLD, "SideRatioThreshold")

        # The same bone mirrored: the answer flips and the two fits exchange.
        flipped = side_of(simple, "arm_r_%s mirrored vs r_%s" % (bone, bone),
                          producer(mirrored(lm.fetch(raw))), ref, BoneType=btype,
                          ReferenceSide=2)
        check(field(flipped, "Side") == "left", "%s mirrored: %s" % (
            bone, field(flipped, "SideMethod")))
        for a, b in ((field(flipped, "SideRMSDirect"), mirror),
                     (field(flipped, "SideRMSMirrored"), direct)):
            check(abs(a - b) < 0.15 * b, "%s mirrored: RMS %.3f, unmirrored fit %.3f" % (bone, a, b))

        # The reference's side from its own field data (a prepared, labelled bone).
        labelled = simple.PrepareBone(Input=ref, BoneType=btype, Side=2)
        left = side_of(simple, "l_%s vs prepared r_%s" % (bone, bone),
                       opensim(simple, "l_%s.vtp" % bone), labelled, BoneType=btype)
        check(field(left, "Side") == "left", "l_%s: %s" % (bone, field(left, "SideMethod")))
        check(field(left, "ReferenceSide") == "right", "ReferenceSide from the field data")

        # A given side overrides the reference, which is still reported.
        given = side_of(simple, "arm_r_%s given left" % bone, raw, ref, BoneType=btype,
                        ReferenceSide=2, Side=1)
        check(field(given, "Side") == "left" and field(given, "SideMethod") == "given", "given")
        check(field(given, "SideFromReference") == "right", "SideFromReference with Side given")

    # A raw reference has no Side field: ReferenceSide must be given.
    try:
        lm.fetch(simple.PrepareBone(Input=opensim(simple, "arm_r_radius.vtp"),
                                    Reference=opensim(simple, "r_radius.vtp")))
        raise AssertionError("a reference without a known side was accepted")
    except lm.LigamentError as e:
        check("no field data Side" in str(e) and "set ReferenceSide" in str(e), str(e))
        print("reference without a side refused: %s" % e)

    # Mirror-symmetric shapes: undetermined.
    sym = side_of(simple, "cylinder vs cylinder", producer(cylinder(12.0, 240.0)),
                  producer(cylinder(14.0, 220.0)), BoneType=2, ReferenceSide=1)
    check(field(sym, "Side") == "unknown", "cylinder: Side %s" % field(sym, "Side"))
    check(field(sym, "SideMethod").startswith("undetermined ("), field(sym, "SideMethod"))
    check(field(sym, "SideRatio") < THRESHOLD, "cylinder ratio %g" % field(sym, "SideRatio"))
    check(field(sym, "SideFromReference") == "undetermined", "SideFromReference")

    # The demo cohort: deformed real radii of both sides (three source models, half of them
    # mirrored) against the right OpenSim reference. Bowing, torsion and bumps can make a bone
    # and its mirror image fit about equally: never the wrong side, and most decided.
    cohort = lm.project_root() + "/Data/demo/cohort"
    manifest = json.load(open(os.path.join(cohort, "cohort.json")))
    ref = opensim(simple, "r_radius.vtp")
    decided = 0
    for s in manifest["subjects"]:
        d = side_of(simple, "cohort %s %s radius vs r_radius" % (s["subject"], s["side_name"]),
                    simple.OpenDataFile(os.path.join(cohort, s["files"]["radius"])), ref,
                    BoneType=0, ReferenceSide=2, Side=0)
        got = field(d, "Side")
        check(got in (s["side_name"], "unknown"), "%s %s radius taken as %s: %s"
              % (s["subject"], s["side_name"], got, field(d, "SideMethod")))
        decided += got == s["side_name"]
    n = len(manifest["subjects"])
    print("cohort radii: %d of %d sides decided (the rest undetermined, none wrong)" % (decided, n))
    check(decided >= 0.75 * n, "only %d of %d cohort radii decided" % (decided, n))

if __name__ == "__main__":
    run_main(main)
