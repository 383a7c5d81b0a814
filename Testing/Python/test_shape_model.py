"""BuildShapeModel, RegisterShapeModel and CrossValidateShapeModel through paraview.simple on
synthetic bone-like shapes (deformed ellipsoids, mm), plus the error cases, and the training
shapes' field data as PrepareBone writes it (Side, Units): mixed sides refused unless one side
is marked Mirrored, unconverted or mixed normalised/measured units refused, all normalised
accepted with a warning.

Run by CTest under pvpython (LIGAMENT_PLUGIN, PYTHONPATH set)."""

import numpy as np

from ligament_testing import check, expect_ligament_error, multiblock, producer, run_main, setup
import ligament_modeling as lm

simple = setup()
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import (vtkPartitionedDataSet,  # noqa: E402
                                           vtkPartitionedDataSetCollection, vtkPolyData)
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402

from ligament_testing import landmarks as landmark_set  # noqa: E402

LM_IDS = {"P": 0, "D": 1, "M1": 300, "M2": 700, "M3": 900}


def sphere():
    s = vtkSphereSource()
    s.SetThetaResolution(40)
    s.SetPhiResolution(30)
    s.SetRadius(1.0)
    s.Update()
    return s.GetOutput()


BASE = sphere()
UNIT = vtk_to_numpy(BASE.GetPoints().GetData()).astype(float)


def shape(a, b, c, bend, twist=0.0, offset=(0, 0, 0)):
    """Ellipsoid (a, b, c) mm with a smooth bend of its long (z) axis and a bulge."""
    p = UNIT * np.array([a, b, c])
    z = p[:, 2] / c
    p[:, 0] += bend * (z ** 2)
    p[:, 1] += twist * np.sin(np.pi * z)
    p[:, 0] *= 1.0 + 0.2 * np.exp(-4.0 * (z - 0.8) ** 2)
    p += np.array(offset, dtype=float)
    pd = vtkPolyData()
    pd.DeepCopy(BASE)
    pd.GetPointData().Initialize()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(p), deep=True))
    pd.SetPoints(pts)
    return pd


PARAMS = [(12, 9, 40, 0.0), (13, 9.5, 42, 2.0), (11, 8.5, 38, -1.5, 1.0), (12.5, 10, 41, 1.0, -1.0)]
SHAPES = [shape(*p) for p in PARAMS]


def landmarks_of(pd):
    pts = vtk_to_numpy(pd.GetPoints().GetData())
    return landmark_set({k: pts[i] for k, i in LM_IDS.items()})


def pdc(items):
    c = vtkPartitionedDataSetCollection()
    for i, d in enumerate(items):
        p = vtkPartitionedDataSet()
        p.SetPartition(0, d)
        c.SetPartitionedDataSet(i, p)
    return c


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    if a.IsA("vtkStringArray"):
        return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]
    return vtk_to_numpy(a).astype(float)


def expect_error(make, words, what):
    expect_ligament_error(make(), words, what)


FAST = dict(Rank=40, IterationCounts=[10, 15, 20, 30])


def with_fields(pd, **fields):
    """A copy of pd with string (or number) field data."""
    from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkStringArray
    out = vtkPolyData()
    out.DeepCopy(pd)
    for name, value in fields.items():
        a = vtkStringArray() if isinstance(value, str) else vtkDoubleArray()
        a.SetName(name)
        a.InsertNextValue(value)
        out.GetFieldData().AddArray(a)
    return out


