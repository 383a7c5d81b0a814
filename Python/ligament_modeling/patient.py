"""One patient: the atlas landmarks onto the patient's two bones, then every ligament of the
definition (ligament_model_patient.py; see ligament_modeling.pipeline and docs/Pipeline.md)."""

import json
import os
import shutil
import signal
import time

from . import (LigamentError, fetch, install_signal_handlers, plugin_path,
               restore_signal_handlers)
from . import landmarks as lmio
from .atlas import atlas_of
from .files import write_text
from .ligaments import (FE_MODELS, InputError, LigamentBuilder, MESH_EXTENSIONS,
                        fe_model_value, read_polydata, select_ligaments, write_metrics)
from .outputs import _commit_output, _prepare_output
from .pipeline_base import (SIDES, _default_progress, _definition, _delete_new_sources, _now,
                            _proxy_props, _require_plugin, _sources, check_units,
                            normalise_side)


# TransferLandmarks options: fewer iterations than the filter's defaults (20 30 40 50). The
# filter's own default pose estimation is the one measured best here: alternating shape fits and
# rigid re-alignment (PoseEstimation 1), not jointly with the shape: on a real pair the atlas has not seen, the
# joint fit can slide the model along a featureless shaft (leaving lv out of the atlas: its ulnar
# landmarks 15-24 mm too proximal, mean 8.27 mm; Alternating 1.47 mm; arm_r, r, openforge 0.86,
# 0.80, 1.15 mm against 0.86, 0.71, 1.20 jointly: test_atlas_leave_source_out); pose Off breaks
# r (4.30 mm). It takes about twice as long.
DEFAULT_FIT_OPTIONS = {"IterationCounts": [10, 15, 20, 30]}


# The side check: the declared side is refused when the models fit the two bones this much
# better mirrored the other way (ratio of the sums of the model-fit RMS distances) ...
SIDE_RATIO = 0.85


# ... and the bones-swapped check: when the two models fit the two bones crosswise this much
# better than as given.
SWAP_RATIO = 0.7


def bone_side_field(path):
    """The field data Side ("left"/"right") of a bone mesh file that carries one (a PrepareBone
    output saved as .vtp or legacy .vtk), else None ("unknown", no field, other formats).
    Read with VTK's readers directly (no pipeline proxies)."""
    low = path.lower()
    if low.endswith(".vtp"):
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader as Reader
    elif low.endswith(".vtk"):
        from vtkmodules.vtkIOLegacy import vtkPolyDataReader as Reader
    else:
        return None
    reader = Reader()
    reader.SetFileName(path)
    reader.Update()
    out = reader.GetOutput()
    a = out.GetFieldData().GetAbstractArray("Side") if out is not None else None
    value = a.GetValue(0) if a is not None and a.IsA("vtkStringArray") and a.GetNumberOfValues() else None
    return value if value in SIDES else None


def _side_of_bones(names, given, side, log):
    """The patient's side from the argument and the bones' field data Side (PrepareBone's):
    (side, source). Refused: bones whose Side fields disagree, a declared side that
    contradicts them, no side at all."""
    fields = {n: bone_side_field(given[n]) for n in names}
    known = {n: v for n, v in fields.items() if v}
    described = ", ".join("the %s %s has Side %s" % (n, given[n], v) for n, v in known.items())
    if len(set(known.values())) > 1:
        raise InputError("the bones' field data Side disagree: %s; "
                         "a patient's bones are of one side, check the files" % described)
    from_bones = next(iter(known.values()), None)
    if side is None:
        if from_bones is None:
            raise InputError("the patient's side is not known: give --side left|right (the bone "
                             "files carry no field data Side; PrepareBone writes one when Side "
                             "is given or told by a Reference)")
        log("side: %s, from the bones' field data Side" % from_bones)
        return from_bones, "bones' field data Side"
    if from_bones is not None and from_bones != side:
        raise InputError("--side %s contradicts the bones' field data Side (as PrepareBone "
                         "writes it): %s; use --side %s, or check the files"
                         % (side, described, from_bones))
    return side, "given" + (" (agrees with the bones' field data Side)" if from_bones else "")


