"""PlaceLandmarksByPercentage (pvpython).

- demo01 (Data/demo, SYNTHETIC): every IOM landmark of Data/iom_definition.json, placed by the
  filter through ligament_modeling.placement.place_iom_landmarks, lies within 0.5 mm of the
  analytic crest point (demo_bones.crest_landmark) and at its asked percentage (within 0.05 %:
  the landmark is the crest point of the cross-section at that height, on the surface).
  Tolerance: the mesh's crest column is a polyline of 2 mm edges, the analytic crest a curve,
  and the landmark lies on the mesh's cross-section, resampled every 0.25 mm; where the crest
  is low (the distal shaft) the sharpest point of the section is less well defined (measured:
  0.14 mm worst on demo01, 0.22 mm over the cohort).
  BoneVertexId is the bone vertex nearest to the landmark (VertexDistance the distance).
- the landmarks face the other bone: (landmark - section centroid) . (other section centroid -
  section centroid) > 0, with the centroids computed here from the meshes;
- distal ends detected for radius and ulna of 5 cohort subjects (demo_bones.make_cohort) and
  of the real full bones in $LIGAMENT_BONE_DATA (Data/bones) (expected answers below, checked by
  anatomical cues);
- errors: empty bone, mismatched Labels/Percentages, percentages outside 0..100, metre-scaled
  bone, OtherBone in another frame.
"""

import os
import sys

import numpy as np
from vtkmodules.vtkCommonDataModel import vtkPolyData

import ligament_modeling as lm
from ligament_modeling import demo_bones as db
from ligament_modeling.definition import load_definition
from ligament_modeling.placement import place_iom_landmarks, place_landmarks
from ligament_testing import check, points_of, producer, read_bone, run_main, setup

SRC = os.environ.get("LIGAMENT_SOURCE_DIR", lm.project_root())

# Real bones: the distal end, recorded from anatomical cues along the principal axis (slab
# widths/depths every 10 mm, see docs/PlaceLandmarks.md):
# - OpenSim *_lv (metres x1000, Loop x3): axis ~ +y (OpenSim's up). Radius: at low y a
#   23 x 26 mm flared end, at high y an 18.5 x 19 mm round head with a neck below -> distal at
#   -y. Ulna: at high y a 29.5 x 26 mm olecranon/coronoid block overhanging the radius by about
#   11 mm, at low y a 13-14 mm head -> distal at -y. Both: LengthAxis (distal -> proximal) ~ +y.
# - openforge left bones (x50, Loop x3): axis ~ +x. Radius: at low x a 20 mm round head, a 15 mm
#   neck and the tuberosity 20-30 mm further; at high x a 20 x 30 mm flare ending in the styloid
#   -> distal at +x, LengthAxis ~ -x. Ulna: at low x a 5 mm styloid tip and a 15 mm head; at high
#   x the 23 x 35 mm coronoid/olecranon -> distal at -x, LengthAxis ~ +x. The two are laid out
#   for printing, not articulated (the ulna points the other way), so the filter also warns.
REAL = [
    ("opensim_lv", "opensim/radius_lv.vtp", "opensim/ulna_lv.vtp", 1000.0,
     {"radius": (0, 1, 0), "ulna": (0, 1, 0)}),
    ("openforge", "openforge/left_radius.stl", "openforge/left_ulna.stl", 50.0,
     {"radius": (-1, 0, 0), "ulna": (1, 0, 0)}),
]


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    if a.GetNumberOfComponents() == 1 and hasattr(a, "GetValue"):
        return a.GetValue(0)
    return np.array(a.GetTuple(0))


def labelled(data):
    lab = data.GetPointData().GetAbstractArray("Label")
    pct = data.GetPointData().GetArray("PercentOfLength")
    req = data.GetPointData().GetArray("RequestedPercent")
    vid = data.GetPointData().GetArray("BoneVertexId")
    check(lab is not None and pct is not None and vid is not None, "output arrays missing")
    pts = points_of(data)
    return {lab.GetValue(i): (pts[i], pct.GetValue(i), req.GetValue(i), vid.GetValue(i))
            for i in range(data.GetNumberOfPoints())}


def surface_distance(bone, point):
    """Distance (mm) from a point to the bone's surface (VTK's cell locator)."""
    from vtkmodules.vtkCommonDataModel import vtkCellLocator
    from vtkmodules.vtkCommonCore import mutable, reference
    loc = vtkCellLocator()
    loc.SetDataSet(bone)
    loc.BuildLocator()
    cp, d2 = [0.0, 0.0, 0.0], mutable(0.0)
    loc.FindClosestPoint(list(point), cp, reference(0), reference(0), d2)
    return float(d2) ** 0.5


