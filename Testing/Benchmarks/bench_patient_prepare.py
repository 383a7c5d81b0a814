"""Benchmark of a whole real patient from raw bone files: `ligament_model_patient.py --prepare`.

    pvpython Python/ligament_model_patient.py --atlas A --bone radius=radius_lv.vtp \\
        --bone ulna=ulna_lv.vtp --side left --prepare --output O

as a child process, timed from outside (wall clock, and the child's user + system CPU time):
pvpython start-up and plugin load, PrepareBone on both raw OpenSim lv bones (Data/bones/opensim,
metres, 194 and 198 vertices, not manifold -> mm, about 3,200 vertices, written as
O/prepared/<bone>.vtp), the bone check, TransferLandmarks for both bones with the side check,
the five IOM ligaments with TetGen tetrahedra and .feb / .inp, the refined bones, the tables
and run.json. Also the parts inside the run (run.json timings_s) and the number of ligaments
built. The atlas is built first from the 8 left subjects of the demo cohort
(Data/demo/cohort/training: real bones deformed; the lv pair is one of the cohort's source
pairs) with ligament_build_atlas.py --rank 40 --iterations 10,15,20,30 (timed too, not part
of the patient run), and the plain pvpython start-up + plugin load is timed for reference.

    pvpython Testing/Benchmarks/bench_patient_prepare.py [repeats]    (or the build target
    bench_patient_prepare). Prints the numbers and a Markdown table for RESULTS.md.
"""

import json
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
sys.path.insert(0, HERE)

import ligament_modeling as lm  # noqa: E402
from ligament_modeling import realbones  # noqa: E402
from bench_common import CPU, machine, timed  # noqa: E402
from pipeline_testing import FAST_ATLAS, TOOLS, executable  # noqa: E402

COHORT = os.path.join(lm.project_root(), "Data", "demo", "cohort", "training")


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    lm.load_plugin()
    print("machine: %s" % machine())
    tmp = tempfile.mkdtemp(prefix="bench_prepare_")
    training = os.path.join(tmp, "training")
    os.makedirs(training)
    for n in sorted(os.listdir(COHORT)):
        if "_L_" in n:
            os.symlink(os.path.join(COHORT, n), os.path.join(training, n))
    pvpython = executable("pvpython")
    atlas = os.path.join(tmp, "atlas")
    t_atlas, _ = timed([pvpython, os.path.join(TOOLS, "ligament_build_atlas.py"), "--training",
                        training, "--output", atlas] + FAST_ATLAS)
    cpu_atlas = CPU[-1]
    print("atlas (8 left demo-cohort subjects x 2 bones, rank 40): %.1f s" % t_atlas)
    t_start, _ = timed([pvpython, "-c", "import ligament_modeling as lm; lm.load_plugin()"])
    cpu_start = CPU[-1]
    print("pvpython start-up + plugin load: %.2f s (CPU %.2f s)" % (t_start, cpu_start))

    data = realbones.bone_data_dir()
    raw = {"radius": os.path.join(data, "opensim", "radius_lv.vtp"),
           "ulna": os.path.join(data, "opensim", "ulna_lv.vtp")}
    walls, cpus, inner, built = [], [], [], []
    for k in range(repeats):
        out = os.path.join(tmp, "patient%d" % k)
        dt, _ = timed([pvpython, os.path.join(TOOLS, "ligament_model_patient.py"), "--atlas",
                       atlas, "--bone", "radius=" + raw["radius"], "--bone", "ulna=" + raw["ulna"],
                       "--side", "left", "--prepare", "--output", out], ok=(0, 1))
        with open(os.path.join(out, "run.json")) as f:
            run = json.load(f)
        walls.append(dt)
        cpus.append(CPU[-1])
        inner.append(run["timings_s"])
        built.append(sum(1 for r in run["ligaments"].values() if r["status"] == "ok"))
        print("patient run %d: wall %.2f s, CPU %.2f s, %d of %d ligaments built; inside: %s"
              % (k + 1, dt, CPU[-1], built[-1], len(run["ligaments"]), run["timings_s"]))
    best = min(range(repeats), key=lambda i: walls[i])
    t = inner[best]
    walls_sorted = sorted(walls)
    median = walls_sorted[len(walls) // 2]

    print("\n| measurement | wall seconds | CPU seconds (user + system) |\n|---|---|---|")
    print("| atlas: 8 left demo-cohort subjects x 2 bones (rank 40; not part of the run) "
          "| %.1f | %.1f |" % (t_atlas, cpu_atlas))
    print("| pvpython start-up + plugin load | %.2f | %.2f |" % (t_start, cpu_start))
    print("| **patient run from the raw bones** (median of %d; all: %s) | **%.2f** (best %.2f) "
          "| %.2f (best run) |" % (repeats, ", ".join("%.2f" % w for w in walls), median,
                                  walls[best], cpus[best]))
    print("| inside it: PrepareBone x2 (read, prepare, write prepared/) | %.2f | |" % t["prepare"])
    print("| inside it: reading the atlas models | %.2f | |" % (t["read"] - t["prepare"]))
    print("| inside it: bone check | %.2f | |" % t["checks"])
    print("| inside it: TransferLandmarks x2 + side-check quick fits x2 | %.2f | |" % t["transfer"])
    print("| inside it: 5 ligaments with tets and FE files | %.2f (%s) | |" % (
        sum(t["ligaments"].values()), ", ".join("%s %.2f" % kv for kv in t["ligaments"].items())))
    print("| inside it: total (model_patient, plugin load included) | %.2f | |" % t["total"])
    print("| ligaments built | %s | |" % ", ".join("%d of 5" % b for b in built))
    print("load average after: %s" % " ".join("%.2f" % x for x in os.getloadavg()))
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