def _rigid(simple, moving, fixed, mirror, scaling=False):
    """(RMS distance mm, scale) of RigidAlign of moving onto fixed with Mirror 0/1/2 (its
    convergence warnings are collected, not printed)."""
    from .ligaments import fetch_with_warnings, field
    ra = simple.RigidAlign(Moving=moving, Fixed=fixed, Mirror=int(mirror),
                           AllowScaling=int(bool(scaling)))
    out, _ = fetch_with_warnings(ra, "RigidAlign")
    rms, scale = field(out, "RMSDistance"), field(out, "Scale")
    simple.Delete(ra)
    return rms, scale


def _length(simple, source):
    """Extent of a bone (proxy) along its principal axis (mm): Check Bone's MainAxisLength."""
    from .bones import main_axis_length
    return main_axis_length(simple, source)


_BUILT = [0]


def _test_hook_interrupt():
    """For the tests: LIGAMENT_TEST_INTERRUPT_AFTER=N sends SIGTERM to this process after N
    ligaments built by it (over all its patients), simulating a run stopped half-way."""
    _BUILT[0] += 1
    n = os.environ.get("LIGAMENT_TEST_INTERRUPT_AFTER")
    if n and _BUILT[0] >= int(n):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(1.0)  # the handler raises Interrupted


SIDE_CHECK_FIT = {"IterationCounts": [10, 20], "RegularisationWeights": [0.1, 0.01]}


def _side_fit(simple, name, side, reader, bone, mirror, fit, fit_props, log):
    """A quick TransferLandmarks fit (SIDE_CHECK_FIT) with the opposite mirroring; its RMS goes
    into fit["side_check_rms_mm"] beside the full fit's."""
    from .ligaments import fetch_with_warnings, field
    props = dict(fit_props)
    props.update(SIDE_CHECK_FIT)
    tl = simple.TransferLandmarks(Model=reader, Bone=bone, Mirror=int(not mirror), **props)
    res, _ = fetch_with_warnings(tl, "TransferLandmarks %s (side check)" % name)
    opposite = field(res, "RMSDistance")
    simple.Delete(tl)
    other = [s for s in SIDES if s != side][0]
    fit["side_check_rms_mm"] = {side: fit["rms_mm"], other: opposite}
    log("side check %s: model fit RMS as a %s bone %.2f mm, as a %s bone %.2f mm"
        % (name, side, fit["rms_mm"], other, opposite))


def _check_side(names, given, side, mirror, fits):
    """Refuse bones of the other side: the two bones (one arm) fitted with the opposite
    mirroring (quick fits, _side_fit) fit better in sum than SIDE_RATIO x the full fits as
    declared. A shape model of one side fits a mirrored bone worse; the quick fits are less
    converged, so the test leans towards the declared side."""
    other = [s for s in SIDES if s != side][0]
    declared = sum(fits[n]["side_check_rms_mm"][side] for n in names)
    opposite = sum(fits[n]["side_check_rms_mm"][other] for n in names)
    if opposite < SIDE_RATIO * declared:
        raise InputError("the bones look like %s bones, not %s: the atlas models fit %s with "
                         "RMS %s mm as %s bones and %s mm as %s bones; use --side %s, or "
                         "--mirror %s to force the declared side"
                         % (other, side, " and ".join(given[n] for n in names),
                            " + ".join("%.2f" % fits[n]["side_check_rms_mm"][other]
                                       for n in names), other,
                            " + ".join("%.2f" % fits[n]["side_check_rms_mm"][side]
                                       for n in names), side, other,
                            "on" if mirror[names[0]] else "off"))