def facing(bone_pts, other_pts, point, axis, slab=2.0):
    """(landmark - section centroid) . direction to the other bone's section centroid, with
    the centroids of the vertices within slab/2 of the landmark's height along axis."""
    h = point @ axis
    sb = bone_pts[np.abs(bone_pts @ axis - h) <= slab]
    so = other_pts[np.abs(other_pts @ axis - h) <= slab]
    check(len(sb) >= 3 and len(so) >= 3, "no section at the landmark's height")
    cb, co = sb.mean(axis=0), so.mean(axis=0)
    d = co - cb
    d -= (d @ axis) * axis
    return float((point - cb) @ (d / np.linalg.norm(d)))


def demo01(simple):
    fa = db.make_forearm()  # the generator of Data/demo/demo01 (test_demo_bones checks equality)
    rad = simple.XMLPolyDataReader(FileName=[os.path.join(SRC, "Data", "demo", "demo01_radius.vtp")])
    uln = simple.XMLPolyDataReader(FileName=[os.path.join(SRC, "Data", "demo", "demo01_ulna.vtp")])
    placed = place_iom_landmarks(rad, uln)
    d = load_definition()
    specs = d.landmark_specs()
    both = labelled(lm.fetch(placed["landmarks"], "place_iom_landmarks on demo01"))
    check(sorted(both) == sorted(s[0] for s in specs), "labels: %s" % sorted(both))
    worst, worst_pct = 0.0, 0.0
    for label, bone_name, pct in specs:
        bone = fa.bone(bone_name)
        other = fa.ulna if bone is fa.radius else fa.radius
        p, realised, requested, vid = both[label]
        truth = db.crest_landmark(bone, pct)["point"]
        dist = float(np.linalg.norm(p - truth))
        worst, worst_pct = max(worst, dist), max(worst_pct, abs(realised - pct))
        check(dist <= 0.5, "%s: %.2f mm from the analytic crest point" % (label, dist))
        check(abs(realised - pct) <= 0.05 and requested == pct,
              "%s: realised %.2f %% for %.2f %%" % (label, realised, pct))
        nearest = np.linalg.norm(bone.points - p, axis=1)
        check(abs(nearest[vid] - nearest.min()) < 1e-6,
              "%s: BoneVertexId %d is not the nearest vertex" % (label, vid))
        check(abs(realised - 100 * (p[2] - bone.z_distal) / bone.length) <= 0.5,
              "%s: realised percentage disagrees with the generator's" % label)
        f = facing(bone.points, other.points, p, np.array([0, 0, 1.0]))
        check(f > 0, "%s: does not face the other bone (%.2f)" % (label, f))
    for name, bone in (("radius", fa.radius), ("ulna", fa.ulna)):
        out = lm.fetch(placed[name])
        check(abs(field(out, "BoneLength") - bone.length) <= 0.01 * bone.length,
              "%s: length %.1f vs %.1f" % (name, field(out, "BoneLength"), bone.length))
        check(field(out, "LengthAxis")[2] > 0.99, "%s: LengthAxis %s" % (name, field(out, "LengthAxis")))
        check(abs(field(out, "DistalEnd")[2] - bone.z_distal) < 1e-6, "%s: DistalEnd" % name)
        check(field(out, "DistalEndMethod") == "automatic", "method")
        print("demo01 %s: %s" % (name, field(out, "DistalEndReason")))
    print("demo01: %d landmarks, worst %.2f mm from the analytic crest, %.2f %% from the asked "
          "percentage" % (len(specs), worst, worst_pct))

    # The properties: DistalEnd 2 (+axis = +z here) flips the frame, a hint picks the end.
    flipped = lm.fetch(place_landmarks(rad, uln, ["A"], [50], DistalEnd=2))
    check(field(flipped, "LengthAxis")[2] < -0.99 and field(flipped, "DistalEndMethod") == "+axis",
          "DistalEnd=2: %s" % field(flipped, "LengthAxis"))
    hinted = lm.fetch(place_landmarks(rad, uln, ["A"], [50], DistalEnd=3, DistalHint=[0, 0, 300]))
    check(abs(field(hinted, "DistalEnd")[2] - fa.radius.z_proximal) < 1e-6, "DistalHint")

    # The placed landmarks are the Landmarks input of LigamentSheet (the central band).
    sheet = lm.fetch(simple.LigamentSheet(BoneA=rad, BoneB=uln, Landmarks=placed["landmarks"],
                                          LigamentName="CB", BoneALandmark1="CBP_R",
                                          BoneALandmark2="CBD_R", BoneBLandmark1="CBP_U",
                                          BoneBLandmark2="CBD_U"), "LigamentSheet on placed")
    width = field(sheet, "WidthA")
    expect = np.linalg.norm(both["CBP_R"][0] - both["CBD_R"][0])
    check(abs(width - expect) <= 2.0, "CB width on the radius %.1f vs %.1f" % (width, expect))
    print("demo01: CB sheet from the placed landmarks, width on the radius %.1f mm" % width)


