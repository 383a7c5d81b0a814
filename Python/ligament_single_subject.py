"""Single-subject job: build every ligament of a definition between two bones.

    pvbatch Python/ligament_single_subject.py --output DIR [options]
    pvbatch Python/ligament_demo.py --single-subject --output DIR [options]

(The project's main job before the cohort protocol; the main job is now ligament_demo.py.)

By default it runs on the built-in SYNTHETIC demo subject Data/demo/demo01 (radius, ulna and
IOM landmarks made by ligament_modeling.demo_bones; no real data needed) with the IOM
definition Data/iom_definition.json. For each ligament:

    LigamentSheet (bones + landmarks) -> ExtrudeLigament (thickness)
        -> TetrahedralizeLigament (if the plugin has it)

and writes into DIR (every file atomically: a temporary name in DIR, then os.replace):
    <LIG>_sheet.vtp, <LIG>_solid.vtp, <LIG>_tets.vtu      VTK XML, inline binary
    <LIG>.feb, <LIG>.inp                                  if FEBio / Abaqus writers exist
    <LIG>_perturbed_solid.vtp                             the ligament from perturbed landmarks
    metrics.csv, metrics.md                               one row per ligament
    perturbed_landmarks.csv                               the simulated labelling error
    run.json                                              inputs, options, filters found

When the MeshSimilarity filter is available, every landmark is moved by a simulated labelling
error (default 2 mm along the bone surface in a random direction, seeded) and the ligament
made from the moved landmarks is compared with the one from the exact landmarks (solid
surfaces; Mesh = perturbed, Reference = exact; the filter's default point-to-point distance).

Exit status: 0 all ligaments built; 1 a ligament failed (the others are still written, the
metrics table says which and why); 2 bad arguments or unreadable inputs.
"""

import argparse
import json
import os
import sys
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import ligament_modeling as lm  # noqa: E402
from ligament_modeling.definition import DefinitionError, load_definition  # noqa: E402
from ligament_modeling.files import make_output_folder, write_text, save_data, writer_for  # noqa: E402,F401
from ligament_modeling.ligaments import (InputError, LigamentBuilder, fetch_with_warnings,  # noqa: E402,F401
                                         field, fmt, landmark_polydata, producer,
                                         read_landmarks, read_polydata, select_ligaments,
                                         check_bone,
                                         write_metrics, METRIC_COLUMNS)

from ligament_modeling.cli import progress_logger  # noqa: E402

ROOT = lm.project_root()
log = progress_logger("demo")


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="pvbatch Python/ligament_single_subject.py",
        description="Build the ligaments of a definition (default: the forearm IOM) between two "
                    "bone meshes and write sheets, solids, tetrahedral meshes and a metrics "
                    "table. Default input: the built-in SYNTHETIC demo subject Data/demo/demo01.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--output", required=True, help="folder for the results (created)")
    ap.add_argument("--definition", default=os.path.join(ROOT, "Data", "iom_definition.json"),
                    help="ligament definition JSON")
    ap.add_argument("--data", default=os.path.join(ROOT, "Data", "demo"),
                    help="folder with <subject>_<bone>.vtp and <subject>_landmarks.vtp")
    ap.add_argument("--subject", default="demo01", help="subject name in --data")
    ap.add_argument("--bone-a", help="BoneA mesh (.vtp), overrides --data/--subject")
    ap.add_argument("--bone-b", help="BoneB mesh (.vtp), overrides --data/--subject")
    ap.add_argument("--landmarks",
                    help="landmarks: .vtp with a string point array Label, or a landmark file "
                         "(.mrk.json, .fcsv, .json Scalismo, .pp, .csv label,x,y,z; "
                         "see docs/LandmarkFiles.md)")
    ap.add_argument("--ligaments", help="comma-separated subset, e.g. CB,AB (default all)")
    ap.add_argument("--labelling-error", type=float, default=2.0,
                    help="simulated landmark labelling error in mm for the similarity check "
                         "(0 disables it)")
    ap.add_argument("--seed", type=int, default=2009, help="seed of the labelling error")
    ap.add_argument("--max-radius-edge-ratio", type=float, default=None,
                    help="TetGen quality bound passed to TetrahedralizeLigament; None = the "
                         "filter's own default")
    ap.add_argument("--contact", choices=("insert", "snap", "project"), default="insert",
                    help="LigamentSheet ContactVertices: contact points inserted into the bones "
                         "as vertices (default; <bone>_refined.vtp), snapped to existing bone "
                         "vertices (the paper) or projected onto the bone surface")
    ap.add_argument("--fe-model", choices=("mesh", "static"), default="static",
                    help="FE files: static = ready-to-run static models (CalculiX / FEBio run "
                         "them as they are), mesh = the mesh, node sets and surface only")
    ap.add_argument("--threads", type=int, default=2,
                    help="threads for MeshSimilarity (the filter's NumberOfThreads)")
    return ap.parse_args(argv)


