"""TransferLandmarks through paraview.simple on a real bone: the OpenSim radius (radius_lv,
metres x1000, refined by Loop subdivision). A small PCA model (BuildShapeModel) of deformed
copies with landmarks on known vertices; a further copy, deformed, mirrored and rigidly moved,
is the patient; the transferred landmarks must land within 2 mm of the known vertices. Also:
the model through a Statismo .h5 round trip (SaveData, OpenDataFile), a plain reference
surface with ModelLandmarks (GP model), the uncertainty outputs and the error cases.

Run by CTest under pvpython (LIGAMENT_PLUGIN, PYTHONPATH set)."""

import os
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import ligament_modeling as lm
from ligament_testing import (check, expect_ligament_error, landmarks, multiblock, points_of,
                              polydata, producer, read_bone, rotation, run_main, setup,
                              triangles_of)

simple = setup()

BONE = read_bone("opensim/radius_lv.vtp", 1000.0, 2)
P0 = points_of(BONE)
TRIS = triangles_of(BONE)
CENTRE = P0.mean(axis=0)
# Length axis and extent, for the deformation fields.
_, _, VT = np.linalg.svd(P0 - CENTRE, full_matrices=False)
AXIS = VT[0]
T = (P0 - CENTRE) @ AXIS
T = T / np.max(np.abs(T))          # -1 .. 1 along the bone
SIDE = VT[1]
OTHER = VT[2]
# Landmarks: vertices at both ends and around the middle of the shaft.
LM_IDS = {
    "proximal": int(np.argmax(T)),
    "distal": int(np.argmin(T)),
    "mid_a": int(np.argmax((P0 - CENTRE) @ SIDE - 50 * np.abs(T))),
    "mid_b": int(np.argmin((P0 - CENTRE) @ OTHER + 50 * np.abs(T))),
    "third": int(np.argmax((P0 - CENTRE) @ SIDE - 50 * np.abs(T - 0.5))),
}
FAST = dict(Rank=40, IterationCounts=[10, 15, 20, 30])


def deformed(c):
    """Smooth deformation (mm) of the bone: a bend, a distal bulge and a twist-like shift."""
    p = P0.copy()
    p += np.outer(c[0] * T ** 2, SIDE)
    bulge = 1.0 + c[1] * np.exp(-4.0 * (T + 0.8) ** 2)
    radial = (P0 - CENTRE) - np.outer((P0 - CENTRE) @ AXIS, AXIS)
    p += radial * (bulge - 1.0)[:, None]
    p += np.outer(c[2] * np.sin(np.pi * T), OTHER)
    return p


def lm_set(points):
    return landmarks({k: points[i] for k, i in LM_IDS.items()})


def array(data, name):
    return vtk_to_numpy(data.GetPointData().GetArray(name)).astype(float)


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    return vtk_to_numpy(a).astype(float)


def text_field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    return a.GetValue(0)


def labels_of(data):
    a = data.GetPointData().GetAbstractArray("Label")
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def errors(out, truth):
    pos = points_of(out)
    return {lab: float(np.linalg.norm(pos[i] - truth[LM_IDS[lab]])) for i, lab in enumerate(labels_of(out))}


def expect_error(make, words, what):
    expect_ligament_error(make(), words, what)


