"""RigidAlign on the real bones in Data/bones: a bone moved by a known transform
(general rotations, 180-degree axis flips, a mirror) is moved back onto itself, Transform equal
to the inverse of the applied one and RMSDistance below 1e-6; the output keeps the Moving
arrays (normals transformed, outward after a mirror); scaling; and the error cases (empty, NaN,
metre- and centimetre-scaled input, non-positive parameters); landmark initialisation; partial
overlap with TrimFraction (manske radius with its top 15 % cut off); a clustered 3k radius onto
its scaled original; a left radius onto a right one (Mirror = Automatic).

Bones: openforge left radius (STL, x50, 2 Loop subdivisions), OpenSim radius_lv (metres, x1000,
3 Loop subdivisions), manske ControlSample1 right radius (.vtp, mm, 35,847 vertices).
"""

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkPolyDataNormals

import ligament_modeling as lm
from ligament_testing import (affine, check, expect_ligament_error, landmarks, points_of,
                              polydata, producer, read_bone, rotation, run_main, setup,
                              triangles_of)

TOL = 1e-6
simple = setup()

BONES = [
    ("openforge radius", "openforge/left_radius.stl", 50.0, 2),
    ("OpenSim radius_lv", "opensim/radius_lv.vtp", 1000.0, 3),
    ("manske CS1 radius", "manske/ControlSample1_R_Radius_Mesh.vtp", 1.0, 0),
]


MIRROR_X = np.diag([-1.0, 1.0, 1.0])


def principal_axis(pts):
    c = pts.mean(axis=0)
    w, v = np.linalg.eigh(np.cov((pts - c).T))
    return v[:, -1]


def moved(bone, A):
    """Copy of `bone` with points A*x, triangles reversed if A mirrors (stays outward), with
    point normals and a scalar array to check that the arrays are carried along."""
    pts = points_of(bone) @ A[:3, :3].T + A[:3, 3]
    tris = triangles_of(bone)
    if np.linalg.det(A[:3, :3]) < 0:
        tris = tris[:, ::-1]
    pd = polydata(pts, tris)
    n = vtkPolyDataNormals()
    n.SetInputData(pd)
    n.SplittingOff()
    n.ConsistencyOff()
    n.AutoOrientNormalsOff()
    n.ComputePointNormalsOn()
    n.Update()
    out = vtkPolyData()
    out.DeepCopy(n.GetOutput())
    ids = numpy_to_vtk(np.arange(out.GetNumberOfPoints(), dtype=float), deep=True)
    ids.SetName("VertexIndex")
    out.GetPointData().AddArray(ids)
    return out


def field(data, name):
    arr = data.GetFieldData().GetArray(name)
    check(arr is not None, "field data %s missing" % name)
    return arr


def signed_volume(pd):
    p = points_of(pd)
    t = triangles_of(pd)
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def outwardness(pd):
    """Sum over triangles of (area vector) . (triangle centre - surface centre): positive when
    the normals point away from the centre (also for open surfaces such as cut shafts)."""
    p = points_of(pd)
    t = triangles_of(pd)
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    n = 0.5 * np.cross(b - a, c - a)
    g = (a + b + c) / 3.0
    return float(np.einsum("ij,ij->i", n, g - g.mean(axis=0)).sum())


def align(moving, fixed_src, **props):
    f = simple.RigidAlign(Moving=producer(moving), Fixed=fixed_src)
    for k, v in props.items():
        setattr(f, k, v)
    out = lm.fetch(f, "RigidAlign")
    return f, out


