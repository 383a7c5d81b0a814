"""Complete FE models (FEModel Static of the FEBio and Abaqus writers) solved by CalculiX
(ccx 2.20, Debian calculix-ccx) through paraview.simple:

* a straight slab ligament (30 x 9.7 x 1.3 mm, bone A at x = 0, bone B at x = 30): the
  reaction force on the fixed nodes matches E1 * A * strain within 10 % (small strain, linear
  material, fibres along the slab), also with nu23 = 0.7 (inside -1 < nu23 < 1), and scales
  with the modulus and the strain; with the fibres turned across the slab (a FiberDirection
  cell array of the input) it falls towards E2 * A * strain: the per-element orientation is
  used; the FEBio model's bulk modulus k is 50 x the matrix shear modulus by default (also
  with nu23 = 0.7), or BulkModulus as given;
* real pairs (Data/bones): the central band on the openforge, OpenSim *_lv and
  manske CS1 pairs (as test_real_bones), AB and DOB between the OpenSim *_lv bones with the
  landmarks of PlaceLandmarksByPercentage (as test_pipeline_real; the other three IOM
  ligaments are refused there, README Limits): at least 99 % of the tetrahedra within the
  radius-edge bound, none inverted; ccx converges, the two contact sets' reactions balance, the
  ligament is in tension and |F| is within 20 % of E1 * (V / L) * strain (V / L: the mean
  cross-section; curved, tapering sheets are not prisms); the .feb passes the structural check;
* bad input: a Static export of a mesh without contact labels or with one contact set only is
  refused with a message, while the mesh-only export of the same mesh works.
Run by CTest under pvpython."""

import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid

import ligament_modeling as lm
from fe_testing import check_feb, solve_static
from ligament_modeling.definition import load_definition
from ligament_modeling.ligaments import fe_model_value, InputError
from ligament_modeling.placement import place_iom_landmarks
from ligament_testing import (check, facing_landmarks, landmarks, producer, read_bone,
                              run_main, setup, tet_quality)

E1, E2 = 166.0, 11.0
L, W, T = 30.0, 9.7, 1.3


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    return a.GetVariantValue(0).ToDouble()


def write(simple, proxy, path, **props):
    lm.update(simple.CreateWriter(path, proxy, BoneAName="Radius", BoneBName="Ulna", **props),
              "writing %s" % os.path.basename(path))
    return path


def slab(simple):
    plane = simple.Plane(Origin=[0, 0, 0], Point1=[L, 0, 0], Point2=[0, W, 0], XResolution=20,
                         YResolution=7)
    lab = simple.Calculator(Input=simple.Triangulate(Input=plane), ResultArrayName="BoneContact",
                            ResultArrayType="Int",
                            Function="(coordsX < 0.001) + 2*(coordsX > %g)" % (L - 0.001))
    return simple.TetrahedralizeLigament(Input=simple.ExtrudeLigament(Input=lab, Thickness=T))


def with_fibres(grid, direction):
    """A copy of the grid whose FiberDirection is `direction` everywhere."""
    g = vtkUnstructuredGrid()
    g.DeepCopy(grid)
    arr = numpy_to_vtk(np.tile(np.asarray(direction, float), (g.GetNumberOfCells(), 1)), deep=True)
    arr.SetName("FiberDirection")
    g.GetCellData().RemoveArray("FiberDirection")
    g.GetCellData().AddArray(arr)
    return g


