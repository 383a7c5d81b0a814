"""Issue 4 "must show": the patient pipeline on real bone meshes. The OpenSim radius_lv / ulna_lv
pair (Data/bones/opensim, metres x1000, refined by Loop subdivision; closed and
manifold), labelled with the definition's IOM landmarks by PlaceLandmarksByPercentage. Training
folder: 5 smoothly deformed copies of the pair (written as files, the atlas built by
pipeline.build_atlas); patient: a further deformed copy, mirrored (a left arm: the right models
serve it mirrored), rotated and translated, modelled by pipeline.model_patient (all five IOM ligaments with tetrahedra, and the bones
refined with their contact vertices). Every transferred landmark must lie within 2 mm of its
known vertex (the deformations keep the vertex correspondence). The same patient
declared a right arm must be refused by the side check. Run by CTest under pvpython."""

import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import ligament_modeling as lm
from ligament_modeling import pipeline
from ligament_modeling import landmarks as lmio
from ligament_modeling.placement import place_iom_landmarks
from ligament_testing import (check, landmarks, points_of, producer, read_bone, run_main, setup,
                              triangles_of)
from pipeline_testing import read_csv_landmarks, write_mesh

MAX_ERROR_MM = 2.0
FAST = dict(Rank=40, IterationCounts=[10, 15, 20, 30])


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


class Pair:
    """The two bones, their common length axis, the direction from the ulna to the radius and
    the normal of the plane of the pair (deformations along it cannot make the bones collide)."""

    def __init__(self, radius, ulna):
        self.pts = {"radius": points_of(radius), "ulna": points_of(ulna)}
        self.tris = {"radius": triangles_of(radius), "ulna": triangles_of(ulna)}
        allp = np.vstack(list(self.pts.values()))
        self.centre = allp.mean(axis=0)
        _, _, vt = np.linalg.svd(allp - self.centre, full_matrices=False)
        self.axis = vt[0]
        across = self.pts["radius"].mean(axis=0) - self.pts["ulna"].mean(axis=0)
        across -= (across @ self.axis) * self.axis
        self.across = across / np.linalg.norm(across)
        self.normal = np.cross(self.axis, self.across)
        s = (allp - self.centre) @ self.axis
        self.half = 0.5 * (s.max() - s.min())

    def deformed(self, bone, c):
        """c = (bend, s-bend, axial stretch, thickness): a bend and an S-bend of the whole pair
        out of its plane (mm), a stretch along the length (fraction) and a thickening of each
        bone about its own axis (fraction)."""
        p = self.pts[bone]
        t = ((p - self.centre) @ self.axis) / self.half          # -1 .. 1
        q = p + np.outer(c[0] * t ** 2 + c[1] * np.sin(np.pi * t), self.normal)
        q += np.outer(c[2] * (p - self.centre) @ self.axis, self.axis)
        own = p.mean(axis=0)
        radial = (p - own) - np.outer((p - own) @ self.axis, self.axis)
        return q + c[3] * radial