def check_recovered(name, bone, bone_src, A, **props):
    mov = moved(bone, A)
    _, out = align(mov, bone_src, **props)
    T = np.array([field(out, "Transform").GetComponent(0, k) for k in range(16)]).reshape(4, 4)
    err = np.abs(T - np.linalg.inv(A)).max()
    rms = field(out, "RMSDistance").GetTuple1(0)
    mirrored = np.linalg.det(A[:3, :3]) < 0
    print("   %s: max |T - A^-1| %.2e, RMS %.2e mm, %d iterations, candidate %d, mirrored %d" % (
        name, err, rms, field(out, "Iterations").GetTuple1(0),
        field(out, "FlipCandidate").GetTuple1(0), field(out, "Mirrored").GetTuple1(0)))
    check(err < TOL, "%s: Transform differs from the inverse of the applied one by %g" % (name, err))
    check(rms < TOL, "%s: RMSDistance %g" % (name, rms))
    check(field(out, "Mirrored").GetTuple1(0) == (1.0 if mirrored else 0.0), name + ": Mirrored")
    check(abs(field(out, "Scale").GetTuple1(0) - 1.0) < 1e-9, name + ": Scale 1")
    check(field(out, "Converged").GetTuple1(0) == 1.0, name + ": converged")
    # The output is the Moving mesh moved back onto the bone.
    d = np.abs(points_of(out) - points_of(bone)).max()
    check(d < TOL, "%s: output points equal the bone's (max diff %g mm)" % (name, d))
    check(out.GetNumberOfPolys() == mov.GetNumberOfPolys(), name + ": polygons kept")
    check(out.GetPointData().GetArray("VertexIndex") is not None, name + ": point arrays kept")
    # Outward orientation and normals: same as the bone's own.
    vb, vo = signed_volume(bone), signed_volume(out)
    check(abs(vo - vb) <= 1e-6 * abs(vb), "%s: signed volume %g equals the bone's %g" % (name, vo, vb))
    ref = moved(bone, np.eye(4)).GetPointData().GetNormals()
    nrm = out.GetPointData().GetNormals()
    check(nrm is not None, name + ": normals kept")
    dn = np.abs(vtk_to_numpy(nrm) - vtk_to_numpy(ref)).max()
    check(dn < 1e-5, "%s: normals transformed (max diff %g)" % (name, dn))
    return out


def expect_error(moving, fixed_src, words, what, **props):
    expect_ligament_error(simple.RigidAlign(Moving=producer(moving), Fixed=fixed_src, **props),
                          words, what, "RigidAlign")


