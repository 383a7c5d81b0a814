"""Python tracing: what a user does in the GUI traces to paraview.simple code that replays in
pvbatch to the same result.

Records a trace (paraview.smtrace) of the GUI's way of applying the filters on the demo
data: each filter is created with its inputs only (RegisterPipelineProxy), then its
properties are changed and applied (PropertiesModified, as the Properties panel's Apply
does). The trace is saved, replayed in pvbatch (a subprocess, trace_replay.py), and every
output (points, cells) must equal the direct result. The committed trace
Testing/Python/trace_iom_ligaments.py (recorded the same way, the demo folder replaced by
the placeholder LIGAMENT_DEMO_DIR) is replayed too.
"""

import os
import subprocess
import sys
import tempfile

import numpy as np

import ligament_testing as lt
import ligament_modeling as lm

simple = lt.setup()
from paraview import smtrace  # noqa: E402

check = lt.check
HERE = os.path.dirname(os.path.abspath(__file__))
DEMO = os.path.join(lm.project_root(), "Data", "demo")
COMMITTED = os.path.join(HERE, "trace_iom_ligaments.py")
SOURCES = ["LigamentSheet1", "ExtrudeLigament1", "IOMLigaments1"]
sys.path.insert(0, HERE)
import trace_replay  # noqa: E402


def apply(proxy, **props):
    """Changes properties and applies them, traced as the Properties panel's Apply."""
    item = smtrace.PropertiesModified(proxy)
    for k, v in props.items():
        setattr(proxy, k, v)
    item.finalize()
    proxy.UpdatePipeline()


def record():
    smtrace.start_trace()
    read = lambda n: simple.XMLPolyDataReader(registrationName=n, FileName=[os.path.join(DEMO, n)])
    radius, ulna = read("demo01_radius.vtp"), read("demo01_ulna.vtp")
    marks = read("demo01_landmarks.vtp")
    sheet = simple.LigamentSheet(registrationName="LigamentSheet1", BoneA=radius, BoneB=ulna,
                                 Landmarks=marks)
    apply(sheet, LigamentName="DOB", EndPointMode=1, BoneAMidLandmark="DOB_R",
          BoneBMidLandmark="DOB_U", BoneAWidth=4.4, BoneBWidth=4.4, InterBoneSamples=8)
    solid = simple.ExtrudeLigament(registrationName="ExtrudeLigament1", Input=sheet)
    apply(solid, Thickness=1.5)
    iom = simple.IOMLigaments(registrationName="IOMLigaments1", Radius=radius, Ulna=ulna,
                              Landmarks=marks)
    apply(iom, Ligaments=["CB", "POC"], Tetrahedralize=1)
    view = simple.GetActiveViewOrCreate("RenderView")
    shown = simple.Show(iom, view)
    shown.DiffuseColor = [0.1, 0.35, 0.9]
    text = smtrace.stop_trace()
    direct = {}
    for n in SOURCES:
        direct.update(trace_replay.arrays_of(n, lm.fetch(simple.FindSource(n), n)))
    return text, direct


def replay(trace_file, tmp, what):
    out = os.path.join(tmp, "replayed.npz")
    pvbatch = os.environ.get("PVBATCH", "pvbatch")
    proc = subprocess.run([pvbatch, "--force-offscreen-rendering", os.path.join(HERE, "trace_replay.py"),
                           trace_file, DEMO, out] + SOURCES,
                          capture_output=True, text=True, timeout=300)
    print(proc.stdout[-500:])
    check(proc.returncode == 0 and "Traceback" not in proc.stderr,
          "%s: pvbatch replay failed (status %d):\n%s" % (what, proc.returncode, proc.stderr[-3000:]))
    with np.load(out) as z:
        return {k: z[k] for k in z.files}


def same(a, b, what):
    check(sorted(a) == sorted(b), "%s: outputs %s vs %s" % (what, sorted(a), sorted(b)))
    for k in a:
        check(a[k].shape == b[k].shape and np.array_equal(a[k], b[k]),
              "%s: %s differs (%s vs %s)" % (what, k, a[k].shape, b[k].shape))


def main():
    text, direct = record()
    for needed in ("LigamentSheet(registrationName='LigamentSheet1'", "BoneAMidLandmark = 'DOB_R'",
                   "IOMLigaments(registrationName='IOMLigaments1'", "Ligaments = ['CB', 'POC']",
                   "Thickness = 1.5"):
        check(needed in text, "the trace lacks %r:\n%s" % (needed, text))
    check(direct["IOMLigaments1/CB/points"].shape[0] > 100, "too small a CB")
    tmp = tempfile.mkdtemp(prefix="trace_")
    recorded = os.path.join(tmp, "trace.py")
    portable = text.replace(DEMO, "LIGAMENT_DEMO_DIR")
    with open(recorded, "w") as f:
        f.write(portable)
    if os.environ.get("LIGAMENT_UPDATE_BASELINES") == "1":
        with open(COMMITTED, "w") as f:
            f.write(portable)
        print("committed trace written: %s" % COMMITTED)
    same(direct, replay(recorded, tmp, "recorded trace"), "recorded trace replayed in pvbatch")
    print("recorded trace (%d lines) replays in pvbatch to the same %d arrays"
          % (len(text.splitlines()), len(direct)))
    same(direct, replay(COMMITTED, tmp, "committed trace"), "committed trace replayed in pvbatch")
    print("committed trace %s replays to the same result" % os.path.basename(COMMITTED))


lt.run_main(main)