# ----------------------------------------------------------------------------------------
# labelling error

def perturb_landmarks(bones, landmark_points, definition, error_mm, seed):
    """Move each landmark by error_mm along its bone's surface in a random direction (seeded
    per label, so the result does not depend on the order), then back onto the surface.
    Returns {label: (point, actual displacement)}."""
    import numpy as np
    from vtkmodules.vtkCommonCore import reference
    from vtkmodules.vtkCommonDataModel import vtkCellLocator
    from vtkmodules.vtkFiltersCore import vtkTriangleFilter

    locators = {}
    for role, data in bones.items():
        tri = vtkTriangleFilter()
        tri.SetInputData(data)
        tri.Update()
        surf = tri.GetOutput()
        loc = vtkCellLocator()
        loc.SetDataSet(surf)
        loc.BuildLocator()
        locators[role] = (loc, surf)

    def closest(role, p):
        loc, surf = locators[role]
        c = [0.0, 0.0, 0.0]
        cid, sub, d2 = reference(0), reference(0), reference(0.0)
        loc.FindClosestPoint([float(v) for v in p], c, cid, sub, d2)
        cell = surf.GetCell(int(cid))
        a, b, q = (np.array(cell.GetPoints().GetPoint(i)) for i in range(3))
        n = np.cross(b - a, q - a)
        n /= np.linalg.norm(n)
        return np.array(c), n

    bone_of = {lmk.label: lmk.bone for lig in definition.ligaments for lmk in lig.landmarks}
    out = {}
    for label, p in landmark_points.items():
        if label not in bone_of:
            continue
        rng = np.random.default_rng([int(seed), zlib.crc32(label.encode("utf-8"))])
        c, n = closest(bone_of[label], p)
        v = rng.normal(size=3)
        v -= (v @ n) * n                       # tangent to the bone surface
        v /= np.linalg.norm(v)
        q = np.array(p, float)
        step = error_mm / 4.0                  # follow the surface in four steps
        for _ in range(4):
            q, n2 = closest(bone_of[label], q + step * v)
            v -= (v @ n2) * n2
            v /= np.linalg.norm(v)
        out[label] = (tuple(float(x) for x in q), float(np.linalg.norm(q - np.array(p))))
    return out


# ----------------------------------------------------------------------------------------
# the job