def check_slab(simple, tmp):
    tet = slab(simple)
    g = lm.fetch(tet, "slab")
    fib = vtk_to_numpy(g.GetCellData().GetArray("FiberDirection"))
    check(np.abs(fib - [1, 0, 0]).max() < 1e-9, "slab fibres are not along x: %s" % fib[:3])
    check(abs(field(g, "FiberLength") - L) < 1e-9, "slab fibre length %g" % field(g, "FiberLength"))
    inp = write(simple, tet, os.path.join(tmp, "slab.inp"), FEModel=1, PartName="SLAB")
    r = solve_static(inp, 0.10, area=W * T)
    print("slab: %d tets; reaction on the radius nodes %s N, |F| %.3f N; E1 A strain = %.3f N "
          "(ratio %.4f)" % (g.GetNumberOfCells(), np.round(r["fixed"], 4), r["force"],
                            r["expected"], r["ratio"]))
    check(r["fixed"][0] < 0 and abs(r["fixed"][1]) + abs(r["fixed"][2]) < 1e-3 * r["force"],
          "slab reaction not along -x: %s" % r["fixed"])
    # The modulus and the strain are honoured: F scales with both.
    inp2 = write(simple, tet, os.path.join(tmp, "slab2.inp"), FEModel=1, PartName="SLAB",
                 FiberModulus=300.0, Strain=0.01)
    r2 = solve_static(inp2, 0.10, area=W * T)
    print("slab, E1 300 MPa, strain 0.01: |F| %.3f N, E1 A strain = %.3f N (ratio %.4f)"
          % (r2["force"], r2["expected"], r2["ratio"]))
    check(abs(r2["force"] / r["force"] - (300.0 * 0.01) / (E1 * 0.02)) < 0.01,
          "force does not scale with E1 x strain: %g vs %g" % (r2["force"], r["force"]))
    # Fibres across the slab (y): the stiff axis no longer runs along the pull.
    across = producer(with_fibres(g, (0.0, 1.0, 0.0)))
    inp3 = write(simple, across, os.path.join(tmp, "slab_across.inp"), FEModel=1, PartName="SLAB")
    r3 = solve_static(inp3, area=W * T)
    print("slab, fibres across: |F| %.3f N, E2 A strain = %.3f N" % (r3["force"],
                                                                    E2 * W * T * 0.02))
    check(r3["force"] < 0.2 * r["force"] and r3["force"] > 0.8 * E2 * W * T * 0.02,
          "fibres across: %g N (along: %g N)" % (r3["force"], r["force"]))
    feb = write(simple, tet, os.path.join(tmp, "slab.feb"), FEModel=1, PartName="SLAB")
    s = check_feb(feb)
    check(np.abs(s["fibers"] - [1, 0, 0]).max() < 1e-9, "FEBio fibres of the slab")
    check(np.allclose(s["maps"]["Ulna_contact_ux"], 0.02 * L, atol=1e-12) and
          np.allclose(s["maps"]["Ulna_contact_uy"], 0.0), "FEBio displacements of the slab")
    check_febio_bulk_modulus(simple, tet, tmp, s)
    # nu23 above 0.5 is a legal transversely isotropic matrix (-1 < nu23 < 1): it reaches the
    # deck (with G23 = E2 / (2 (1 + nu23))), ccx solves it, and the fibres still carry the load.
    inp4 = write(simple, tet, os.path.join(tmp, "slab_nu23.inp"), FEModel=1, PartName="SLAB",
                 TransversePoissonRatio=0.7)
    r4 = solve_static(inp4, 0.10, area=W * T)
    c = r4["info"]["constants"]
    print("slab, nu23 0.7: constants %s; |F| %.3f N, E1 A strain = %.3f N (ratio %.4f)"
          % (c, r4["force"], r4["expected"], r4["ratio"]))
    check(c[5] == 0.7, "nu23 of the deck: %s" % c)
    g23 = float(open(inp4).read().split("*ELASTIC, TYPE=ENGINEERING CONSTANTS\n")[1]
                .splitlines()[1].split(",")[0])
    check(abs(g23 - E2 / (2 * 1.7)) < 1e-12, "G23 of the deck with nu23 0.7: %r" % g23)
    # The mesh-only default is unchanged: no material, no step.
    mesh_only = write(simple, tet, os.path.join(tmp, "slab_mesh.inp"), PartName="SLAB")
    check("*STEP" not in open(mesh_only).read(), "the default export is not mesh-only")
    return r


