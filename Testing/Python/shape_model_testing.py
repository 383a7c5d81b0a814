"""Statismo shape-model files (.h5, layout 0.9) with numpy, for the tests and benchmarks (the
tools build and read their models through the filters themselves).

Thin helpers over the plugin's Shape Model Reader and Writer (docs/ShapeModelFiles.md)::

    import shape_model_testing as smt
    smt.save_model("m.h5", mean_points, triangles, basis, variance, landmarks={"CBP_R": 123})
    model = smt.load_model("m.h5")      # dict of numpy arrays
    shape = smt.instance(model, [1.5, -2.0])

Shapes: mean_points (N, 3) mm, triangles (M, 3), basis (3N, k) with orthonormal columns
(interleaved x0 y0 z0 x1 ...), variance (k,). Values are float32 in the file.
"""

import numpy as np

from ligament_modeling import LigamentError, fetch, load_plugin, update
from ligament_testing import polydata, producer

__all__ = ["model_polydata", "save_model", "load_model", "instance"]


def model_polydata(mean_points, triangles, basis, variance, noise_variance=0.0, landmarks=None,
                   build_time=None, builder_name=None):
    """vtkPolyData in the Shape Model Writer's input format: points = mean, point arrays
    Mode<j> = basis_j * sqrt(variance_j) as (N, 3), field data Variance, NoiseVariance, ...
    `landmarks`: {label: point id} (attached to a vertex) or {label: (x, y, z)}."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkStringArray

    mean_points = np.asarray(mean_points, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    basis = np.asarray(basis, dtype=float)
    variance = np.asarray(variance, dtype=float).reshape(-1)
    n = len(mean_points)
    if mean_points.shape != (n, 3) or triangles.ndim != 2 or triangles.shape[1] != 3:
        raise LigamentError("model_polydata: mean_points must be (N, 3) and "
                            "triangles (M, 3)")
    if basis.shape != (3 * n, len(variance)):
        raise LigamentError("model_polydata: basis is %s, expected (%d, %d) = "
                            "(3 x points, one column per variance)"
                            % (basis.shape, 3 * n, len(variance)))
    pd = polydata(mean_points, triangles)
    for j in range(len(variance)):
        mode = numpy_to_vtk(np.ascontiguousarray(
            (basis[:, j] * np.sqrt(max(variance[j], 0.0))).reshape(n, 3)), deep=True)
        mode.SetName("Mode%d" % j)
        pd.GetPointData().AddArray(mode)
    fd = pd.GetFieldData()
    var = numpy_to_vtk(variance.copy(), deep=True)
    var.SetName("Variance")
    fd.AddArray(var)
    noise = vtkDoubleArray()
    noise.SetName("NoiseVariance")
    noise.InsertNextValue(float(noise_variance))
    fd.AddArray(noise)
    for name, value in (("BuildTime", build_time), ("BuilderName", builder_name)):
        if value:
            s = vtkStringArray()
            s.SetName(name)
            s.InsertNextValue(str(value))
            fd.AddArray(s)
    if landmarks:
        labels, ids, pos = vtkStringArray(), vtkIntArray(), vtkDoubleArray()
        labels.SetName("LandmarkLabels")
        ids.SetName("LandmarkPointIds")
        pos.SetName("LandmarkPositions")
        pos.SetNumberOfComponents(3)
        for label, where in landmarks.items():
            if np.isscalar(where):
                pid, xyz = int(where), mean_points[int(where)]
            else:
                pid, xyz = -1, np.asarray(where, dtype=float)
            labels.InsertNextValue(str(label))
            ids.InsertNextValue(pid)
            pos.InsertNextTuple([float(v) for v in xyz])
        for a in (labels, ids, pos):
            fd.AddArray(a)
    return pd


def save_model(path, mean_points, triangles, basis, variance, **kwargs):
    """Write a Statismo 0.9 file (atomically; plus <name>.landmarks.json with landmarks).
    Raises LigamentError with the writer's message on failure."""
    load_plugin()
    from paraview import simple
    src = producer(model_polydata(mean_points, triangles, basis, variance, **kwargs))
    writer = simple.CreateWriter(path, src)
    if writer is None or writer.GetXMLName() != "ShapeModelWriter":
        raise LigamentError("no Shape Model Writer for %s: give the file the .h5 extension" % path)
    try:
        update(writer, "ShapeModelWriter")
    finally:
        simple.Delete(writer)
        simple.Delete(src)


def load_model(path):
    """Read a model: dict with mean_points (N, 3), triangles (M, 3), basis (3N, k) orthonormal,
    variance (k,), noise_variance, build_time, builder_name, landmarks {label: (point id,
    (x, y, z))}. Raises LigamentError with the reader's message."""
    load_plugin()
    from paraview import simple
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = simple.ShapeModelReader(FileName=path)
    try:
        data = fetch(reader, "ShapeModelReader")
        fd = data.GetFieldData()
        mean = vtk_to_numpy(data.GetPoints().GetData()).astype(float)
        conn = vtk_to_numpy(data.GetPolys().GetConnectivityArray())
        variance = vtk_to_numpy(fd.GetArray("Variance")).astype(float)
        k = len(variance)
        basis = np.empty((3 * len(mean), k))
        for j in range(k):
            scaled = vtk_to_numpy(data.GetPointData().GetArray("Mode%d" % j)).reshape(-1)
            basis[:, j] = scaled / np.sqrt(variance[j]) if variance[j] > 0 else 0.0
        landmarks = {}
        labels = fd.GetAbstractArray("LandmarkLabels")
        if labels is not None:
            ids = vtk_to_numpy(fd.GetArray("LandmarkPointIds"))
            pos = vtk_to_numpy(fd.GetArray("LandmarkPositions"))
            for i in range(labels.GetNumberOfValues()):
                landmarks[labels.GetValue(i)] = (int(ids[i]), tuple(float(v) for v in pos[i]))

        def string(name):
            a = fd.GetAbstractArray(name)
            return a.GetValue(0) if a is not None and a.GetNumberOfValues() else ""

        return {
            "mean_points": mean,
            "triangles": conn.reshape(-1, 3).astype(np.int64),
            "basis": basis,
            "variance": variance,
            "noise_variance": float(fd.GetArray("NoiseVariance").GetValue(0)),
            "build_time": string("BuildTime"),
            "builder_name": string("BuilderName"),
            "landmarks": landmarks,
        }
    finally:
        simple.Delete(reader)


def instance(model, weights):
    """mean + basis diag(sqrt(variance)) weights, as (N, 3); missing weights are 0."""
    k = len(model["variance"])
    w = np.zeros(k)
    weights = np.asarray(weights, dtype=float).reshape(-1)[:k]
    w[:len(weights)] = weights
    v = model["mean_points"].reshape(-1) + model["basis"] @ (np.sqrt(model["variance"]) * w)
    return v.reshape(-1, 3)
