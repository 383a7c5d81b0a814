"""IOM Ligaments in atlas mode: the landmarks come from a radius and an ulna shape model
(BuildShapeModel of the demo bones and two smooth deformations of each, with landmarks),
transferred to the demo bones. The landmarks the filter used (output 1) must equal what two
Transfer Landmarks filters with their defaults give, and each ligament block must equal the
separate filters on those landmarks."""

import os

import numpy as np

import ligament_testing as lt
import ligament_modeling as lm
from ligament_modeling.definition import load_definition

simple = lt.setup()
check = lt.check
DEMO = os.path.join(lm.project_root(), "Data", "demo")
FAST = dict(Rank=30, IterationCounts=[10, 15, 20, 30])


def read(name):
    return simple.XMLPolyDataReader(FileName=[os.path.join(DEMO, name)])


def labelled(data):
    a = data.GetPointData().GetAbstractArray("Label")
    return {a.GetValue(i): np.array(data.GetPoint(i)) for i in range(data.GetNumberOfPoints())}


def model_of(bone, marks):
    """A small shape model of `bone` (vtkPolyData) with the landmarks `marks` {label: xyz}."""
    p0 = lt.points_of(bone)
    tris = lt.triangles_of(bone)
    c = p0.mean(axis=0)
    axis = np.linalg.svd(p0 - c)[2][0]
    t = (p0 - c) @ axis
    t = t / np.abs(t).max()
    side = np.cross(axis, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    ids = {k: int(np.argmin(np.linalg.norm(p0 - v, axis=1))) for k, v in marks.items()}
    shapes, sets = [], []
    for a, s in ((0.0, 1.0), (3.0, 1.02), (-2.5, 0.98)):
        p = c + (p0 - c) * s + np.outer(a * t ** 2, side)
        shapes.append(lt.polydata(p, tris))
        sets.append(lt.landmarks({k: p[i] for k, i in ids.items()}))
    return simple.BuildShapeModel(Shapes=lt.producer(lt.multiblock(shapes)),
                                  Landmarks=lt.producer(lt.multiblock(sets)), **FAST)


def main():
    radius, ulna, marks = read("demo01_radius.vtp"), read("demo01_ulna.vtp"), read("demo01_landmarks.vtp")
    all_marks = labelled(lm.fetch(marks))
    models = {}
    for name, bone, suffix in (("radius", radius, "_R"), ("ulna", ulna, "_U")):
        mine = {k: v for k, v in all_marks.items() if k.endswith(suffix)}
        models[name] = model_of(lm.fetch(bone), mine)
        lm.update(models[name], "BuildShapeModel %s" % name)
    iom = simple.IOMLigaments(Radius=radius, Ulna=ulna, RadiusModel=models["radius"],
                              UlnaModel=models["ulna"])
    iom.Ligaments = ["CB", "DOB"]
    data = lm.fetch(iom, "IOMLigaments (atlas)")
    used = labelled(simple.servermanager.Fetch(iom, idx=1))

    # the atlas landmarks: Transfer Landmarks, then each onto the crest at its height (Place
    # Landmarks By Percentage with AtHeightsOf), by default
    expected, transferred = {}, {}
    pair = {"radius": (radius, ulna), "ulna": (ulna, radius)}
    for name in ("radius", "ulna"):
        bone, other = pair[name]
        tl = simple.TransferLandmarks(Model=models[name], Bone=bone, PoseEstimation=1)
        transferred.update(labelled(lm.fetch(tl, "TransferLandmarks %s" % name)))
        expected.update(labelled(lm.fetch(simple.PlaceLandmarksByPercentage(
            Bone=bone, OtherBone=other, AtHeightsOf=tl), "onto the crest %s" % name)))
    check(sorted(used) == sorted(expected) == sorted(all_marks),
          "labels %s vs %s" % (sorted(used), sorted(expected)))
    for k in expected:
        check(np.array_equal(used[k], expected[k]), "%s: %s vs %s" % (k, used[k], expected[k]))
    err = max(np.linalg.norm(used[k] - all_marks[k]) for k in used)
    before = max(np.linalg.norm(transferred[k] - all_marks[k]) for k in used)
    print("atlas landmarks equal Transfer Landmarks moved onto the crests; largest distance to "
          "the demo landmarks %.2f mm (%.2f mm before the crest step)" % (err, before))
    check(err < 10.0, "transferred landmarks %.1f mm from the demo's" % err)
    # off: Transfer Landmarks' own points
    iom.LandmarksOntoCrest = 0
    plain = labelled(simple.servermanager.Fetch(iom, idx=1))
    for k in transferred:
        check(np.array_equal(plain[k], transferred[k]), "LandmarksOntoCrest off: %s" % k)
    iom.LandmarksOntoCrest = 1

    definition = load_definition()
    used_proxy = lt.producer(simple.servermanager.Fetch(iom, idx=1))
    bone_a, bone_b = radius, ulna  # chained as IOM Ligaments chains them
    for i, name in enumerate(["CB", "DOB"]):
        check(data.GetMetaData(i).Get(data.NAME()) == name, "block %d is %s, not %s" % (i, data.GetMetaData(i).Get(data.NAME()), name))
        lig = definition.ligament(name)
        sheet = simple.LigamentSheet(BoneA=bone_a, BoneB=bone_b, Landmarks=used_proxy, **lig.sheet_properties())
        solid = simple.ExtrudeLigament(Input=sheet, BoneA=simple.OutputPort(sheet, 1),
                                       BoneB=simple.OutputPort(sheet, 2), Thickness=lig.thickness)
        tets = lm.fetch(simple.TetrahedralizeLigament(Input=solid))
        bone_a, bone_b = simple.OutputPort(solid, 1), simple.OutputPort(solid, 2)
        block = data.GetBlock(i)
        check(block.GetNumberOfCells() == tets.GetNumberOfCells() and
              np.array_equal(lt.points_of(block), lt.points_of(tets)),
              "%s differs from the separate filters" % name)
        print("%s: %d tetrahedra, equal to the separate filters" % (name, tets.GetNumberOfCells()))


lt.run_main(main)