def check_febio_bulk_modulus(simple, tet, tmp, s):
    """FEBio's k: by default 50 x the matrix shear modulus mu = E2 / (2 (1 + nu23)) (k from nu23,
    E2 / (3 (1 - 2 nu23)) = 18.3 MPa, made the uncoupled fibre 34 % too soft, docs/FEExport.md),
    else BulkModulus as given; the matrix (c1 = mu / 2) follows nu23."""
    mu = E2 / (2 * (1 + 0.4))
    mat = s["materials"]["SLAB_material"]
    print("slab.feb: c1 %r, k %r (50 mu = %r)" % (mat["c1"], mat["k"], 50 * mu))
    check(abs(mat["c1"] - mu / 2) < 1e-12 and abs(mat["k"] - 50 * mu) < 1e-10,
          "default FEBio material: c1 %r, k %r; expected %r, %r" % (mat["c1"], mat["k"], mu / 2,
                                                                    50 * mu))
    given = check_feb(write(simple, tet, os.path.join(tmp, "slab_k.feb"), FEModel=1,
                            PartName="SLAB", BulkModulus=333.5))["materials"]["SLAB_material"]
    check(given["k"] == 333.5 and abs(given["c1"] - mu / 2) < 1e-12,
          "BulkModulus 333.5: k %r, c1 %r" % (given["k"], given["c1"]))
    mu7 = E2 / (2 * (1 + 0.7))
    nu = check_feb(write(simple, tet, os.path.join(tmp, "slab_nu23.feb"), FEModel=1,
                         PartName="SLAB", TransversePoissonRatio=0.7))["materials"]["SLAB_material"]
    check(abs(nu["c1"] - mu7 / 2) < 1e-12 and abs(nu["k"] - 50 * mu7) < 1e-10,
          "nu23 0.7: c1 %r, k %r; expected %r, %r" % (nu["c1"], nu["k"], mu7 / 2, 50 * mu7))


def real_cases(simple):
    """(name, sheet proxy, thickness) of the real pairs."""
    out = []
    for name, ra, ul, scale, sub, axis in (
            ("openforge", "openforge/left_radius.stl", "openforge/left_ulna.stl", 50.0, 3, None),
            ("opensim_lv", "opensim/radius_lv.vtp", "opensim/ulna_lv.vtp", 1000.0, 3, None),
            ("manske_CS1", "manske/ControlSample1_R_Radius_Mesh.vtp",
             "manske/ControlSample1_R_Ulna_Mesh.vtp", 1.0, 0, (0.0, 0.0, 1.0))):
        radius, ulna = read_bone(ra, scale, sub), read_bone(ul, scale, sub)
        span = {"P": 0.55, "D": 0.45} if axis is None else {"P": 0.85, "D": 0.7}
        lms, _ = facing_landmarks(radius, ulna, span, "R_", "U_", axis)
        sheet = simple.LigamentSheet(BoneA=producer(radius), BoneB=producer(ulna),
                                     Landmarks=producer(landmarks(lms)), LigamentName="CB",
                                     BoneALandmark1="R_P", BoneALandmark2="R_D",
                                     BoneBLandmark1="U_P", BoneBLandmark2="U_D")
        out.append(("%s CB" % name, sheet, 1.3 if axis is None else 0.3))
    definition = load_definition(None)
    radius = producer(read_bone("opensim/radius_lv.vtp", 1000.0, 2))
    ulna = producer(read_bone("opensim/ulna_lv.vtp", 1000.0, 2))
    placed = place_iom_landmarks(radius, ulna, definition)
    for lig in definition.ligaments:
        if lig.name in ("AB", "DOB"):
            props = lig.sheet_properties()
            props.update(BoneA=radius, BoneB=ulna, Landmarks=placed["landmarks"])
            out.append(("opensim_lv %s" % lig.name, simple.LigamentSheet(**props), lig.thickness))
    return out


