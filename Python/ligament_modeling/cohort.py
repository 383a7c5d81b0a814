"""SYNTHETIC demo cohort: training and held-out forearms with known truth.

THE DATA MADE HERE ARE SYNTHETIC (ligament_modeling.demo_bones: parametric shapes, not from
any person or image). The cohort exists so that the paper's protocol (atlas from training
subjects, landmark transfer to held-out ones, ligament meshes against a known truth) runs
without real data.

A cohort is n_training + n_heldout subjects of demo_bones.cohort_parameters(seed), a fixed
mix of right and left forearms. Left forearms are the generator's right forearm mirrored
across the sagittal plane (x -> -x) with every triangle's vertex order reversed, so that the
surfaces stay outward oriented. Files (H1's training-folder convention of the pipeline):

    training/<subject>_<side>_<bone>.vtp              bone surface (inline binary VTK XML)
    training/<subject>_<side>_<bone>_landmarks.csv    label,x,y,z of that bone's landmarks
    heldout/...                                       the same for the held-out subjects
    truth/<subject>_truth_<LIG>_solid.vtp             truth ligament of a held-out subject
    cohort.json                                       the manifest (seed, generator version,
                                                      subjects, split, sides, files)

The landmarks are the crest landmarks of demo_bones (on the mesh, on the interosseous crest
at the definition's percentage of bone length from the distal end); they are the truth of the
landmark errors.

Truth ligaments are made independently of the project's LigamentSheet / ExtrudeLigament code,
from the generator's *analytic* crest curves (not the meshes): the insertion segment on each
bone is the analytic crest between the two landmark heights (four-landmark ligaments) or
the crest over +/- width/2 along the length axis around the mid-point height (mid-point
ligaments); the ligament mid-surface is the ruled surface between the two segments (proximal
ends matched), sampled finely (truth_spacing, default 0.5 mm), thickened by +/- thickness/2
along its normals (the anatomy does not say on which side of the crest-to-crest surface the
membrane lies, so the truth is centred on it), and closed by side walls: a closed, manifold,
outward-oriented triangle surface.

Regenerate the committed cohort (byte for byte; see Data/demo/cohort/README.md):

    PYTHONPATH=Python pvpython Python/ligament_modeling/cohort.py --output Data/demo/cohort
"""

import json
import os
import sys

import numpy as np

try:
    from . import demo_bones as db
except ImportError:  # run as a script
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from ligament_modeling import demo_bones as db

__all__ = ["GENERATOR_VERSION", "DEFAULT_SEED", "plan", "subject_forearm", "mirror_points",
           "mirror_triangles", "side_landmarks", "insertion_curve", "truth_ligament",
           "write_cohort", "load_manifest"]

GENERATOR_VERSION = 1
DEFAULT_SEED = 2009
DEFAULT_TRAINING = 12
DEFAULT_HELDOUT = 3
SIDES = {"R": "right", "L": "left"}


def plan(n_training=DEFAULT_TRAINING, n_heldout=DEFAULT_HELDOUT, seed=DEFAULT_SEED):
    """The subjects: list of dicts subject, index, side ("R"/"L"), split. Training subjects
    alternate right/left (R first); held-out subjects alternate starting with R."""
    out = []
    for i in range(n_training + n_heldout):
        training = i < n_training
        k = i if training else i - n_training
        out.append({"subject": "synth%03d" % (i + 1), "index": i,
                    "side": "R" if k % 2 == 0 else "L",
                    "split": "training" if training else "heldout"})
    return out


def subject_forearm(entry, seed=DEFAULT_SEED):
    """The (right-handed, unmirrored) demo_bones forearm of a plan entry."""
    params = db.cohort_parameters(entry["index"] + 1, seed, prefix="synth")[entry["index"]]
    return db.make_forearm(params)


def mirror_points(points, side):
    """Mirror across the sagittal plane (x -> -x) for a left forearm."""
    p = np.array(points, float, copy=True)
    if side == "L":
        p[..., 0] = -p[..., 0]
    return p


def mirror_triangles(triangles, side):
    """Reverse the vertex order of each triangle of a mirrored (left) mesh: a reflection
    turns outward normals inward otherwise."""
    t = np.asarray(triangles, np.int64)
    return t[:, [0, 2, 1]].copy() if side == "L" else t.copy()


