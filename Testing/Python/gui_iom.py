"""Run by CTest inside the real ParaView GUI (xvfb-run paraview --script=... --exit).

1. The plugin loads in the GUI; IOM Ligaments runs on the demo data (5 ligaments); the
   bones, landmarks and ligaments are rendered with a fixed camera, and the screenshot is
   compared with Testing/Baselines/gui_iom.png with a tolerance (a picture without the
   ligaments must fail the same comparison: the check can fail).
2. A filter error raised in the GUI (Ligament Sheet with a label that is not in the
   landmarks) appears in the Output Messages window with the filter's message.
Prints "GUI IOM test PASSED", or exits the GUI with status 1.
"""

import os

import gui_testing as gt
import ligament_modeling as lm
from ligament_modeling.display import show_demo


def main():
    lm.load_plugin()
    from paraview import simple

    radius, ulna, marks, iom = gt.demo_pipeline(simple)
    data = lm.fetch(iom, "IOMLigaments")
    names = [data.GetMetaData(i).Get(data.NAME()) for i in range(data.GetNumberOfBlocks())]
    assert names == ["CB", "AB", "DOAC", "DOB", "POC"], names

    view = simple.GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    show_demo(simple, view, (radius, ulna), marks, iom)
    view.CameraParallelProjection = 0
    simple.GetActiveCamera().Zoom(2.2)  # the middle of the forearm: CB, AB, DOAC
    simple.Render(view)

    out = os.path.join(gt.TMP, "gui_iom.png")
    simple.SaveScreenshot(out, view, ImageResolution=[600, 600])
    gt.compare_with_baseline(out, "gui_iom.png")

    # The comparison must reject a wrong picture: the same view without the ligaments.
    simple.Hide(iom, view)
    wrong = os.path.join(gt.TMP, "gui_iom_without_ligaments.png")
    simple.SaveScreenshot(wrong, view, ImageResolution=[600, 600])
    frac, mean = gt.image_difference(wrong, os.path.join(gt.BASELINES, "gui_iom.png"))
    print("without the ligaments: %.4f of the pixels differ (mean %.3f)" % (frac, mean), flush=True)
    assert frac > 0.02, "the image comparison does not see missing ligaments"
    simple.Show(iom, view)

    # An error in the GUI goes to the Output Messages window with the filter's message.
    from vtkmodules.vtkCommonCore import vtkOutputWindow
    print("output window: %s" % vtkOutputWindow.GetInstance().GetClassName(), flush=True)
    bad = simple.LigamentSheet(registrationName="BadSheet", BoneA=radius, BoneB=ulna,
                               Landmarks=marks, BoneALandmark1="NO_SUCH_LABEL")
    bad.UpdatePipeline()
    gt.process_events()
    text = gt.output_messages_text()
    expected = "landmark 'NO_SUCH_LABEL' (BoneALandmark1) is not in the Landmarks input"
    assert expected in text, "Output Messages lack the filter's message; they show:\n%s" % text[-2000:]
    line = [l for l in text.splitlines() if "NO_SUCH_LABEL" in l][0]
    print("Output Messages show: %s" % line.strip(), flush=True)


gt.run(main, "GUI IOM test")
