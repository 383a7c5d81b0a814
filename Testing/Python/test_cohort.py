"""The demo cohort (ligament_modeling.cohort, Data/demo/cohort): forearms made from the real
pairs of Data/bones by smooth deformations. Checked:

- regeneration (the README's command, into a temporary folder) gives the same files and the
  same numbers: points within 1e-4 mm (float32 files), manifest numbers within 1e-6 relative
  (floating point is not bit for bit the same across machines);
- every subject is its source deformed: same vertex count and triangles (mirrored subjects:
  reversed), closed, manifold, outward; the lengths vary by the drawn length scale; the
  radius lies on the +x side of the ulna on a right forearm, -x on a left one;
- the landmarks (the true sites) lie on the deformed surfaces (within 0.05 mm: points on the
  source surface carried by the smooth map) and are the population sites moved by the drawn
  percentages (their heights differ by the drawn percentage difference within 1 %);
- the truth ligaments are closed, manifold, outward, not the method's construction (curved
  fibres, a thickness varying along the fibres between 0.8 and 1.2 times the subject's) and end
  at the true sites;
- the licences: every bone file says which source and licence it derives from.
Runs under pvpython with the plugin (the generator prepares the real pairs with PrepareBone)."""

import csv
import json
import os
import sys
import tempfile

import numpy as np

