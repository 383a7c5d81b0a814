"""Run by CTest under `mpirun -np 2 pvbatch --symmetric`: shape-model files in ParaView's
parallel engine. The writer gathers to rank 0 (vtkParallelSerialWriter) and writes one file;
the reader's piece 0 holds the whole instance, other ranks' pieces are empty. BuildShapeModel
shares its registrations over the ranks and builds the model one process alone builds."""

import os

import numpy as np

import ligament_modeling as lm
from ligament_testing import check, cylinder, producer, run_main, setup


def main():
    simple = setup()
    from paraview import servermanager as sm
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    from shape_model_testing import model_polydata
    controller = vtkMultiProcessController.GetGlobalController()
    rank = sm.vtkProcessModule.GetProcessModule().GetPartitionId()
    # One folder for both ranks: rank 0's pid, broadcast.
    import array
    buf = array.array("i", [os.getpid()])
    controller.Broadcast(buf, 1, 0)
    folder = os.path.join(os.environ.get("TMPDIR", "/tmp"), "ligament_mpi_shape_model_%d" % buf[0])
    if rank == 0:
        os.makedirs(folder, exist_ok=True)
    controller.Barrier()

    pts, tris = cylinder(0.0, 10.0, 30.0, 12, 4)
    n = len(pts)
    q, _ = np.linalg.qr(np.random.default_rng(5).normal(size=(3 * n, 2)))
    variance = np.array([4.0, 1.0])
    # Only rank 0 holds the model; the other ranks give an empty piece (as our filters do).
    data = model_polydata(pts, tris, q, variance, landmarks={"rim": 3},
                          build_time="2026-12-13T02:30:00Z") if rank == 0 else vtkPolyData()
    src = producer(data)
    path = os.path.join(folder, "model.h5")
    writer = simple.CreateWriter(path, src)
    check(writer is not None and writer.GetXMLName() == "ShapeModelWriter",
          "rank %d: the .h5 writer is available in a parallel session" % rank)
    lm.update(writer, "ShapeModelWriter")
    controller.Barrier()
    check(os.path.exists(path), "rank %d sees the written model" % rank)

    reader = simple.ShapeModelReader(FileName=path)
    reader.Mode0 = 1.0
    lm.update(reader, "ShapeModelReader")
    local = reader.GetClientSideObject().GetOutputDataObject(0)
    if rank == 0:
        got = np.array([local.GetPoint(i) for i in range(local.GetNumberOfPoints())])
        f = lambda a: np.asarray(a, dtype=np.float32).astype(float)  # noqa: E731
        expected = (f(pts).reshape(-1) + f(q)[:, 0] * np.sqrt(f(variance)[0])).reshape(n, 3)
        check(got.shape == (n, 3) and np.max(np.abs(got - expected)) < 1e-9,
              "rank 0: instance = mean + sqrt(var_0) basis_0")
    else:
        check(local.GetNumberOfPoints() == 0, "rank %d holds an empty piece" % rank)

    # Reader output (weights 0) saved again from the parallel session: the same bytes.
    reader.Mode0 = 0.0
    copy = os.path.join(folder, "copy.h5")
    w2 = simple.CreateWriter(copy, reader)
    lm.update(w2, "ShapeModelWriter")
    controller.Barrier()
    if rank == 0:
        with open(path, "rb") as a, open(copy, "rb") as b:
            check(a.read() == b.read(), "model re-saved under MPI is byte-identical")
        check(sorted(os.listdir(folder)) == ["copy.h5", "copy.landmarks.json", "model.h5",
                                             "model.landmarks.json"],
              "one file per model (and its landmark file), no temporary files: %s"
              % sorted(os.listdir(folder)))
        import shutil
        shutil.rmtree(folder)
    controller.Barrier()
    shared_building(simple, controller, rank)
    print("rank %d ok" % rank)


def shared_building(simple, controller, rank):
    """BuildShapeModel over both ranks (rank 0: the GP, shape s registered by rank s % 2) gives
    the model that one process alone builds (rank 0 inside local_pipelines())."""
    from ligament_testing import multiblock, polydata
    pts, tris = cylinder(0.0, 10.0, 40.0, 24, 12)
    shapes = []
    for s in range(5):
        p = pts.copy()
        p[:, :2] *= 1.0 + 0.04 * s                          # thicker
        p[:, 2] *= 1.0 + 0.03 * ((s * 7) % 5 - 2)            # longer or shorter
        bump = np.exp(-np.sum((p - [10.0, 0.0, 15.0 + 3 * s]) ** 2, axis=1) / 40.0)
        p[:, 0] += (0.8 + 0.2 * s) * bump
        shapes.append(polydata(p, tris))
    props = dict(Rank=30, AlignRigidly=0, RegularisationWeights=[0.1, 0.01],
                 IterationCounts=[15, 20], NumberOfThreads=1)
    shared = simple.BuildShapeModel(Shapes=producer(multiblock(shapes)), **props)
    lm.update(shared, "BuildShapeModel on 2 ranks")
    out = shared.GetClientSideObject().GetOutputDataObject(0)
    if rank == 0:
        with lm.local_pipelines():   # one process alone, piece 0 of 1: no sharing
            alone = lm.fetch(simple.BuildShapeModel(Shapes=producer(multiblock(shapes)),
                                                    **props), "BuildShapeModel alone")
        fd, fa = out.GetFieldData(), alone.GetFieldData()
        by = [fd.GetArray("RegisteredByRank").GetValue(i) for i in range(5)]
        by_alone = [fa.GetArray("RegisteredByRank").GetValue(i) for i in range(5)]
        check(by == [0, 1, 0, 1, 0] and by_alone == [0] * 5,
              "shapes registered by ranks %s (alone %s)" % (by, by_alone))
        va = np.array([fd.GetArray("Variance").GetValue(i)
                       for i in range(fd.GetArray("Variance").GetNumberOfTuples())])
        vb = np.array([fa.GetArray("Variance").GetValue(i)
                       for i in range(fa.GetArray("Variance").GetNumberOfTuples())])
        pa = np.array([out.GetPoint(i) for i in range(out.GetNumberOfPoints())])
        pb = np.array([alone.GetPoint(i) for i in range(alone.GetNumberOfPoints())])
        print("shared build: variances %s, alone %s" % (np.round(va, 4), np.round(vb, 4)))
        check(len(va) == 4 and va.shape == vb.shape and np.allclose(va, vb, rtol=1e-9, atol=0),
              "the same variances on 2 ranks as alone")
        check(pa.shape == pb.shape and np.max(np.abs(pa - pb)) < 1e-9, "the same mean shape")
    else:
        check(out.GetNumberOfPoints() == 0, "rank %d's piece of the model is empty" % rank)
    controller.Barrier()


run_main(main)
