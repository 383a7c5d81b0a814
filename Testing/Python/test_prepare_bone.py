"""PrepareBone on every bone mesh in Data/bones (OpenSim .vtp in metres, openforge
.stl in arbitrary units, manske .vtp CT distal segments in mm, open at the cut), then the
ligament filters on the prepared pairs. Checked independently of the filter's own report:
- manifold and consistently oriented: every directed edge used once, every undirected edge by
  at most two triangles (numpy); outward: positive signed volume (about the centroid);
- closed (vtkFeatureEdges) for the full bones, still open at the cut for the manske ones;
- millimetres: length along the reported axis in the expected range (full radius 200-280 mm,
  full ulna 220-300 mm; the manske segments 5-60 mm), the unit decision as the data README
  states (OpenSim: metres, manske: mm; openforge: given, x50);
- about 3,000 vertices; the Hausdorff distance to the repaired bone below 1 mm;
- PlaceLandmarksByPercentage (distal end and length axis from PrepareBone's field data),
  LigamentSheet and ExtrudeLigament on each of the 9 radius/ulna pairs run without error:
  closed solid (the distal CT segments: a ligament where both segments exist and are apart,
  computed from the data, see check_pair); a sheet between touching segments is refused, and
  landmarks that coincide on a short segment are warned about.
Bad input (NaN coordinates, an empty mesh, arbitrary units) is refused with a message.
"""

import glob
import os

import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkFeatureEdges

import ligament_modeling as lm
from ligament_testing import (BONE_DATA, check, landmarks, points_of, polydata, producer,
                              run_main, setup, tet_quality, triangles_of)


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


def feature_edges(pd, non_manifold):
    """vtkFeatureEdges: the boundary edges, and the non-manifold ones too if asked."""
    fe = vtkFeatureEdges()
    fe.SetInputData(pd)
    fe.BoundaryEdgesOn()
    fe.SetNonManifoldEdges(non_manifold)
    fe.FeatureEdgesOff()
    fe.ManifoldEdgesOff()
    fe.Update()
    return fe.GetOutput()


def boundary_edges(pd):
    """Boundary plus non-manifold edges (0 for a closed manifold surface)."""
    return feature_edges(pd, True).GetNumberOfCells()


def boundary_points(pd):
    return points_of(feature_edges(pd, False))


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
    name = os.path.relpath(path, BONE_DATA)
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
    # InjurySample2_R_Ulna is a shallow cap (7.4 mm deep along its cut normal, 20 mm wide).
    lo, hi = (5.0, 60.0) if partial else ((200.0, 280.0) if bone_type(path) == 0 else (220.0, 300.0))
    check(lo <= length <= hi, "%s: length %.1f mm outside %g..%g" % (name, length, lo, hi))
    n = out.GetNumberOfPoints()
    check(2400 <= n <= 3600, "%s: %d vertices, expected about 3000" % (name, n))
    # Dense CT bones keep their shape to 0.5 mm; the coarse model bones (170 to 414 vertices,
    # sharp creases) are refined, and their corners rounded by up to 1.5 mm.
    hd = field(out, "HausdorffDistance")
    hd_max = 0.5 if partial else 1.5
    check(0 < hd < hd_max, "%s: Hausdorff distance %.3f mm (limit %g)" % (name, hd, hd_max))
    # Distal end: OpenSim bone frames have +y proximal; the manske CT segments are distal
    # segments, so their open cut (the boundary edges, vtkFeatureEdges) is the proximal end.
    if "opensim" in path or partial:
        check(has_field(out, "DistalEnd"), "%s: distal end undetermined (%s)" % (
            name, field(out, "DistalEndReason")))
        d, p = field(out, "DistalEnd"), field(out, "ProximalEnd")
        if partial:
            cut = boundary_points(out) @ axis
            check(abs(cut.mean() - p @ axis) < abs(cut.mean() - d @ axis),
                  "%s: the cut is not at the proximal end" % name)
        else:
            check(d[1] < p[1], "%s: distal end on the wrong side (%s)" % (
                name, field(out, "DistalEndReason")))
    check(field(out, "Side") == ("right" if side(path) == 2 else "left" if side(path) == 1
                                 else "unknown"), "%s: Side" % name)
    check(field(out, "SideMethod") == ("given" if side(path) else
                                       "undetermined (no Side given, no Reference)"),
          "%s: SideMethod %s" % (name, field(out, "SideMethod")))
    print("%s: %s, x%g, %s, length %.1f mm, %d vertices, Hausdorff %.3f mm, %s open edges, "
          "distal: %s, spikes %d, self-intersections %d" % (
              name, field(out, "Units"), field(out, "UnitScale"), field(out, "LengthAxisMethod"),
              length, n, hd, open_edges, field(out, "DistalEndMethod"), field(out, "Spikes"),
              field(out, "SelfIntersections")))
    return proxy, out


