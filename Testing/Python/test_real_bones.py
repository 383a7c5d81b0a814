"""LigamentSheet + ExtrudeLigament on the real bones in Data/bones, checked with
VTK's own geometry filters (independent of the CGAL code under test):
- every contact vertex is a vertex of the refined bone the sheet outputs (exact coordinates
  and id), whose original vertices are the input's;
- the sheet does not enter either bone by more than 0.05 mm (vtkImplicitPolyDataDistance along
  every fibre, vtkSelectEnclosedPoints for the interior vertices);
- the solid is closed and manifold (vtkFeatureEdges) with volume = area x thickness within 2 %
  (vtkMassProperties); conformed to the bones (Extrude Ligament with the sheet's bones), none
  of its vertices is inside a bone.
Coarse meshes are refined by Loop subdivision (closed ones only) and scaled to mm: the OpenSim
bones are in metres (x1000), the openforge ones in arbitrary units (x50 gives a 236 mm radius).
"""

import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkFeatureEdges, vtkImplicitPolyDataDistance, vtkMassProperties
from vtkmodules.vtkFiltersModeling import vtkSelectEnclosedPoints
from vtkmodules.vtkFiltersGeneral import vtkOBBTree
from vtkmodules.vtkCommonDataModel import vtkCellLocator
from vtkmodules.vtkCommonCore import mutable, reference

import ligament_modeling as lm
from ligament_testing import (check, close, facing_landmarks, landmarks, points_of, producer,
                              read_bone, run_main, setup, tet_quality)

CASES = [
    # name, radius, ulna, scale to mm, Loop subdivisions, closed, length axis (None: computed).
    # The manske bones are short distal segments, wider than long: their principal axis is not
    # the length axis, which is z in their CT frame.
    ("openforge", "openforge/left_radius.stl", "openforge/left_ulna.stl", 50.0, 3, True, None),
    ("opensim_lv", "opensim/radius_lv.vtp", "opensim/ulna_lv.vtp", 1000.0, 3, True, None),
    ("manske_CS1", "manske/ControlSample1_R_Radius_Mesh.vtp",
     "manske/ControlSample1_R_Ulna_Mesh.vtp", 1.0, 0, False, (0.0, 0.0, 1.0)),
]


def edge_counts(pd):
    fe = vtkFeatureEdges()
    fe.SetInputData(pd)
    fe.BoundaryEdgesOn()
    fe.NonManifoldEdgesOff()
    fe.FeatureEdgesOff()
    fe.ManifoldEdgesOff()
    fe.Update()
    boundary = fe.GetOutput().GetNumberOfCells()
    fe.BoundaryEdgesOff()
    fe.NonManifoldEdgesOn()
    fe.Update()
    return boundary, fe.GetOutput().GetNumberOfCells()


def depth(bone, points):
    """Largest depth (mm) of the points inside a closed bone (0 when all are outside):
    VTK's signed distance to the surface."""
    f = vtkImplicitPolyDataDistance()
    f.SetInput(bone)
    return max(0.0, max(-f.EvaluateFunction(*p) for p in points))


def inside_count(bone, pts):
    pd = vtkPolyData()
    vp = vtkPoints()
    for p in pts:
        vp.InsertNextPoint(*p)
    pd.SetPoints(vp)
    sel = vtkSelectEnclosedPoints()
    sel.SetInputData(pd)
    sel.SetSurfaceData(bone)
    sel.SetTolerance(1e-6)
    sel.Update()
    return sum(sel.IsInside(i) for i in range(len(pts)))