def side_landmarks(forearm, specs, side):
    """demo_bones crest landmarks, mirrored for a left forearm."""
    lms = db.landmarks(forearm, specs)
    for lmk in lms:
        lmk["point"] = mirror_points(lmk["point"], side)
        lmk["analytic_point"] = mirror_points(lmk["analytic_point"], side)
    return lms


# --------------------------------------------------------------------------------------
# truth ligaments (independent of LigamentSheet / ExtrudeLigament)

def insertion_curve(bone, t0, t1, n):
    """n points of the analytic interosseous crest of `bone` from length fraction t0 to t1."""
    t = np.linspace(float(t0), float(t1), int(n))
    return bone.surface_point(t, np.full_like(t, bone.crest_theta)).reshape(-1, 3)


def insertion_range(bone, lig, role_prefix, bone_length):
    """(t_proximal, t_distal) length fractions of a ligament's insertion on one bone."""
    marks = {l.role: l.percent / 100.0 for l in lig.landmarks}
    if lig.mode == "four_landmarks":
        return marks[role_prefix + "1"], marks[role_prefix + "2"]
    width = lig.width_a if role_prefix == "BoneA" else lig.width_b
    t = marks[role_prefix + "Mid"]
    half = 0.5 * width / bone_length
    return max(0.0, t + half), min(1.0, t - half)


def _spacing_count(length, spacing):
    return max(2, int(np.ceil(length / spacing)) + 1)


def truth_ligament(forearm, lig, side, spacing=0.5, thickness=None):
    """The truth solid of ligament `lig` (a definition.Ligament) on a demo_bones forearm
    (unmirrored), mirrored for side "L". Returns (points V x 3, triangles F x 3, info)."""
    thickness = float(lig.thickness if thickness is None else thickness)
    bones = {"BoneA": forearm.radius, "BoneB": forearm.ulna}
    ranges = {r: insertion_range(b, lig, r, b.length) for r, b in bones.items()}
    # along: proximal to distal on both bones; count from the longer insertion
    lens = []
    for r, b in bones.items():
        c = insertion_curve(b, *ranges[r], n=400)
        lens.append(float(np.linalg.norm(np.diff(c, axis=0), axis=1).sum()))
    n_along = _spacing_count(max(lens), spacing)
    ca = insertion_curve(bones["BoneA"], *ranges["BoneA"], n=n_along)
    cb = insertion_curve(bones["BoneB"], *ranges["BoneB"], n=n_along)
    ca, cb = mirror_points(ca, side), mirror_points(cb, side)
    across = float(np.max(np.linalg.norm(ca - cb, axis=1)))
    n_across = _spacing_count(across, spacing)
    s = np.linspace(0.0, 1.0, n_across)
    mid = (1 - s)[None, :, None] * ca[:, None, :] + s[None, :, None] * cb[:, None, :]
    # normals of the ruled surface (central differences on the grid)
    du = np.gradient(mid, axis=0)
    dv = np.gradient(mid, axis=1)
    nrm = np.cross(du, dv)
    nrm /= np.linalg.norm(nrm, axis=2, keepdims=True)
    na, nc = n_along, n_across
    bottom = mid - 0.5 * thickness * nrm
    top = mid + 0.5 * thickness * nrm
    points = np.vstack([bottom.reshape(-1, 3), top.reshape(-1, 3)])
    off = na * nc

    def vid(i, j, layer):
        return layer * off + i * nc + j

    tris = []
    for i in range(na - 1):
        for j in range(nc - 1):
            a, b, c, d = vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0)
            tris += [(a, c, b), (a, d, c)]                         # bottom, facing -n
            a, b, c, d = (x + off for x in (a, b, c, d))
            tris += [(a, b, c), (a, c, d)]                         # top, facing +n
    # side walls along the boundary loop of the grid, counter-clockwise in (i, j)
    loop = ([(i, 0) for i in range(na - 1)] + [(na - 1, j) for j in range(nc - 1)]
            + [(i, nc - 1) for i in range(na - 1, 0, -1)] + [(0, j) for j in range(nc - 1, 0, -1)])
    for k in range(len(loop)):
        p, q = loop[k], loop[(k + 1) % len(loop)]
        a, b = vid(*p, 0), vid(*q, 0)
        c, d = vid(*q, 1), vid(*p, 1)
        tris += [(a, b, c), (a, c, d)]
    triangles = np.array(tris, np.int64)
    vol = db.signed_volume(points, triangles)
    if vol < 0:
        triangles = triangles[:, [0, 2, 1]]
        vol = -vol
    info = {"ligament": lig.name, "side": side, "thickness_mm": thickness,
            "spacing_mm": spacing, "samples_along": na, "samples_across": nc,
            "insertion_fraction_BoneA": [float(v) for v in ranges["BoneA"]],
            "insertion_fraction_BoneB": [float(v) for v in ranges["BoneB"]],
            "insertion_length_BoneA_mm": lens[0], "insertion_length_BoneB_mm": lens[1],
            "volume_mm3": float(vol)}
    return points, triangles, info