def _check_swapped(simple, names, given, data, bones, readers, log):
    """Refuse two bones given the wrong way round. First cue: the length ratio of the two
    bones against that of the two atlas means (when those differ by more than 3 %, e.g. ulna /
    radius 1.08): swapped when the patient's ratio is nearer the inverse. Otherwise: the rigid
    fit of each model mean onto each bone, swapped when crosswise fits better than SWAP_RATIO x
    as given."""
    import math
    a, b = names
    model_ratio = math.log(_length(simple, readers[a]) / _length(simple, readers[b]))
    ratio = math.log(_length(simple, bones[a]) / _length(simple, bones[b]))
    if abs(model_ratio) > math.log(1.03):
        log("bone check: length %s / %s %.3f (atlas means %.3f)"
            % (a, b, math.exp(ratio), math.exp(model_ratio)))
        if abs(ratio + model_ratio) < abs(ratio - model_ratio):
            raise InputError("the bones look swapped: %s given as the %s and %s given as the %s "
                             "have the length ratio %s / %s = %.3f, but the atlas's is %.3f (the "
                             "%s is the %s one); exchange the two files"
                             % (given[a], a, given[b], b, a, b, math.exp(ratio),
                                math.exp(model_ratio), a if model_ratio > 0 else b,
                                "longer" if model_ratio > 0 else "shorter"))
        return
    rms = {(m, x): _rigid(simple, readers[m], bones[x], 2)[0] for m in names for x in names}
    straight = rms[(a, a)] + rms[(b, b)]
    crossed = rms[(a, b)] + rms[(b, a)]
    log("bone check: rigid RMS as given %.2f mm, swapped %.2f mm" % (straight, crossed))
    if crossed < SWAP_RATIO * straight:
        raise InputError("the bones look swapped: %s given as the %s fits the %s model better "
                         "(rigid RMS %.2f vs %.2f mm) and %s given as the %s fits the %s model "
                         "better (%.2f vs %.2f mm); exchange the two files"
                         % (given[a], a, b, rms[(b, a)], rms[(a, a)], given[b], b, a,
                            rms[(a, b)], rms[(b, b)]))


def _landmarks_onto_crest(simple, names, bones, sources, transferred, log):
    """Move the transferred landmarks of each bone onto its crest facing the other bone at
    their transferred heights (placement.onto_crest, fed by the TransferLandmarks proxy
    itself); `sources` {bone: landmark proxy} becomes the crest proxies and `transferred` the
    crest points, in place. Returns {label: distance moved, mm}. A bone whose crest cannot be
    found keeps its landmarks where the transfer put them (logged)."""
    from .placement import onto_crest
    moved = {}
    for n in names:
        other = names[1] if n == names[0] else names[0]
        if not any(v[0] == n for v in transferred.values()):
            continue
        try:
            placed, crest = onto_crest(bones[n], bones[other], sources[n], proxy=True)
        except LigamentError as e:
            log("%s: landmarks left where transferred: no crest (%s)" % (n, e))
            continue
        sources[n] = crest
        for l, (q, _, d) in placed.items():
            transferred[l] = (n, q, transferred[l][2])
            moved[l] = d
        log("%s: %d landmarks onto the crest at their transferred heights (moved %.2f mm on "
            "average, at most %.2f mm)" % (n, len(placed), sum(placed[l][2] for l in placed)
                                          / len(placed), max(placed[l][2] for l in placed)))
    return moved