def main():
    for name, rel, scale, subdiv in BONES:
        bone = read_bone(rel, scale=scale, subdivisions=subdiv)
        src = producer(bone)
        pts = points_of(bone)
        axis = principal_axis(pts)
        print("%s: %d vertices" % (name, bone.GetNumberOfPoints()))
        general = affine(rotation(41, (1, 2, -3)), (15.0, -30.0, 8.0))
        check_recovered(name + " rotation+translation", bone, src, general)
        flip = affine(rotation(25, (0, 1, 1)) @ rotation(180, axis), (-5.0, 12.0, 40.0))
        check_recovered(name + " 180-degree flip about the main axis", bone, src, flip)
        flip2 = affine(rotation(180, np.cross(axis, (1, 0, 0))), (3.0, 3.0, 3.0))
        check_recovered(name + " 180-degree flip across the main axis", bone, src, flip2)
        mirror = affine(rotation(70, (1, -1, 2)) @ MIRROR_X, (20.0, 0.0, -10.0))
        check_recovered(name + " mirror (Mirror = On)", bone, src, mirror, Mirror="On")
        mirror_flip = affine(rotation(180, axis) @ MIRROR_X, (0.0, -8.0, 2.0))
        check_recovered(name + " mirror + flip (Mirror = Automatic)", bone, src, mirror_flip,
                        Mirror="Automatic")

        # Scaling when allowed: moving = 1.2 R x + t gives Scale = 1/1.2.
        S = affine(1.2 * rotation(30, (1, 0, 0)), (4.0, 5.0, 6.0))
        _, out = align(moved(bone, S), src, AllowScaling=1)
        sc = field(out, "Scale").GetTuple1(0)
        check(abs(sc - 1 / 1.2) < TOL, "%s: Scale %.9f equals 1/1.2" % (name, sc))
        d = np.abs(points_of(out) - pts).max()
        check(d < TOL, "%s: scaled copy moved back onto the bone (max diff %g)" % (name, d))

        # Landmark initialisation: 5 labelled landmarks about 1 mm off, listed in another
        # order on Moving; ICP then recovers the exact transform.
        A = affine(rotation(150, (2, -1, 1)), (30.0, -20.0, 10.0))
        idx = np.linspace(0, len(pts) - 1, 5).astype(int)
        off = np.array([0.6, -0.5, 0.4])
        fixed_lm = {"L%d" % k: pts[i] + (off if k % 2 else -off) for k, i in enumerate(idx)}
        moving_lm = {"L%d" % k: A[:3, :3] @ pts[i] + A[:3, 3] for k, i in reversed(list(enumerate(idx)))}
        f = simple.RigidAlign(Moving=producer(moved(bone, A)), Fixed=src,
                              MovingLandmarks=producer(landmarks(moving_lm)),
                              FixedLandmarks=producer(landmarks(fixed_lm)))
        out = lm.fetch(f, "RigidAlign with landmarks")
        T = np.array([field(out, "Transform").GetComponent(0, k) for k in range(16)]).reshape(4, 4)
        err = np.abs(T - np.linalg.inv(A)).max()
        init = out.GetFieldData().GetAbstractArray("Initialisation").GetValue(0)
        lrms = field(out, "LandmarkRMSDistance").GetTuple1(0)
        print("   %s landmarks: max |T - A^-1| %.2e, landmark RMS %.3f mm" % (name, err, lrms))
        check(init == "landmarks", name + ": initialised from landmarks (%s)" % init)
        check(err < TOL, "%s: landmark-initialised transform off by %g" % (name, err))
        check(0.1 < lrms < 1.5, "%s: landmark RMS %g" % (name, lrms))

        if name.startswith("manske"):
            # Partial overlap: Fixed without its top 15 % along z (the length axis in the CT
            # frame), Moving the whole radius slightly moved; trimmed ICP still recovers it.
            tris = triangles_of(bone)
            z = pts[:, 2]
            cut = z.min() + 0.85 * (z.max() - z.min())
            keep = tris[pts[tris].max(axis=1)[:, 2] < cut]
            partial = polydata(pts, keep)
            overlap = len(np.unique(keep)) / float(len(pts))
            P = affine(rotation(8, (1, 1, 0)), (2.0, -1.5, 3.0))
            trim = np.floor(100 * (overlap - 0.05)) / 100
            _, out = align(moved(bone, P), producer(partial), TrimFraction=trim,
                           UsePrincipalAxes=0)
            T = np.array([field(out, "Transform").GetComponent(0, k) for k in range(16)]).reshape(4, 4)
            err = np.abs(T - np.linalg.inv(P)).max()
            rms = field(out, "RMSDistance").GetTuple1(0)
            rms_all = field(out, "RMSDistanceAll").GetTuple1(0)
            print("   %s partial (overlap %.2f, TrimFraction %.2f): max |T - A^-1| %.2e, RMS %.2e, "
                  "RMS all %.2f mm" % (name, overlap, trim, err, rms, rms_all))
            check(err < TOL, "%s partial overlap: transform off by %g" % (name, err))
            check(rms < TOL, "%s partial overlap: trimmed RMS %g" % (name, rms))
            check(rms_all > 0.5, "%s partial overlap: untrimmed RMS %g shows the cut" % (name, rms_all))

        if name.startswith("manske"):
            # Different meshes: the radius clustered to ~3k vertices against the original
            # scaled by 1.1 and moved; the scale and pose come back to the clustering error.
            from vtkmodules.vtkFiltersCore import vtkQuadricClustering
            q = vtkQuadricClustering()
            q.AutoAdjustNumberOfDivisionsOff()
            q.SetNumberOfDivisions(30, 30, 30)
            q.SetInputData(bone)
            q.Update()
            small = q.GetOutput()
            G = affine(1.1 * rotation(160, axis), (5.0, 6.0, 7.0))
            big = moved(bone, G)
            _, out = align(small, producer(big), AllowScaling=1)
            T = np.array([field(out, "Transform").GetComponent(0, k) for k in range(16)]).reshape(4, 4)
            ps = points_of(small)
            disp = np.linalg.norm((ps @ T[:3, :3].T + T[:3, 3]) - (ps @ G[:3, :3].T + G[:3, 3]),
                                  axis=1).max()
            sc = field(out, "Scale").GetTuple1(0)
            print("   %s clustered (%d vertices) to the original x1.1: scale %.6f, max vertex "
                  "error %.4f mm" % (name, small.GetNumberOfPoints(), sc, disp))
            check(abs(sc - 1.1) < 1e-3, "%s clustered: scale %g, not 1.1" % (name, sc))
            check(disp < 0.05, "%s clustered: vertices %g mm off the true transform" % (name, disp))

            # Left to right: ControlSample2's left radius onto ControlSample1's right one.
            left = read_bone("manske/ControlSample2_L_Radius_Mesh.vtp")
            _, off = align(left, src, Mirror="Off")
            _, auto = align(left, src, Mirror="Automatic")
            r_off = field(off, "RMSDistance").GetTuple1(0)
            r_auto = field(auto, "RMSDistance").GetTuple1(0)
            print("   left CS2 radius onto right CS1: RMS %.3f mm unmirrored, %.3f mm with "
                  "Mirror = Automatic (Mirrored = %d)" % (r_off, r_auto,
                                                           field(auto, "Mirrored").GetTuple1(0)))
            check(field(auto, "Mirrored").GetTuple1(0) == 1.0, "left onto right: not mirrored")
            check(r_auto < 0.5 * r_off, "left onto right: mirroring does not fit better")
            check(outwardness(auto) > 0 and outwardness(left) > 0,
                  "left onto right: mirrored output not outward (%g, input %g)" % (
                      outwardness(auto), outwardness(left)))

        if name.startswith("openforge"):
            # Errors.
            one = simple.RigidAlign(Moving=producer(bone), Fixed=src,
                                    FixedLandmarks=producer(landmarks(fixed_lm)))
            try:
                lm.fetch(one)
                check(False, "one landmark input: no LigamentError")
            except lm.LigamentError as e:
                check("connect both landmark inputs" in str(e), "one landmark input: %s" % e)
            wrong = dict(fixed_lm)
            wrong["X9"] = wrong.pop("L0")
            two = simple.RigidAlign(Moving=producer(bone), Fixed=src,
                                    MovingLandmarks=producer(landmarks(moving_lm)),
                                    FixedLandmarks=producer(landmarks(wrong)))
            try:
                lm.fetch(two)
                check(False, "unknown landmark label: no LigamentError")
            except lm.LigamentError as e:
                check("'L0'" in str(e) and "not in FixedLandmarks" in str(e),
                      "unknown landmark label: %s" % e)
            empty = producer(vtkPolyData())
            expect_error(vtkPolyData(), src, ["Moving is empty"], "empty Moving")
            expect_error(bone, empty, ["Fixed is empty"], "empty Fixed")
            nan = moved(bone, np.eye(4))
            p = vtk_to_numpy(nan.GetPoints().GetData())
            p[3, 2] = np.nan
            nan.GetPoints().Modified()
            expect_error(nan, src, ["Moving", "point 3", "non-finite"], "NaN in Moving")
            metres = moved(bone, affine(0.001 * np.eye(3), (0, 0, 0)))
            expect_error(metres, src, ["Moving", "metres", "millimetres"], "metre-scaled Moving")
            cm = moved(bone, affine(0.1 * np.eye(3), (0, 0, 0)))
            expect_error(cm, src, ["different units", "AllowScaling"], "cm Moving vs mm Fixed")
            for prop, value, word in (("MaximumIterations", 0, "MaximumIterations"),
                                      ("TrimFraction", 0.0, "TrimFraction"),
                                      ("TrimFraction", -0.5, "TrimFraction"),
                                      ("Tolerance", 0.0, "Tolerance"),
                                      ("Tolerance", -1e-3, "Tolerance")):
                expect_error(bone, src, [word], "%s = %g" % (prop, value), **{prop: value})


run_main(main)
