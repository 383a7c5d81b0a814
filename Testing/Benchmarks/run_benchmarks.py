"""All benchmarks in one run: each stage against its nearest peer, measured in the same process
(and the same minutes) as a ratio, and how each stage scales with the vertex count (1k to 1M)
and model building with the training-set size (5 to 200 shapes). Writes BENCHMARKS.md (tables,
context, machine line, command, date), results.json and log-log plots (PNG, matplotlib Agg).

Run:  cmake --build <build> --target benchmarks          (about 15-20 min on 2 cores)
  or  ./setup.sh bench
  or  LIGAMENT_PLUGIN=<build>/lib/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so \\
      LIGAMENT_BONE_DATA=<src>/Data/bones PYTHONPATH=<src>/Python:<src>/Testing/Python:<src>/Testing/Benchmarks \\
      pvpython --force-offscreen-rendering Testing/Benchmarks/run_benchmarks.py \\
      --core <build>/bin/ligament_bench_core [--output DIR] [--cap 60] [--quick] [--stages a,b]

--quick: the smallest size of every stage only, one repeat (the CTest smoke test; about 30 s).
--cap S: a peer or stage is skipped at a size when the time predicted from the two previous
sizes (power law, exponent between 1 and 3) exceeds S seconds; the tables say so.
Exit status 1 when a result disagrees with its peer beyond the stated tolerance.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import ligament_modeling as lm

lm.load_plugin()
from bench_common import (affine, decimated, fast_polydata, machine, pts, read_manske,  # noqa: E402
                          rerun, rotation, smooth_field, subdivided, transformed, tris,
                          vtk_hausdorff, vtk_icp, with_points, write_ply)
from ligament_testing import cylinder, landmarks, producer  # noqa: E402
from paraview import simple  # noqa: E402
from shape_model_testing import model_polydata  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

# Vertex-count levels: the manske CT radius ControlSample1_R (35,847 vertices) and, for the
# similarity pair, ControlSample2_L (32,588, moved so that the centroids coincide), made
# coarser by vtkQuadricClustering (divisions^3 bins) or finer by vtkAdaptiveSubdivisionFilter
# (maximum edge length in mm). Real bone geometry at every size.
LEVELS = [("1k", ("cluster", 16)), ("3k", ("cluster", 30)), ("10k", ("cluster", 55)),
          ("36k", ("original", None)), ("100k", ("subdivide", 0.27)),
          ("300k", ("subdivide", 0.155)), ("1M", ("subdivide", 0.085))]
TRAINING_SIZES = [5, 10, 20, 50, 100, 200]
# Build settings for the training-set study (kept affordable at 200 shapes).
SMALL_BUILD = dict(Rank=30, IterationCounts=[10, 15, 20, 30])
LANDMARK_IDS_FRACTIONS = (0.05, 0.3, 0.5, 0.7, 0.95)  # landmark vertices by rank along the axis


# --- timing -------------------------------------------------------------------------------

class Timer:
    """Repeats a run until `max_repeats` or `budget` seconds, whichever comes first; min and
    median wall time, min process CPU time. Predicts the next size's time for the cap."""

    def __init__(self, max_repeats, budget, cap):
        self.max_repeats, self.budget, self.cap = max_repeats, budget, cap
        self.history = {}

    def time(self, run, max_repeats=None):
        walls, cpus = [], []
        limit = max_repeats or self.max_repeats
        while True:
            c0, t0 = time.process_time(), time.perf_counter()
            run()
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
            if len(walls) >= limit or sum(walls) >= self.budget:
                break
        return dict(min=min(walls), median=float(np.median(walls)), cpu=min(cpus), n=len(walls))

    def predicted(self, key, n):
        h = self.history.get(key, [])
        if not h:
            return None
        n1, t1 = h[-1]
        p = 1.0
        if len(h) >= 2:
            n0, t0 = h[-2]
            if t0 > 0.05 and n1 > n0:  # exponent from the last two sizes, when measurable
                p = min(3.0, max(1.0, math.log(t1 / t0) / math.log(n1 / n0)))
        return t1 * (n / n1) ** p

    def capped(self, key, n, fn):
        """fn() -> dict with 'min' (seconds) or a dict(skipped=predicted seconds)."""
        p = self.predicted(key, n)
        if p is not None and p > self.cap:
            print("  skip %s at %d: predicted %.0f s > cap %.0f s" % (key, n, p, self.cap), flush=True)
            return dict(skipped=p, cap=self.cap)
        r = fn()
        self.history.setdefault(key, []).append((n, r["min"]))
        return r


def fmt_t(r, digits=4):
    if r is None:
        return "-"
    if "skipped" in r:
        return "skipped (predicted %.0f s > cap %.0f s)" % (r["skipped"], r["cap"])
    s = ("%%.%df" % digits) % r["min"]
    if r.get("n", 1) > 1:
        s += (" (%%.%df)" % digits) % r["median"]
    return s


def ratio(peer, ours):
    if peer is None or ours is None or "skipped" in peer or "skipped" in ours:
        return "-"
    return "%.1fx" % (peer["min"] / ours["min"])


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def field(data, name, i=0):
    return data.GetFieldData().GetArray(name).GetTuple1(i)


def timed_update(T, proxy, what, max_repeats=None):
    """Update `proxy` once (lm.update: a filter error raises), then time the vtkAlgorithm's
    update alone (Modified + Update, as for the VTK peers); returns (timing, its output)."""
    lm.update(proxy, what)
    algo = proxy.GetClientSideObject()
    t = T.time(rerun(algo), max_repeats)
    return t, algo.GetOutputDataObject(0)


def level_bone(ctx, level):
    """The level's radius and the start of its result row."""
    bone = ctx.meshes.get(1, level)
    return bone, dict(level=level, n=bone.GetNumberOfPoints())