def model_patient(atlas, bone_paths, side, output_dir, definition=None, ligaments=None,
                  tetrahedralize=True, fe_formats=("feb", "inp"), progress=None, fe_model=None,
                  **options):
    """Transfer the atlas landmarks to a patient's bones and build every ligament.

    bone_paths: {bone name: mesh path} for the definition's two bones; side: the patient's
    side (left/right). options: mirror (None: from the atlas and checked; True/False: force
    TransferLandmarks Mirror and skip the side check), check_side (True: the side check, two
    quick extra fits; False skips it), check_bones (True: refuse swapped bones), subject (name for the tables), contact ("insert", "snap" or "project": LigamentSheet ContactVertices), max_radius_edge_ratio,
    refine_landmarks ("crest", the default: each transferred landmark moved onto its bone's
    crest facing the other bone at its transferred height, placement.onto_crest; "none": the
    paper's nearest bone vertex only), and
    TransferLandmarks properties (iteration_counts, observation_noise, number_of_threads,
    pose_estimation, ...). fe_model: "static" (default, ligaments.DEFAULT_FE_MODEL: complete
    static FE models) or "mesh" (the mesh only). Returns the run.json content (a dict, plus
    "output"). Raises InputError (bad input, nothing written) or LigamentError (a step failed; if some
    ligaments failed, the folder is still written, run.json says which, and the error has
    .result).

    Raw bones: option prepare, None (the bones are used as read: millimetres, model-ready) or
    a dict of PrepareBone properties (preparation.properties(); {} for the filter's defaults):
    each bone is run through PrepareBone first (BoneType from its name, Side the patient's),
    written as prepared/<bone>.vtp into the output folder and used."""
    log = progress or _default_progress("patient")
    t_start = time.time()
    timings = {}
    atlas = atlas_of(atlas)
    definition = _definition(definition or atlas.definition)
    ligs = select_ligaments(definition, ligaments)
    side = normalise_side(side) if side else None
    opts = dict(options)
    prepare = opts.pop("prepare", None)     # raw bones: PrepareBone options, or None
    mirror_override = opts.pop("mirror", None)
    check_bones = opts.pop("check_bones", True)
    check_side = opts.pop("check_side", True) and mirror_override is None
    subject = opts.pop("subject", None) or os.path.basename(os.path.abspath(output_dir))
    contact = opts.pop("contact", "insert")
    max_rer = opts.pop("max_radius_edge_ratio", None)
    refine = opts.pop("refine_landmarks", "crest")
    if refine not in ("crest", "none"):
        raise InputError("refine_landmarks: 'crest' or 'none', got %r" % (refine,))
    fe_model = FE_MODELS[fe_model_value(fe_model)]
    # inputs named as the definition's bones
    # bone names are compared in lower case (training file names are lower-cased too)
    roles = {r: n.lower() for r, n in definition.bones.items()}
    names = [roles["BoneA"], roles["BoneB"]]
    given = {k.lower(): v for k, v in (bone_paths or {}).items()}
    unknown = [k for k in given if k not in names]
    missing = [n for n in names if n not in given]
    if unknown or missing:
        raise InputError("bones: the definition %s needs %s (got %s)%s"
                         % (os.path.basename(definition.path), " and ".join(names),
                            ", ".join(sorted(given)) or "none",
                            ("; unknown: %s" % ", ".join(unknown)) if unknown else ""))
    for n in names:
        if not os.path.isfile(given[n]):
            raise InputError("%s mesh not found: %s" % (n, given[n]))
    side, side_source = _side_of_bones(names, given, side, log)
    models = {}
    for n in names:
        if n not in atlas.bones:
            raise InputError("atlas %s has no model of the %s (it has %s)"
                             % (atlas.path, n, ", ".join(atlas.bones)))
        models[n] = atlas.model_path(n, side)
    # definition landmark names against the atlas models
    for lig in ligs:
        for lmk in lig.landmarks:
            bone = roles[lmk.bone]
            if lmk.label not in atlas.labels(bone, side):
                raise InputError("landmark %s of ligament %s (definition %s) is not in the atlas "
                                 "%s model %s (its landmarks: %s): use the definition the atlas "
                                 "was built with (%s) or rebuild the atlas"
                                 % (lmk.label, lig.name, os.path.basename(definition.path),
                                    bone, os.path.basename(models[bone][0]),
                                    ", ".join(atlas.labels(bone, side)), atlas.definition))
    out, partial = _prepare_output(output_dir)
    old_handlers = install_signal_handlers()
    result = None
    failed = []
    before = None
    try:
        simple = _require_plugin()
        before = _sources()
        fit_props = _proxy_props("TransferLandmarks", opts, DEFAULT_FIT_OPTIONS)
        t0 = time.time()
        bones, data = {}, {}
        for n in names:
            if prepare is not None:   # raw bones: PrepareBone, written to prepared/<n>.vtp
                from .preparation import bone_type_of, prepare_bone
                os.makedirs(os.path.join(partial, "prepared"), exist_ok=True)
                bones[n], data[n], _ = prepare_bone(
                    simple, given[n], n, bone_type=bone_type_of(n), side=side, props=prepare,
                    output=os.path.join(partial, "prepared", "%s.vtp" % n), log=log,
                    option_prefix="prepare-")
            else:
                bones[n], data[n] = read_polydata(simple, given[n], "%s mesh" % n,
                                                  MESH_EXTENSIONS)
            check_units(data[n], given[n], "%s mesh" % n)
            if prepare is None:
                log("%s: %s (%d vertices)" % (n, given[n], data[n].GetNumberOfPoints()))
        if prepare is not None:
            timings["prepare"] = round(time.time() - t0, 3)
        readers = {}
        for n in names:
            readers[n] = simple.ShapeModelReader(FileName=models[n][0])
            fetch(readers[n], "reading the %s model %s" % (n, models[n][0]))
        timings["read"] = round(time.time() - t0, 3)

        t0 = time.time()
        if check_bones:
            _check_swapped(simple, names, given, data, bones, readers, log)
        mirror = {n: bool(mirror_override) if mirror_override is not None else models[n][1]
                  for n in names}
        timings["checks"] = round(time.time() - t0, 3)

        t0 = time.time()
        transferred = {}
        fits = {}
        sources = {}   # bone -> the proxy of its landmarks (TransferLandmarks, then the crest)
        for n in names:
            tl = simple.TransferLandmarks(Model=readers[n], Bone=bones[n],
                                          Mirror=int(mirror[n]), **fit_props)
            sources[n] = tl
            from .ligaments import fetch_with_warnings, field
            res, warnings = fetch_with_warnings(tl, "TransferLandmarks %s" % n)
            for w in warnings:
                log("%s: TransferLandmarks warning: %s" % (n, w))
            lab = res.GetPointData().GetAbstractArray("Label")
            sd = res.GetPointData().GetArray("StandardDeviation")
            for i in range(res.GetNumberOfPoints()):
                transferred[lab.GetValue(i)] = (n, res.GetPoint(i),
                                                float(sd.GetValue(i)) if sd else float("nan"))
            fits[n] = {"model": os.path.relpath(models[n][0], atlas.folder),
                       "mirror": mirror[n], "rms_mm": field(res, "RMSDistance"),
                       "landmarks": res.GetNumberOfPoints()}
            if check_side:
                _side_fit(simple, n, side, readers[n], bones[n], mirror[n], fits[n], fit_props,
                          log)
            log("%s: %d landmarks transferred (model %s%s), fit RMS %.2f mm"
                % (n, res.GetNumberOfPoints(), os.path.basename(models[n][0]),
                   ", mirrored" if mirror[n] else "", fits[n]["rms_mm"]))
        if check_side:
            _check_side(names, given, side, mirror, fits)
        timings["transfer"] = round(time.time() - t0, 3)

        moved = {}
        if refine == "crest":
            t0 = time.time()
            moved = _landmarks_onto_crest(simple, names, bones, sources, transferred, log)
            timings["crest"] = round(time.time() - t0, 3)
        labels = list(transferred)
        # the landmarks of both bones, straight from the filters' output ports
        lm_proxy = simple.AppendGeometry(Input=[sources[n] for n in names])
        lines = ["label,x,y,z,bone,sd_mm,moved_to_crest_mm"]
        for l in labels:
            n, p, s = transferred[l]
            lines.append("%s,%.6f,%.6f,%.6f,%s,%.4f,%s" % (l, p[0], p[1], p[2], n, s,
                                                           "%.4f" % moved[l] if l in moved else ""))
        write_text(os.path.join(partial, "landmarks.csv"), "\n".join(lines) + "\n")
        lmio.save_landmarks(os.path.join(partial, "landmarks.mrk.json"), lm_proxy)

        t0 = time.time()
        builder = LigamentBuilder(
            simple, {"BoneA": bones[roles["BoneA"]], "BoneB": bones[roles["BoneB"]]}, lm_proxy,
            definition, partial, contact=contact, tetrahedralize=tetrahedralize,
            fe_formats=fe_formats, max_radius_edge_ratio=max_rer, log=log, fe_model=fe_model,
            on_ligament=_test_hook_interrupt)
        rows, failed = builder.build_all(ligs)
        per_lig = {r["ligament"]: r.get("seconds", 0.0) for r in rows}
        timings["ligaments"] = per_lig
        refined = builder.write_refined_bones() if contact == "insert" else []
        for name in refined:
            log("%s: the bone with every ligament's contact vertices" % name)
        write_metrics(partial, rows, definition, "Ligament metrics: %s (%s)" % (subject, side), [
            "Definition `%s`; %s = `%s`, %s = `%s`; atlas `%s`; landmarks transferred by "
            "TransferLandmarks (landmarks.csv, with their posterior standard deviation)."
            % (os.path.basename(definition.path), roles["BoneA"],
               os.path.basename(given[roles["BoneA"]]), roles["BoneB"],
               os.path.basename(given[roles["BoneB"]]), atlas.folder)])
        status = "ok" if not failed else "failed"
        timings["total"] = round(time.time() - t_start, 3)
        result = {
            "status": status, "subject": subject, "side": side, "side_source": side_source,
            "time": _now(),
            "inputs": {"atlas": atlas.path, "bones": {n: os.path.abspath(given[n]) for n in names},
                       "definition": os.path.abspath(definition.path)},
            "prepared": ({n: "prepared/%s.vtp" % n for n in names}
                         if prepare is not None else None),
            "options": {"ligaments": [l.name for l in ligs], "tetrahedralize": bool(tetrahedralize),
                        "fe_formats": list(fe_formats or ()), "fe_model": fe_model,
                        "contact": contact, "refine_landmarks": refine,
                        "max_radius_edge_ratio": max_rer, "mirror": mirror_override,
                        "prepare": prepare,
                        "check_bones": bool(check_bones), "check_side": bool(check_side),
                        "transfer_landmarks": fit_props},
            "fits": fits, "timings_s": timings,
            "ligaments": {r["ligament"]: dict({"status": r["status"], "note": r.get("note", "")},
                                              **({"tet_quality": r["quality"]}
                                                 if r.get("quality") else {}))
                          for r in rows},
            "failed": failed, "plugin": plugin_path(),
        }
        write_text(os.path.join(partial, "run.json"), json.dumps(result, indent=2) + "\n")
        _commit_output(partial, out)
        result["output"] = out
    finally:
        restore_signal_handlers(old_handlers)
        if before is not None:
            _delete_new_sources(before)
        if os.path.exists(partial):
            shutil.rmtree(partial, ignore_errors=True)
    log("%s: %s in %.1f s -> %s" % (subject, "done" if not failed else
                                     "%d ligament(s) FAILED: %s" % (len(failed), ", ".join(failed)),
                                     time.time() - t_start, out))
    if failed:
        err = LigamentError("%s: %d of %d ligaments failed: %s (see %s)"
                            % (subject, len(failed), len(rows), ", ".join(failed),
                               os.path.join(out, "metrics.md")))
        err.result = result
        raise err
    return result
