"""Registration cases with known correspondence on the real bones (issue 13): a reference bone
(a real radius or ulna of Data/bones, prepared by PrepareBone, with the IOM landmarks placed on
its interosseous crest by PlaceLandmarksByPercentage) and targets made from the same bone by the
documented smooth forearm deformations of ligament_modeling.deformation, with the length scaled
by a given factor (0.9, 1.1) and the rest (bows, torsion, pronation, cross-section, bumps) drawn
from the family. Every point moves by the same map, so the truth of each landmark on a target
is the landmark carried through that map. Use from pvpython / pvbatch::

    import ligament_modeling as lm
    from ligament_modeling import registration_cases as rc
    lm.load_plugin()
    ref = rc.reference_pair("arm_r")                    # prepared, landmarks placed
    case = rc.deformed_case(ref, "radius", 1.1, seed=3)
    res = rc.register(case, "TransferLandmarks")        # landmark errors against the truth
    print(res["errors"], res["best"])

The reference of a case is the undeformed bone with its landmarks: TransferLandmarks gets it as
a plain reference surface plus ModelLandmarks (a Gaussian process model is built on it),
RegisterShapeModel as Reference (the landmarks then follow the reference vertices they are
attached to). The landmark error is the distance of the transferred landmark to the truth; the
best possible is the distance of the truth to the nearest target vertex (TransferLandmarks puts
landmarks on target vertices).
"""

import numpy as np

from .ligaments import landmark_polydata

from . import deformation

__all__ = ["reference_pair", "deformed_case", "register", "summary"]


def _points(data):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    return vtk_to_numpy(data.GetPoints().GetData()).astype(float)


def _labels(data):
    a = data.GetPointData().GetAbstractArray("Label")
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def _field3(data, name):
    a = data.GetFieldData().GetArray(name)
    return None if a is None else np.array([a.GetComponent(0, k) for k in range(3)])