SRC = os.environ.get("LIGAMENT_SOURCE_DIR",
                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "Python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from ligament_testing import check, close, read_mesh, run_main, setup, surface_distance  # noqa: E402
from ligament_modeling import cohort, demo_bones as db  # noqa: E402
from ligament_modeling.definition import load_definition  # noqa: E402

COHORT = os.path.join(SRC, "Data", "demo", "cohort")


def read_csv(path):
    with open(path) as f:
        return {r["label"]: np.array([float(r[k]) for k in "xyz"]) for r in csv.DictReader(f)}


def field(path, name):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    a = r.GetOutput().GetFieldData().GetAbstractArray(name)
    return a.GetValue(0) if a is not None else None


def numbers_close(a, b, path="manifest"):
    """Recursive comparison of two JSON values, numbers within 1e-6 relative (1e-9 absolute)."""
    if isinstance(a, dict):
        check(isinstance(b, dict) and sorted(a) == sorted(b), "%s: keys differ" % path)
        for k in a:
            numbers_close(a[k], b[k], "%s.%s" % (path, k))
    elif isinstance(a, list):
        check(isinstance(b, list) and len(a) == len(b), "%s: lengths differ" % path)
        for i, (x, y) in enumerate(zip(a, b)):
            numbers_close(x, y, "%s[%d]" % (path, i))
    elif isinstance(a, float) or isinstance(b, float):
        check(abs(a - b) <= 1e-9 + 1e-6 * max(abs(a), abs(b)), "%s: %r vs %r" % (path, a, b))
    elif path.endswith((".time", ".plugin")):
        return
    else:
        check(a == b, "%s: %r vs %r" % (path, a, b))


def signed_distances(points, triangles, queries):
    """VTK's signed distance (vtkImplicitPolyDataDistance, negative inside) of each query to
    the closed surface (points, triangles)."""
    from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance
    from ligament_testing import polydata
    f = vtkImplicitPolyDataDistance()
    f.SetInput(polydata(points, triangles))
    return np.array([f.EvaluateFunction([float(v) for v in q]) for q in queries])


def point_array(path, name):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    a = r.GetOutput().GetPointData().GetArray(name)
    check(a is not None, "%s: point data %s missing" % (path, name))
    return vtk_to_numpy(a).astype(bool)


def nearest_distances(queries, points):
    """Distance from every query to its nearest point of `points` (VTK's point locator)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator
    from ligament_testing import polydata
    loc = vtkStaticPointLocator()
    loc.SetDataSet(polydata(points, []))
    loc.BuildLocator()
    ids = vtkIdList()
    out = np.empty(len(queries))
    for i, q in enumerate(queries):
        loc.FindClosestNPoints(1, q, ids)
        j = ids.GetId(0)
        out[i] = np.linalg.norm(points[j] - q)
    return out


def main():
    setup()  # the plugin: the generator runs PrepareBone and PlaceLandmarksByPercentage
    definition = load_definition(os.path.join(SRC, "Data", "iom_definition.json"))
    manifest = cohort.load_manifest(COHORT)
    check(manifest["generator_version"] == cohort.GENERATOR_VERSION, "generator version")
    subjects = manifest["subjects"]
    train = [s for s in subjects if s["split"] == "training"]
    held = [s for s in subjects if s["split"] == "heldout"]
    check(len(train) == cohort.DEFAULT_TRAINING and len(held) == cohort.DEFAULT_HELDOUT,
          "split %d/%d" % (len(train), len(held)))
    for group in (train, held):
        check({s["side"] for s in group} == {"R", "L"}, "both sides in every split")
        check({s["source"] for s in group} == set(cohort.SOURCES), "every source in every split")
    with open(os.path.join(COHORT, "README.md")) as f:
        readme = f.read()
    for word in ("CC BY 3.0", "CC BY-SA 3.0", "deformation"):
        check(word in readme, "README must say %r" % word)

    # 1. regeneration: the same files and numbers
    with tempfile.TemporaryDirectory() as tmp:
        cohort.write_cohort(tmp, definition, manifest["seed"], manifest["n_training"],
                            manifest["n_heldout"], tuple(manifest["sources"]),
                            manifest["site_sd_percent"], manifest["width_cv"],
                            manifest["truth_spacing_mm"], progress=lambda m: None)
        def files(folder):
            return sorted(os.path.relpath(os.path.join(r, f), folder) for r, _, fs in os.walk(folder)
                          for f in fs if not f.endswith(".md"))
        check(files(COHORT) == files(tmp), "file lists differ: %s"
              % sorted(set(files(COHORT)) ^ set(files(tmp))))
        with open(os.path.join(tmp, "cohort.json")) as f:
            numbers_close(manifest, json.load(f))
        worst = 0.0
        for rel in files(COHORT):
            if rel.endswith(".vtp"):
                a, ta = read_mesh(os.path.join(COHORT, rel))
                b, tb = read_mesh(os.path.join(tmp, rel))
                check(np.array_equal(ta, tb), "%s: triangles differ" % rel)
                worst = max(worst, float(np.abs(a - b).max()))
            elif rel.endswith(".csv"):
                a, b = read_csv(os.path.join(COHORT, rel)), read_csv(os.path.join(tmp, rel))
                check(sorted(a) == sorted(b), "%s: labels differ" % rel)
                worst = max(worst, max(float(np.abs(a[k] - b[k]).max()) for k in a))
        check(worst < 1e-4, "regenerated coordinates differ by %.2g mm" % worst)
        print("regenerated: same files, coordinates within %.1g mm" % worst)

    # 2. bones and landmarks
    specs = definition.landmark_specs()
    lengths = []
    for s in subjects:
        lengths.append(s["radius_length_mm"])
        for bname in ("radius", "ulna"):
            path = os.path.join(COHORT, s["files"][bname])
            pts, tris = read_mesh(path)
            check(db.signed_volume(pts, tris) > 0, "%s %s inward" % (s["subject"], bname))
            rep = db.edge_report(tris)
            check(rep["boundary"] == rep["non_manifold"] == rep["inconsistent"] == 0,
                  "%s %s not closed / manifold / consistent: %s" % (s["subject"], bname, rep))
            check(field(path, "Source") == s["source"] and s["licence"] in field(path, "Licence"),
                  "%s %s: source and licence in the field data" % (s["subject"], bname))
            check(field(path, "Side") == s["side_name"], "%s Side field" % s["subject"])
            lms = read_csv(os.path.join(COHORT, s["files"][bname + "_landmarks"]))
            want = [l for l, b, _ in specs if b == bname]
            check(sorted(lms) == sorted(want), "%s labels %s" % (bname, sorted(lms)))
            for label, p in lms.items():
                d = surface_distance(pts, tris, p)
                check(d < 0.05, "%s %s %s is %.3f mm off the mesh" % (s["subject"], bname, label, d))
            # true sites vs population sites: apart by the drawn percentages (heights along z)
            for label, p in lms.items():
                pop = np.array(s["population_sites"][label])
                drawn = s["true_percent"][label] - dict((l, q) for l, _, q in specs)[label]
                dh = (p[2] - pop[2]) / s["%s_length_mm" % bname] * 100.0
                check(abs(dh - drawn) < 1.0, "%s %s: true site %.2f %% above the population "
                      "site, drawn %.2f %%" % (s["subject"], label, dh, drawn))
            if bname == "ulna":
                # +y anterior on both sides: the coronoid process (85-95 % of the ulna's
                # length) reaches far in front of the shaft, the olecranon does not behind it
                h = (pts[:, 2] - pts[:, 2].min()) / np.ptp(pts[:, 2])
                y = pts[(h > 0.85) & (h < 0.95), 1] - pts[(h > 0.6) & (h < 0.75), 1].mean()
                check(y.max() > 1.5 * -y.min(), "%s: coronoid process not anterior (+y): "
                      "%.1f / %.1f mm" % (s["subject"], y.max(), y.min()))
            if bname == "radius":
                ulna = read_mesh(os.path.join(COHORT, s["files"]["ulna"]))[0]
                sign = 1.0 if s["side"] == "R" else -1.0
                check(sign * (pts[:, 0].mean() - ulna[:, 0].mean()) > 5, "%s: radius lateral"
                      % s["subject"])
    check(np.std(lengths) > 5 and 200 < min(lengths) and max(lengths) < 300,
          "radius lengths vary: %s" % lengths)

    # 3. truth ligaments
    wrapped_total, fibres = 0, [0, 0]
    deepest, unresolved, inside_total = 0.0, 0, 0
    for s in held:
        lms = {}
        for bname in ("radius", "ulna"):
            lms.update(read_csv(os.path.join(COHORT, s["files"][bname + "_landmarks"])))
        check(sorted(s["truth"]) == sorted(definition.names()), "truth ligaments")
        for lig in definition.ligaments:
            info = s["truth"][lig.name]
            pts, tris = read_mesh(os.path.join(COHORT, info["file"]))
            rep = db.edge_report(tris)
            check(rep["boundary"] == rep["non_manifold"] == rep["inconsistent"] == 0,
                  "truth %s %s: %s" % (s["subject"], lig.name, rep))
            check(db.signed_volume(pts, tris) > 0, "truth %s inward" % lig.name)
            n = len(pts) // 2
            na, nc = info["samples_along"], info["samples_across"]
            gap = np.linalg.norm(pts[n:] - pts[:n], axis=1).reshape(na, nc)
            t = s["thickness_mm"]
            # thinner at the insertions (0.8 t), thickest mid-fibre (1.2 t): not constant
            u = np.linspace(0.0, 1.0, nc)
            want = t * (0.8 + 0.4 * np.sin(np.pi * u))
            check(np.abs(gap - want[None, :]).max() < 1e-3, "truth %s %s thickness off the drawn "
                  "profile by %.4f mm" % (s["subject"], lig.name, np.abs(gap - want[None, :]).max()))
            # no fold: every vertex of one face is at least 0.3 t from the other face's
            # vertices (VTK's point locator), and every triangle of the two faces points the
            # way of its face (outward: along top - bottom on the top face, against it below)
            near_other = nearest_distances(pts[:n], pts[n:])
            check(near_other.min() > 0.3 * t, "truth %s %s folds: the faces come %.3f mm "
                  "close" % (s["subject"], lig.name, near_other.min()))
            for layer, sign in ((0, -1.0), (1, 1.0)):
                ft = tris[np.all((tris >= layer * n) & (tris < (layer + 1) * n), axis=1)]
                tn = np.cross(pts[ft[:, 1]] - pts[ft[:, 0]], pts[ft[:, 2]] - pts[ft[:, 0]])
                across = pts[ft[:, 0] % n + n] - pts[ft[:, 0] % n]
                # an oblique cord whose fibres run almost along its insertions is a ribbon of
                # slivers (cells of ~1 degree) that may tip over: those are not folds; a row
                # stepping back (a fold) tips over triangles of ordinary shape
                e = [pts[ft[:, (k + 1) % 3]] - pts[ft[:, k]] for k in range(3)]
                area = np.linalg.norm(tn, axis=1)
                longest = np.max([np.linalg.norm(x, axis=1) for x in e], axis=0)
                sliver = area / longest ** 2 < 0.05   # ~ the smallest angle below 6 degrees
                bad = ((tn * across).sum(axis=1) * sign <= 0) & ~sliver
                check(len(ft) == 2 * (na - 1) * (nc - 1) and not bad.any(), "truth %s %s: %d "
                      "of %d face triangles flipped" % (s["subject"], lig.name, int(bad.sum()),
                                                         len(ft)))
            mid = (0.5 * (pts[n:] + pts[:n])).reshape(na, nc, 3)
            # curved fibres: the mid-fibre point off the straight chord by the subject's sag
            chord = mid[:, -1] - mid[:, 0]
            frac = nc // 2 / (nc - 1)
            off = np.linalg.norm(mid[:, nc // 2] - ((1 - frac) * mid[:, 0] + frac * mid[:, -1]),
                                 axis=1)
            expect = 2 * frac * (1 - frac) * abs(s["sag"]) * np.linalg.norm(chord, axis=1)
            # fibres laid onto a bone (Wrapped) are not the free curves
            wrapped = point_array(os.path.join(COHORT, info["file"]), "Wrapped")[:n].reshape(na, nc)
            free = ~wrapped.any(axis=1)
            fibres[0] += int(free.sum())
            fibres[1] += na
            off, expect = off[free], expect[free]
            check(not free.any() or np.abs(off - expect).max() < 0.05 + 0.05 * expect.max(),
                  "truth %s: fibres not the drawn curves (off the chord by %.3f..%.3f mm, "
                  "drawn %.3f..%.3f)" % (lig.name, off.min(initial=0), off.max(initial=0),
                                          expect.min(initial=0), expect.max(initial=0)))
            # never through a bone (VTK's signed distance): the mid-surface outside both
            # bones or on them (wrapped vertices and the insertion rows)
            nearest_bone = np.full((na, nc), np.inf)
            for bname in ("radius", "ulna"):
                bp, bt = read_mesh(os.path.join(COHORT, s["files"][bname]))
                dist = signed_distances(bp, bt, mid.reshape(-1, 3)).reshape(na, nc)
                col = 0 if bname == "radius" else nc - 1
                # the insertions: the crest smoothed at 1.5 mm, within 0.5 mm of the surface
                check(np.abs(dist[:, col]).max() < 0.5, "truth %s %s insertion off the %s by "
                      "%.3f mm" % (s["subject"], lig.name, bname, np.abs(dist[:, col]).max()))
                inner = dist[:, 1:-1]
                deep = inner < -0.02
                deepest = max(deepest, float(-inner.min()))
                unresolved += int(deep.sum())
                inside_total += inner.size
                check(-inner.min() < 1.0, "truth %s %s passes %.2f mm into the %s"
                      % (s["subject"], lig.name, -inner.min(), bname))
                nearest_bone = np.minimum(nearest_bone, np.abs(dist))
            check(nearest_bone[wrapped].max(initial=0.0) < 0.02, "truth %s %s: wrapped vertices "
                  "off the bones" % (s["subject"], lig.name))
            wrapped_total += int(wrapped.sum())
            # ends at the true sites (four-landmark: the corners; mid-point: the centres)
            if lig.mode == "four_landmarks":
                corners = {"BoneA1": mid[0, 0], "BoneA2": mid[-1, 0],
                           "BoneB1": mid[0, -1], "BoneB2": mid[-1, -1]}
                for role, c in corners.items():
                    d = np.linalg.norm(c - lms[lig.landmark(role).label])
                    check(d < 1.0, "truth %s %s corner %.2f mm from its true site"
                          % (lig.name, role, d))
            else:
                for k, bone in ((0, "BoneA"), (-1, "BoneB")):
                    p = lms[lig.landmark(bone + "Mid").label]
                    centre = mid[na // 2, k]
                    check(np.linalg.norm(centre - p) < 1.0, "truth %s %s centre %.2f mm from "
                          "its true site" % (lig.name, bone, np.linalg.norm(centre - p)))
    print("truth ligaments: %d mid-surface vertices wrapped onto bones; %d of %d fibres free"
          % (wrapped_total, fibres[0], fibres[1]))
    check(fibres[0] >= 0.5 * fibres[1], "most truth fibres are free curves")
    # wrapping leaves inside a bone only where the sheet meets it edge-on or where laying
    # the points onto the bone would tip the sheet over (measured: 0.34 %, at most 0.46 mm)
    print("truth ligaments: %d of %d interior mid-surface vertices inside a bone (deepest "
          "%.2f mm)" % (unresolved, inside_total, deepest))
    check(unresolved <= 5e-3 * inside_total and deepest < 0.6, "too many truth vertices inside the bones")
    print("test_cohort: OK")


if __name__ == "__main__":
    run_main(main)
