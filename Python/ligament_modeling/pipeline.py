"""The patient pipeline: an atlas of shape models from training bones, then every ligament of a
definition for a patient (or a cohort of patients) from the patient's two bone meshes.
Run from pvpython / pvbatch (the command-line tools Python/ligament_build_atlas.py and
Python/ligament_model_patient.py wrap these functions); details in docs/Pipeline.md.

    import ligament_modeling as lm
    from ligament_modeling import pipeline
    manifest = pipeline.build_atlas("training/", "atlas/")              # -> atlas/atlas.json
    atlas = pipeline.load_atlas("atlas/")
    result = pipeline.model_patient(atlas, {"radius": "p_radius.stl", "ulna": "p_ulna.stl"},
                                    "right", "out/p01")
    summary = pipeline.model_cohort(atlas, "patients/", "out/")

Training folder: meshes ``<subject>_<side>_<bone>.<ext>`` (ext .vtp .vtk .stl .ply .obj; side
left/right, also L/R, any case) and landmark files ``<subject>_<side>_<bone>_landmarks.<fmt>``
(.csv label,x,y,z, .mrk.json, .fcsv, Scalismo .json, .pp, or .vtp with a string point array
Label). One PCA model per (bone, side) group: ``<bone>_<side>.h5`` (Statismo, landmarks inside
and in ``<bone>_<side>.landmarks.json``), plus ``atlas.json`` and a copy of the definition
(``definition.json``). A bone with training shapes of one side only serves the other side
mirrored (``atlas.json``: ``"mirror": true``; TransferLandmarks Mirror = On).

Patient output folder (exactly these names; evaluation tools read them):
    <LIG>_sheet.vtp  <LIG>_solid.vtp  <LIG>_tets.vtu  <LIG>.feb  <LIG>.inp   per ligament
    <bone>_refined.vtp   each bone with every ligament's contact vertices inserted (the
                         conforming bone an FE model shares nodes with; contact "insert")
    prepared/<bone>.vtp  with the option prepare (raw bones): each bone as PrepareBone made it
                         (mm, about 3,000 vertices, its field data), the bone the run used
    landmarks.csv (label,x,y,z,bone,sd_mm)  landmarks.mrk.json (3D Slicer)
    metrics.csv  metrics.md  run.json (inputs, options, timings, status per ligament)
The folder is written as a hidden sibling ``.<name>.partial-<pid>`` and renamed into place
when complete, so an interrupted or failed run never leaves a half-written subject folder.

Errors: InputError (bad input or arguments: exit 2 of the tools) or LigamentError (a step
failed: exit 1), each with a message saying what is wrong, with which file, what to do.

This module gathers the pipeline's public names; the code lives along its seams:
ligament_modeling.atlas (training folder, build_atlas, Atlas), .patient (model_patient and its
checks), .scheduling (the patients folder, a cohort over processes and MPI ranks), .outputs (the
partial-then-renamed output folders), .pipeline_base (what they share).
"""

from .atlas import (ATLAS_FORMAT_VERSION, DEFAULT_MODEL_OPTIONS, LANDMARK_SUFFIXES, Atlas,
                    atlas_of, build_atlas, load_atlas, scan_training)
from .ligaments import InputError, Interrupted
from .outputs import _commit_output, _prepare_output, _remove_stale_partials  # noqa: F401
from .patient import (DEFAULT_FIT_OPTIONS, SIDE_CHECK_FIT, SIDE_RATIO, SWAP_RATIO,  # noqa: F401
                      _BUILT, bone_side_field, model_patient)
from .pipeline_base import SIDES, check_units, normalise_side  # noqa: F401
from .scheduling import child_environment, model_cohort, scan_patients

__all__ = ["ATLAS_FORMAT_VERSION", "DEFAULT_MODEL_OPTIONS", "DEFAULT_FIT_OPTIONS", "Atlas",
           "build_atlas", "load_atlas", "model_patient", "model_cohort", "scan_training",
           "scan_patients", "normalise_side", "child_environment", "Interrupted", "InputError"]