def check_real(simple, tmp):
    rows = []
    for name, sheet, thickness in real_cases(simple):
        solid = simple.ExtrudeLigament(Input=sheet, Thickness=thickness)
        tet = simple.TetrahedralizeLigament(Input=solid)
        g = lm.fetch(tet, "TetrahedralizeLigament %s" % name)
        vol, rer = tet_quality(g)
        bound = 1.5
        above = float((rer > bound * (1 + 1e-9)).mean())
        check(vol.min() > 0 and field(g, "InvertedTetrahedra") == 0, "%s: inverted tets" % name)
        check(above <= 0.01, "%s: %.2f %% of the tets above the radius-edge bound %g"
              % (name, 100 * above, bound))
        check(abs(field(g, "ShareAboveRadiusEdgeBound") - above) < 1e-12,
              "%s: field ShareAboveRadiusEdgeBound %g, recomputed %g"
              % (name, field(g, "ShareAboveRadiusEdgeBound"), above))
        check(int(field(g, "TetrahedraAboveRadiusEdgeBound")) == int((rer > bound * (1 + 1e-9)).sum()),
              "%s: TetrahedraAboveRadiusEdgeBound" % name)
        fib = vtk_to_numpy(g.GetCellData().GetArray("FiberDirection"))
        check(fib.shape == (g.GetNumberOfCells(), 3) and
              np.allclose(np.linalg.norm(fib, axis=1), 1.0), "%s: FiberDirection" % name)
        stem = os.path.join(tmp, name.replace(" ", "_"))
        inp = write(simple, tet, stem + ".inp", FEModel=1, PartName=name.split()[-1])
        r = solve_static(inp, 0.20, volume=vol.sum())
        # The pull runs along the ligament: the fixed set's reaction against the mean fibre.
        mean_fibre = fib.mean(axis=0)
        cos = -(r["fixed"] @ mean_fibre) / (np.linalg.norm(r["fixed"]) * np.linalg.norm(mean_fibre))
        check(cos > 0.9, "%s: reaction %s not along the fibres (cos %.3f)" % (name, r["fixed"], cos))
        feb = write(simple, tet, stem + ".feb", FEModel=1, PartName=name.split()[-1])
        check_feb(feb)
        rows.append((name, g.GetNumberOfCells(), 100 * field(g, "FirstPassShareAboveBound"),
                     100 * above, rer.max(), field(g, "MinDihedralAngle"),
                     int(field(g, "SurfaceRemeshed")), r["force"], r["expected"], r["ratio"], cos))
    print("case | tets | above bound before remeshing (%) | above bound (%) | max ratio | min "
          "dihedral (deg) | remeshed | |F| (N) | E1 V/L strain (N) | ratio | cos to fibres")
    for row in rows:
        print("%s | %d | %.2f | %.2f | %.2f | %.1f | %d | %.2f | %.2f | %.3f | %.3f" % row)


def check_bad_input(simple, tmp):
    plane = simple.Plane(Origin=[0, 0, 0], Point1=[10, 0, 0], Point2=[0, 5, 0], XResolution=5,
                         YResolution=3)
    tet = simple.TetrahedralizeLigament(Input=simple.ExtrudeLigament(
        Input=simple.Triangulate(Input=plane), Thickness=1.0))
    g = lm.fetch(tet, "unlabelled box")
    check(g.GetCellData().GetArray("FiberDirection") is None, "FiberDirection without labels")
    for ext in ("inp", "feb"):
        path = os.path.join(tmp, "unlabelled.%s" % ext)
        try:
            write(simple, tet, path, FEModel=1)
            check(False, "a static model of an unlabelled mesh was written")
        except lm.LigamentError as e:
            check("BoneContact" in str(e) and "Mesh" in str(e), "message: %s" % e)
            print("refused as expected: %s" % e)
        check(not os.path.exists(path), "a refused model left a file")
        write(simple, tet, path)  # the mesh-only export works
        check(os.path.getsize(path) > 0, "mesh-only export of the unlabelled mesh")
    one = simple.Calculator(Input=simple.Triangulate(Input=plane), ResultArrayName="BoneContact",
                            ResultArrayType="Int", Function="(coordsX < 0.001)")
    tet1 = simple.TetrahedralizeLigament(Input=simple.ExtrudeLigament(Input=one, Thickness=1.0))
    try:
        write(simple, tet1, os.path.join(tmp, "one.inp"), FEModel=1)
        check(False, "a static model with one contact set was written")
    except lm.LigamentError as e:
        check("bone B" in str(e) and "export the mesh only" in str(e), "message: %s" % e)
        print("refused as expected: %s" % e)
    write(simple, tet1, os.path.join(tmp, "one.inp"))
    # The tools' --fe-model values.
    check(fe_model_value("mesh") == 0 and fe_model_value("static") == 1 and
          fe_model_value(None) == 1, "fe_model_value")
    try:
        fe_model_value("dynamic")
        check(False, "--fe-model dynamic accepted")
    except InputError as e:
        check("mesh or static" in str(e), str(e))


def main():
    simple = setup()
    tmp = tempfile.mkdtemp(prefix="fe_models_")
    try:
        check_slab(simple, tmp)
        check_bad_input(simple, tmp)
        check_real(simple, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


run_main(main)
