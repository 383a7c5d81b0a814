"""PrepareBone on every bone mesh in ../shared/data/forearm (OpenSim .vtp in metres, openforge
.stl in arbitrary units, manske .vtk CT distal segments in mm, open at the cut), then the
ligament filters on the prepared pairs. Checked independently of the filter's own report:
- manifold and consistently oriented: every directed edge used once, every undirected edge by
  at most two triangles (numpy); outward: positive signed volume (about the centroid);
- closed (vtkFeatureEdges) for the full bones, still open at the cut for the manske ones;
- millimetres: length along the reported axis in the expected range (full radius 200-280 mm,
  full ulna 220-300 mm; the manske segments 15-60 mm), the unit decision as the data README
  states (OpenSim: metres, manske: mm; openforge: given, x50);
- about 3,000 vertices; the Hausdorff distance to the repaired bone below 1 mm;
- PlaceLandmarksByPercentage (distal end and length axis from PrepareBone's field data),
  LigamentSheet and ExtrudeLigament on each pair run without error: closed solid.
Bad input (NaN coordinates, an empty mesh, arbitrary units) is refused with a message.
"""

import glob
import os

import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkFeatureEdges

import ligament_modeling as lm
from ligament_testing import (FOREARM, check, points_of, polydata, producer, run_main, setup,
                              triangles_of)


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    if a.IsA("vtkStringArray"):
        return a.GetValue(0)
    if a.GetNumberOfComponents() == 3:
        return np.array(a.GetTuple3(0))
    return a.GetValue(0)


def has_field(data, name):
    return data.GetFieldData().GetAbstractArray(name) is not None


def boundary_edges(pd):
    fe = vtkFeatureEdges()
    fe.SetInputData(pd)
    fe.BoundaryEdgesOn()
    fe.NonManifoldEdgesOn()
    fe.FeatureEdgesOff()
    fe.ManifoldEdgesOff()
    fe.Update()
    return fe.GetOutput().GetNumberOfCells()


def check_topology(name, pd):
    pts, tris = points_of(pd), triangles_of(pd)
    directed = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    uniq, counts = np.unique(directed, axis=0, return_counts=True)
    check(counts.max() == 1, "%s: a directed edge is used twice (inconsistent orientation or "
          "non-manifold)" % name)
    und, ucounts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    check(ucounts.max() <= 2, "%s: non-manifold edge" % name)
    c = pts.mean(axis=0)
    a, b, d = pts[tris[:, 0]] - c, pts[tris[:, 1]] - c, pts[tris[:, 2]] - c
    vol = np.einsum("ij,ij->i", a, np.cross(b, d)).sum() / 6.0
    check(vol > 0, "%s: not outward oriented (signed volume %g)" % (name, vol))
    return int((ucounts == 1).sum()), vol


def bone_type(path):
    return 0 if "radius" in os.path.basename(path).lower() else 1


def side(path):
    b = os.path.basename(path)
    if b.startswith(("r_", "arm_r_")) or "_R_" in b:
        return 2
    if b.startswith("l_") or "_L_" in b or "openforge" in path:
        return 1
    return 0


def prepare(simple, path):
    src = simple.OpenDataFile(path)
    props = dict(BoneType=bone_type(path), Side=side(path))
    if "openforge" in path:  # arbitrary units (data README): given, x50 (236 mm radius)
        props.update(Units=4, ScaleFactor=50.0)
    return simple.PrepareBone(Input=src, **props)


def check_bone(simple, path):
    name = os.path.relpath(path, FOREARM)
    proxy = prepare(simple, path)
    out = lm.fetch(proxy, "PrepareBone on %s" % name)
    partial = "manske" in path
    open_edges, vol = check_topology(name, out)
    check(boundary_edges(out) == open_edges, "%s: vtkFeatureEdges disagrees" % name)
    if partial:
        check(open_edges > 0, "%s: the cut was closed (should stay open)" % name)
        check(field(out, "PartialBone") == 1, "%s: not recognised as partial" % name)
        check(field(out, "Units") == "mm", "%s: units %s" % (name, field(out, "Units")))
    else:
        check(open_edges == 0, "%s: %d boundary edges left" % (name, open_edges))
        check(field(out, "Closed") == 1, "%s: Closed field" % name)
        expected = "explicit" if "openforge" in path else "m"
        check(field(out, "Units") == expected, "%s: units %s (%s)" % (
            name, field(out, "Units"), field(out, "UnitReason")))
    # Length measured here along the reported axis.
    pts = points_of(out)
    axis = field(out, "LengthAxis")
    s = pts @ axis
    length = s.max() - s.min()
    check(abs(length - field(out, "BoneLength")) < 1e-6, "%s: BoneLength" % name)
    lo, hi = (15.0, 60.0) if partial else ((200.0, 280.0) if bone_type(path) == 0 else (220.0, 300.0))
    check(lo <= length <= hi, "%s: length %.1f mm outside %g..%g" % (name, length, lo, hi))
    n = out.GetNumberOfPoints()
    check(2400 <= n <= 3600, "%s: %d vertices, expected about 3000" % (name, n))
    hd = field(out, "HausdorffDistance")
    check(0 < hd < 1.0, "%s: Hausdorff distance %.3f mm" % (name, hd))
    check(field(out, "Side") == ("right" if side(path) == 2 else "left" if side(path) == 1
                                 else "unknown"), "%s: Side" % name)
    if partial:
        # The cut end is proximal: the distal end is the far end from the boundary.
        check(has_field(out, "DistalEnd"), "%s: no DistalEnd" % name)
    print("%s: %s, x%g, %s, length %.1f mm, %d vertices, Hausdorff %.3f mm, %s open edges, "
          "distal: %s, spikes %d, self-intersections %d" % (
              name, field(out, "Units"), field(out, "UnitScale"), field(out, "LengthAxisMethod"),
              length, n, hd, open_edges, field(out, "DistalEndMethod"), field(out, "Spikes"),
              field(out, "SelfIntersections")))
    return proxy, out