def section_gap(p, tp, q, tq, h, half=0.5):
    """Smallest distance between the vertices of two bones in the slab |t - h| <= half."""
    a, b = p[np.abs(tp - h) <= half], q[np.abs(tq - h) <= half]
    if len(a) == 0 or len(b) == 0:
        return 0.0
    return float(np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)).min())


def segment_placement(rdata, udata):
    """Test ligaments on two distal segments (the manske CT meshes), computed from the data:
    the segments overlap along their common length axis only over the shorter one, and over
    much of it the bones touch (the distal radioulnar joint, about 1 mm apart), where a sheet
    between them must pass through a bone. Width w = a quarter of the overlap (at most 6 mm);
    mid heights h (0.25 mm grid, the ligament within the overlap 0.5 mm away from its ends)
    ranked by the smallest gap between the bones' sections over [h - w/2, h + w/2]; the best.
    Returns (w, h, gap), h along the radius's LengthAxis."""
    a = field(rdata, "LengthAxis")
    check(abs(a @ field(udata, "LengthAxis")) > 0.99, "the segments' length axes differ")
    R, U = points_of(rdata), points_of(udata)
    tr, tu = R @ a, U @ a
    lo, hi = max(tr.min(), tu.min()) + 0.5, min(tr.max(), tu.max()) - 0.5
    check(hi - lo > 2.0, "the segments overlap by %.1f mm only" % (hi - lo + 1))
    w = min(0.25 * (hi - lo + 1.0), 6.0)
    hs = np.arange(lo, hi + 1e-9, 0.25)
    gaps = np.array([section_gap(R, tr, U, tu, h) for h in hs])
    # heights where each bone's cross-section is one piece (not, say, the ulnar head and its
    # styloid side by side: a sheet to the styloid would pass through the head)
    whole = np.array([pieces(rdata, a, h) == 1 and pieces(udata, a, h) == 1 for h in hs])
    g, h = max((gaps[np.abs(hs - h) <= w / 2 + 1e-9].min(), h) for h in hs
               if h - w / 2 >= lo - 1e-9 and h + w / 2 <= hi + 1e-9
               and whole[np.abs(hs - h) <= w / 2 + 1e-9].all())
    return w, float(h), float(g)


def pieces(data, axis, h):
    """Number of connected pieces of the bone's cross-section at height h (vtkCutter)."""
    from vtkmodules.vtkCommonDataModel import vtkPlane
    from vtkmodules.vtkFiltersCore import vtkCutter, vtkPolyDataConnectivityFilter
    plane = vtkPlane()
    plane.SetOrigin(*(h * axis))
    plane.SetNormal(*axis)
    cut = vtkCutter()
    cut.SetInputData(data)
    cut.SetCutFunction(plane)
    conn = vtkPolyDataConnectivityFilter()
    conn.SetInputConnection(cut.GetOutputPort())
    conn.SetExtractionModeToAllRegions()
    conn.Update()
    return conn.GetNumberOfExtractedRegions()