def field_data_checks():
    """The training shapes' field data (PrepareBone's Side and Units)."""
    sides = ["right", "right", "left", "left"]
    mixed = producer(multiblock([with_fields(s, Side=d) for s, d in zip(SHAPES, sides)]))
    for f in ("BuildShapeModel", "CrossValidateShapeModel"):
        expect_error(lambda: getattr(simple, f)(Shapes=mixed, **FAST),
                     ["%s: the training shapes are of both sides" % f, "left 2, 3", "right 0, 1",
                      "mirror the shapes of one side first", "one model per side"],
                     "%s with left and right shapes" % f)
    expect_error(lambda: simple.BuildShapeModel(Shapes=producer(multiblock(
        [with_fields(SHAPES[0], Units="cm")] + SHAPES[1:])), **FAST),
        ["shape 0 has the field data Units 'cm'", "not converted"], "Units cm, not converted")
    prepared = [with_fields(s, Units=u, UnitScale=k) for s, u, k in
                zip(SHAPES, ["normalised", "m", "m", "m"], [47.0, 1000.0, 1000.0, 1000.0])]
    expect_error(lambda: simple.BuildShapeModel(Shapes=producer(multiblock(prepared)), **FAST),
                 ["shape(s) 0 were normalised", "shape(s) 1, 2, 3 were measured", "not comparable"],
                 "normalised mixed with measured")
    # Mixed units (the core's kMaxUnitsRatio, 8x): shape 2 ten times larger (800 mm, a bone
    # in mm itself), named by index against the smallest
    big = vtkPolyData()
    big.DeepCopy(SHAPES[2])
    pts = vtk_to_numpy(big.GetPoints().GetData())
    pts *= 10.0
    big.GetPoints().Modified()
    mixed_units = producer(multiblock(SHAPES[:2] + [big] + SHAPES[3:]))
    for f in ("BuildShapeModel", "CrossValidateShapeModel"):
        expect_error(lambda: getattr(simple, f)(Shapes=mixed_units, **FAST),
                     ["shape model: mixed units: shape 0 is 8", "mm in its largest extent and "
                      "shape 2 ", "more than 8x apart", "scale them all to millimetres"],
                     "%s with mixed units" % f)
    # Left shapes mirrored by RigidAlign (Mirrored = 1) count as right; all normalised: a
    # warning, and the model is built.
    ok = [with_fields(s, Side=d, Mirrored=1.0 if d == "left" else 0.0, Units="normalised",
                      UnitScale=50.0) for s, d in zip(SHAPES, sides)]
    from ligament_modeling.ligaments import fetch_with_warnings
    model, warnings = fetch_with_warnings(
        simple.BuildShapeModel(Shapes=producer(multiblock(ok)), **FAST), "mirrored left shapes")
    check(model.GetFieldData().GetArray("NumberOfShapes").GetValue(0) == 4, "4 shapes")
    side = model.GetFieldData().GetAbstractArray("Side")
    check(side is not None and side.GetValue(0) == "right", "the model's Side (all right)")
    check(any("no measured size variation" in w for w in warnings), "warnings %s" % warnings)
    print("ok   mirrored left shapes built, model Side right; warning: %s" % warnings)


