"""Statismo shape-model files in ParaView: a synthetic model (mean mesh + 2 orthonormal modes as
point arrays) saved with SaveData('m.h5'), opened with OpenDataFile, instance = mean +
w sqrt(var) basis for set weights; reader -> writer round trip byte-identical; error messages;
and the HDF5 library: the plugin uses the libhdf5 that ParaView's VTK already maps, no copy.

Run by CTest under pvpython (LIGAMENT_PLUGIN, PYTHONPATH set)."""

import os
import re
import subprocess
import tempfile

import numpy as np

import ligament_testing as lt


def hdf5_maps():
    """Paths of the HDF5 libraries mapped into this process."""
    libs = set()
    with open("/proc/self/maps") as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 6 and re.search(r"hdf5", os.path.basename(parts[-1])):
                libs.add(os.path.realpath(parts[-1]))
    return libs


maps_before = hdf5_maps()
simple = lt.setup()  # loads the plugin
from paraview import servermanager as sm  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

import ligament_modeling as lm  # noqa: E402
import shape_model_testing as smt  # noqa: E402

check = lt.SoftChecks()


def f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def field_array(fd, name):
    a = fd.GetAbstractArray(name)
    if a is None:
        return None
    if a.IsA("vtkStringArray"):
        return [a.GetValue(i) for i in range(a.GetNumberOfValues())]
    return vtk_to_numpy(a)


tmp = tempfile.mkdtemp(prefix="shape_model_files_")

# --- 1. A synthetic model: cylinder mesh (mm) as mean, two orthonormal modes -------------
pts, tris = lt.cylinder(0.0, 12.0, 40.0, 16, 6)
n = len(pts)
rng = np.random.default_rng(3)
q, _ = np.linalg.qr(rng.normal(size=(3 * n, 2)))
basis = q  # (3N, 2), orthonormal columns
variance = np.array([9.0, 2.25])
noise = 0.04
# the Shape Model Writer's input: point arrays Mode<j> = basis_j sqrt(var_j), field data
# Variance, NoiseVariance, BuildTime and the landmarks (labels, point ids, positions)
mesh = smt.model_polydata(pts, tris, basis, variance, noise_variance=noise,
                          landmarks={"top_rim": 5 * 16 + 3, "bottom_centre": n - 2},
                          build_time="2026-12-13T02:00:00Z")
check(mesh.GetPointData().GetArray("Mode1").GetNumberOfComponents() == 3 and
      mesh.GetFieldData().GetAbstractArray("BuilderName") is None,
      "writer input: (N, 3) mode arrays, no BuilderName")
src = lt.producer(mesh)

path = os.path.join(tmp, "cylinder_model.h5")
simple.SaveData(path, src)
check(os.path.exists(path), "SaveData('...h5') wrote %s" % path)
check(os.path.exists(os.path.join(tmp, "cylinder_model.landmarks.json")),
      "landmark sidecar cylinder_model.landmarks.json written")
check(not [f for f in os.listdir(tmp) if ".tmp-" in f], "no temporary files left")
with open(os.path.join(tmp, "cylinder_model.landmarks.json")) as f:
    import json
    side = json.load(f)
check([d["id"] for d in side] == ["top_rim", "bottom_centre"] and
      np.allclose(side[0]["coordinates"], pts[5 * 16 + 3], atol=1e-5),
      "sidecar is Scalismo landmark JSON [{id, coordinates}]")

# --- 2. Open it, set weights, compare with mean + w sqrt(var) basis ----------------------
reader = simple.OpenDataFile(path)
check(reader is not None and reader.GetXMLName() == "ShapeModelReader",
      "OpenDataFile picks the ShapeModelReader (got %s)" %
      (reader.GetXMLName() if reader else None))
weights = [1.5, -2.0]
reader.Mode0, reader.Mode1 = weights
inst = lm.fetch(reader, "ShapeModelReader")
got = lt.points_of(inst)
mean32, basis32, var32 = f32(pts).reshape(-1), f32(basis), f32(variance)
expected = (mean32 + basis32 @ (np.sqrt(var32) * np.array(weights))).reshape(n, 3)
err = np.max(np.abs(got - expected))
check(err < 1e-9, "instance = mean + w sqrt(var) basis (max error %.3g mm)" % err)
moved = np.max(np.abs(got - pts))
check(moved > 1.0, "the instance differs from the mean (max %.3g mm)" % moved)
check(np.array_equal(lt.triangles_of(inst), tris), "instance keeps the triangles")
ifd = inst.GetFieldData()
check(np.array_equal(field_array(ifd, "Variance"), var32), "field data Variance (float32)")
check(int(field_array(ifd, "Rank")[0]) == 2, "field data Rank = 2")
check(abs(field_array(ifd, "NoiseVariance")[0] - float(np.float32(noise))) == 0,
      "field data NoiseVariance")
check(np.allclose(field_array(ifd, "ModeWeights"), weights), "field data ModeWeights")
m0 = vtk_to_numpy(inst.GetPointData().GetArray("Mode0"))
check(np.max(np.abs(m0.reshape(-1) - basis32[:, 0] * np.sqrt(var32[0]))) < 1e-12,
      "point array Mode0 = basis_0 sqrt(var_0)")
lms = sm.Fetch(reader, None, None, 1)
lab = lms.GetPointData().GetAbstractArray("Label")
check(lms.GetNumberOfPoints() == 2 and lab.GetValue(0) == "top_rim",
      "Landmarks output: 2 labelled points")
pid = 5 * 16 + 3
check(np.allclose(lms.GetPoint(0), got[pid], atol=1e-5),
      "an attached landmark moves with the instance")