class Job:
    def __init__(self, args):
        self.args = args
        self.out = os.path.abspath(args.output)

    def setup(self):
        args = self.args
        try:
            self.definition = load_definition(args.definition)
        except DefinitionError as e:
            raise InputError(str(e))
        self.ligaments = select_ligaments(self.definition, args.ligaments)
        bones = self.definition.bones
        self.paths = {
            "BoneA": args.bone_a or os.path.join(args.data, "%s_%s.vtp" % (args.subject,
                                                                           bones["BoneA"])),
            "BoneB": args.bone_b or os.path.join(args.data, "%s_%s.vtp" % (args.subject,
                                                                           bones["BoneB"])),
            "Landmarks": args.landmarks or os.path.join(args.data,
                                                        "%s_landmarks.vtp" % args.subject),
        }
        make_output_folder(self.out, InputError)

        lm.load_plugin()
        from paraview import simple
        self.simple = simple
        if not hasattr(simple, "LigamentSheet") or not hasattr(simple, "ExtrudeLigament"):
            raise lm.LigamentError("the LigamentModeling plugin at %s lacks LigamentSheet or "
                                   "ExtrudeLigament: rebuild it from this source tree"
                                   % lm.plugin_path())
        self.has_tets = hasattr(simple, "TetrahedralizeLigament")
        self.has_similarity = hasattr(simple, "MeshSimilarity") and args.labelling_error > 0
        log("plugin %s" % lm.plugin_path())
        log("filters: LigamentSheet, ExtrudeLigament%s%s"
            % (", TetrahedralizeLigament" if self.has_tets else " (no TetrahedralizeLigament: "
               "no tetrahedral meshes)",
               ", MeshSimilarity" if hasattr(simple, "MeshSimilarity")
               else " (no MeshSimilarity: no similarity metrics)"))
        log("definition %s: %s" % (self.definition.path, ", ".join(l.name for l in self.ligaments)))
        self.bone_proxies, self.bone_data = {}, {}
        for role in ("BoneA", "BoneB"):
            proxy, data = read_polydata(simple, self.paths[role],
                                        "%s (%s)" % (role, bones[role]))
            check_bone(simple, proxy, "%s (%s)" % (role, bones[role]), self.paths[role])
            self.bone_proxies[role], self.bone_data[role] = proxy, data
            log("%s = %s: %s (%d vertices, %d cells)" % (role, bones[role], self.paths[role],
                                                          data.GetNumberOfPoints(),
                                                          data.GetNumberOfCells()))
        self.landmarks, self.landmark_points = read_landmarks(simple, self.paths["Landmarks"])
        needed = [l for lig in self.ligaments for l in lig.labels()]
        missing = [l for l in needed if l not in self.landmark_points]
        if missing:
            raise InputError("%s lacks the landmarks %s needed by the definition"
                             % (self.paths["Landmarks"], ", ".join(missing)))
        log("landmarks %s: %d points" % (self.paths["Landmarks"], len(self.landmark_points)))
        self.builder = LigamentBuilder(
            simple, self.bone_proxies, self.landmarks, self.definition, self.out,
            contact=args.contact, tetrahedralize=self.has_tets,
            max_radius_edge_ratio=args.max_radius_edge_ratio, log=log, fe_model=args.fe_model)
        self.perturbed_proxy = None
        if self.has_similarity:
            moved = perturb_landmarks(self.bone_data, self.landmark_points, self.definition,
                                      self.args.labelling_error, self.args.seed)
            labels = list(self.landmark_points)
            pts = [moved[l][0] if l in moved else self.landmark_points[l] for l in labels]
            self.perturbed_proxy = producer(simple, landmark_polydata(labels, pts))
            lines = ["label,x,y,z,displacement_mm"]
            for l in labels:
                if l in moved:
                    p, d = moved[l]
                    lines.append("%s,%.6f,%.6f,%.6f,%.4f" % (l, p[0], p[1], p[2], d))
            write_text(os.path.join(self.out, "perturbed_landmarks.csv"), "\n".join(lines) + "\n")
            disp = [moved[l][1] for l in moved]
            log("simulated labelling error: %.1f mm along the bone surface, seed %d "
                "(actual displacement %.2f to %.2f mm) -> perturbed_landmarks.csv"
                % (self.args.labelling_error, self.args.seed, min(disp), max(disp)))

    def similarity_checked(self, lig, solid, row):
        """After each ligament's files: the similarity check, a failure of which is a note."""
        if not self.has_similarity:
            return
        try:
            self.similarity(lig, solid, row)
        except lm.LigamentError as e:
            row["note"] = "; ".join(filter(None, [row["note"],
                                                  "similarity not computed: %s" % e]))
            log("%s: warning: %s" % (lig.name, row["note"]))

    def similarity(self, lig, solid, row):
        s = self.simple
        psheet = self.builder.sheet(lig, self.perturbed_proxy)
        _, warnings = fetch_with_warnings(psheet, "LigamentSheet %s (perturbed landmarks)"
                                          % lig.name)
        for w in warnings:
            log("%s: warning (perturbed landmarks): %s" % (lig.name, w))
        psolid = s.ExtrudeLigament(Input=psheet, Thickness=lig.thickness)
        lm.update(psolid, "ExtrudeLigament %s (perturbed landmarks)" % lig.name)
        save_data(s, os.path.join(self.out, "%s_perturbed_solid.vtp" % lig.name), psolid)
        sim = s.MeshSimilarity(Mesh=psolid, Reference=solid)
        if "NumberOfThreads" in sim.ListProperties():
            sim.NumberOfThreads = max(1, self.args.threads)
        sd = lm.fetch(sim, "MeshSimilarity %s" % lig.name)
        row.update(hausdorff_mm=field(sd, "HausdorffDistance"),
                   mean_euclidean_mm=field(sd, "MeanEuclideanDistance"),
                   assd_mm=field(sd, "AverageSymmetricSurfaceDistance"),
                   rmssd_mm=field(sd, "RMSSymmetricSurfaceDistance"))
        log("%s: %.1f mm labelling error -> Hausdorff %s, mean %s, ASSD %s, RMS %s mm"
            % (lig.name, self.args.labelling_error, fmt(row["hausdorff_mm"], 2),
               fmt(row["mean_euclidean_mm"], 2), fmt(row["assd_mm"], 2),
               fmt(row["rmssd_mm"], 2)))

    def write_tables(self, rows):
        bones = self.definition.bones
        title = ("Ligament metrics: %s" % self.args.subject
                 if not (self.args.bone_a or self.args.bone_b) else "Ligament metrics")
        md = ["Definition `%s`; BoneA = %s (`%s`), BoneB = %s (`%s`), landmarks `%s`."
              % (os.path.basename(self.definition.path), bones["BoneA"],
                 os.path.basename(self.paths["BoneA"]), bones["BoneB"],
                 os.path.basename(self.paths["BoneB"]),
                 os.path.basename(self.paths["Landmarks"]))]
        if os.path.abspath(self.paths["BoneA"]).startswith(os.path.join(ROOT, "Data", "demo")):
            md.append("The demo bones are SYNTHETIC (ligament_modeling.demo_bones).")
        if self.has_similarity:
            md.append("Similarity: ligament from landmarks moved by a simulated %.1f mm "
                      "labelling error (seed %d) against the one from the exact landmarks "
                      "(solid surfaces, MeshSimilarity defaults)."
                      % (self.args.labelling_error, self.args.seed))
        else:
            md.append("Similarity: not computed (%s)." % (
                "MeshSimilarity filter not available" if self.args.labelling_error > 0
                else "--labelling-error 0"))
        if not self.has_tets:
            md.append("Tetrahedral meshes: not made (TetrahedralizeLigament filter not "
                      "available).")
        write_metrics(self.out, rows, self.definition, title, md)

    def run(self):
        t0 = time.time()
        self.setup()
        rows, failed = self.builder.build_all(self.ligaments, self.similarity_checked)
        if self.args.contact == "insert":
            for name in self.builder.write_refined_bones():
                log("%s: the bone with every ligament's contact vertices" % name)
        self.write_tables(rows)
        info = {"definition": self.definition.path, "inputs": self.paths,
                "options": vars(self.args), "plugin": lm.plugin_path(),
                "tetrahedralize": self.has_tets, "similarity": self.has_similarity,
                "failed": failed, "seconds": round(time.time() - t0, 2),
                "fe_model": self.args.fe_model,
                "tet_quality": {r["ligament"]: r["quality"] for r in rows if r.get("quality")}}
        write_text(os.path.join(self.out, "run.json"), json.dumps(info, indent=2) + "\n")
        log("wrote metrics.csv, metrics.md, run.json in %s (%.1f s)"
            % (self.out, time.time() - t0))
        if failed:
            raise lm.LigamentError("%d of %d ligaments failed: %s (see metrics.md)"
                                   % (len(failed), len(rows), ", ".join(failed)))


def run_job(job):
    """Run job.run() as the [demo] tool (exit status of cli.run_tool; "finished" on success);
    shared with ligament_demo.py."""
    from ligament_modeling.cli import run_tool
    status = run_tool("demo", job.run)
    if status == 0:
        log("finished")
    return status


def main(argv=None):
    return run_job(Job(parse_args(sys.argv[1:] if argv is None else argv)))


if __name__ == "__main__":
    status = main()
    if status:  # no sys.exit on success: pvbatch under MPI must finalize
        sys.exit(status)