def main():
    simple = setup()
    radius = read_bone("opensim/radius_lv.vtp", 1000.0, 2)
    ulna = read_bone("opensim/ulna_lv.vtp", 1000.0, 2)
    pair = Pair(radius, ulna)
    print("radius %d vertices, ulna %d vertices" % (radius.GetNumberOfPoints(),
                                                   ulna.GetNumberOfPoints()))
    placed = place_iom_landmarks(producer(radius), producer(ulna))
    ids = {}
    for bone in ("radius", "ulna"):
        out = lm.fetch(placed[bone], "PlaceLandmarksByPercentage %s" % bone)
        labels = out.GetPointData().GetAbstractArray("Label")
        vid = vtk_to_numpy(out.GetPointData().GetArray("BoneVertexId"))
        ids[bone] = {labels.GetValue(i): int(vid[i]) for i in range(out.GetNumberOfPoints())}
    print("landmark vertices:", ids)

    tmp = tempfile.mkdtemp(prefix="pipeline_real_")
    training = os.path.join(tmp, "training")
    os.makedirs(training)
    coeffs = [(0, 0, 0, 0), (3, 0, 0.03, 0.04), (-3, 2, -0.03, -0.04), (1.5, -2.5, 0.02, -0.03),
              (-2, -1.5, -0.02, 0.05)]
    for k, c in enumerate(coeffs):
        for bone in ("radius", "ulna"):
            stem = os.path.join(training, "real%02d_right_%s" % (k, bone))
            p = pair.deformed(bone, c)
            write_mesh(stem + ".vtp", p, pair.tris[bone])
            lmio.write_landmarks(stem + "_landmarks.csv", {l: p[i] for l, i in ids[bone].items()})
    atlas_path = pipeline.build_atlas(training, os.path.join(tmp, "atlas"), **FAST)
    atlas = pipeline.load_atlas(atlas_path)
    check(atlas.model_path("radius", "left")[1] and atlas.model_path("ulna", "left")[1],
          "left models served by the right ones mirrored")

    # The patient: deformed inside the training span, mirrored (left), rotated, translated.
    R, t = rotation((1.0, -2.0, 0.5), 0.7), np.array([40.0, -25.0, 80.0])
    M = np.diag([-1.0, 1.0, 1.0])
    patient, truth = {}, {}
    for bone in ("radius", "ulna"):
        p = (pair.deformed(bone, (1.5, 1.0, 0.01, 0.02)) - pair.centre) @ (R @ M).T + t
        patient[bone] = write_mesh(os.path.join(tmp, "patient_left_%s.vtp" % bone), p,
                                   pair.tris[bone][:, ::-1])
        truth.update({l: p[i] for l, i in ids[bone].items()})
    # All five IOM ligaments with tetrahedra (once LigamentSheet refused three on this pair with
    # the landmarks of the support-point rule that PlaceLandmarksByPercentage used before the
    # crest finder).
    # The correspondence of the transfer itself (refine_landmarks none: the paper's nearest
    # vertices; the crest step is checked below).
    res = pipeline.model_patient(atlas, patient, "left", os.path.join(tmp, "out"),
                                 refine_landmarks="none")
    check(res["status"] == "ok", "patient run: %s" % res["ligaments"])
    got = read_csv_landmarks(os.path.join(res["output"], "landmarks.csv"))
    err = {l: float(np.linalg.norm(got[l][0] - truth[l])) for l in truth}
    print("transferred landmark errors (mm): %s" % {l: round(e, 3) for l, e in err.items()})
    print("max %.3f mm, mean %.3f mm; fit RMS radius %.3f, ulna %.3f mm; %.1f s" % (
        max(err.values()), np.mean(list(err.values())), res["fits"]["radius"]["rms_mm"],
        res["fits"]["ulna"]["rms_mm"], res["timings_s"]["total"]))
    check(sorted(got) == sorted(truth), "labels %s" % sorted(got))
    check(max(err.values()) < MAX_ERROR_MM, "every transferred landmark within 2 mm: %s" % err)
    # The crest step (the default of model_patient) on the same landmarks: the deformed bone's
    # own crest at each landmark's height; the labelled vertices lie within a vertex spacing of
    # the undeformed crest, so it moves them by at most 3 mm and keeps them within 3 mm.
    from ligament_modeling.placement import onto_crest
    readers = {b: simple.XMLPolyDataReader(FileName=[patient[b]]) for b in ("radius", "ulna")}
    for b, other, suffix in (("radius", "ulna", "_R"), ("ulna", "radius", "_U")):
        own = [(l, got[l][0]) for l in sorted(got) if l.endswith(suffix)]
        moved = onto_crest(readers[b], readers[other], own)
        for l, (q, _, d) in moved.items():
            e = float(np.linalg.norm(np.asarray(q) - truth[l]))
            check(d < 3.0 and e < 3.0, "%s onto the crest: moved %.2f mm, %.2f mm from its "
                  "vertex" % (l, d, e))
        print("%s: onto the crest, moved at most %.2f mm" % (b, max(v[2] for v in moved.values())))
    for lig in ("CB", "AB", "DOAC", "DOB", "POC"):
        check(os.path.getsize(os.path.join(res["output"], "%s_tets.vtu" % lig)) > 0, lig)
    for bone in ("radius", "ulna"):
        check(os.path.getsize(os.path.join(res["output"], "%s_refined.vtp" % bone)) > 0, bone)
    # The exact landmarks on the undeformed pair: CB is built there too.
    exact = {l: pair.pts[b][i] for b in ("radius", "ulna") for l, i in ids[b].items()}
    sheet = simple.LigamentSheet(BoneA=producer(radius), BoneB=producer(ulna),
                                 Landmarks=producer(landmarks(exact)), BoneALandmark1="CBP_R",
                                 BoneALandmark2="CBD_R", BoneBLandmark1="CBP_U",
                                 BoneBLandmark2="CBD_U")
    cb = lm.fetch(sheet, "CB from the exact landmarks")
    check(cb.GetNumberOfCells() > 0, "CB from the exact landmarks")
    # The same patient declared as a right arm: refused by the side check.
    try:
        pipeline.model_patient(atlas, patient, "right", os.path.join(tmp, "out_right"),
                               ligaments=["AB"])
        check(False, "a left arm modelled as right was not refused")
    except pipeline.InputError as e:
        check("look like left bones, not right" in str(e), "side message: %s" % e)
        print("side mismatch refused: %s" % e)
    check(not os.path.exists(os.path.join(tmp, "out_right")), "no output after the side error")
    shutil.rmtree(tmp)


run_main(main)