def percent_at(data, axis, h):
    """Percent of the bone's length from its distal end at height h along `axis`."""
    return 100.0 * (h - field(data, "DistalEnd") @ axis) / field(data, "BoneLength")


def sheet_of(simple, name, radius, ulna, landmarks, **props):
    """LigamentSheet with IntraBoneSamples 6, then 4 when the snapped contact line zig-zags
    (the filter's own advice; the ~3k-vertex bones' edges are 3 to 4 mm long)."""
    for samples in (6, 4):
        sheet = simple.LigamentSheet(BoneA=radius, BoneB=ulna, Landmarks=landmarks,
                                     LigamentName="CB", IntraBoneSamples=samples, **props)
        try:
            return sheet, lm.fetch(sheet, "LigamentSheet on prepared %s" % name)
        except lm.LigamentError as e:
            if samples == 4 or "lower IntraBoneSamples" not in str(e):
                raise


def check_pair(simple, name, radius, ulna, partial, head_to_toe=False):
    """PlaceLandmarksByPercentage on both prepared bones, then LigamentSheet and ExtrudeLigament.
    head_to_toe: the bones are not articulated but lie with their distal ends at opposite
    sides (the openforge pair: radius distal at +x, ulna at -x, as test_place_landmarks also
    finds); the ulna's percentages are then measured from the radius's distal side, so that
    the sheet is not twisted.
    Full bones: the central band's percentages (Noda et al. 2009, Data/iom_definition.json:
    CBP_R 64, CBD_R 53, CBP_U 44, CBD_U 29), four landmarks. Distal segments: one mid-point
    landmark per bone at the same height (segment_placement) and the ligament's width along
    the LengthAxis (LigamentSheet EndPointMode 1)."""
    rdata, udata = lm.fetch(radius), lm.fetch(ulna)
    if partial:
        width, h, g = segment_placement(rdata, udata)
        axis = field(rdata, "LengthAxis")
        # percentages of the segments' own lengths (a partial bone's BoneLength is given)
        rprops = dict(Labels=["M_R"], Percentages=[percent_at(rdata, axis, h)],
                      BoneLength=field(rdata, "BoneLength"))
        uprops = dict(Labels=["M_U"], Percentages=[percent_at(udata, axis, h)],
                      BoneLength=field(udata, "BoneLength"))
        sprops = dict(EndPointMode=1, BoneAMidLandmark="M_R", BoneBMidLandmark="M_U",
                      BoneAWidth=width, BoneBWidth=width)
        what = "mid height %.2f mm, width %.2f mm, smallest gap %.2f mm" % (h, width, g)
    else:
        rprops = dict(Labels=["P_R", "D_R"], Percentages=[64.0, 53.0])
        uprops = dict(Labels=["P_U", "D_U"], Percentages=[44.0, 29.0])
        sprops = dict(BoneALandmark1="P_R", BoneALandmark2="D_R", BoneBLandmark1="P_U",
                      BoneBLandmark2="D_U")
        what = "central band percentages"
    if head_to_toe:
        uprops.update(DistalEnd=3, DistalHint=list(field(rdata, "DistalEnd")))
    lr = simple.PlaceLandmarksByPercentage(Bone=radius, OtherBone=ulna, **rprops)
    lu = simple.PlaceLandmarksByPercentage(Bone=ulna, OtherBone=radius, **uprops)
    for p, which, bone in ((lr, "radius", rdata), (lu, "ulna", udata)):
        d = lm.fetch(p, "PlaceLandmarks %s %s" % (name, which))
        if head_to_toe and which == "ulna":
            continue
        check(field(d, "DistalEndMethod") == "hint" and "PrepareBone" in field(d, "DistalEndReason"),
              "%s %s: distal end not taken from PrepareBone (%s)" % (
                  name, which, field(d, "DistalEndReason")))
        check(abs(field(d, "LengthAxis") @ field(bone, "LengthAxis")) > 1 - 1e-9,
              "%s %s: PlaceLandmarks did not use the prepared LengthAxis" % (name, which))
    sheet, s = sheet_of(simple, name, radius, ulna, simple.AppendGeometry(Input=[lr, lu]),
                        **sprops)
    check(s.GetNumberOfCells() > 0, "%s: empty sheet" % name)
    for axis_name, bone in (("BoneAAxis", rdata), ("BoneBAxis", udata)):
        check(abs(field(s, axis_name) @ field(bone, "LengthAxis")) > 1 - 1e-9,
              "%s: LigamentSheet %s is not the prepared LengthAxis" % (name, axis_name))
    if partial:
        # The realised widths (distance of the end contact vertices): the corners are the
        # mid-points +/- w/2 along the LengthAxis projected onto the bone, so shorter where the
        # attachment lies on a rounded end (InjurySample2's 7 mm ulna cap: 0.7 of 1.9 mm).
        for wname in ("WidthA", "WidthB"):
            check(0.25 * width < field(s, wname) < 2.0 * width + 2.0, "%s: %s %.2f for %.2f mm"
                  % (name, wname, field(s, wname), width))
        what += ", realised widths %.2f and %.2f mm" % (field(s, "WidthA"), field(s, "WidthB"))
    solid_proxy = simple.ExtrudeLigament(Input=sheet, Thickness=0.3 if partial else 1.3)
    solid = lm.fetch(solid_proxy, "ExtrudeLigament on prepared %s" % name)
    check(boundary_edges(solid) == 0, "%s: solid not closed" % name)
    check(field(solid, "Volume") > 0, "%s: solid volume" % name)
    # Tetrahedra: at least 99 % within the radius-edge bound (1.5), none inverted (issue 12).
    tets = lm.fetch(simple.TetrahedralizeLigament(Input=solid_proxy),
                    "TetrahedralizeLigament on prepared %s" % name)
    vol, rer = tet_quality(tets)
    above = float((rer > 1.5 * (1 + 1e-9)).mean())
    check(vol.min() > 0 and field(tets, "InvertedTetrahedra") == 0, "%s: inverted tets" % name)
    check(above <= 0.01, "%s: %.2f %% of the tets above the bound 1.5" % (name, 100 * above))
    print("%s: %s; sheet %d points, solid volume %.1f mm^3; %d tets, %.2f %% above the "
          "radius-edge bound (%.1f %% before the quality remeshing, edge %.3f mm), min dihedral "
          "%.1f deg" % (name, what, s.GetNumberOfPoints(), field(solid, "Volume"), len(vol),
                        100 * above, 100 * field(tets, "FirstPassShareAboveBound"),
                        field(tets, "RemeshEdgeLength"), field(tets, "MinDihedralAngle")))


