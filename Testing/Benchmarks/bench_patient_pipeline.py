"""Benchmark of the whole patient run from the command line, and of the MPI cohort runner.

1. `pvpython Python/ligament_model_patient.py --atlas A --bone radius=.. --bone ulna=..
   --side right --output O`: wall time of the child process (pvpython start-up, plugin load,
   two bones, the bone check, TransferLandmarks x2 and the side check, five IOM ligaments with
   tetrahedra and .feb/.inp), on a SYNTHETIC held-out subject (ligament_modeling.demo_bones,
   ~3k vertices a bone), atlas of 5 SYNTHETIC subjects built first (timed too). Goal: < 10 s.
   Also the time of the same run from its run.json (without the process start-up).
2. The cohort runner on 16 SYNTHETIC patients: `pvbatch ligament_model_patient.py --patients`
   (1 rank with 1 and 2 threads; --isolate) and `mpirun -np 2 pvbatch --symmetric ...` (2
   ranks, 1 thread each), wall time each; and the atlas of 12 SYNTHETIC subjects on 1 rank and
   on 2 ranks (BuildShapeModel shares its registrations).

    pvpython Testing/Benchmarks/bench_patient_pipeline.py [repeats]     (or the build target
    bench_patient_pipeline). Prints the numbers and a Markdown table for RESULTS.md.
"""

import csv
import json
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "Python"))

import ligament_modeling as lm  # noqa: E402
from ligament_modeling import demo_bones  # noqa: E402
from bench_common import CPU, machine, timed  # noqa: E402
from pipeline_testing import (FAST_ATLAS, TOOLS, executable, write_patient,  # noqa: E402
                              write_training)