def main():
    print("bone: %d vertices, length %.0f mm" % (len(P0), np.ptp((P0 - CENTRE) @ AXIS)))
    coeffs = [(0, 0, 0), (4, 0.08, -2), (-3, -0.06, 3), (2, 0.1, 2.5), (-4, 0.04, -3)]
    shapes = [polydata(deformed(c), TRIS) for c in coeffs]
    build = simple.BuildShapeModel(Shapes=producer(multiblock(shapes)),
                                   Landmarks=producer(multiblock([lm_set(points_of(s)) for s in shapes])),
                                   **FAST)
    model = lm.fetch(build, "BuildShapeModel")
    check(model.GetFieldData().GetAbstractArray("LandmarkLabels") is not None, "model has landmarks")

    # The patient: deformed (inside the training span), mirrored, rotated, translated.
    R = rotation(np.degrees(0.7), (1, -2, 0.5))
    M = np.diag([-1.0, 1.0, 1.0])
    truth = (deformed((1.5, -0.03, -1.0)) - CENTRE) @ (R @ M).T + np.array([40.0, -25.0, 80.0])
    patient = producer(polydata(truth, TRIS[:, ::-1]))  # mirrored: flip the triangles back outward

    transfer = simple.TransferLandmarks(Model=build, Bone=patient, Mirror=1)
    out = lm.fetch(transfer, "TransferLandmarks")
    err = errors(out, truth)
    print("landmark errors (mm):", {k: round(v, 3) for k, v in err.items()})
    check(max(err.values()) < 2.0, "every landmark within 2 mm of the truth: %s" % err)
    check(field(out, "Mirrored")[0] == 1, "Mirrored = 1")
    Tm = field(out, "Transform").reshape(4, 4)
    check(np.linalg.det(Tm[:3, :3]) < 0, "the transform mirrors (det %.3f)" % np.linalg.det(Tm[:3, :3]))
    check(field(out, "RMSDistance")[0] < 1.0, "fit RMS %.3f mm" % field(out, "RMSDistance")[0])
    check(text_field(out, "PoseEstimation") == "alternating", "pose refined by alternation by default")
    print("fit RMS %.4f mm, %d fitting evaluations, fitted landmark to vertex (mm): %s" % (
        field(out, "RMSDistance")[0], field(out, "FittingEvaluations")[0],
        np.round(array(out, "DistanceToFit"), 3)))
    bone_ids = array(out, "BoneVertexId").astype(int)
    check(np.allclose(points_of(out), truth[bone_ids]), "each landmark is its bone vertex")
    fitted = array(out, "FittedPosition")
    check(np.allclose(array(out, "DistanceToFit"), np.linalg.norm(points_of(out) - fitted, axis=1)),
          "DistanceToFit = |bone vertex - fitted landmark|")
    cov = array(out, "Covariance").reshape(-1, 3, 3)
    sd = array(out, "StandardDeviation")
    check(np.allclose(sd, np.sqrt(np.trace(cov, axis1=1, axis2=2) / 3)), "StandardDeviation = sqrt(trace/3)")
    check(np.allclose(cov, np.transpose(cov, (0, 2, 1))) and np.all(np.linalg.eigvalsh(cov) > -1e-12),
          "covariances symmetric positive semi-definite")
    check(np.all(array(out, "LargestStandardDeviation") >= sd - 1e-12), "largest s.d. >= s.d.")
    print("standard deviations (mm):", np.round(sd, 4))

    # Less noise assumed: smaller uncertainty.
    t2 = simple.TransferLandmarks(Model=build, Bone=patient, Mirror=1, ObservationNoise=1.0)
    t3 = simple.TransferLandmarks(Model=build, Bone=patient, Mirror=1, ObservationNoise=0.2)
    sd2, sd3 = array(lm.fetch(t2), "StandardDeviation"), array(lm.fetch(t3), "StandardDeviation")
    check(np.all(sd3 < sd2), "s.d. shrinks with less noise: %s vs %s" % (sd3, sd2))

    # With the pose of the mean's rigid alignment kept (biased by the patient's shape) the fit
    # is worse; alternating re-alignments (the older method) are in between, and slower.
    plain = lm.fetch(simple.TransferLandmarks(Model=build, Bone=patient, Mirror=1, PoseEstimation=2))
    alt = lm.fetch(simple.TransferLandmarks(Model=build, Bone=patient, Mirror=1, PoseEstimation=1,
                                            MaximumPoseRefinements=4))
    for name, res in (("off", plain), ("alternating", alt)):
        print("pose %s: fit RMS %.4f mm, %d evaluations, %d refinements, landmark errors %s" % (
            name, field(res, "RMSDistance")[0], field(res, "FittingEvaluations")[0],
            field(res, "PoseRefinements")[0], {k: round(v, 3) for k, v in errors(res, truth).items()}))
    check(field(plain, "PoseRefinements")[0] == 0 and text_field(plain, "PoseEstimation") == "off",
          "PoseEstimation Off: no refinement")
    check(1 <= field(alt, "PoseRefinements")[0] <= 4, "Alternating: at most MaximumPoseRefinements")
    check(field(plain, "RMSDistance")[0] >= field(alt, "RMSDistance")[0] - 1e-9,
          "alternating refinement does not worsen the fit")
    check(field(alt, "RMSDistance")[0] >= field(out, "RMSDistance")[0] - 1e-9,
          "the joint fit is at least as close as the alternating one")

    # Automatic mirroring finds it too.
    auto = lm.fetch(simple.TransferLandmarks(Model=build, Bone=patient, Mirror=2))
    check(field(auto, "Mirrored")[0] == 1 and max(errors(auto, truth).values()) < 2.0, "Mirror Automatic")

    # --- Statismo .h5 round trip ------------------------------------------------------------
    tmp = tempfile.mkdtemp(prefix="transfer_")
    path = os.path.join(tmp, "radius_model.h5")
    simple.SaveData(path, build)
    reader = simple.OpenDataFile(path)
    check(reader.GetXMLName() == "ShapeModelReader", "the .h5 opens with the ShapeModelReader")
    from_file = lm.fetch(simple.TransferLandmarks(Model=reader, Bone=patient, Mirror=1), "from .h5")
    err_file = errors(from_file, truth)
    print("from .h5, landmark errors (mm):", {k: round(v, 3) for k, v in err_file.items()})
    check(max(err_file.values()) < 2.0, "from the .h5 file: within 2 mm")
    check(np.array_equal(array(from_file, "BoneVertexId"), array(out, "BoneVertexId")),
          "same bone vertices as from the in-memory model")

    # --- Sides from the field data (PrepareBone's Side on the bone, the training shapes' Side
    # carried by BuildShapeModel and the .h5 file) -------------------------------------------
    def sided(pd, side):
        from vtkmodules.vtkCommonCore import vtkStringArray
        a = vtkStringArray()
        a.SetName("Side")
        a.InsertNextValue(side)
        pd.GetFieldData().AddArray(a)
        return pd
    right_shapes = [sided(polydata(deformed(c), TRIS), "right") for c in coeffs]
    right_model = simple.BuildShapeModel(
        Shapes=producer(multiblock(right_shapes)),
        Landmarks=producer(multiblock([lm_set(points_of(x)) for x in right_shapes])), **FAST)
    check(text_field(lm.fetch(right_model), "Side") == "right", "BuildShapeModel carries Side")
    sided_path = os.path.join(tmp, "right_model.h5")
    simple.SaveData(sided_path, right_model)
    right_file = simple.OpenDataFile(sided_path)
    check(text_field(lm.fetch(right_file), "Side") == "right", "the .h5 file keeps Side")
    left_bone = producer(sided(polydata(truth, TRIS[:, ::-1]), "left"))
    for model_proxy, what in ((right_model, "in memory"), (right_file, "from .h5")):
        res = lm.fetch(simple.TransferLandmarks(Model=model_proxy, Bone=left_bone, Mirror=2))
        reason = text_field(res, "MirrorReason")
        print("sides, model %s: Mirrored %d, %s" % (what, field(res, "Mirrored")[0], reason))
        check(field(res, "Mirrored")[0] == 1 and "from the sides" in reason and
              max(errors(res, truth).values()) < 2.0, "Automatic mirror from the sides (%s)" % what)
    from ligament_modeling.ligaments import fetch_with_warnings
    _, warned = fetch_with_warnings(simple.TransferLandmarks(Model=right_model, Bone=left_bone,
                                                             Mirror=0), "Mirror Off, sides differ")
    check(any("Mirror is Off but the model is of right bones and the bone is a left one" in w
              for w in warned), "a Mirror setting against the sides is reported: %s" % warned)

    # --- A plain reference surface with labelled landmarks (GP model on it) --------------------
    gp = lm.fetch(simple.TransferLandmarks(Model=producer(shapes[0]), Bone=patient, Mirror=1,
                                           ModelLandmarks=producer(lm_set(points_of(shapes[0]))),
                                           **FAST), "GP on the reference")
    err_gp = errors(gp, truth)
    print("GP model on the reference, landmark errors (mm):", {k: round(v, 3) for k, v in err_gp.items()})
    check(max(err_gp.values()) < 2.0, "GP model: within 2 mm")

    # --- Errors -----------------------------------------------------------------------------
    bare = simple.BuildShapeModel(Shapes=producer(multiblock(shapes)), **FAST)
    expect_error(lambda: simple.TransferLandmarks(Model=bare, Bone=patient), ["no landmarks"],
                 "model without landmarks")
    expect_error(lambda: simple.TransferLandmarks(Model=producer(shapes[0]), Bone=patient),
                 ["ModelLandmarks"], "plain surface without landmarks")
    metres = producer(polydata(truth / 1000.0, TRIS))
    expect_error(lambda: simple.TransferLandmarks(Model=build, Bone=metres), ["metres"], "bone in metres")
    expect_error(lambda: simple.TransferLandmarks(Model=build, Bone=producer(polydata(np.zeros((0, 3)), []))),
                 ["empty"], "empty bone")


run_main(main)
