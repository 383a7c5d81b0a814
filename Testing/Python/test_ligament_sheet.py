"""LigamentSheet and ExtrudeLigament through paraview.simple on two parallel cylinders,
where width, length, contact lines and volume are known; and the filters' error messages."""

import numpy as np

import ligament_modeling as lm
from ligament_testing import (check, close, cylinder, landmarks, points_of, polydata,
                              producer, run_main, setup, tet_quality)

RA, RB, D, H = 8.0, 7.0, 30.0, 100.0


def main():
    simple = setup()
    a = producer(polydata(*cylinder(0, RA, H, 96, 200)))
    b = producer(polydata(*cylinder(D, RB, H, 96, 200, np.pi)))
    lms = producer(landmarks({
        "CBP_R": (RA, 0, 55), "CBD_R": (RA, 0, 45), "CBP_U": (D - RB, 0, 55),
        "CBD_U": (D - RB, 0, 45), "MID_R": (RA, 0, 50), "MID_U": (D - RB, 0, 50),
        "FAR": (RA + 25, 0, 50)}))

    sheet = simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, LigamentName="CB",
                                 BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                 BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U")
    s = lm.fetch(sheet)
    check(s.GetNumberOfPoints() == 120, "10 x 12 samples expected, got %d" % s.GetNumberOfPoints())
    fd = s.GetFieldData()
    close(fd.GetArray("Length").GetValue(0), D - RA - RB, 1e-9, "Length")
    close(fd.GetArray("WidthA").GetValue(0), 10.0, 1e-9, "WidthA")  # contact points inserted
    close(fd.GetArray("MaxContactShift").GetValue(0), 0.0, 1e-12, "no fibre enters a bone")
    check(fd.GetAbstractArray("LigamentName").GetValue(0) == "CB", "LigamentName")
    contact = np.array([s.GetPointData().GetArray("BoneContact").GetValue(i)
                        for i in range(s.GetNumberOfPoints())])
    vid = np.array([s.GetPointData().GetArray("BoneVertexId").GetValue(i)
                    for i in range(s.GetNumberOfPoints())])
    # Contact vertices are vertices of the refined bones (outputs 1 and 2): the input's
    # vertices first, unchanged, then the inserted contact points.
    pa0 = points_of(a.GetClientSideObject().GetOutputDataObject(0))
    pts = points_of(s)
    check((contact == 1).sum() == 10 and (contact == 2).sum() == 10, "contact counts")
    for port, code in ((1, 1), (2, 2)):
        refined = lm.fetch(sheet, "LigamentSheet bone %d" % port, port=port)
        pr = points_of(refined)
        check(np.all(pr[vid[contact == code]] == pts[contact == code]),
              "contact vertices are vertices of the refined bone %d" % port)
        flags = np.array([refined.GetPointData().GetArray("LigamentContact").GetValue(i)
                          for i in range(refined.GetNumberOfPoints())])
        check(set(np.nonzero(flags)[0]) == set(vid[contact == code]), "LigamentContact marks them")
    pr = points_of(lm.fetch(sheet, port=1))
    check(np.array_equal(pr[:len(pa0)], pa0), "the original vertices keep their ids")
    # The paper's snapping: existing bone vertices (the 0.5 mm rings bound the width).
    snapped = lm.fetch(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, ContactVertices=1,
                                            BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                            BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U"))
    sid = np.array([snapped.GetPointData().GetArray("BoneVertexId").GetValue(i)
                    for i in range(snapped.GetNumberOfPoints())])
    check(np.all(pa0[sid[contact == 1]] == points_of(snapped)[contact == 1]),
          "snapped contact vertices are input bone A vertices")

    # Mid-point mode with a width gives the same sheet.
    mid = simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, EndPointMode=1,
                               BoneAMidLandmark="MID_R", BoneBMidLandmark="MID_U",
                               BoneAWidth=10.0, BoneBWidth=10.0)
    m = lm.fetch(mid)
    check(np.abs(points_of(m) - pts).max() < 1e-9, "mid-point mode differs from four-landmark mode")

    # Solid: volume = area x thickness (flat sheet: exact).
    solid = lm.fetch(simple.ExtrudeLigament(Input=sheet, Thickness=1.3))
    sfd = solid.GetFieldData()
    close(sfd.GetArray("Volume").GetValue(0), sfd.GetArray("SheetArea").GetValue(0) * 1.3, 1e-6,
          "Volume")
    check(solid.GetPointData().GetArray("BoneContact") is not None, "BoneContact kept")

    # Tetrahedra: none inverted, the requested radius-edge ratio met, volume kept, and the
    # bone-contact nodes carried over.
    for ratio in (1.5, 2.0):
        tets = lm.fetch(simple.TetrahedralizeLigament(Input=simple.ExtrudeLigament(
            Input=sheet, Thickness=1.3), MaxRadiusEdgeRatio=ratio))
        vol, rer = tet_quality(tets)
        check(vol.min() > 0, "inverted tetrahedra")
        check(rer.max() <= ratio + 1e-9, "radius-edge ratio %g above %g" % (rer.max(), ratio))
        close(vol.sum(), sfd.GetArray("Volume").GetValue(0), 1e-9, "tet volume")
        tc = tets.GetPointData().GetArray("BoneContact")
        tp = points_of(tets)
        for code in (1, 2):
            nodes = {tuple(tp[i]) for i in range(len(tp)) if tc.GetValue(i) == code}
            for i in np.where(contact == code)[0]:
                check(tuple(pts[i]) in nodes, "contact vertex %d lost by TetGen" % i)

    # Errors: a clear LigamentError each, never a crash.
    def expect_error(proxy, words):
        try:
            lm.update(proxy)
        except lm.LigamentError as e:
            for w in words:
                check(w in str(e), "message %r lacks %r" % (str(e), w))
            return
        raise AssertionError("no error for %s" % words)

    expect_error(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, BoneALandmark1="NOPE",
                                      BoneALandmark2="CBD_R", BoneBLandmark1="CBP_U",
                                      BoneBLandmark2="CBD_U"), ["'NOPE'", "CBP_R"])
    # The proxy's defaults are the IOM's CB labels (drop-downs of the landmark labels); an
    # emptied label is refused naming the property.
    expect_error(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, BoneALandmark1=""),
                 ["BoneALandmark1", "not set"])
    expect_error(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, BoneALandmark1="FAR",
                                      BoneALandmark2="CBD_R", BoneBLandmark1="CBP_U",
                                      BoneBLandmark2="CBD_U"), ["FAR", "mm from BoneA"])
    expect_error(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, EndPointMode=1,
                                      BoneAMidLandmark="MID_R", BoneBMidLandmark="MID_U",
                                      BoneAWidth=0.0), ["width"])
    expect_error(simple.ExtrudeLigament(Input=sheet, Thickness=0.0), ["Thickness"])
    expect_error(simple.ExtrudeLigament(Input=sheet, Thickness=-2.0), ["Thickness"])
    empty = producer(polydata(np.zeros((0, 3)), []))
    expect_error(simple.LigamentSheet(BoneA=empty, BoneB=b, Landmarks=lms,
                                      BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                      BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U"),
                 ["BoneA is empty"])
    p, t = cylinder(0, RA, H, 96, 200)
    metres = producer(polydata(p / 1000.0, t))
    expect_error(simple.LigamentSheet(BoneA=metres, BoneB=b, Landmarks=lms,
                                      BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                      BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U"),
                 ["metres"])
    p2 = p.copy()
    p2[7, 0] = np.nan
    expect_error(simple.LigamentSheet(BoneA=producer(polydata(p2, t)), BoneB=b, Landmarks=lms,
                                      BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                      BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U"),
                 ["NaN"])
    nolabel = producer(polydata(np.array([[RA, 0, 50.0]]), []))
    expect_error(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=nolabel,
                                      BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                      BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U"),
                 ["Label"])
    # Wrong side: landmarks on the far side of bone A -> the sheet would pass through it.
    wrong = producer(landmarks({"P_R": (-RA, 0, 55), "D_R": (-RA, 0, 45),
                                "P_U": (D - RB, 0, 55), "D_U": (D - RB, 0, 45)}))
    expect_error(simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=wrong, BoneALandmark1="P_R",
                                      BoneALandmark2="D_R", BoneBLandmark1="P_U",
                                      BoneBLandmark2="D_U"), ["pass through BoneA"])


run_main(main)