# --------------------------------------------------------------------------------------
# writing (needs VTK)

def _polydata(points, triangles, fields):
    """A triangle vtkPolyData with float32 points (the cohort is stored in single precision,
    about 1e-5 mm at these coordinates, to halve the committed size) and field data."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray, vtkDoubleArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float32), deep=True))
    pd.SetPoints(pts)
    tri = np.asarray(triangles, np.int64)
    conn = np.hstack([np.full((len(tri), 1), 3, np.int64), tri]).ravel()
    cells = vtkCellArray()
    cells.SetCells(len(tri), numpy_to_vtkIdTypeArray(conn, deep=True))
    pd.SetPolys(cells)
    for key, value in fields.items():
        if isinstance(value, str):
            a = vtkStringArray()
            a.InsertNextValue(value)
        else:
            a = vtkDoubleArray()
            a.InsertNextValue(float(value))
        a.SetName(key)
        pd.GetFieldData().AddArray(a)
    return pd


def _write_polydata(polydata, path):
    """Inline binary VTK XML (appended mode does not read back here), 32-bit ids and the
    strongest zlib level: the committed cohort stays small. Atomic (temporary name, rename)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    from vtkmodules.vtkIOCore import vtkZLibDataCompressor
    tmp = db._atomic_target(path)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(tmp)
    w.SetInputData(polydata)
    w.SetDataModeToBinary()
    w.SetIdTypeToInt32()
    comp = vtkZLibDataCompressor()
    comp.SetCompressionLevel(9)
    w.SetCompressor(comp)
    if not w.Write():
        raise RuntimeError("could not write %s" % path)
    os.replace(tmp, path)


def _write_text(path, text):
    tmp = db._atomic_target(path)
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    os.replace(tmp, path)