def main():
    shapes_src = producer(multiblock(SHAPES))
    lms_src = producer(multiblock([landmarks_of(s) for s in SHAPES]))

    # --- BuildShapeModel on a multiblock, with landmarks -----------------------------------
    build = simple.BuildShapeModel(Shapes=shapes_src, Landmarks=lms_src, **FAST)
    model = lm.fetch(build, "BuildShapeModel")
    n = SHAPES[0].GetNumberOfPoints()
    check(model.GetNumberOfPoints() == n, "mean mesh has the reference's %d vertices" % n)
    check(model.GetNumberOfCells() == SHAPES[0].GetNumberOfCells(), "reference triangles kept")
    var = field(model, "Variance")
    check(len(var) == 3, "4 shapes give 3 modes (got %d)" % len(var))
    check(np.all(np.diff(var) <= 1e-9) and var[-1] > 0, "variances positive, non-increasing: %s" % var)
    for k in range(3):
        mode = model.GetPointData().GetArray("Mode%d" % k)
        check(mode is not None and mode.GetNumberOfComponents() == 3, "Mode%d is a 3-vector" % k)
        m = vtk_to_numpy(mode)
        check(abs(np.sum(m * m) - var[k]) < 1e-6 * var[0], "Mode%d scaled by sqrt(variance)" % k)
    check(field(model, "NoiseVariance")[0] == 0.0, "NoiseVariance recorded")
    reg = field(model, "RegistrationMeanDistance")
    check(len(reg) == 4 and np.max(reg) < 0.3, "registration mean distances small: %s" % reg)
    check(sorted(field(model, "LandmarkLabels")) == sorted(LM_IDS), "model landmarks carried")
    ids = dict(zip(field(model, "LandmarkLabels"), field(model, "LandmarkPointIds")))
    check(all(int(ids[k]) == v for k, v in LM_IDS.items()), "landmark point ids: %s" % ids)
    # The mean is close to the mean of the (already corresponding) inputs.
    mean_in = np.mean([vtk_to_numpy(s.GetPoints().GetData()) for s in SHAPES], axis=0)
    mean_out = vtk_to_numpy(model.GetPoints().GetData())
    err = np.mean(np.linalg.norm(mean_out - mean_in, axis=1))
    print("   mean shape vs mean of inputs: %.3f mm; variances %s; registration %s" % (err, var, reg))
    check(err < 1.0, "mean shape within 1 mm of the inputs' mean (%.3f)" % err)

    # --- a partitioned data set collection, no landmarks, NumberOfModes ------------------
    build2 = simple.BuildShapeModel(Shapes=producer(pdc(SHAPES)), NumberOfModes=2, **FAST)
    model2 = lm.fetch(build2, "BuildShapeModel (PDC)")
    check(len(field(model2, "Variance")) == 2, "NumberOfModes = 2 keeps 2 modes")
    check(model2.GetPointData().GetArray("Mode2") is None, "no Mode2 array")

    # --- RegisterShapeModel -------------------------------------------------------------------
    ref_src, target_src = producer(SHAPES[0]), producer(SHAPES[2])
    regf = simple.RegisterShapeModel(Reference=ref_src, Target=target_src, Rank=60)
    out = lm.fetch(regf, "RegisterShapeModel")
    check(out.GetNumberOfPoints() == n, "registered mesh has the reference's vertices")
    res = vtk_to_numpy(out.GetPointData().GetArray("ResidualDistance"))
    mean_d, rms_d = field(out, "MeanDistance")[0], field(out, "RMSDistance")[0]
    print("   RegisterShapeModel: mean %.4f mm, RMS %.4f mm, max %.4f" % (
        mean_d, rms_d, field(out, "MaxDistance")[0]))
    check(abs(np.mean(res) - mean_d) < 1e-9, "MeanDistance = mean of ResidualDistance")
    check(mean_d < 0.1, "registration mean distance < 0.1 mm (%.4f)" % mean_d)
    regl = simple.RegisterShapeModel(Reference=ref_src, Target=target_src, Rank=60,
                                     ReferenceLandmarks=producer(landmarks_of(SHAPES[0])),
                                     TargetLandmarks=producer(landmarks_of(SHAPES[2])))
    outl = lm.fetch(regl, "RegisterShapeModel with landmarks")
    ld = field(outl, "LandmarkDistance")
    print("   with landmarks: landmark distances %s mm" % np.round(ld, 3))
    check(len(ld) == 5 and np.max(ld) < 0.5, "landmarks within 0.5 mm")

    # AlignRigidly: the target moved by a rigid motion; Nystrom low-rank approximation.
    p2 = vtk_to_numpy(SHAPES[2].GetPoints().GetData()).astype(float)
    a = 0.15
    rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    moved = shape(*PARAMS[2])
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(p2 @ rot.T + [5.0, -3.0, 2.0]), deep=True))
    moved.SetPoints(pts)
    rega = simple.RegisterShapeModel(Reference=ref_src, Target=producer(moved), Rank=60,
                                     AlignRigidly=1, LowRankMethod="Nystrom")
    outa = lm.fetch(rega, "RegisterShapeModel with AlignRigidly")
    print("   AlignRigidly + Nystrom: mean %.4f mm" % field(outa, "MeanDistance")[0])
    check(field(outa, "MeanDistance")[0] < 0.1, "rigidly moved target registered (< 0.1 mm)")

    # --- CrossValidateShapeModel ----------------------------------------------------------------
    cv = simple.CrossValidateShapeModel(Shapes=shapes_src, Landmarks=lms_src, **FAST)
    table = lm.fetch(cv, "CrossValidateShapeModel")
    check(table.GetNumberOfRows() == 4, "one row per shape")
    cols = [table.GetColumnName(i) for i in range(table.GetNumberOfColumns())]
    for c in ["Shape", "MeanDistance", "RMSDistance", "MaxDistance"] + \
            ["LandmarkError_" + k for k in LM_IDS]:
        check(c in cols, "column %s in %s" % (c, cols))
    loo = vtk_to_numpy(table.GetColumnByName("MeanDistance"))
    print("   leave-one-out mean distances %s mm" % np.round(loo, 3))
    check(np.all(np.isfinite(loo)) and np.all(loo >= 0), "finite errors")

    # --- errors ------------------------------------------------------------------------------
    field_data_checks()
    expect_error(lambda: simple.BuildShapeModel(Shapes=producer(multiblock(SHAPES[:1]))),
                 ["at least 2 training shapes"], "one shape")
    expect_error(lambda: simple.BuildShapeModel(Shapes=shapes_src, BoneSigma=0.0, **FAST),
                 ["BoneSigma", "> 0"], "zero BoneSigma")
    expect_error(lambda: simple.BuildShapeModel(Shapes=shapes_src, Rank=3 * n + 1),
                 ["rank %d is impossible" % (3 * n + 1)], "rank too large")
    bad = [landmarks_of(s) for s in SHAPES]
    bad[2] = landmark_set({"P": (0, 0, 0)})
    expect_error(lambda: simple.BuildShapeModel(Shapes=shapes_src, Landmarks=producer(multiblock(bad)),
                                                **FAST),
                 ["missing from shape 2"], "landmark missing from a shape")
    expect_error(lambda: simple.CrossValidateShapeModel(Shapes=producer(multiblock(SHAPES[:2]))),
                 ["at least 3"], "leave-one-out with 2 shapes")
    expect_error(lambda: simple.RegisterShapeModel(Reference=ref_src, Target=target_src,
                                                   ReferenceLandmarks=producer(landmarks_of(SHAPES[0]))),
                 ["only one of Reference and Target"], "landmarks on one side only")


run_main(main)
