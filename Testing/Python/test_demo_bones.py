"""Checks of the SYNTHETIC demo-bone generator (Python/ligament_modeling/demo_bones.py) and of
the committed demo data in Data/demo. Runs under pvpython (uses VTK for independent checks)."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.environ.get("LIGAMENT_SOURCE_DIR",
                os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")), "Python"))
from ligament_modeling import demo_bones as db  # noqa: E402
from ligament_modeling.definition import load_definition  # noqa: E402

from vtkmodules.vtkFiltersCore import vtkFeatureEdges  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkMassProperties  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkCellLocator  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

SRC = os.environ.get("LIGAMENT_SOURCE_DIR",
                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def feature_edge_counts(pd):
    counts = {}
    for name, flags in (("boundary", (1, 0, 0)), ("non_manifold", (0, 1, 0))):
        fe = vtkFeatureEdges()
        fe.SetInputData(pd)
        fe.SetBoundaryEdges(flags[0])
        fe.SetNonManifoldEdges(flags[1])
        fe.SetFeatureEdges(0)
        fe.SetManifoldEdges(0)
        fe.Update()
        counts[name] = fe.GetOutput().GetNumberOfCells()
    return counts


class DemoBones(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.fa = db.make_forearm()

    def test_closed_manifold_outward(self):
        for bone in (self.fa.radius, self.fa.ulna):
            rep = db.edge_report(bone.triangles)
            self.assertEqual(rep["boundary"], 0, bone.name)
            self.assertEqual(rep["non_manifold"], 0, bone.name)
            self.assertEqual(rep["inconsistent"], 0, bone.name)
            # Euler characteristic of a sphere
            self.assertEqual(len(bone.points) - rep["edges"] + len(bone.triangles), 2)
            pd = db.bone_polydata(bone)
            fe = feature_edge_counts(pd)
            self.assertEqual(fe, {"boundary": 0, "non_manifold": 0}, bone.name)
            vol = db.signed_volume(bone.points, bone.triangles)
            mp = vtkMassProperties()
            mp.SetInputData(pd)
            mp.Update()
            self.assertGreater(vol, 0, bone.name)
            self.assertAlmostEqual(vol / mp.GetVolume(), 1.0, places=3)
            # realistic bone volumes (tens of cm^3)
            self.assertTrue(20e3 < vol < 120e3, (bone.name, vol))

    def test_size_and_lengths(self):
        r, u = self.fa.radius, self.fa.ulna
        for bone in (r, u):
            self.assertTrue(2500 <= len(bone.points) <= 3500, len(bone.points))
            ext = bone.points[:, 2].max() - bone.points[:, 2].min()
            self.assertAlmostEqual(ext, bone.length, places=6)
        self.assertTrue(220 <= r.length <= 260, r.length)
        self.assertTrue(240 <= u.length <= 280, u.length)
        self.assertGreater(u.points[:, 2].max(), r.points[:, 2].max() + 10)  # olecranon
        self.assertLess(r.points[:, 2].min(), u.points[:, 2].min())          # radial styloid
        # side by side, radius lateral (+x); 20..30 mm centre to centre at mid-shaft
        zmid = r.z_at(0.5)
        xr = float(r.centre(r.t_at(zmid))[0])
        xu = float(u.centre(u.t_at(zmid))[0])
        self.assertTrue(20 <= xr - xu <= 30, xr - xu)
        # the bones do not touch
        self.assertGreater(db.x_gap(r.points, r.triangles, u.points, u.triangles), 1.0)

    def test_shape_features(self):
        r, u = self.fa.radius, self.fa.ulna

        def width(bone, t):
            th = np.linspace(0, 2 * np.pi, 360, endpoint=False)
            p = bone.surface_point(t, th)
            return p[:, 0].max() - p[:, 0].min()
        # radial head and distal flare wider than the shaft; ulnar head, proximal widening
        self.assertGreater(width(r, 0.97), 1.3 * width(r, 0.5))
        self.assertGreater(width(r, 0.04), 1.5 * width(r, 0.5))
        self.assertGreater(width(u, 0.85), 1.3 * width(u, 0.3))
        self.assertGreater(width(u, 0.04), width(u, 0.10))
        # lateral bow of the radius: centreline at the apex off the chord by the bow
        self.assertAlmostEqual(float(r.centre(0.6)[0]) - r.x_chord, r.params.bow, places=1)
        # crest: ridge on the facing side, higher than its neighbourhood
        for bone in (r, u):
            t = 0.45
            c = bone.section_radius(t, bone.crest_theta)
            side = bone.section_radius(t, bone.crest_theta + np.radians(45))
            self.assertGreater(c - side, 1.0, bone.name)

    def test_landmarks(self):
        r, u = self.fa.radius, self.fa.ulna
        for bone, other in ((r, u), (u, r)):
            pd = db.bone_polydata(bone)
            loc = vtkCellLocator()
            loc.SetDataSet(pd)
            loc.BuildLocator()
            for pct in (10, 15, 23, 29, 37, 44, 53, 62, 64, 79, 80):
                lm = db.crest_landmark(bone, pct)
                p = lm["point"]
                closest = [0.0, 0.0, 0.0]
                import vtkmodules.vtkCommonCore as cc
                cid, sub, d2 = cc.reference(0), cc.reference(0), cc.reference(0.0)
                loc.FindClosestPoint(list(p), closest, cid, sub, d2)
                self.assertLess(float(d2) ** 0.5, 1e-6, (bone.name, pct))   # on the mesh
                zt = bone.z_distal + pct / 100.0 * bone.length
                self.assertLess(abs(p[2] - zt), 1.0, (bone.name, pct))
                self.assertLess(abs(lm["vertex"][2] - zt), 2.0, (bone.name, pct))
                self.assertLess(np.linalg.norm(lm["analytic_point"] - p), 0.2)
                # facing the other bone: towards it from the bone's centreline
                cx, cy = bone.centre(bone.t_at(p[2]))
                ox, oy = other.centre(np.clip(other.t_at(p[2]), 0, 1))
                towards = np.array([ox - cx, oy - cy])
                towards /= np.linalg.norm(towards)
                radial = np.array([p[0] - cx, p[1] - cy])
                self.assertGreater(radial @ towards / np.linalg.norm(radial), 0.95)
        with self.assertRaises(ValueError):
            db.crest_landmark(r, 120)

    def test_cohort_deterministic_and_varied(self):
        a = db.make_cohort(4, seed=11)
        b = db.make_cohort(4, seed=11)
        c = db.make_cohort(4, seed=12)
        for fa, fb in zip(a, b):
            np.testing.assert_array_equal(fa.radius.points, fb.radius.points)
            np.testing.assert_array_equal(fa.ulna.points, fb.ulna.points)
            np.testing.assert_array_equal(fa.ulna.triangles, fb.ulna.triangles)
        # subject i does not depend on the cohort size
        np.testing.assert_array_equal(db.make_cohort(2, seed=11)[1].radius.points,
                                      a[1].radius.points)
        lengths = [fa.radius.length for fa in a]
        self.assertGreater(np.std(lengths), 1.0)
        self.assertGreater(len(set(round(fa.params.spacing, 6) for fa in a)), 2)
        for fa, fc in zip(a, c):
            self.assertFalse(np.allclose(fa.radius.points, fc.radius.points))
        for fa in a + c:
            for bone in (fa.radius, fa.ulna):
                rep = db.edge_report(bone.triangles)
                self.assertEqual((rep["boundary"], rep["non_manifold"], rep["inconsistent"]),
                                 (0, 0, 0))
                self.assertGreater(db.signed_volume(bone.points, bone.triangles), 0)
            self.assertTrue(200 <= fa.radius.length <= 280)
            self.assertTrue(fa.ulna.length > fa.radius.length)
            self.assertGreaterEqual(db.x_gap(fa.radius.points, fa.radius.triangles,
                                             fa.ulna.points, fa.ulna.triangles), 1.4)


class CommittedDemoData(unittest.TestCase):
    def read(self, name):
        path = os.path.join(SRC, "Data", "demo", name)
        self.assertTrue(os.path.exists(path), path)
        r = vtkXMLPolyDataReader()
        r.SetFileName(path)
        r.Update()
        return r.GetOutput()

    def test_matches_generator(self):
        fa = db.make_forearm(db.nominal_parameters("demo01"))
        for bone in (fa.radius, fa.ulna):
            pd = self.read("demo01_%s.vtp" % bone.name)
            pts = vtk_to_numpy(pd.GetPoints().GetData())
            np.testing.assert_allclose(pts, bone.points, atol=1e-9)
            self.assertEqual(pd.GetNumberOfCells(), len(bone.triangles))

    def test_landmark_files(self):
        d = load_definition(os.path.join(SRC, "Data", "iom_definition.json"))
        pd = self.read("demo01_landmarks.vtp")
        labels = pd.GetPointData().GetAbstractArray("Label")
        self.assertEqual(labels.GetClassName(), "vtkStringArray")
        got = {labels.GetValue(i): np.array(pd.GetPoint(i)) for i in range(pd.GetNumberOfPoints())}
        want = [s[0] for s in d.landmark_specs()]
        self.assertEqual(sorted(got), sorted(want))
        with open(os.path.join(SRC, "Data", "demo", "demo01_landmarks.csv")) as f:
            lines = f.read().split()
        self.assertEqual(lines[0], "label,x,y,z")
        rows = {l.split(",")[0]: np.array([float(v) for v in l.split(",")[1:]]) for l in lines[1:]}
        self.assertEqual(sorted(rows), sorted(want))
        for k in want:
            np.testing.assert_allclose(rows[k], got[k], atol=1e-5)
        fa = db.make_forearm(db.nominal_parameters("demo01"))
        for label, bone, pct in d.landmark_specs():
            b = fa.bone(bone)
            self.assertLess(abs(got[label][2] - (b.z_distal + pct / 100 * b.length)), 1e-6)

    def test_command_line_cohort(self):
        import tempfile
        import contextlib
        import io
        with tempfile.TemporaryDirectory() as tmp:
            with contextlib.redirect_stdout(io.StringIO()):
                rc = db.main(["--cohort", "2", "--seed", "5", "--output", tmp, "--definition",
                              os.path.join(SRC, "Data", "iom_definition.json")])
            self.assertEqual(rc, 0)
            names = sorted(os.listdir(tmp))
            self.assertFalse([n for n in names if n.startswith(".")], names)  # no temp files
            fa = db.make_cohort(2, seed=5)[1]
            r = vtkXMLPolyDataReader()
            r.SetFileName(os.path.join(tmp, "synth002_ulna.vtp"))
            r.Update()
            np.testing.assert_allclose(vtk_to_numpy(r.GetOutput().GetPoints().GetData()),
                                       fa.ulna.points, atol=1e-9)
            self.assertIn("synth001_landmarks.csv", names)
            self.assertIn("synth002_parameters.json", names)


if __name__ == "__main__":
    res = unittest.main(exit=False, verbosity=2).result
    if not res.wasSuccessful():
        sys.exit(1)