# Weights outside the GUI's -3..3 range are still honoured from Python.
reader.Mode0, reader.Mode1 = 0.0, 0.0
mean_inst = lt.points_of(lm.fetch(reader))
check(np.array_equal(mean_inst, f32(pts)), "weights 0 give the mean (float32 values)")

# --- 3. Reader output -> writer: the same bytes --------------------------------------------
path2 = os.path.join(tmp, "copy.h5")
simple.SaveData(path2, reader)
with open(path, "rb") as a, open(path2, "rb") as b:
    same = a.read() == b.read()
check(same, "reader output (weights 0) saved again is byte-identical to the original file")

# --- 4. Errors: LigamentError with the message ---------------------------------------------
def expect_error(filename, words, what):
    lt.expect_ligament_error(simple.ShapeModelReader(FileName=filename), words, what,
                             "ShapeModelReader", check)


garbage = os.path.join(tmp, "garbage.h5")
with open(garbage, "w") as f:
    f.write("not a model\n")
expect_error(garbage, ["not an HDF5 file", garbage], "garbage file")
truncated = os.path.join(tmp, "truncated.h5")
with open(path, "rb") as a, open(truncated, "wb") as b:
    data = a.read()
    b.write(data[:len(data) // 2])
expect_error(truncated, ["truncated", "save the model again"], "truncated file")
expect_error(os.path.join(tmp, "nope.h5"), ["not found"], "missing file")

bad = lt.polydata(pts, tris)
bad.GetPointData().AddArray(mesh.GetPointData().GetArray("Mode0"))
w = simple.CreateWriter(os.path.join(tmp, "bad.h5"), lt.producer(bad))
check(w.GetXMLName() == "ShapeModelWriter", "CreateWriter('.h5') gives the ShapeModelWriter")
try:
    lm.update(w, "ShapeModelWriter")
    check(False, "writer without Variance: no LigamentError")
except lm.LigamentError as e:
    check("no field data array Variance" in str(e), "writer without Variance: '%s'" % e)
check(not os.path.exists(os.path.join(tmp, "bad.h5")), "nothing written on error")

# --- 5. The numpy helpers of the tests (shape_model_testing) -------------------------------
p3 = os.path.join(tmp, "helper.h5")
smt.save_model(p3, pts, tris, basis, variance, noise_variance=noise,
                    landmarks={"top_rim": 5 * 16 + 3, "free": (1.0, 2.0, 3.0)},
                    build_time="2026-12-13T02:00:00Z", builder_name="test")
model = smt.load_model(p3)
check(np.array_equal(model["mean_points"], f32(pts)) and
      np.array_equal(model["triangles"], tris), "load_model: mean and triangles")
check(np.max(np.abs(model["basis"] - basis32)) < 1e-12 and
      np.array_equal(model["variance"], var32), "load_model: basis and variance")
check(model["landmarks"]["top_rim"][0] == 5 * 16 + 3 and model["landmarks"]["free"][0] == -1,
      "load_model: landmarks with point ids")
check(model["builder_name"] == "test" and model["build_time"] == "2026-12-13T02:00:00Z",
      "load_model: builder info")
check(np.max(np.abs(smt.instance(model, weights) - expected)) < 1e-9,
      "instance equals the reader's instance")
try:
    smt.save_model(os.path.join(tmp, "neg.h5"), pts, tris, basis, [1.0, -1.0])
    check(False, "negative variance: no LigamentError")
except lm.LigamentError as e:
    check("Variance of mode 1" in str(e), "save_model negative variance: '%s'" % e)

# --- 6. One HDF5: the plugin brings no second copy -------------------------------------------
maps_after = hdf5_maps()
print("   HDF5 libraries mapped before loading the plugin: %s" % sorted(maps_before))
print("   HDF5 libraries mapped after reading and writing models: %s" % sorted(maps_after))
openmpi = [p for p in maps_after if "libhdf5_openmpi.so" in p]
check(len(openmpi) == 1, "exactly one libhdf5_openmpi mapped (%s)" % openmpi)
check(maps_after == maps_before,
      "loading and using the plugin mapped no HDF5 library that ParaView had not mapped already "
      "(new: %s)" % sorted(maps_after - maps_before))
check(not [p for p in maps_after if "vtkhdf5" in p], "no VTK-bundled vtkhdf5 copy")
plugin = lm.plugin_path()


def needed_of(lib):
    out = subprocess.run(["readelf", "-d", lib], capture_output=True, text=True, check=True).stdout
    return re.findall(r"\(NEEDED\).*\[(.*?)\]", out)


needed = needed_of(plugin)
hdf_needed = [x for x in needed if "hdf5" in x]
check(hdf_needed == ["libhdf5_openmpi.so.103"],
      "plugin links exactly libhdf5_openmpi.so.103 (NEEDED: %s)" % hdf_needed)
vtk_core = [p for p in open("/proc/self/maps").read().split() if "libvtkCommonCore-pv" in p]
vtk_hdf = os.path.join(os.path.dirname(vtk_core[0]), "libvtkIOHDF-pv5.11.so.1") if vtk_core else ""
check(os.path.exists(vtk_hdf) and "libhdf5_openmpi.so.103" in needed_of(vtk_hdf),
      "ParaView's own vtkIOHDF (%s) links the same libhdf5_openmpi.so.103" % vtk_hdf)
syms = subprocess.run(["objdump", "-T", plugin], capture_output=True, text=True).stdout
h5syms = [l for l in syms.splitlines() if re.search(r"\sH5[A-Za-z]+open", l)]
check(h5syms and all("HDF5_MPI_" in l for l in h5syms),
      "plugin binds the HDF5_MPI-versioned symbols (never the serial build's HDF5_SERIAL_)")

if not check.failures:
    import shutil
    shutil.rmtree(tmp)
check.finish("all shape-model file checks passed", "; files kept in %s" % tmp)
