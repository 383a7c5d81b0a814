"""A non-forearm ligament definition (issue 4 part 1: "users can supply their own definition for
any other ligament"): a knee medial collateral ligament between a synthetic femur and tibia
(two coaxial closed cylinders made here, radius 25 mm, a 30 mm joint gap), its own definition
JSON in a temporary folder, built with the package's ligament code (LigamentBuilder, as the
patient pipeline does) and written with the same file layout. The sheet's widths and length are
checked against the analytic geometry. Run by CTest under pvpython."""

import csv
import json
import math
import os
import tempfile

import numpy as np

from ligament_modeling.definition import load_definition
from ligament_modeling.ligaments import (LigamentBuilder, landmark_polydata, producer,
                                         select_ligaments, write_metrics)
from ligament_testing import check, cylinder, polydata, run_main, setup

R = 25.0            # bone radius (mm)
NT = 72             # vertices around (5 degrees)
GAP = (50.0, 80.0)  # tibia top, femur bottom (mm)
HALF_ANGLE = 15.0   # the MCL spans +/- 15 degrees of the medial (+x) rim on both bones


def knee_definition(path):
    d = {
        "format_version": 1,
        "name": "Knee medial collateral ligament (test: SYNTHETIC cylinders)",
        "bones": {"BoneA": {"name": "femur"}, "BoneB": {"name": "tibia"}},
        "sources": {"test": "analytic test geometry, not anatomy"},
        "defaults": {"intra_bone_samples": 7, "inter_bone_samples": 6},
        "ligaments": [{
            "name": "MCL", "full_name": "medial collateral ligament (synthetic)",
            "end_point_mode": "four_landmarks", "thickness_mm": 2.0, "thickness_source": "test",
            "landmarks": [
                {"role": "BoneA1", "label": "MCLA_F", "bone": "BoneA", "percent_of_length": 0},
                {"role": "BoneA2", "label": "MCLP_F", "bone": "BoneA", "percent_of_length": 0},
                {"role": "BoneB1", "label": "MCLA_T", "bone": "BoneB", "percent_of_length": 100},
                {"role": "BoneB2", "label": "MCLP_T", "bone": "BoneB", "percent_of_length": 100}],
        }],
    }
    with open(path, "w") as f:
        json.dump(d, f, indent=1)
    return path


def main():
    simple = setup()
    tmp = tempfile.mkdtemp(prefix="pipeline_knee_")
    definition = load_definition(knee_definition(os.path.join(tmp, "knee.json")))
    check(definition.bones == {"BoneA": "femur", "BoneB": "tibia"}, "bones %s" % definition.bones)
    lig = select_ligaments(definition, "MCL")[0]

    tib_pts, tib_tris = cylinder(0.0, R, GAP[0], NT, 25)
    fem_pts, fem_tris = cylinder(0.0, R, 100.0, NT, 50)
    fem_pts = fem_pts + np.array([0.0, 0.0, GAP[1]])
    a = math.radians(HALF_ANGLE)
    corner = lambda sign, z: (R * math.cos(a), sign * R * math.sin(a), z)  # noqa: E731
    lms = {"MCLA_F": corner(-1, GAP[1]), "MCLP_F": corner(1, GAP[1]),
           "MCLA_T": corner(-1, GAP[0]), "MCLP_T": corner(1, GAP[0])}
    bones = {"BoneA": producer(simple, polydata(fem_pts, fem_tris)),
             "BoneB": producer(simple, polydata(tib_pts, tib_tris))}
    lp = producer(simple, landmark_polydata(list(lms), list(lms.values())))
    out = os.path.join(tmp, "out")
    os.makedirs(out)
    builder = LigamentBuilder(simple, bones, lp, definition, out, log=print)
    rows, failed = builder.build_all([lig])
    check(not failed, "MCL failed: %s" % rows)
    write_metrics(out, rows, definition, "knee MCL")
    row = rows[0]

    # Analytic: the contact lines run between the corner vertices on the rims of the two bone
    # ends (z = 80 and z = 50), the same on both bones. So each width is the chord
    # 2 R sin(15 deg), every femur-tibia pair of contact points is 30 mm apart (same x, y), and
    # the sheet, swept over the 30 mm gap, lies between the flat chord and the rim polyline
    # (6 chords of 5 degrees).
    chord = 2 * R * math.sin(a)
    polyline = 6 * 2 * R * math.sin(math.radians(2.5))
    gap = GAP[1] - GAP[0]
    print("MCL: width %.4f / %.4f mm (chord %.4f), length %.4f mm (gap %.1f), area %.2f "
          "(%.2f), volume %.2f, %d tetrahedra" % (
              row["width_a_mm"], row["width_b_mm"], chord, row["length_mm"], gap,
              row["sheet_area_mm2"], polyline * gap, row["solid_volume_mm3"], row["tetrahedra"]))
    for key in ("width_a_mm", "width_b_mm"):
        check(abs(row[key] - chord) < 1e-6, "%s %.6f vs chord %.6f" % (key, row[key], chord))
    check(abs(row["length_mm"] - gap) < 1e-6, "length %.6f" % row["length_mm"])
    check(row["samples"] == "7x6", "samples %s" % row["samples"])
    # The sheet lies between the flat chord plane and the rim: its area is bounded by the two.
    check(chord * gap - 1e-6 <= row["sheet_area_mm2"] <= polyline * gap + 1e-6,
          "area %.4f outside [%.4f, %.4f]" % (row["sheet_area_mm2"], chord * gap, polyline * gap))
    vol = row["solid_volume_mm3"]
    check(abs(vol - 2.0 * row["sheet_area_mm2"]) < 0.02 * 2.0 * row["sheet_area_mm2"],
          "volume %.3f vs area x thickness %.3f" % (vol, 2.0 * row["sheet_area_mm2"]))
    check(row["tetrahedra"] > 0, "tetrahedra")
    names = sorted(os.listdir(out))
    check(names == sorted(["MCL_sheet.vtp", "MCL_solid.vtp", "MCL_tets.vtu", "MCL.feb", "MCL.inp",
                           "metrics.csv", "metrics.md"]), "files %s" % names)
    feb = open(os.path.join(out, "MCL.feb")).read()
    check('name="femur_contact"' in feb and 'name="tibia_contact"' in feb,
          "FEBio node sets named after the definition's bones")
    md = open(os.path.join(out, "metrics.md")).read()
    check("width on femur" in md and "width on tibia" in md, "metrics.md bone names")
    with open(os.path.join(out, "metrics.csv")) as f:
        check([r["ligament"] for r in csv.DictReader(f)] == ["MCL"], "metrics.csv")


run_main(main)
