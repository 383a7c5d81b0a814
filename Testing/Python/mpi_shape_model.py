"""Run by CTest under `mpirun -np 2 pvbatch --symmetric`: shape-model files in ParaView's
parallel engine. The writer gathers to rank 0 (vtkParallelSerialWriter) and writes one file;
the reader's piece 0 holds the whole instance, other ranks' pieces are empty."""

import os

import numpy as np

import ligament_modeling as lm
from ligament_testing import check, cylinder, producer, run_main, setup


def main():
    simple = setup()
    from paraview import servermanager as sm
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    from ligament_modeling import statismo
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
    data = statismo.model_polydata(pts, tris, q, variance, landmarks={"rim": 3},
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
    print("rank %d ok" % rank)


run_main(main)