COHORT = 16


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    lm.load_plugin()
    print("machine: %s" % machine())
    tmp = tempfile.mkdtemp(prefix="bench_pipeline_")
    cohort = demo_bones.make_cohort(6 + COHORT, seed=21)
    training = write_training(os.path.join(tmp, "training"), cohort[:5], left_bones=())
    atlas = os.path.join(tmp, "atlas")
    pvpython, pvbatch = executable("pvpython"), executable("pvbatch")
    t_atlas, _ = timed([pvpython, os.path.join(TOOLS, "ligament_build_atlas.py"), "--training",
                        training, "--output", atlas] + FAST_ATLAS)
    print("atlas (5 subjects x 2 bones, rank 40): %.1f s" % t_atlas)
    t_start, _ = timed([pvpython, "-c", "import ligament_modeling as lm; lm.load_plugin()"])
    cpu_start = CPU[-1]
    print("pvpython start-up + plugin load: %.2f s (CPU %.2f s)" % (t_start, cpu_start))

    bones = write_patient(os.path.join(tmp, "patient"), cohort[5], "p")
    walls, inner, cpus = [], [], []
    for k in range(repeats):
        out = os.path.join(tmp, "out%d" % k)
        dt, _ = timed([pvpython, os.path.join(TOOLS, "ligament_model_patient.py"), "--atlas",
                       atlas, "--bone", "radius=" + bones["radius"], "--bone",
                       "ulna=" + bones["ulna"], "--side", "right", "--output", out])
        with open(os.path.join(out, "run.json")) as f:
            run = json.load(f)
        walls.append(dt)
        cpus.append(CPU[-1])
        inner.append(run["timings_s"])
        print("patient run %d: wall %.2f s, CPU %.2f s; inside: %s" % (k + 1, dt, CPU[-1],
                                                                      run["timings_s"]))
    best = min(range(repeats), key=lambda i: walls[i])
    t = inner[best]

    patients = os.path.join(tmp, "patients")
    for i, fa in enumerate(cohort[6:6 + COHORT]):
        write_patient(patients, fa, "c%d" % (i + 1), side="right")
    cohort_args = [os.path.join(TOOLS, "ligament_model_patient.py"), "--atlas", atlas,
                   "--patients", patients, "--mirror", "off"]
    mpirun = os.environ.get("LIGAMENT_MPIEXEC") or shutil.which("mpirun")
    mpi = [mpirun, "--allow-run-as-root", "--oversubscribe", "-np", "2", pvbatch, "--symmetric"]
    mpi_env = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
    runs = {}
    for name, cmd in (("1 rank, 1 thread", [pvbatch] + cohort_args + ["--threads", "1"]),
                      ("1 rank, 2 threads", [pvbatch] + cohort_args),
                      ("2 ranks, 1 thread each", mpi + cohort_args),
                      ("1 rank, --isolate", [pvbatch] + cohort_args + ["--isolate"])):
        out = os.path.join(tmp, "cohort-%d" % len(runs))
        wall, _ = timed(cmd + ["--output", out], env=mpi_env if cmd[0] == mpirun else None)
        ok = sum(1 for d in os.listdir(out) if os.path.isfile(os.path.join(out, d, "run.json")))
        # The subjects' own times (cohort.csv, in subject order; subject i ran on rank i % 2):
        # the busiest rank's sum is the wall time without the per-process start-up.
        with open(os.path.join(out, "cohort.csv")) as f:
            secs = [float(r["seconds"]) for r in csv.DictReader(f)]
        ranks = 2 if cmd[0] == mpirun else 1
        busiest = max(sum(secs[r::ranks]) for r in range(ranks))
        runs[name] = (wall, CPU[-1], ok, busiest)
        print("cohort of %d, %s: %.1f s (%d subjects built; busiest rank's subjects %.1f s)"
              % (COHORT, name, wall, ok, busiest), flush=True)
    # Model building: the 12-shape groups of the training set (5 subjects are too few), on 1
    # rank and shared over 2 ranks (BuildShapeModel's registrations).
    big = write_training(os.path.join(tmp, "training12"), cohort[:12], left_bones=())
    atlas_args = [os.path.join(TOOLS, "ligament_build_atlas.py"), "--training", big] + FAST_ATLAS
    builds = {}
    for name, cmd in (("1 rank, 1 thread", [pvbatch] + atlas_args + ["--threads", "1"]),
                      ("1 rank, 2 threads", [pvbatch] + atlas_args),
                      ("2 ranks, 1 thread each", mpi + atlas_args)):
        out = os.path.join(tmp, "atlas-%d" % len(builds))
        wall, _ = timed(cmd + ["--output", out], env=mpi_env if cmd[0] == mpirun else None)
        with open(os.path.join(out, "atlas.json")) as f:
            m = json.load(f)["models"]
        builds[name] = (wall, CPU[-1], sum(m[b]["right"]["seconds"] for b in m))
        print("atlas of 12 subjects, %s: %.1f s (models %.2f s)" % (name, wall, builds[name][2]),
              flush=True)

    print("\n| measurement | wall seconds | CPU seconds (user + system) |\n|---|---|---|")
    print("| atlas: 5 subjects x 2 bones (ligament_build_atlas.py, rank 40) | %.1f | %.1f |"
          % (t_atlas, CPU[0]))
    print("| pvpython start-up + plugin load | %.2f | %.2f |" % (t_start, cpu_start))
    print("| **patient run** (best of %d; all: %s) | **%.2f** | %.2f |"
          % (repeats, ", ".join("%.2f" % w for w in walls), walls[best], cpus[best]))
    print("| inside it: read | %.2f | |" % t["read"])
    print("| inside it: bone check (length ratio) | %.2f | |" % t["checks"])
    print("| inside it: TransferLandmarks x2 + side-check quick fits x2 | %.2f | |" % t["transfer"])
    print("| inside it: 5 ligaments with tets and FE files | %.2f (%s) | |" % (
        sum(t["ligaments"].values()), ", ".join("%s %.2f" % kv for kv in t["ligaments"].items())))
    print("| inside it: total (model_patient, plugin load included) | %.2f | |" % t["total"])
    base, base_work = runs["1 rank, 1 thread"][0], runs["1 rank, 1 thread"][3]
    for name, (wall, cpu, ok, busiest) in runs.items():
        print("| cohort of %d, %s (%d built) | %.1f (speed-up %.2fx; subjects alone: busiest "
              "rank %.1f s, %.2fx) | %.1f |"
              % (COHORT, name, ok, wall, base / wall, busiest, base_work / busiest, cpu))
    base = builds["1 rank, 1 thread"][2]
    for name, (wall, cpu, models) in builds.items():
        print("| atlas of 12 subjects x 2 bones, %s | %.1f (the two BuildShapeModel %.2f s, "
              "speed-up %.2fx) | %.1f |" % (name, wall, models, base / models, cpu))
    print("load average after: %s" % " ".join("%.2f" % x for x in os.getloadavg()))
    shutil.rmtree(tmp)


main()