def check_case(simple, name, ra, ul, scale, sub, closed, axis):
    radius = read_bone(ra, scale, sub)
    ulna = read_bone(ul, scale, sub)
    # The manske pairs are distal segments whose bones nearly touch at the distal radioulnar
    # joint: use their proximal part (3 to 5 mm gap) and thinner solids there.
    span = {"P": 0.55, "D": 0.45} if axis is None else {"P": 0.85, "D": 0.7}
    thicknesses = (1.3, 3.0) if axis is None else (0.3, 0.6)
    mid_width = 7.0 if axis is None else 3.0
    lms, _ = facing_landmarks(radius, ulna, span, "R_", "U_", axis)
    lms["MID_R"] = 0.5 * (lms["R_P"] + lms["R_D"])
    lms["MID_U"] = 0.5 * (lms["U_P"] + lms["U_D"])
    pr, pu = producer(radius), producer(ulna)
    lp = producer(landmarks(lms))
    sheet = simple.LigamentSheet(BoneA=pr, BoneB=pu, Landmarks=lp, LigamentName="CB",
                                 BoneALandmark1="R_P", BoneALandmark2="R_D",
                                 BoneBLandmark1="U_P", BoneBLandmark2="U_D")
    s = lm.fetch(sheet, "LigamentSheet on %s" % name)
    pts = points_of(s)
    contact = np.array([s.GetPointData().GetArray("BoneContact").GetValue(i)
                        for i in range(s.GetNumberOfPoints())])
    vid = np.array([s.GetPointData().GetArray("BoneVertexId").GetValue(i)
                    for i in range(s.GetNumberOfPoints())])
    for code, bone in ((1, radius), (2, ulna)):
        refined = lm.fetch(sheet, "LigamentSheet %s bone %d" % (name, code), port=code)
        bp = points_of(refined)
        check(np.array_equal(bp[:bone.GetNumberOfPoints()], points_of(bone)),
              "%s: the refined bone changed the input's vertices" % name)
        sel = contact == code
        check(sel.sum() >= 2, "%s: too few contact vertices on bone %d" % (name, code))
        check(np.all(vid[sel] >= 0), "%s: contact vertex without bone vertex id" % name)
        check(np.all(bp[vid[sel]] == pts[sel]), "%s: a contact vertex is not a bone vertex" % name)
    # Not through either bone: the fibres (one per contact column, every 0.2 mm) and the
    # interior vertices.
    ia = np.where(contact == 1)[0]
    ib = np.where(contact == 2)[0]
    if closed:
        for bone in (radius, ulna):
            fibres = [pts[a_i] + t * (pts[b_i] - pts[a_i]) for a_i, b_i in zip(ia, ib)
                      for t in np.linspace(0, 1, int(np.linalg.norm(pts[b_i] - pts[a_i]) / 0.2) + 2)]
            d = depth(bone, fibres)
            check(d <= 0.05, "%s: the sheet enters a bone by %.3f mm" % (name, d))
    interior = pts[contact == 0]
    if closed:
        for bone in (radius, ulna):
            check(inside_count(bone, interior) == 0, "%s: interior sheet vertex inside a bone" % name)
    width = s.GetFieldData().GetArray("WidthA").GetValue(0)
    close(width, np.linalg.norm(lms["R_P"] - lms["R_D"]), 3.0, "%s: realised width" % name)

    # Solid: closed, manifold; volume = area x thickness within 2 %.
    for t in thicknesses:
        solid = lm.fetch(simple.ExtrudeLigament(Input=sheet, Thickness=t), "Extrude %s" % name)
        check(edge_counts(solid) == (0, 0), "%s: solid not closed/manifold: %s"
              % (name, edge_counts(solid)))
        mp = vtkMassProperties()
        mp.SetInputData(solid)
        mp.Update()
        area = solid.GetFieldData().GetArray("SheetArea").GetValue(0)
        close(mp.GetVolume() / (area * t), 1.0, 0.02, "%s: volume / (area x %g)" % (name, t))
        check(solid.GetFieldData().GetArray("Volume").GetValue(0) > 0, "outward orientation")
    # Conformed to the bones: no solid vertex inside either, the thickness kept.
    conformed = lm.fetch(simple.ExtrudeLigament(Input=sheet, BoneA=simple.OutputPort(sheet, 1),
                                                BoneB=simple.OutputPort(sheet, 2),
                                                Thickness=thicknesses[0]), "conformed %s" % name)
    check(edge_counts(conformed) == (0, 0), "%s: conformed solid not closed" % name)
    if closed:
        for bone in (radius, ulna):
            d = depth(bone, points_of(conformed))
            check(d <= 0.05, "%s: the conformed solid enters a bone by %.3f mm" % (name, d))
    close(conformed.GetFieldData().GetArray("MeasuredThickness").GetValue(0), thicknesses[0],
          0.01 * thicknesses[0], "%s: measured thickness" % name)

    # Tetrahedra (TetGen, ratio bound 1.5): none inverted, volume kept, contact nodes carried,
    # at least 99 % of the tetrahedra within the bound. On these curved, snapped sheets plain
    # TetGen leaves 10-18 % of the (boundary) tetrahedra above it; the filter's quality
    # remeshing (AutoRemesh: the surface at half the thickness, contact vertices kept, -Y)
    # brings that under 1 % (README, Limits).
    solid = simple.ExtrudeLigament(Input=sheet, Thickness=thicknesses[0])
    tets = lm.fetch(simple.TetrahedralizeLigament(Input=solid, MaxRadiusEdgeRatio=1.5),
                    "TetrahedralizeLigament on %s" % name)
    vol, rer = tet_quality(tets)
    check(vol.min() > 0, "%s: inverted tetrahedra" % name)
    tfd = tets.GetFieldData()
    # The tets fill the surface TetGen got exactly; remeshing that surface moved it off the
    # curved solid by a little (0.1 % of the volume at most).
    close(vol.sum(), tfd.GetArray("SurfaceVolume").GetValue(0), 1e-5 * vol.sum(),
          "%s: tet volume" % name)
    close(vol.sum(), lm.fetch(solid).GetFieldData().GetArray("Volume").GetValue(0),
          1e-3 * vol.sum(), "%s: tet volume against the solid's" % name)
    close(tfd.GetArray("MaxRadiusEdgeRatio").GetValue(0), rer.max(), 1e-9, "reported max ratio")
    above = float((rer > 1.5 * (1 + 1e-9)).mean())
    check(above <= 0.01, "%s: %.2f %% of the tetrahedra above the bound 1.5" % (name, 100 * above))
    close(tfd.GetArray("ShareAboveRadiusEdgeBound").GetValue(0), above, 1e-12,
          "%s: reported share above the bound" % name)
    check(tfd.GetArray("FirstPassShareAboveBound").GetValue(0) > 0.01 and
          tfd.GetArray("SurfaceRemeshed").GetValue(0) == 1,
          "%s: plain TetGen met the bound here: the note above is out of date" % name)
    tc = tets.GetPointData().GetArray("BoneContact")
    tp = points_of(tets)
    nodes = {tuple(tp[i]) for i in range(len(tp)) if tc.GetValue(i) == 1}
    for i in np.where(contact == 1)[0]:
        check(tuple(pts[i]) in nodes, "%s: contact vertex lost by TetGen" % name)
    print("%s: %d tets, radius-edge ratio max %.2f, %.2f %% above 1.5 (%.1f %% before the "
          "quality remeshing), min dihedral %.1f deg" % (
              name, len(vol), rer.max(), 100.0 * above,
              100.0 * tfd.GetArray("FirstPassShareAboveBound").GetValue(0),
              tfd.GetArray("MinDihedralAngle").GetValue(0)))

    # Mid-point mode along the main axis (an AB-like 7 mm attachment; 3 mm on the short
    # manske segments).
    axes = {} if axis is None else {"ComputeBoneAxes": 0, "BoneAAxis": axis, "BoneBAxis": axis}
    mid = lm.fetch(simple.LigamentSheet(BoneA=pr, BoneB=pu, Landmarks=lp, EndPointMode=1,
                                        BoneAMidLandmark="MID_R", BoneBMidLandmark="MID_U",
                                        BoneAWidth=mid_width, BoneBWidth=mid_width, **axes),
                   "mid-point LigamentSheet on %s" % name)
    close(mid.GetFieldData().GetArray("WidthA").GetValue(0), mid_width, 3.0,
          "%s: mid-point width" % name)
    print("%s: %d sheet vertices, width %.2f mm, length %.2f mm" % (
        name, s.GetNumberOfPoints(), width, s.GetFieldData().GetArray("Length").GetValue(0)))


