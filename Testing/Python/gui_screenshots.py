"""Screenshots of the real ParaView GUI with the plugin's panels (paraview --script=...
under Xvfb; Qt grab through PyQt5). Writes into $LIGAMENT_TEST_TMP:
  gui_main_window.png            the main window: pipeline, IOM Ligaments panel, the result
  gui_panel_iom_ligaments.png    the Properties panel of IOM Ligaments
  gui_panel_ligament_sheet.png   the Properties panel of Ligament Sheet (label drop-downs)
checks that each is a real picture (size, not blank) and, with LIGAMENT_UPDATE_BASELINES=1,
copies them to Testing/Baselines (the README shows those). Prints "GUI screenshots PASSED".
"""

import os
import shutil

import gui_testing as gt
import ligament_modeling as lm
from ligament_modeling.display import show_demo


def grab(widget, name):
    gt.process_events(40)
    path = os.path.join(gt.TMP, name)
    assert widget.grab().save(path), "cannot save %s" % path
    img = gt.read_png(path)
    h, w, _ = img.shape
    assert w > 200 and h > 200, "%s: %dx%d" % (name, w, h)
    assert img.max() - img.min() > 100, "%s is blank" % name
    print("%s: %dx%d" % (name, w, h), flush=True)
    if os.environ.get("LIGAMENT_UPDATE_BASELINES") == "1":
        shutil.copyfile(path, os.path.join(gt.BASELINES, name))
    return path


def panel_dock(win):
    from PyQt5.QtWidgets import QDockWidget
    panel = gt.widgets_of_class(win, "pqPropertiesPanel")[0]
    w = panel
    while w is not None and not isinstance(w, QDockWidget):
        w = w.parentWidget()
    return w or panel


def main():
    lm.load_plugin()
    from paraview import simple
    app, win = gt.qt()
    win.resize(1280, 960)
    radius, ulna, marks, iom = gt.demo_pipeline(simple)
    view = simple.GetActiveViewOrCreate("RenderView")
    show_demo(simple, view, (radius, ulna), marks, iom)
    simple.SetActiveSource(iom)
    simple.Render(view)
    grab(win, "gui_main_window.png")
    grab(panel_dock(win), "gui_panel_iom_ligaments.png")

    sheet = simple.LigamentSheet(registrationName="LigamentSheet1", BoneA=radius, BoneB=ulna,
                                 Landmarks=marks, LigamentName="CB")
    simple.Show(sheet, view)
    simple.SetActiveSource(sheet)
    simple.Render(view)
    grab(panel_dock(win), "gui_panel_ligament_sheet.png")


gt.run(main, "GUI screenshots")
