"""Run by CTest inside the real ParaView GUI (xvfb-run paraview --script=... --exit): the
plugin loads in the GUI, the filters run on the demo data and render, and a screenshot is
written. Exits the GUI with status 1 on any failure (the test then fails)."""

import os
import sys

try:
    import ligament_modeling as lm
    lm.load_plugin()
    from paraview import servermanager as sm
    from paraview import simple

    demo = os.path.join(lm.project_root(), "Data", "demo")
    read = lambda n: simple.XMLPolyDataReader(FileName=[os.path.join(demo, n)])
    radius, ulna = read("demo01_radius.vtp"), read("demo01_ulna.vtp")
    marks = read("demo01_landmarks.vtp")
    sheet = simple.LigamentSheet(BoneA=radius, BoneB=ulna, Landmarks=marks, LigamentName="CB",
                                 BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
                                 BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U")
    tets = simple.TetrahedralizeLigament(Input=simple.ExtrudeLigament(Input=sheet))
    data = lm.fetch(tets)
    assert data.GetNumberOfCells() > 100, "too few tetrahedra: %d" % data.GetNumberOfCells()
    view = simple.GetActiveViewOrCreate("RenderView")
    for p in (radius, ulna):
        simple.Show(p, view)
    shown = simple.Show(tets, view)
    simple.ColorBy(shown, ("POINTS", "BoneContact"))
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, -600, 120], [0, 0, 120], [0, 0, 1]
    simple.ResetCamera(view)
    out = os.path.join(os.environ.get("LIGAMENT_TEST_TMP", "."), "gui_smoke.png")
    simple.SaveScreenshot(out, view, ImageResolution=[600, 600])
    assert os.path.getsize(out) > 5000, "screenshot too small"
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(out)
    r.Update()
    rng = r.GetOutput().GetPointData().GetScalars().GetRange(0)
    assert rng[1] - rng[0] > 50, "blank screenshot (value range %s)" % (rng,)
    print("GUI smoke test PASSED: %d tetrahedra, screenshot %s" % (data.GetNumberOfCells(), out),
          flush=True)
except Exception as e:  # noqa: BLE001 - report any failure and end the GUI with status 1
    import traceback
    traceback.print_exc()
    print("GUI smoke test FAILED: %s" % e, flush=True)
    os._exit(1)