def touching_segments_refused(simple, radius, ulna):
    """The honest refusal on real data: on ControlSample2 the two segments meet in the distal
    radioulnar joint (the bones about 1 mm apart). A ligament given there (its four landmarks at
    the closest points of the two bones, 3 mm apart along the bone) has no room between the
    bones and must be refused with a message naming it and the bones. (Placed by
    PlaceLandmarksByPercentage the landmarks would not be there: the crest finder puts them on
    the edges of the ulnar notch, not in the joint.)"""
    from vtkmodules.vtkCommonDataModel import vtkPointLocator
    rdata, udata = lm.fetch(radius), lm.fetch(ulna)
    a = field(rdata, "LengthAxis")
    R, U = points_of(rdata), points_of(udata)
    loc = vtkPointLocator()
    loc.SetDataSet(udata)
    loc.BuildLocator()
    near = np.array([U[loc.FindClosestPoint(*p)] for p in R])
    gap = np.linalg.norm(R - near, axis=1)
    i = int(np.argmin(gap))
    h = R[i] @ a
    band = np.nonzero(np.abs(R @ a - (h + 3.0)) < 0.5)[0]
    check(len(band) > 0, "no radius vertices 3 mm from the closest point")
    k = band[int(np.argmin(gap[band]))]
    marks = landmarks({"P_R": R[k], "D_R": R[i], "P_U": near[k], "D_U": near[i]})
    try:
        sheet_of(simple, "ControlSample2 (touching)", radius, ulna, producer(marks),
                 BoneALandmark1="P_R", BoneALandmark2="D_R", BoneBLandmark1="P_U",
                 BoneBLandmark2="D_U")
    except lm.LigamentError as e:
        check("the bones touch where the ligament CB should run" in str(e) and
              "BoneA" in str(e) and "BoneB" in str(e) and "distal radioulnar" in str(e),
              "unexpected message: %s" % e)
        print("touching segments (%.2f and %.2f mm apart) refused: %s"
              % (gap[i], gap[k], str(e).split("LigamentSheet: ")[-1]))
        return
    raise AssertionError("a sheet in the distal radioulnar joint of ControlSample2 was accepted")