def main():
    simple = setup()
    for case in CASES:
        check_case(simple, *case)

    # Non-manifold coarse OpenSim bones (x1000, not refined): accepted with projected contact
    # points (ContactVertices 2), which then lie on the bone surfaces.
    radius = read_bone("opensim/r_radius.vtp", 1000.0)
    ulna = read_bone("opensim/r_ulna.vtp", 1000.0)
    lms, _ = facing_landmarks(radius, ulna, {"P": 0.6, "D": 0.5}, "R_", "U_")
    pr, pu, lp = producer(radius), producer(ulna), producer(landmarks(lms))
    s = lm.fetch(simple.LigamentSheet(BoneA=pr, BoneB=pu, Landmarks=lp, ContactVertices=2,
                                      BoneALandmark1="R_P", BoneALandmark2="R_D",
                                      BoneBLandmark1="U_P", BoneBLandmark2="U_D"))
    loc = vtkCellLocator()
    loc.SetDataSet(radius)
    loc.BuildLocator()
    contact = s.GetPointData().GetArray("BoneContact")
    for i in range(s.GetNumberOfPoints()):
        if contact.GetValue(i) == 1:
            cp = [0.0, 0.0, 0.0]
            d2 = mutable(0.0)
            loc.FindClosestPoint(s.GetPoint(i), cp, reference(0), reference(0), d2)
            check(float(d2) < 1e-12, "unsnapped contact point off the non-manifold bone")

    # The same bones left in metres are refused with the units advice.
    raw = producer(read_bone("opensim/r_radius.vtp", 1.0))
    try:
        lm.update(simple.LigamentSheet(BoneA=raw, BoneB=pu, Landmarks=lp,
                                       BoneALandmark1="R_P", BoneALandmark2="R_D",
                                       BoneBLandmark1="U_P", BoneBLandmark2="U_D"))
        raise AssertionError("metre-scaled bone accepted")
    except lm.LigamentError as e:
        check("metres" in str(e), "units advice missing: %s" % e)


run_main(main)