# --- meshes -------------------------------------------------------------------------------

class Meshes:
    def __init__(self, levels):
        self.cs1 = read_manske("ControlSample1_R_Radius_Mesh.vtp")
        cs2 = read_manske("ControlSample2_L_Radius_Mesh.vtp")
        self.cs2 = with_points(cs2, pts(cs2) - pts(cs2).mean(axis=0) + pts(self.cs1).mean(axis=0))
        self.levels = levels
        self.cache = {}

    def get(self, which, level):
        key = (which, level)
        if key not in self.cache:
            kind, arg = dict(self.levels)[level]
            src = self.cs1 if which == 1 else self.cs2
            t0 = time.perf_counter()
            if kind == "cluster":
                out = decimated(src, arg)
            elif kind == "subdivide":
                out = subdivided(src, arg)
            else:
                out = src
            # plain float64 triangle mesh without arrays
            self.cache[key] = fast_polydata(pts(out), tris(out))
            print("  mesh %d %s: %d vertices (%.1f s)" % (
                which, level, self.cache[key].GetNumberOfPoints(), time.perf_counter() - t0), flush=True)
        return self.cache[key]


def run_core(core, *args):
    out = subprocess.run([core] + [str(a) for a in args], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError("%s %s failed: %s" % (core, " ".join(map(str, args)), out.stderr.strip()))
    return json.loads(out.stdout)


def core_timing(res):
    s = res["seconds"]
    return dict(min=min(s), median=float(np.median(s)), n=len(s))


# --- 1. similarity --------------------------------------------------------------------------

def bench_similarity(ctx, level):
    a, b = ctx.meshes.get(1, level), ctx.meshes.get(2, level)
    n = a.GetNumberOfPoints()
    T = ctx.timer
    pa, pb = producer(a), producer(b)
    row = dict(level=level, na=n, nb=b.GetNumberOfPoints())

    def ours(method, threads):
        sim = simple.MeshSimilarity(Mesh=pa, Reference=pb, TargetDistanceMethod=method,
                                    NumberOfThreads=threads)
        t, out = timed_update(T, sim, "MeshSimilarity")
        t["hd"] = field(out, "HausdorffDistance")
        t["mean"] = field(out, "MeanDistanceMeshToReference")
        simple.Delete(sim)
        return t

    def vtk(point_to_cell):
        h = vtk_hausdorff(a, b, point_to_cell)
        t = T.time(rerun(h))
        t["hd"] = field(h.GetOutput(0), "HausdorffDistance")
        t["mean"] = float(np.mean(vtk_to_numpy(h.GetOutput(0).GetPointData().GetArray("Distance"))))
        return t

    row["ours_p2p"] = T.capped("MeshSimilarity p2p", n, lambda: ours("Point to Point", 0))
    row["ours_p2p_1"] = T.capped("MeshSimilarity p2p 1 thread", n, lambda: ours("Point to Point", 1))
    row["vtk_p2p"] = T.capped("VTK point-to-point", n, lambda: vtk(False))
    row["ours_p2s"] = T.capped("MeshSimilarity p2s", n, lambda: ours("Point to Surface", 0))
    row["ours_p2s_1"] = T.capped("MeshSimilarity p2s 1 thread", n, lambda: ours("Point to Surface", 1))
    row["vtk_p2c"] = T.capped("VTK point-to-cell", n, lambda: vtk(True))

    def cgal():
        fa, fb = os.path.join(ctx.tmp, "a.ply"), os.path.join(ctx.tmp, "b.ply")
        write_ply(a, fa)
        write_ply(b, fb)
        res = run_core(ctx.core, "cgal-hausdorff", fa, fb, 1)
        t = core_timing(res)
        if t["min"] * 3 < T.budget and T.max_repeats > 1:  # repeat the cheap ones
            res = run_core(ctx.core, "cgal-hausdorff", fa, fb, min(T.max_repeats, 5))
            t = core_timing(res)
        t["hd"] = res["hausdorff"]
        return t
    row["cgal"] = T.capped("CGAL approximate_Hausdorff_distance", n, cgal)

    # Agreement of the numbers (where both ran).
    checks = []
    for ours_k, peer_k, tol, what in (("ours_p2p", "vtk_p2p", 1e-9, "HD p2p vs VTK"),
                                      ("ours_p2s", "vtk_p2c", 1e-6, "HD p2s vs VTK p2c"),
                                      ("ours_p2s", "cgal", 1e-6, "HD p2s vs CGAL")):
        o, p = row[ours_k], row[peer_k]
        if "hd" in o and "hd" in p:
            d = rel(o["hd"], p["hd"])
            checks.append((what, d, d <= tol))
    row["checks"] = checks
    for p in (pa, pb):
        simple.Delete(p)
    print("  similarity %s: %s" % (level, "; ".join(
        "%s %s" % (k, fmt_t(row[k])) for k in ("ours_p2p", "vtk_p2p", "ours_p2s", "vtk_p2c", "cgal"))),
        flush=True)
    return row


# --- 2. rigid alignment ---------------------------------------------------------------------

RMS_EVALUATION_LIMIT = 100000  # the surface RMS evaluation itself is slow above this
SMALL_MOTION = affine(rotation(20, (1, 2, 3)), (8.0, -5.0, 12.0))


def rms_to_surface(moving, T4, fixed_producer):
    """RMS distance of T4 * moving's vertices to the Fixed surface (closest point on the
    triangles, MeshSimilarity point-to-surface), the same evaluation for both methods."""
    moved = producer(transformed(moving, T4))
    sim = simple.MeshSimilarity(Mesh=moved, Reference=fixed_producer,
                                TargetDistanceMethod="Point to Surface")
    out = lm.fetch(sim, "RMS evaluation")
    d = vtk_to_numpy(out.GetPointData().GetArray("Distance"))
    simple.Delete(sim)
    simple.Delete(moved)
    return float(np.sqrt(np.mean(d ** 2)))


def bench_rigid_pair(ctx, label, moving, fixed, A, key_suffix=""):
    T = ctx.timer
    n = moving.GetNumberOfPoints()
    pm, pf = producer(moving), producer(fixed)
    row = dict(label=label, nm=n, nf=fixed.GetNumberOfPoints())

    def ours():
        f = simple.RigidAlign(Moving=pm, Fixed=pf)
        t, out = timed_update(T, f, "RigidAlign")
        fd = out.GetFieldData()
        t["T"] = np.array([fd.GetArray("Transform").GetComponent(0, k) for k in range(16)]).reshape(4, 4)
        simple.Delete(f)
        return t

    def vtk():
        icp = vtk_icp(moving, fixed)
        t = T.time(rerun(icp), max_repeats=min(T.max_repeats, 3))
        M = icp.GetMatrix()
        t["T"] = np.array([[M.GetElement(i, j) for j in range(4)] for i in range(4)])
        return t

    row["ours"] = T.capped("RigidAlign" + key_suffix, n, ours)
    row["vtk"] = T.capped("VTK ICP" + key_suffix, n, vtk)
    p = pts(moving)
    truth = p @ A[:3, :3].T + A[:3, 3]
    for k in ("ours", "vtk"):
        r = row[k]
        if "T" in r:
            if n <= RMS_EVALUATION_LIMIT:
                r["rms"] = rms_to_surface(moving, r["T"], pf)
            q = p @ r["T"][:3, :3].T + r["T"][:3, 3]
            r["err"] = float(np.linalg.norm(q - truth, axis=1).max())
            del r["T"]
    for q in (pm, pf):
        simple.Delete(q)
    print("  rigid %s: RigidAlign %s (RMS %s), VTK ICP %s (RMS %s)" % (
        label, fmt_t(row["ours"]), row["ours"].get("rms"), fmt_t(row["vtk"]), row["vtk"].get("rms")),
        flush=True)
    return row


def bench_rigid_headline(ctx):
    """The realistic pairs of bench_rigid_align.py: a 3k clustered radius onto the 36k original
    moved by A (small motion; and a 180-degree flip about the main axis)."""
    moving = ctx.meshes.get(1, "3k")
    original = ctx.meshes.get(1, "36k")
    p = pts(original)
    main_axis = np.linalg.eigh(np.cov((p - p.mean(axis=0)).T))[1][:, -1]
    flip = affine(rotation(30, (0, 1, 1)) @ rotation(180, main_axis), (20.0, 10.0, -15.0))
    rows = []
    for label, A in (("small: 3k onto 36k", SMALL_MOTION), ("flip: 3k onto 36k", flip)):
        rows.append(bench_rigid_pair(ctx, label, moving, transformed(original, A), A, " " + label))
    return rows


def bench_rigid_scaling(ctx, level):
    m = ctx.meshes.get(1, level)
    return bench_rigid_pair(ctx, level, m, transformed(m, SMALL_MOTION), SMALL_MOTION)


# --- 3. landmark transfer -------------------------------------------------------------------

def pca_model(bone, rng, shapes=10):
    """A PCA model on `bone` (mean = bone) from `shapes` smooth random deformations (known
    correspondence, no registration), with 5 landmarks on vertices along the main axis."""
    p = pts(bone)
    X = np.stack([smooth_field(p, rng).ravel() for _ in range(shapes)])
    X -= X.mean(axis=0)
    _, s, vt = np.linalg.svd(X, full_matrices=False)
    k = shapes - 1
    basis, variance = vt[:k].T, s[:k] ** 2 / (shapes - 1)
    c = p - p.mean(axis=0)
    axis = np.linalg.eigh(np.cov(c.T))[1][:, -1]
    order = np.argsort(c @ axis)
    ids = {"L%d" % i: int(order[int(f * (len(p) - 1))]) for i, f in enumerate(LANDMARK_IDS_FRACTIONS)}
    model = model_polydata(p, tris(bone), basis, variance, landmarks=ids)
    return model, basis, variance, ids


def bench_transfer(ctx, level):
    T = ctx.timer
    bone, row = level_bone(ctx, level)
    rng = np.random.default_rng(7)

    def run_it():
        model, basis, variance, ids = pca_model(bone, rng)
        coeff = rng.normal(0, 1, len(variance)).clip(-2, 2)
        patient = pts(bone) + (basis @ (coeff * np.sqrt(variance))).reshape(-1, 3)
        A = affine(rotation(15, (1, -2, 0.5)), (10.0, -5.0, 20.0))
        patient = patient @ A[:3, :3].T + A[:3, 3]
        pm, pb = producer(model), producer(fast_polydata(patient, tris(bone)))
        tr = simple.TransferLandmarks(Model=pm, Bone=pb)
        t, out = timed_update(T, tr, "TransferLandmarks", min(T.max_repeats, 3))
        labels = out.GetPointData().GetAbstractArray("Label")
        err = [float(np.linalg.norm(np.array(out.GetPoint(i)) - patient[ids[labels.GetValue(i)]]))
               for i in range(out.GetNumberOfPoints())]
        t["err"] = max(err)
        t["rms"] = field(out, "RMSDistance")
        for q in (tr, pm, pb):
            simple.Delete(q)
        return t
    row["ours"] = T.capped("TransferLandmarks", row["n"], run_it)
    print("  transfer %s: %s, max landmark error %s mm" % (level, fmt_t(row["ours"]),
                                                           row["ours"].get("err")), flush=True)
    return row


# --- 4. registration (GPMM fitting) ---------------------------------------------------------

def bench_register(ctx, level):
    T = ctx.timer
    bone, row = level_bone(ctx, level)
    rng = np.random.default_rng(11)

    def run_it():
        target = with_points(bone, pts(bone) + smooth_field(pts(bone), rng))
        pr, pt = producer(bone), producer(target)
        reg = simple.RegisterShapeModel(Reference=pr, Target=pt, Rank=100)
        t, out = timed_update(T, reg, "RegisterShapeModel", min(T.max_repeats, 3))
        t.update(lowrank=field(out, "LowRankSeconds"), fitting=field(out, "FittingSeconds"),
                 mean=field(out, "MeanDistance"))
        for q in (reg, pr, pt):
            simple.Delete(q)
        return t
    row["ours"] = T.capped("RegisterShapeModel", row["n"], run_it)
    print("  register %s: %s" % (level, fmt_t(row["ours"])), flush=True)
    return row


# --- 5. TetGen ------------------------------------------------------------------------------

TET_SAMPLES = [("1k", 22), ("3k", 39), ("10k", 71), ("30k", 122), ("100k", 224), ("300k", 387)]


def ligament_solid(samples):
    """The CB-like solid between two analytic cylinders (as bench_ligament_chain's first case)
    with samples x samples sheet points, extruded 1.3 mm."""
    a = fast_polydata(*cylinder(0, 8.0, 100, 96, 200))
    b = fast_polydata(*cylinder(30, 7.0, 100, 96, 200, np.pi))
    lms = {"P_R": (8, 0, 55), "D_R": (8, 0, 45), "P_U": (23, 0, 55), "D_U": (23, 0, 45)}
    sheet = simple.LigamentSheet(BoneA=producer(a), BoneB=producer(b), Landmarks=producer(landmarks(lms)),
                                 LigamentName="CB", BoneALandmark1="P_R", BoneALandmark2="D_R",
                                 BoneBLandmark1="P_U", BoneBLandmark2="D_U",
                                 IntraBoneSamples=samples, InterBoneSamples=samples)
    solid = simple.ExtrudeLigament(Input=sheet, Thickness=1.3)
    return solid


def bench_tetgen(ctx, label, samples):
    T = ctx.timer
    solid = ligament_solid(samples)
    surface = lm.fetch(solid, "ExtrudeLigament")
    n = surface.GetNumberOfPoints()
    row = dict(level=label, n=n)

    def ours():
        # AutoRemesh off: the same surface and switches as the direct TetGen call (the quality
        # remeshing would mesh a remeshed surface a second time).
        tets = simple.TetrahedralizeLigament(Input=solid, MaxRadiusEdgeRatio=1.5, AutoRemesh=0)
        t, out = timed_update(T, tets, "TetrahedralizeLigament", min(T.max_repeats, 3))
        t["tets"] = out.GetNumberOfCells()
        t["switches"] = out.GetFieldData().GetAbstractArray("TetGenSwitches").GetValue(0)
        simple.Delete(tets)
        return t
    row["ours"] = T.capped("TetrahedralizeLigament", n, ours)

    def direct():
        f = os.path.join(ctx.tmp, "solid.ply")
        write_ply(surface, f)
        switches = row["ours"].get("switches", "pzQq1.5")
        res = run_core(ctx.core, "tetgen", f, switches, min(T.max_repeats, 3))
        t = core_timing(res)
        t["tets"] = res["tets"]
        return t
    row["direct"] = T.capped("TetGen library", n, direct)
    print("  tetgen %s (%d surface vertices): ours %s (%s tets), direct %s (%s tets)" % (
        label, n, fmt_t(row["ours"]), row["ours"].get("tets"), fmt_t(row["direct"]),
        row["direct"].get("tets")), flush=True)
    return row


# --- 6. model building ----------------------------------------------------------------------

def training_set(bone, count, rng):
    mb = vtkMultiBlockDataSet()
    p0 = pts(bone)
    for i in range(count):
        p = p0 + smooth_field(p0, rng) if i else p0.copy()
        if i:
            c = p.mean(axis=0)
            axis = rng.normal(size=3)
            p = (p - c) @ rotation(rng.uniform(-6, 6), axis).T + c + rng.normal(0, 2.0, 3)
        mb.SetBlock(i, with_points(bone, p))
    return mb


def bench_build(ctx, key, bone, count, settings):
    T = ctx.timer
    n = bone.GetNumberOfPoints()
    rng = np.random.default_rng(2026)
    row = dict(n=n, shapes=count)

    def run_it():
        ps = producer(training_set(bone, count, rng))
        b = simple.BuildShapeModel(Shapes=ps, **settings)
        algo = b.GetClientSideObject()
        t0 = time.perf_counter()
        c0 = time.process_time()
        algo.Update()
        t = dict(min=time.perf_counter() - t0, median=0, cpu=time.process_time() - c0, n=1)
        lm.update(b, "BuildShapeModel")
        regd = vtk_to_numpy(algo.GetOutput().GetFieldData().GetArray("RegistrationMeanDistance"))
        t["reg_mean"] = float(np.mean(regd[1:]))
        t["modes"] = algo.GetOutput().GetFieldData().GetArray("Variance").GetNumberOfTuples()
        for q in (b, ps):
            simple.Delete(q)
        return t
    # the cap's size variable is the amount of work: shapes x vertices
    saved, T.cap = T.cap, ctx.build_cap
    try:
        row["ours"] = T.capped(key, count * n, run_it)
    finally:
        T.cap = saved
    print("  build %s: %d shapes of %d vertices: %s" % (key, count, n, fmt_t(row["ours"])), flush=True)
    return row


# --- report ---------------------------------------------------------------------------------

def plot(path, title, xlabel, series, xs_key="n"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=100)
    for label, xs, ys in series:
        pairs = [(x, y) for x, y in zip(xs, ys) if y is not None]
        if pairs:
            ax.loglog([p[0] for p in pairs], [p[1] for p in pairs], "o-", label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("time [s] (min of the repeats)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png")
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def cpu(r):
    return "%.3f" % r["cpu"] if r and "cpu" in r else "-"


def tmin(r):
    return r["min"] if r is not None and "min" in r else None


def write_report(ctx, res, out_dir):
    plots = os.path.join(out_dir, "plots")
    os.makedirs(plots, exist_ok=True)
    L = []
    w = L.append
    w("# Benchmarks: LigamentModeling against its nearest peers")
    w("")
    w("Generated by `Testing/Benchmarks/run_benchmarks.py` (do not edit by hand; the profiling "
      "section at the end comes from `Testing/Benchmarks/profiling.md`). Every ratio is "
      "peer time / our time, both measured in the same process in this run.")
    w("")
    w("- Command: `%s`" % res["command"])
    w("- Date: %s UTC, %s (source commit %s)" % (res["date"], "%.0f s in all" % res["total_seconds"], res["commit"]))
    w("- Machine: %s (at the start); load average at the end %s" % (res["machine"], res["load_end"]))
    w("- Timing: wall time of the bare update of each vtkAlgorithm (`Modified(); Update()`), "
      "minimum of up to %d repeats within %.0f s (median in parentheses when repeated); the C++ "
      "peers (CGAL, TetGen library) are timed inside `ligament_bench_core` around the library call. "
      "Cap: a method is skipped at a size when the power-law prediction from its two previous "
      "sizes (exponent between 1 and 3) exceeds %.0f s (model building: %.0f s)." % (ctx.timer.max_repeats, ctx.timer.budget,
                                                          ctx.timer.cap, ctx.build_cap))
    cores = os.cpu_count() or 1
    if res.get("load_start", 0.0) > 0.75 * cores + 0.5:
        w("- **The machine was shared** (load average %.2f at the start on %d cores: other "
          "builds or tests were running): absolute times are inflated and noisy; ratios "
          "measured seconds apart are fairer. Re-run the command on a quiet machine for clean "
          "numbers." % (res["load_start"], cores))
    else:
        w("- No other jobs were running (load average %.2f at the start on %d cores; the "
          "benchmark itself keeps up to 2 cores busy)." % (res.get("load_start", 0.0), cores))
    w("- Meshes: real bone geometry at every size: the manske CT radius `ControlSample1_R` "
      "(36k vertices; for MeshSimilarity against `ControlSample2_L`, centroids aligned), coarsened "
      "by `vtkQuadricClustering` (1k, 3k, 10k) or refined by `vtkAdaptiveSubdivisionFilter` "
      "(100k, 300k, 1M: maximum edge 0.27, 0.155, 0.085 mm). TetGen: the CB solid between two "
      "analytic cylinders with n x n sheet samples.")
    w("")

    def section(title, *paragraphs):
        w("## " + title)
        w("")
        for p in paragraphs:
            w(p)
            w("")

    def table(header, rows):
        w("| %s |" % " | ".join(header))
        w("|" + "---|" * len(header))
        for cells in rows:
            w("| %s |" % " | ".join(cells))
        w("")

    def figure(name, alt, title, xlabel, series):
        plot(os.path.join(plots, name + ".png"), title, xlabel, series)
        w("![%s](plots/%s.png)" % (alt, name))
        w("")

    def opt(fmt, d, key):
        return fmt % d[key] if d and key in d else "-"

    section("Headline")
    table(("Stage", "Peer", "Case", "Ours [s]", "Peer [s]", "Ratio", "Goal"), res["headline"])

    sim = res.get("similarity", [])
    if sim:
        section(
            "Similarity metrics: MeshSimilarity vs VTK and CGAL",
            "MeshSimilarity `Point to Point` (nanoflann k-d tree; all threads and 1 thread) against "
            "`vtkHausdorffDistancePointSetFilter` `PointToPoint`; MeshSimilarity `Point to Surface` "
            "(CGAL AABB tree) against VTK's `PointToCell` (`vtkCellLocator`) and CGAL PMP "
            "`approximate_Hausdorff_distance<Sequential_tag>` in both directions sampling the "
            "vertices only (`do_sample_vertices`, no edge/face samples: exactly the vertex-to-surface "
            "Hausdorff distance MeshSimilarity reports; each call builds its own AABB tree). All "
            "compute per-vertex distances in both directions; VTK and CGAL run on 1 thread. "
            "Agreement: relative difference of the Hausdorff distance.")
        table(("Vertices M / R", "ours p2p [s]", "ours p2p 1 thr [s]", "VTK p2p [s]", "ratio (1 thr)",
               "ours p2s [s]", "ours p2s 1 thr [s]", "VTK p2c [s]", "ratio", "CGAL [s]",
               "ratio (1 thr)", "Hausdorff agreement"),
              [("%d / %d" % (r["na"], r["nb"]), fmt_t(r["ours_p2p"]), fmt_t(r["ours_p2p_1"]),
                fmt_t(r["vtk_p2p"]),
                "%s (%s)" % (ratio(r["vtk_p2p"], r["ours_p2p"]), ratio(r["vtk_p2p"], r["ours_p2p_1"])),
                fmt_t(r["ours_p2s"]), fmt_t(r["ours_p2s_1"]), fmt_t(r["vtk_p2c"]),
                ratio(r["vtk_p2c"], r["ours_p2s"]), fmt_t(r["cgal"]),
                "%s (%s)" % (ratio(r["cgal"], r["ours_p2s"]), ratio(r["cgal"], r["ours_p2s_1"])),
                "; ".join("%s %.1e%s" % (k, d, "" if ok else " **FAIL**") for k, d, ok in r["checks"]))
               for r in sim])
        ns = [r["na"] for r in sim]
        figure("similarity", "similarity scaling", "Similarity metrics vs vertex count",
               "vertices per mesh", [
                   ("MeshSimilarity p2p", ns, [tmin(r["ours_p2p"]) for r in sim]),
                   ("VTK point-to-point", ns, [tmin(r["vtk_p2p"]) for r in sim]),
                   ("MeshSimilarity p2s", ns, [tmin(r["ours_p2s"]) for r in sim]),
                   ("VTK point-to-cell", ns, [tmin(r["vtk_p2c"]) for r in sim]),
                   ("CGAL approximate_Hausdorff_distance", ns, [tmin(r["cgal"]) for r in sim])])

    rig = res.get("rigid", [])
    if rig:
        section(
            "Rigid alignment: RigidAlign vs vtkIterativeClosestPointTransform",
            "RigidAlign defaults (principal-axis candidates + input pose, trimmed point-to-plane ICP, "
            "all threads) against VTK's ICP (rigid body, 100 iterations, 3000 landmarks, "
            "StartByMatchingCentroids, mean-distance check off). Final RMS for both: the moved "
            "Moving vertices to the Fixed surface (closest point on the triangles). Error: largest "
            "vertex displacement against the true transform. The scaling rows align a level's mesh "
            "onto the same mesh moved by 20 degrees about (1, 2, 3) and (8, -5, 12) mm.",
            "RMS is evaluated up to %d vertices (the evaluation itself is slow above). CPU: "
            "process CPU time of the fastest run (RigidAlign uses both threads, VTK one)."
            % RMS_EVALUATION_LIMIT)

        def goal(o, v):
            if "rms" in o and "rms" in v:
                return "yes" if v["min"] / o["min"] >= 5 and o["rms"] <= v["rms"] + 1e-4 else "NO"
            if "err" in o and "err" in v:
                return "yes (error)" if v["min"] / o["min"] >= 5 and o["err"] <= v["err"] + 1e-4 else "NO (error)"
            return "-"
        table(("Case", "Vertices Moving / Fixed", "RigidAlign [s]", "CPU [s]", "RMS [mm]", "error [mm]",
               "VTK ICP [s]", "CPU [s]", "RMS [mm]", "error [mm]", "ratio",
               ">= 5x at equal or lower RMS"),
              [(r["label"], "%d / %d" % (r["nm"], r["nf"]), fmt_t(r["ours"]), cpu(r["ours"]),
                opt("%.4f", r["ours"], "rms"), opt("%.4f", r["ours"], "err"), fmt_t(r["vtk"], 3),
                cpu(r["vtk"]), opt("%.4f", r["vtk"], "rms"), opt("%.4f", r["vtk"], "err"),
                ratio(r["vtk"], r["ours"]), goal(r["ours"], r["vtk"]))
               for r in rig])
        sc = [r for r in rig if r["label"] in dict(LEVELS)]
        ns = [r["nm"] for r in sc]
        figure("rigid", "rigid scaling", "Rigid alignment vs vertex count", "vertices (Moving = Fixed)", [
            ("RigidAlign", ns, [tmin(r["ours"]) for r in sc]),
            ("VTK ICP (3000 landmarks)", ns, [tmin(r["vtk"]) for r in sc])])

    tr = res.get("transfer", [])
    reg = res.get("register", [])
    if tr or reg:
        section(
            "Landmark transfer and model fitting",
            "TransferLandmarks end to end (rigid alignment of the model mean, pose and shape "
            "fitted jointly, landmarks to the nearest bone vertex, posterior covariances): a PCA model (9 "
            "modes) on the level's radius made from 10 smooth random deformations with known "
            "correspondence (no registration, built outside the timing) and 5 landmarks; the "
            "patient is a model instance (coefficients N(0,1) clipped to +-2) moved by 15 degrees "
            "and 24 mm. RegisterShapeModel: rank-100 GPMM registration (default kernel and "
            "schedule) of the level's radius onto itself deformed by a smooth random field "
            "(low-rank approximation + fitting). No peer: the usual tools for this (Scalismo, "
            "Statismo, ShapeWorks) are not Debian packages; RESULTS.md has the history.",
            "CPU: process CPU time of the fastest run (both threads counted; less sensitive to "
            "other jobs than wall time).")
        regs = {r["level"]: r for r in reg}
        rows = []
        for r in tr:
            o = r["ours"]
            g = regs.get(r["level"], {}).get("ours")
            rows.append(("%d" % r["n"], fmt_t(o, 3), cpu(o), opt("%.3f", o, "err"), opt("%.4f", o, "rms"),
                         fmt_t(g, 3), cpu(g), opt("%.3f", g, "lowrank"), opt("%.3f", g, "fitting"),
                         opt("%.4f", g, "mean")))
        table(("Vertices", "TransferLandmarks [s]", "CPU [s]", "max landmark error [mm]", "fit RMS [mm]",
               "RegisterShapeModel rank 100 [s]", "CPU [s]", "low-rank [s]", "fitting [s]",
               "mean distance [mm]"), rows)
        figure("fitting", "fitting scaling", "Landmark transfer and registration vs vertex count",
               "vertices", [("TransferLandmarks (PCA model, 9 modes)", [r["n"] for r in tr],
                             [tmin(r["ours"]) for r in tr]),
                            ("RegisterShapeModel (GPMM rank 100)", [r["n"] for r in reg],
                             [tmin(r["ours"]) for r in reg])])

    tg = res.get("tetgen", [])
    if tg:
        section(
            "TetGen meshing: TetrahedralizeLigament vs the TetGen library",
            "TetrahedralizeLigament (`MaxRadiusEdgeRatio` 1.5, `AutoRemesh` off: validation, CGAL self-intersection "
            "test, TetGen, node labels, quality statistics, VTK output) against TetGen 1.5's own "
            "`tetrahedralize(switches, in, out)` called directly on the same closed surface with "
            "the same switches (in `ligament_bench_core`). The tet counts must be equal.")
        table(("Sheet samples", "Surface vertices", "TetrahedralizeLigament [s]", "tets", "TetGen library [s]",
               "tets", "overhead (ours / direct)"),
              [(r["samples"], "%d" % r["n"], fmt_t(r["ours"]), str(r["ours"].get("tets", "-")),
                fmt_t(r["direct"]), str(r["direct"].get("tets", "-")),
                "%.2fx" % (r["ours"]["min"] / r["direct"]["min"])
                if "min" in r["ours"] and "min" in r["direct"] else "-")
               for r in tg])
        ns = [r["n"] for r in tg]
        figure("tetgen", "tetgen scaling", "TetGen meshing vs surface vertex count", "surface vertices", [
            ("TetrahedralizeLigament", ns, [tmin(r["ours"]) for r in tg]),
            ("TetGen library tetrahedralize()", ns, [tmin(r["direct"]) for r in tg])])

    bs, bv = res.get("build_shapes", []), res.get("build_vertices", [])
    if bs or bv:
        section(
            "Model building: BuildShapeModel",
            "BuildShapeModel (rigid alignment, GP model on the reference, one registration per "
            "shape, PCA), 1 run each. Training sets: the level's radius and copies deformed by "
            "independent smooth random fields (12 Gaussian bumps, sigma 30 mm, N(0, 2 mm) weights) "
            "and moved rigidly (up to 6 degrees, N(0, 2 mm)). Settings (kept affordable at 200 "
            "shapes): Rank %d, IterationCounts %s, the other parameters default. No peer in "
            "Debian (see above)." % (SMALL_BUILD["Rank"], SMALL_BUILD["IterationCounts"]))
        table(("Shapes", "Vertices", "Time [s]", "per shape [s]", "modes", "mean registration distance [mm]"),
              [("%d" % r["shapes"], "%d" % r["n"], fmt_t(r["ours"], 2),
                "%.3f" % (r["ours"]["min"] / r["shapes"]) if "min" in r["ours"] else "-",
                str(r["ours"].get("modes", "-")), opt("%.4f", r["ours"], "reg_mean"))
               for r in bs + bv])
        if bs:
            figure("build_shapes", "model building vs shapes",
                   "BuildShapeModel vs training-set size (%d vertices)" % bs[0]["n"], "shapes",
                   [("BuildShapeModel", [r["shapes"] for r in bs], [tmin(r["ours"]) for r in bs])])
        if bv:
            figure("build_vertices", "model building vs vertices",
                   "BuildShapeModel vs vertex count (%d shapes)" % bv[0]["shapes"], "vertices",
                   [("BuildShapeModel", [r["n"] for r in bv], [tmin(r["ours"]) for r in bv])])

    prof = os.path.join(HERE, "profiling.md")
    if os.path.exists(prof):
        with open(prof) as f:
            w(f.read().rstrip())
        w("")
    path = os.path.join(out_dir, "BENCHMARKS.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(path + ".tmp", path)
    with open(os.path.join(out_dir, "results.json.tmp"), "w") as f:
        json.dump(res, f, indent=1, default=str)
    os.replace(os.path.join(out_dir, "results.json.tmp"), os.path.join(out_dir, "results.json"))
    print("wrote %s and %s" % (path, plots))


def headline(res):
    H = []
    sim = {r["level"]: r for r in res.get("similarity", [])}
    for lv in ("3k", "100k", "1M"):
        r = sim.get(lv)
        if r:
            H.append(("MeshSimilarity p2p", "VTK point-to-point", "%d vertices" % r["na"], fmt_t(r["ours_p2p"]),
                      fmt_t(r["vtk_p2p"]), ratio(r["vtk_p2p"], r["ours_p2p"]), ">= 3x"))
    for lv in ("3k", "36k"):
        r = sim.get(lv)
        if r:
            H.append(("MeshSimilarity p2s", "VTK point-to-cell", "%d vertices" % r["na"], fmt_t(r["ours_p2s"]),
                      fmt_t(r["vtk_p2c"]), ratio(r["vtk_p2c"], r["ours_p2s"]), "-"))
            H.append(("MeshSimilarity p2s", "CGAL approximate_Hausdorff_distance", "%d vertices" % r["na"],
                      fmt_t(r["ours_p2s"]), fmt_t(r["cgal"]), ratio(r["cgal"], r["ours_p2s"]), "-"))
    for r in res.get("rigid", []):
        if r["label"] in ("3k",) or r["label"].startswith(("small", "flip")):
            o, v = r["ours"], r["vtk"]
            H.append(("RigidAlign", "VTK ICP", "%s (RMS %s vs %s mm)" % (
                r["label"], "%.4f" % o["rms"] if "rms" in o else "-", "%.4f" % v["rms"] if "rms" in v else "-"),
                fmt_t(o), fmt_t(v, 3), ratio(v, o), ">= 5x at equal or lower RMS"))
    for r in res.get("transfer", []):
        if r["level"] == "3k":
            H.append(("TransferLandmarks", "-", "%d vertices, end to end" % r["n"], fmt_t(r["ours"], 3), "-", "-",
                      "< 1 s: %s" % ("met" if tmin(r["ours"]) is not None and tmin(r["ours"]) < 1 else "NOT met")))
    for r in res.get("tetgen", []):
        if r["level"] == "3k":
            H.append(("TetrahedralizeLigament", "TetGen library", "%d surface vertices" % r["n"], fmt_t(r["ours"]),
                      fmt_t(r["direct"]), ratio(r["direct"], r["ours"]), "-"))
    for r in res.get("build_shapes", []):
        if r["shapes"] in (20, 200):
            H.append(("BuildShapeModel", "-", "%d shapes of %d vertices" % (r["shapes"], r["n"]),
                      fmt_t(r["ours"], 2), "-", "-", "-"))
    return H


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--core", required=True, help="the ligament_bench_core executable")
    ap.add_argument("--output", default=HERE, help="folder for BENCHMARKS.md, results.json, plots/")
    ap.add_argument("--cap", type=float, default=60.0, help="skip a method at a size predicted to take longer (s)")
    ap.add_argument("--build-cap", type=float, default=240.0, help="the cap for model building (s)")
    ap.add_argument("--repeats", type=int, default=5, help="at most this many repeats per timing")
    ap.add_argument("--budget", type=float, default=3.0, help="stop repeating after this many seconds")
    ap.add_argument("--quick", action="store_true", help="smallest sizes only, one repeat (smoke test)")
    ap.add_argument("--stages", default="similarity,rigid,transfer,register,tetgen,build",
                    help="comma-separated subset of similarity,rigid,transfer,register,tetgen,build")
    ap.add_argument("--export-meshes", metavar="DIR",
                    help="only write the similarity pairs as PLY (DIR/a_<level>.ply, b_<level>.ply) "
                         "for ligament_bench_core (profiling), up to --max-level, and exit")
    ap.add_argument("--max-level", default="1M", help="largest vertex level (1k 3k 10k 36k 100k 300k 1M)")
    args = ap.parse_args()
    t_start = time.perf_counter()
    load_start = os.getloadavg()[0]   # before this run adds its own load
    names = [n for n, _ in LEVELS]
    levels = LEVELS[:names.index(args.max_level) + 1]
    if args.quick:
        levels, args.repeats = LEVELS[:1], 1
    stages = args.stages.split(",")
    if args.export_meshes:
        meshes = Meshes(levels)
        os.makedirs(args.export_meshes, exist_ok=True)
        for name, _ in levels:
            for which, prefix in ((1, "a"), (2, "b")):
                write_ply(meshes.get(which, name), os.path.join(args.export_meshes, "%s_%s.ply" % (prefix, name)))
        print("wrote the meshes to", args.export_meshes)
        return

    class Ctx:
        pass
    ctx = Ctx()
    ctx.core = args.core
    ctx.timer = Timer(args.repeats, args.budget, args.cap)
    ctx.build_cap = args.build_cap
    ctx.meshes = Meshes(levels)
    ctx.tmp = tempfile.mkdtemp(prefix="ligament_bench_")
    try:
        commit = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip() or "?"
        if subprocess.run(["git", "-C", HERE, "status", "--porcelain", "--untracked-files=no"],
                          capture_output=True, text=True).stdout.strip():
            commit += " with uncommitted changes"
    except OSError:
        commit = "?"
    res = dict(machine=machine(), date=time.strftime("%Y-%m-%d %H:%M", time.gmtime()), commit=commit,
               command=os.environ.get("LIGAMENT_BENCH_COMMAND", "cmake --build build --target benchmarks"))
    print("machine:", res["machine"], flush=True)
    lv = [n for n, _ in levels]
    if "similarity" in stages:
        print("[bench] similarity", flush=True)
        res["similarity"] = [bench_similarity(ctx, x) for x in lv]
    if "rigid" in stages:
        print("[bench] rigid alignment", flush=True)
        res["rigid"] = ([] if args.quick else bench_rigid_headline(ctx)) + [bench_rigid_scaling(ctx, x) for x in lv]
    if "transfer" in stages:
        print("[bench] landmark transfer", flush=True)
        res["transfer"] = [bench_transfer(ctx, x) for x in lv]
    if "register" in stages:
        print("[bench] registration", flush=True)
        res["register"] = [bench_register(ctx, x) for x in lv]
    if "tetgen" in stages:
        print("[bench] TetGen", flush=True)
        samples = TET_SAMPLES[:1] if args.quick else TET_SAMPLES
        res["tetgen"] = []
        for label, s in samples:
            r = bench_tetgen(ctx, label, s)
            r["samples"] = "%d x %d" % (s, s)
            res["tetgen"].append(r)
    if "build" in stages:
        print("[bench] model building", flush=True)
        bone = ctx.meshes.get(1, "1k")
        sizes = TRAINING_SIZES[:1] if args.quick else TRAINING_SIZES
        res["build_shapes"] = [bench_build(ctx, "BuildShapeModel vs shapes", bone, k, SMALL_BUILD) for k in sizes]
        res["build_vertices"] = [bench_build(ctx, "BuildShapeModel vs vertices", ctx.meshes.get(1, x), 10, SMALL_BUILD)
                                 for x in lv[1:]]
    res["headline"] = headline(res)
    res["total_seconds"] = time.perf_counter() - t_start
    res["load_end"] = " ".join("%.2f" % x for x in os.getloadavg())
    res.setdefault("load_start", load_start)
    write_report(ctx, res, args.output)
    bad = [(r["level"], c) for r in res.get("similarity", []) for c in r["checks"] if not c[2]]
    bad += [r["level"] for r in res.get("tetgen", []) if r["ours"].get("tets") != r["direct"].get("tets")
            and "tets" in r["ours"] and "tets" in r["direct"]]
    if bad:
        print("DISAGREEMENT with a peer:", bad)
    print("total %.0f s" % res["total_seconds"])
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
