"""Helpers of the scripts that run inside the real ParaView GUI (paraview --script=...,
under Xvfb): Qt access through PyQt5 (Debian python3-pyqt5, the same Qt 5 as ParaView),
the demo pipeline, image comparison with a tolerance, and a clean exit status."""

import os
import sys

import numpy as np

import ligament_modeling as lm

TMP = os.environ.get("LIGAMENT_TEST_TMP", ".")
BASELINES = os.path.join(lm.project_root(), "Testing", "Baselines")
DEMO = os.path.join(lm.project_root(), "Data", "demo")


def qt():
    """(QApplication, the ParaView main window) of the running GUI."""
    from PyQt5.QtWidgets import QApplication, QMainWindow
    app = QApplication.instance()
    windows = [w for w in QApplication.topLevelWidgets() if isinstance(w, QMainWindow)]
    if app is None or not windows:
        raise RuntimeError("no ParaView main window: run this script with paraview --script")
    return app, windows[0]


_closer = None


def _close_modal_dialogs():
    """ParaView opens modal dialogs from timers at start-up (the welcome dialog); in a test
    they would wait for a click forever. A Qt timer closes any modal dialog and says so."""
    global _closer
    from PyQt5.QtCore import QTimer
    from PyQt5.QtWidgets import QApplication

    def close():
        w = QApplication.activeModalWidget()
        if w is not None:
            print("closing modal dialog: %s" % w.windowTitle(), flush=True)
            w.close()
    if _closer is None:
        _closer = QTimer()
        _closer.timeout.connect(close)
        _closer.start(200)


def process_events(n=20):
    """Let the GUI handle its queued events (repaint panels, show messages)."""
    from PyQt5.QtWidgets import QApplication
    _close_modal_dialogs()
    for _ in range(n):
        QApplication.processEvents()


def widgets_of_class(root, class_name):
    from PyQt5.QtWidgets import QWidget
    return [w for w in root.findChildren(QWidget) if w.metaObject().className() == class_name]


def output_messages_text():
    """Everything the Output Messages window (pqOutputWidget) shows: its message list and
    text views."""
    from PyQt5.QtWidgets import QAbstractItemView, QPlainTextEdit, QTextEdit
    _, win = qt()
    texts = []
    for ow in widgets_of_class(win, "pqOutputWidget") or []:
        for te in ow.findChildren(QTextEdit) + ow.findChildren(QPlainTextEdit):
            texts.append(te.toPlainText())
        for view in ow.findChildren(QAbstractItemView):
            model = view.model()
            if model is None:
                continue
            stack = [(r, None) for r in range(model.rowCount())]
            while stack:
                r, parent = stack.pop()
                idx = model.index(r, 0) if parent is None else model.index(r, 0, parent)
                texts.append(str(model.data(idx)))
                stack.extend((k, idx) for k in range(model.rowCount(idx)))
    return "\n".join(texts)


def demo_pipeline(simple):
    """The demo readers and the IOM Ligaments filter on them (landmark mode)."""
    read = lambda n, name: simple.XMLPolyDataReader(registrationName=name,
                                                    FileName=[os.path.join(DEMO, n)])
    radius = read("demo01_radius.vtp", "demo01_radius.vtp")
    ulna = read("demo01_ulna.vtp", "demo01_ulna.vtp")
    marks = read("demo01_landmarks.vtp", "demo01_landmarks.vtp")
    iom = simple.IOMLigaments(registrationName="IOMLigaments1", Radius=radius, Ulna=ulna,
                              Landmarks=marks)
    return radius, ulna, marks, iom


def read_png(path):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    if img.GetNumberOfPoints() == 0:
        raise RuntimeError("cannot read image %s" % path)
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars())
    return a.reshape(h, w, -1)[:, :, :3].astype(int)


def image_difference(test, baseline, threshold=40):
    """(fraction of pixels whose largest channel differs by more than `threshold`, mean
    absolute difference) of two images of the same size (else (1.0, 255))."""
    a, b = read_png(test), read_png(baseline)
    if a.shape != b.shape:
        return 1.0, 255.0
    d = np.abs(a - b).max(axis=2)
    return float((d > threshold).mean()), float(np.abs(a - b).mean())


def compare_with_baseline(image, name, max_fraction=0.01, max_mean=2.0):
    """Compares `image` with Testing/Baselines/NAME; with LIGAMENT_UPDATE_BASELINES=1 the
    baseline is (re)written instead. Returns (fraction, mean); raises when too different."""
    baseline = os.path.join(BASELINES, name)
    if os.environ.get("LIGAMENT_UPDATE_BASELINES") == "1":
        import shutil
        shutil.copyfile(image, baseline)
        print("baseline written: %s" % baseline, flush=True)
    if not os.path.exists(baseline):
        raise RuntimeError("no baseline %s (run with LIGAMENT_UPDATE_BASELINES=1 once)" % baseline)
    frac, mean = image_difference(image, baseline)
    print("image %s vs baseline %s: %.4f of the pixels differ, mean difference %.3f"
          % (image, name, frac, mean), flush=True)
    if frac > max_fraction or mean > max_mean:
        raise AssertionError("%s differs from the baseline %s: %.4f of the pixels (max %g), mean "
                             "%.3f (max %g)" % (image, name, frac, max_fraction, mean, max_mean))
    return frac, mean


def run(fn, name):
    """Runs fn() inside the GUI; prints NAME PASSED, or the failure and exits status 1."""
    try:
        fn()
        print("%s PASSED" % name, flush=True)
    except Exception as e:  # noqa: BLE001 - report every failure, end the GUI with status 1
        import traceback
        traceback.print_exc()
        print("%s FAILED: %s" % (name, e), flush=True)
        sys.stdout.flush()
        os._exit(1)


# Inside the GUI, close start-up dialogs from the first event-loop turn on.
try:
    _close_modal_dialogs()
except ImportError:  # not inside the GUI (no PyQt5): nothing to close
    pass