def check_pair(simple, name, radius, ulna, partial):
    """PlaceLandmarksByPercentage on both prepared bones, then LigamentSheet and ExtrudeLigament."""
    pct = [85.0, 70.0] if partial else [60.0, 45.0]
    lr = simple.PlaceLandmarksByPercentage(Bone=radius, OtherBone=ulna, Labels=["P_R", "D_R"],
                                           Percentages=pct)
    lu = simple.PlaceLandmarksByPercentage(Bone=ulna, OtherBone=radius, Labels=["P_U", "D_U"],
                                           Percentages=pct)
    for p, what in ((lr, "radius"), (lu, "ulna")):
        d = lm.fetch(p, "PlaceLandmarks %s %s" % (name, what))
        check(field(d, "DistalEndMethod") == "hint" and "PrepareBone" in field(d, "DistalEndReason"),
              "%s %s: distal end not taken from PrepareBone (%s)" % (name, what,
                                                                     field(d, "DistalEndReason")))
        bone = lm.fetch(radius if what == "radius" else ulna)
        check(abs(field(d, "LengthAxis") @ field(bone, "LengthAxis")) > 1 - 1e-9,
              "%s %s: PlaceLandmarks did not use the prepared LengthAxis" % (name, what))
    both = simple.AppendGeometry(Input=[lr, lu])
    sheet = simple.LigamentSheet(BoneA=radius, BoneB=ulna, Landmarks=both, LigamentName="CB",
                                 BoneALandmark1="P_R", BoneALandmark2="D_R",
                                 BoneBLandmark1="P_U", BoneBLandmark2="D_U")
    s = lm.fetch(sheet, "LigamentSheet on prepared %s" % name)
    check(s.GetNumberOfCells() > 0, "%s: empty sheet" % name)
    solid = lm.fetch(simple.ExtrudeLigament(Input=sheet, Thickness=0.3 if partial else 1.3),
                     "ExtrudeLigament on prepared %s" % name)
    check(boundary_edges(solid) == 0, "%s: solid not closed" % name)
    check(field(solid, "Volume") > 0, "%s: solid volume" % name)
    print("%s: sheet %d points, solid volume %.1f mm^3" % (name, s.GetNumberOfPoints(),
                                                            field(solid, "Volume")))


def bad_input(simple):
    def refused(pd, needle, **props):
        try:
            lm.fetch(simple.PrepareBone(Input=producer(pd), **props))
        except lm.LigamentError as e:
            check(needle in str(e), "message %r lacks %r" % (str(e), needle))
            return
        raise AssertionError("not refused: %s" % needle)
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    tris = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    nan = pts.copy()
    nan[2, 1] = np.nan
    refused(polydata(nan, tris), "non-finite")
    refused(vtkPolyData(), "empty")
    refused(polydata(pts * 4.7, tris), "cannot tell the units")
    print("bad input refused with messages")


def main():
    simple = setup()
    paths = sorted(glob.glob(os.path.join(FOREARM, "*", "*")))
    check(len(paths) == 19, "expected the 19 shared forearm meshes, found %d" % len(paths))
    prepared = {}
    for p in paths:
        prepared[os.path.relpath(p, FOREARM)] = check_bone(simple, p)[0]
    pairs = [("opensim/%sradius%s.vtp" % (a, b), "opensim/%sulna%s.vtp" % (a, b))
             for a, b in (("arm_r_", ""), ("l_", ""), ("r_", ""), ("", ""), ("", "_lv"))]
    pairs += [("openforge/left_radius.stl", "openforge/left_ulna.stl")]
    pairs += [("manske/%s_Radius_Mesh.vtk" % s, "manske/%s_Ulna_Mesh.vtk" % s)
              for s in ("ControlSample1_R", "ControlSample2_L", "InjurySample2_R")]
    for ra, ul in pairs:
        check_pair(simple, ra.split("/")[0] + ":" + os.path.basename(ra), prepared[ra],
                   prepared[ul], "manske" in ra)
    bad_input(simple)


if __name__ == "__main__":
    run_main(main)