def write_cohort(output, definition=None, seed=DEFAULT_SEED, n_training=DEFAULT_TRAINING,
                 n_heldout=DEFAULT_HELDOUT, truth_spacing=0.5, progress=print):
    """Write the cohort into `output` (training/, heldout/, truth/, cohort.json). Returns the
    manifest dict. Deterministic: the same arguments give byte-identical files."""
    from .definition import load_definition
    definition = definition if definition is not None and not isinstance(definition, str) \
        else load_definition(definition)
    specs = definition.landmark_specs()
    bone_names = definition.bones  # {"BoneA": "radius", "BoneB": "ulna"}
    folders = {k: os.path.join(output, k) for k in ("training", "heldout", "truth")}
    for f in folders.values():
        os.makedirs(f, exist_ok=True)
    subjects = []
    for entry in plan(n_training, n_heldout, seed):
        fa = subject_forearm(entry, seed)
        side, name = entry["side"], entry["subject"]
        folder = folders[entry["split"]]
        lms = side_landmarks(fa, specs, side)
        files = {}
        for role, bname in bone_names.items():
            bone = fa.bone(bname)
            stem = "%s_%s_%s" % (name, side, bname)
            mesh_path = os.path.join(folder, stem + ".vtp")
            pts = mirror_points(bone.points, side)
            tris = mirror_triangles(bone.triangles, side)
            _write_polydata(_polydata(pts, tris, {"Note": db.SYNTHETIC_NOTE, "Bone": bname,
                                                     "Subject": name, "Side": SIDES[side]}),
                               mesh_path)
            lm_path = os.path.join(folder, stem + "_landmarks.csv")
            db.write_landmarks_csv([l for l in lms if l["bone"] == bname], lm_path)
            files[bname] = os.path.relpath(mesh_path, output)
            files[bname + "_landmarks"] = os.path.relpath(lm_path, output)
        truth = {}
        if entry["split"] == "heldout":
            for lig in definition.ligaments:
                p, t, info = truth_ligament(fa, lig, side, spacing=truth_spacing)
                path = os.path.join(folders["truth"], "%s_truth_%s_solid.vtp" % (name, lig.name))
                _write_polydata(_polydata(p, t, {"Note": db.SYNTHETIC_NOTE + "; truth ligament",
                                                    "LigamentName": lig.name, "Subject": name,
                                                    "Thickness": info["thickness_mm"]}), path)
                info["file"] = os.path.relpath(path, output)
                info["vertices"] = int(len(p))
                truth[lig.name] = info
        from dataclasses import asdict
        subjects.append(dict(entry, sex_note="n/a (synthetic)", files=files, truth=truth,
                             radius_length_mm=round(fa.radius.length, 6),
                             ulna_length_mm=round(fa.ulna.length, 6),
                             parameters=asdict(fa.params)))
        progress("[cohort] %s (%s, %s): radius %.1f mm, ulna %.1f mm%s"
                 % (name, SIDES[side], entry["split"], fa.radius.length, fa.ulna.length,
                    ", %d truth ligaments" % len(truth) if truth else ""))
    manifest = {
        "note": "SYNTHETIC cohort made by ligament_modeling.cohort / demo_bones (parametric "
                "shapes, not from any person or image)",
        "generator": "ligament_modeling.cohort", "generator_version": GENERATOR_VERSION,
        "seed": int(seed), "n_training": int(n_training), "n_heldout": int(n_heldout),
        "truth_spacing_mm": truth_spacing,
        "definition": os.path.basename(definition.path) if getattr(definition, "path", None)
        else None,
        "sides": {"R": "right (generator frame: +x lateral, +y anterior, +z proximal)",
                  "L": "left: the right forearm mirrored x -> -x, triangles reversed"},
        "conventions": {"bone": "<split>/<subject>_<side>_<bone>.vtp",
                        "landmarks": "<split>/<subject>_<side>_<bone>_landmarks.csv (label,x,y,z)",
                        "truth": "truth/<subject>_truth_<LIG>_solid.vtp (held-out subjects)"},
        "training": [s["subject"] for s in subjects if s["split"] == "training"],
        "heldout": [s["subject"] for s in subjects if s["split"] == "heldout"],
        "subjects": subjects,
    }
    _write_text(os.path.join(output, "cohort.json"), json.dumps(manifest, indent=1) + "\n")
    return manifest


def load_manifest(folder):
    """Read cohort.json of a cohort folder (a clear error when it is missing)."""
    from . import LigamentError
    path = os.path.join(folder, "cohort.json")
    if not os.path.isfile(path):
        raise LigamentError("%s: no cohort.json (make a cohort with "
                            "`pvpython Python/ligament_modeling/cohort.py --output DIR`)" % folder)
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description="Write the SYNTHETIC demo cohort (training and "
                                 "held-out forearms, landmarks, truth ligaments). Run under "
                                 "pvpython (needs VTK).")
    ap.add_argument("--output", required=True)
    ap.add_argument("--definition", default=None, help="default Data/iom_definition.json")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--training", type=int, default=DEFAULT_TRAINING)
    ap.add_argument("--heldout", type=int, default=DEFAULT_HELDOUT)
    ap.add_argument("--truth-spacing", type=float, default=0.5)
    a = ap.parse_args(argv)
    write_cohort(a.output, a.definition, a.seed, a.training, a.heldout, a.truth_spacing)
    return 0


if __name__ == "__main__":
    if __package__ in (None, ""):
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        from ligament_modeling import cohort as _c
        sys.exit(_c.main())
    sys.exit(main())