def _with_points(data, points):
    """A deep copy of polydata `data` with its points replaced."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    out = data.NewInstance()
    out.DeepCopy(data)
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=float), deep=True))
    out.SetPoints(pts)
    return out


def reference_pair(name, simple=None):
    """The real pair `name` (realbones.PAIRS) prepared by PrepareBone, with the IOM landmarks
    placed on each bone's crest: {"name", "radius": polydata, "ulna": polydata,
    "landmarks": {"radius": (labels, N x 3), "ulna": (...)}, "frame": deformation.PairFrame}."""
    if simple is None:
        from paraview import simple
    from . import fetch, realbones
    from .placement import place_iom_landmarks
    pair = realbones.prepared_pair(name, simple=simple)
    placed = place_iom_landmarks(pair["radius"], pair["ulna"])
    out = {"name": name, "landmarks": {}}
    for bone in ("radius", "ulna"):
        out[bone] = fetch(pair[bone], "PrepareBone %s %s" % (name, bone))
        lms = fetch(placed[bone], "PlaceLandmarksByPercentage %s %s" % (name, bone))
        out["landmarks"][bone] = (_labels(lms), _points(lms))
    d, p = _field3(out["radius"], "DistalEnd"), _field3(out["radius"], "ProximalEnd")
    out["frame"] = deformation.PairFrame(_points(out["radius"]), _points(out["ulna"]),
                                         None if d is None or p is None else p - d)
    return out


def deformed_case(ref, bone, length_scale, seed):
    """A target made from bone `bone` ("radius" or "ulna") of `ref` (reference_pair): the
    deformation drawn by deformation.sample(numpy.random.default_rng(seed)) with its
    length_scale replaced by `length_scale`. Returns {"reference", "reference_landmarks"
    (polydata with Label), "target", "labels", "truth" (N x 3), "deformation" (dict), ...}."""
    rng = np.random.default_rng(seed)
    d = deformation.sample(rng)
    d.length_scale = float(length_scale)
    labels, lm = ref["landmarks"][bone]
    frame = ref["frame"]
    target_points = deformation.apply(d, frame, _points(ref[bone]), bone)
    truth = deformation.apply(d, frame, lm, bone)
    return {"pair": ref["name"], "bone": bone, "length_scale": float(length_scale), "seed": seed,
            "reference": ref[bone], "reference_landmarks": landmark_polydata(labels, lm),
            "target": _with_points(ref[bone], target_points), "target_points": target_points,
            "labels": labels, "truth": truth, "deformation": d.as_dict()}


def register(case, method, simple=None, **properties):
    """Moves the reference's landmarks onto the case's target with `method`
    ("TransferLandmarks": plain reference + ModelLandmarks; "RegisterShapeModel": the
    landmarks follow their reference vertices, offsets kept) and measures them.
    `properties`: filter properties. Returns {"errors" (per landmark, mm), "fitted_errors"
    (TransferLandmarks: the fitted position before the snap to a vertex), "best" (truth to
    the nearest target vertex), "scale", "rms", "seconds"}."""
    import time
    if simple is None:
        from paraview import simple
    from . import fetch
    from .ligaments import producer
    from vtkmodules.util.numpy_support import vtk_to_numpy
    ref_src = producer(simple, case["reference"])
    target_src = producer(simple, case["target"])
    lm_src = producer(simple, case["reference_landmarks"])
    truth = case["truth"]
    tp = case["target_points"]
    best = np.array([np.min(np.linalg.norm(tp - t, axis=1)) for t in truth])
    t0 = time.perf_counter()
    if method == "TransferLandmarks":
        f = simple.TransferLandmarks(Model=ref_src, Bone=target_src, ModelLandmarks=lm_src,
                                     **properties)
        out = fetch(f, "TransferLandmarks %s %s" % (case["pair"], case["bone"]))
        seconds = time.perf_counter() - t0
        by_label = dict(zip(_labels(out), range(out.GetNumberOfPoints())))
        pos = _points(out)
        fitted = vtk_to_numpy(out.GetPointData().GetArray("FittedPosition")).astype(float)
        idx = [by_label[lab] for lab in case["labels"]]
        errors = np.linalg.norm(pos[idx] - truth, axis=1)
        fitted_errors = np.linalg.norm(fitted[idx] - truth, axis=1)
    elif method == "RegisterShapeModel":
        f = simple.RegisterShapeModel(Reference=ref_src, Target=target_src, **properties)
        out = fetch(f, "RegisterShapeModel %s %s" % (case["pair"], case["bone"]))
        seconds = time.perf_counter() - t0
        reg = _points(out)
        refp = _points(case["reference"])
        lm = _points(case["reference_landmarks"])
        ids = [int(np.argmin(np.linalg.norm(refp - p, axis=1))) for p in lm]
        T = out.GetFieldData().GetArray("Transform")
        A = np.eye(3) if T is None else vtk_to_numpy(T).astype(float).reshape(4, 4)[:3, :3]
        # each landmark follows its reference vertex (its offset turned with the pose)
        fitted = reg[ids] + (lm - refp[ids]) @ A.T
        fitted_errors = np.linalg.norm(fitted - truth, axis=1)
        errors = fitted_errors
    else:
        raise ValueError("method must be TransferLandmarks or RegisterShapeModel, not %r" % method)
    fd = out.GetFieldData()
    scale = fd.GetArray("Scale")
    rms = fd.GetArray("RMSDistance")
    simple.Delete(f)
    for s in (lm_src, target_src, ref_src):
        simple.Delete(s)
    return {"errors": errors, "fitted_errors": fitted_errors, "best": best,
            "scale": scale.GetComponent(0, 0) if scale is not None else 1.0,
            "rms": rms.GetComponent(0, 0) if rms is not None else float("nan"),
            "seconds": seconds}


def summary(results, key="errors"):
    """mean, 95th percentile and max (mm) of `key` over a list of register() results."""
    e = np.concatenate([r[key] for r in results]) if results else np.zeros(0)
    if e.size == 0:
        return {"mean": float("nan"), "p95": float("nan"), "max": float("nan"), "n": 0}
    return {"mean": float(np.mean(e)), "p95": float(np.percentile(e, 95)), "max": float(np.max(e)),
            "n": int(e.size)}
