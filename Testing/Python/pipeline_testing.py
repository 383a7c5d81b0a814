"""Helpers of the patient-pipeline tests (test_pipeline_*.py, mpi_cohort.py): SYNTHETIC training
folders and patients from ligament_modeling.demo_bones, and running the command-line tools as
child processes (pvpython, the environment CTest gives: LIGAMENT_PLUGIN, PYTHONPATH)."""

import os
import shutil
import subprocess
import sys

import numpy as np
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

import ligament_modeling as lm
from ligament_modeling import demo_bones
from ligament_modeling.definition import load_definition
from ligament_modeling.pipeline import child_environment
from ligament_modeling import landmarks as lmio
from ligament_testing import polydata

SRC = lm.project_root()
TOOLS = os.path.join(SRC, "Python")
DEFINITION = load_definition()
# Fast model building (BuildShapeModel), the tools' defaults.
FAST_ATLAS = ["--rank", "40", "--iterations", "10,15,20,30"]
MIRROR = np.diag([-1.0, 1.0, 1.0])   # demo frame: x lateral, so mirroring x = the other arm


def write_mesh(path, points, triangles):
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(polydata(points, triangles))
    w.SetDataModeToBinary()
    if not w.Write():
        raise RuntimeError("could not write %s" % path)
    return path


def anterior_bump(bone, points):
    """A smooth 5 mm bump towards anterior (+y) on the lateral side of the proximal shaft (the
    side away from the other bone): an asymmetry the synthetic bones lack (they are almost
    symmetric front to back, so a mirrored bone fits nearly as well rotated), so that a left
    and a right bone can be told apart. Demo frame: radius at x > 0, ulna at x < 0."""
    c = np.array([19.0, 5.0, 170.0]) if bone == "radius" else np.array([-19.0, 5.0, 190.0])
    w = np.exp(-np.sum((points - c) ** 2, axis=1) / 12.0 ** 2)
    return points + 5.0 * np.outer(w, [0.0, 1.0, 0.0])


def bone_geometry(forearm, bone, mirror=False, transform=None, feature=None):
    """(points, triangles) of a synthetic bone, with feature(bone, points) added if given (e.g.
    anterior_bump); mirrored in x (a left bone) with the triangles reversed so that they stay
    outward; then transform(points) if given."""
    b = forearm.bone(bone)
    pts, tris = np.asarray(b.points, float), np.asarray(b.triangles)
    if feature is not None:
        pts = feature(bone, pts)
    if mirror:
        pts, tris = pts @ MIRROR, tris[:, ::-1]
    if transform is not None:
        pts = transform(pts)
    return pts, tris


def truth_landmarks(forearm, bone, mirror=False, transform=None, definition=DEFINITION,
                    feature=None):
    """{label: point} of the definition's landmarks on the bone (the generator's crest points,
    exactly on the mesh), mirrored / transformed like bone_geometry."""
    out = {}
    for label, b, pct in definition.landmark_specs():
        if b == bone:
            p = np.asarray(demo_bones.crest_landmark(forearm.bone(bone), pct)["point"], float)
            if feature is not None:
                p = feature(bone, p[None, :])[0]
            if mirror:
                p = p @ MIRROR
            if transform is not None:
                p = transform(p[None, :])[0]
            out[label] = p
    return out


def write_training(folder, forearms, left_bones=("radius",), definition=DEFINITION,
                   landmark_format="csv", feature=None):
    """<subject>_right_<bone>.vtp + _landmarks.<fmt> for every subject and bone, and mirrored
    copies <subject>m_left_<bone> for the bones in left_bones."""
    os.makedirs(folder, exist_ok=True)
    for fa in forearms:
        for bone in ("radius", "ulna"):
            sides = [("right", False)] + ([("left", True)] if bone in left_bones else [])
            for side, mirror in sides:
                subject = fa.subject + ("m" if mirror else "")
                stem = os.path.join(folder, "%s_%s_%s" % (subject, side, bone))
                write_mesh(stem + ".vtp", *bone_geometry(fa, bone, mirror, feature=feature))
                lmio.write_landmarks(stem + "_landmarks." + landmark_format,
                                     truth_landmarks(fa, bone, mirror, definition=definition,
                                                     feature=feature))
    return folder


def write_patient(folder, forearm, name, mirror=False, transform=None, side=None, feature=None):
    """<name>_[<side>_]radius.vtp and ..._ulna.vtp of one synthetic patient; returns
    {bone: path}."""
    os.makedirs(folder, exist_ok=True)
    out = {}
    for bone in ("radius", "ulna"):
        stem = "%s_%s%s" % (name, (side + "_") if side else "", bone)
        out[bone] = write_mesh(os.path.join(folder, stem + ".vtp"),
                               *bone_geometry(forearm, bone, mirror, transform, feature))
    return out


def executable(name):
    env = {"pvpython": "LIGAMENT_PVPYTHON", "pvbatch": "LIGAMENT_PVBATCH"}[name]
    return os.environ.get(env) or shutil.which(name) or name


def run_tool(script, args, env=None, launcher=None, timeout=600):
    """Run Python/<script> with pvpython (or launcher + [script, args]); returns
    (exit status, stdout, stderr), echoing both for the test log."""
    cmd = (launcher or [executable("pvpython")]) + [os.path.join(TOOLS, script)] + list(args)
    full_env = child_environment()   # without pvpython's MPI singleton variables
    full_env.update(env or {})
    p = subprocess.run(cmd, capture_output=True, text=True, env=full_env, timeout=timeout)
    sys.stdout.write("$ %s\n%s" % (" ".join(cmd), p.stdout))
    if p.stderr:
        sys.stdout.write("[stderr]\n%s" % p.stderr)
    sys.stdout.flush()
    return p.returncode, p.stdout, p.stderr


def read_csv_landmarks(path):
    """{label: (point, bone, sd)} of a patient's landmarks.csv."""
    import csv
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {r["label"]: (np.array([float(r[k]) for k in "xyz"]), r["bone"], float(r["sd_mm"]))
            for r in rows}


def leftovers(folder):
    """Hidden partial / temporary entries anywhere under folder (should be none)."""
    bad = []
    for root, dirs, files in os.walk(folder):
        for n in dirs + files:
            if n.startswith(".") and (".partial-" in n or ".tmp-" in n or ".old-" in n):
                bad.append(os.path.join(root, n))
    return bad
