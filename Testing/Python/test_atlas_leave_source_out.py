"""Does the built-in atlas generalise to bones it did not see? (issue 11, item 3)

Leave one source out: for each real pair of Data/bones (OpenSim arm_r, r, lv; the articulated
openforge pair), a cohort is generated from the OTHER sources only (ligament_modeling.cohort,
8 training subjects, insertion sites at the population percentages: site SD 0, so that the
atlas's landmarks are the same rule as the reference), an atlas is built from it
(pipeline.build_atlas, the main job's options), and pipeline.model_patient (what
ligament_model_patient.py runs) models the UNDEFORMED real pair, prepared by PrepareBone.
The reference: PlaceLandmarksByPercentage's landmarks on the same prepared pair (the
definition's percentages on the crests, issue 11 item 1).

Asserted, for every left-out source:
* all five ligaments are built;
* the transferred landmarks' mean distance from the reference is at most LANDMARK_MEAN_MM.

r and arm_r are one anatomy (0.08 mm RMS apart): leaving one out leaves its twin in the atlas.
openforge and lv are the independent ones. Measured (2026-12-16, recorded in the README), with
the pipeline's pose estimation (Alternating): arm_r 0.86 mm, r 0.80 mm, lv 1.47 mm, openforge
1.15 mm, 5 of 5 ligaments each. With the joint pose fit (TransferLandmarks' own default) lv
failed: 8.27 mm, its ulnar landmarks 5-9 % of the length too proximal (the model slid along the
shaft); with the pose Off r failed (4.30 mm).
"""

import contextlib
import csv
import os
import sys
import tempfile

import numpy as np

import ligament_modeling as lm
from ligament_modeling import cohort, pipeline, realbones
from ligament_modeling.definition import load_definition
from ligament_modeling.files import save_data
from ligament_modeling.placement import place_iom_landmarks
from ligament_testing import check, run_main, setup

LANDMARK_MEAN_MM = 2.0     # the bound
N_TRAINING = 8


def labelled(data):
    lab = data.GetPointData().GetAbstractArray("Label")
    return {lab.GetValue(i): np.array(data.GetPoint(i)) for i in range(data.GetNumberOfPoints())}


def main():
    simple = setup()
    definition = load_definition()
    names = definition.names()
    only = os.environ.get("LOO_SOURCES")
    sources = only.split(",") if only else list(realbones.SOURCES)
    results = {}
    keep = os.environ.get("LOO_WORKDIR")  # keep the folders there (for a look), else a temp dir
    with (contextlib.nullcontext(keep) if keep else tempfile.TemporaryDirectory()) as tmp:
        for left_out in sources:
            others = [s for s in realbones.SOURCES if s != left_out]
            folder = os.path.join(tmp, left_out)
            cohort.write_cohort(os.path.join(folder, "cohort"), definition, n_training=N_TRAINING,
                                n_heldout=0, sources=others, site_sd=0.0, width_cv=0.0,
                                progress=lambda *a: None)
            atlas = pipeline.build_atlas(os.path.join(folder, "cohort", "training"),
                                         os.path.join(folder, "atlas"), definition,
                                         progress=lambda *a: None, pool_sides=True)
            pair = realbones.prepared_pair(left_out, simple=simple)
            files = {}
            for b in ("radius", "ulna"):
                files[b] = save_data(simple, os.path.join(folder, "%s_%s.vtp" % (left_out, b)),
                                     pair[b])
            reference = labelled(lm.fetch(place_iom_landmarks(pair["radius"], pair["ulna"],
                                                              definition)["landmarks"],
                                          "reference landmarks on %s" % left_out))
            out = os.path.join(folder, "patient")
            try:
                run = pipeline.model_patient(atlas, files, pair["side"], out, definition,
                                             tetrahedralize=False, fe_formats=(),
                                             progress=lambda *a: None)
            except lm.LigamentError as e:
                run = getattr(e, "result", None) or {"ligaments": {}}
            built = [n for n in names if run["ligaments"].get(n, {}).get("status") == "ok"]
            got = {}
            with open(os.path.join(out, "landmarks.csv")) as f:
                for row in csv.DictReader(f):
                    got[row["label"]] = np.array([float(row[k]) for k in "xyz"])
            err = {k: float(np.linalg.norm(got[k] - reference[k])) for k in reference}
            mean = float(np.mean(list(err.values())))
            results[left_out] = (built, mean, max(err.values()))
            print("left out %-9s: %d of 5 ligaments (%s), transferred landmarks %.2f mm from "
                  "the crest landmarks on average, max %.2f mm (%s)"
                  % (left_out, len(built), ",".join(built), mean, max(err.values()),
                     ", ".join("%s %.1f" % (k, v) for k, v in sorted(err.items()))))
            sys.stdout.flush()
    for left_out, (built, mean, worst) in results.items():
        check(len(built) == len(names), "left out %s: %d of %d ligaments built"
              % (left_out, len(built), len(names)))
        check(mean <= LANDMARK_MEAN_MM, "left out %s: transferred landmarks %.2f mm from the "
              "crest landmarks on average (bound %.1f mm)" % (left_out, mean, LANDMARK_MEAN_MM))


if __name__ == "__main__":
    run_main(main)