def cohort(simple):
    worst = 0.0
    for fa in db.make_cohort(5, seed=11):
        pr, pu = producer(db.bone_polydata(fa.radius)), producer(db.bone_polydata(fa.ulna))
        for bone, other, pb, po in ((fa.radius, fa.ulna, pr, pu), (fa.ulna, fa.radius, pu, pr)):
            pcts = [64, 53, 37, 10] if bone is fa.radius else [44, 29, 23, 15, 80]
            out = lm.fetch(place_landmarks(pb, po, ["L%d" % p for p in pcts], pcts),
                           "%s %s" % (fa.subject, bone.name))
            check(field(out, "LengthAxis")[2] > 0.99 and
                  abs(field(out, "DistalEnd")[2] - bone.z_distal) < 1e-6,
                  "%s %s: distal end wrong: %s" % (fa.subject, bone.name,
                                                   field(out, "DistalEndReason")))
            for label, (p, realised, _, _) in labelled(out).items():
                pct = float(label[1:])
                dist = float(np.linalg.norm(p - db.crest_landmark(bone, pct)["point"]))
                worst = max(worst, dist)
                check(dist <= 0.5 and abs(realised - pct) <= 0.05,
                      "%s %s %s: %.2f mm, %.2f %%" % (fa.subject, bone.name, label, dist, realised))
                check(facing(bone.points, other.points, p, np.array([0, 0, 1.0])) > 0,
                      "%s %s %s: not facing" % (fa.subject, bone.name, label))
    print("cohort: distal ends right for 5 subjects, worst crest distance %.2f mm" % worst)


def real_bones(simple):
    for name, ra, ul, scale, expected in REAL:
        radius, ulna = read_bone(ra, scale, 3), read_bone(ul, scale, 3)
        pr, pu = producer(radius), producer(ulna)
        for bname, pb, po, bd, od in (("radius", pr, pu, radius, ulna),
                                      ("ulna", pu, pr, ulna, radius)):
            out = lm.fetch(place_landmarks(pb, po, ["P50", "P30", "P70"], [50, 30, 70]),
                           "%s %s" % (name, bname))
            axis = field(out, "LengthAxis")
            check(axis @ np.array(expected[bname], float) > 0.9,
                  "%s %s: LengthAxis %s, expected ~%s (%s)" % (
                      name, bname, axis.round(3), expected[bname], field(out, "DistalEndReason")))
            # the distal end is the extreme vertex at the distal side of the axis
            bp = points_of(bd)
            check(abs(field(out, "DistalEnd") @ axis - (bp @ axis).min()) < 1e-6, "DistalEnd")
            for label, (p, realised, req, vid) in labelled(out).items():
                nearest = np.linalg.norm(bp - p, axis=1)
                check(abs(nearest[vid] - nearest.min()) < 1e-6,
                      "%s %s %s: BoneVertexId is not the nearest vertex" % (name, bname, label))
                check(surface_distance(bd, p) < 1e-6,
                      "%s %s %s: not on the bone surface" % (name, bname, label))
                check(abs(realised - req) <= 0.05, "%s %s %s: %.2f %%" % (name, bname, label, realised))
                check(facing(bp, points_of(od), p, axis) > 0,
                      "%s %s %s: not facing the other bone" % (name, bname, label))
            print("%s %s: distal end ok (%s)" % (name, bname, field(out, "DistalEndReason")))


def errors(simple):
    fa = db.make_forearm()
    pr, pu = producer(db.bone_polydata(fa.radius)), producer(db.bone_polydata(fa.ulna))

    def refused(bone, other, labels, pcts, needle, **props):
        try:
            lm.fetch(place_landmarks(bone, other, labels, pcts, **props))
        except lm.LigamentError as e:
            check(needle in str(e), "message %r lacks %r" % (str(e), needle))
            return
        raise AssertionError("not refused: %s" % needle)

    refused(producer(vtkPolyData()), pu, ["A"], [50], "Bone is empty")
    refused(pr, pu, ["A", "B"], [50], "2 Labels but 1 Percentages")
    refused(pr, pu, ["A"], [101], "outside 0..100")
    refused(pr, pu, ["A"], [-5], "outside 0..100")
    metre = simple.Transform(Input=pr)
    metre.Transform.Scale = [0.001, 0.001, 0.001]
    refused(metre, pu, ["A"], [50], "metres")
    moved = simple.Transform(Input=pu)
    moved.Transform.Translate = [0, 400, 0]
    refused(pr, moved, ["A"], [50], "different frames")
    # AtHeightsOf: points without labels, or none at all
    from ligament_modeling.ligaments import landmark_polydata
    unlabelled = landmark_polydata(["A"], [[0.0, 0.0, 100.0]])
    unlabelled.GetPointData().RemoveArray("Label")
    refused(pr, pu, [], [], "AtHeightsOf has no string point array Label",
            AtHeightsOf=producer(unlabelled))
    refused(pr, pu, [], [], "AtHeightsOf has no points", AtHeightsOf=producer(vtkPolyData()))
    print("errors: all refused with their messages")


def main():
    simple = setup()
    demo01(simple)
    cohort(simple)
    real_bones(simple)
    errors(simple)


if __name__ == "__main__":
    run_main(main)