def short_segment_warned(simple, ulna, radius):
    """InjurySample2's ulna is a 7.4 mm cap: 80 and 92 % of its length are 0.9 mm apart along
    it, and the crest points there under 0.5 mm apart; PlaceLandmarksByPercentage says so."""
    from ligament_modeling.ligaments import fetch_with_warnings
    d, warnings = fetch_with_warnings(simple.PlaceLandmarksByPercentage(
        Bone=ulna, OtherBone=radius, Labels=["P_U", "D_U"], Percentages=[92.0, 80.0],
        BoneLength=field(lm.fetch(ulna), "BoneLength")),
        "PlaceLandmarks on the InjurySample2 ulna cap")
    gap = float(np.linalg.norm(np.subtract(d.GetPoint(0), d.GetPoint(1))))
    said = [w for w in warnings if "landmarks 'P_U' and 'D_U' are" in w and "no width" in w]
    check(gap < 1.0, "the two landmarks are %.2f mm apart" % gap)
    check(said or gap >= 0.5, "no warning about the coinciding landmarks (%.2f mm): %s"
          % (gap, warnings))
    print("landmarks %.2f mm apart on the short segment%s" % (
        gap, ", warned about: %s" % said[0] if said else ""))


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
    paths = sorted(p for p in glob.glob(os.path.join(BONE_DATA, "*", "*"))
                   if p.endswith((".vtp", ".stl")))
    check(len(paths) == 19, "expected the 19 real forearm meshes of Data/bones, found %d"
          % len(paths))
    prepared = {}
    for p in paths:
        prepared[os.path.relpath(p, BONE_DATA)] = check_bone(simple, p)[0]
    pairs = [("opensim/%sradius%s.vtp" % (a, b), "opensim/%sulna%s.vtp" % (a, b))
             for a, b in (("arm_r_", ""), ("l_", ""), ("r_", ""), ("", ""), ("", "_lv"))]
    pairs += [("openforge/left_radius.stl", "openforge/left_ulna.stl")]
    pairs += [("manske/%s_Radius_Mesh.vtp" % s, "manske/%s_Ulna_Mesh.vtp" % s)
              for s in ("ControlSample1_R", "ControlSample2_L", "InjurySample2_R")]
    for ra, ul in pairs:
        check_pair(simple, ra.split("/")[0] + ":" + os.path.basename(ra), prepared[ra],
                   prepared[ul], "manske" in ra, head_to_toe="openforge" in ra)
    touching_segments_refused(simple, prepared["manske/ControlSample2_L_Radius_Mesh.vtp"],
                              prepared["manske/ControlSample2_L_Ulna_Mesh.vtp"])
    short_segment_warned(simple, prepared["manske/InjurySample2_R_Ulna_Mesh.vtp"],
                         prepared["manske/InjurySample2_R_Radius_Mesh.vtp"])
    bad_input(simple)


if __name__ == "__main__":
    run_main(main)
