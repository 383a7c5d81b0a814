"""The demo cohort: forearms made from the real radius/ulna pairs shipped in Data/bones by a
statistical family of smooth deformations, with true insertion sites drawn from published
variation and truth ligaments made by a construction of their own.

A cohort is n_training + n_heldout subjects. Subject i comes from the real source pair
SOURCES[i % 4] (ligament_modeling.realbones: OpenSim arm_r, r, lv and the articulated openforge
pair, each prepared by PrepareBone and expressed in its anatomical forearm frame: +x towards
the subject's right (from the ulna towards the radius on a right forearm), +y anterior, +z along
the length axis from distal to proximal, the origin at the radial styloid tip; so the subjects
share an anatomical frame, as training bones usually do), deformed by a draw of ligament_modeling.deformation
(length, bowing, torsion, cross-section scaling, bumps, relative pose of the radius; draws whose
shafts would intersect are drawn again) and, for every other subject of a source, mirrored
(x -> -x, triangles reversed: a forearm of the other side). Deterministic for the seed.

Insertion sites (the landmarks of Data/iom_definition.json):

* the **population sites**: on the crest that PlaceLandmarksByPercentage finds on the source
  pair (the interosseous borders facing each other), at the definition's percentages of bone
  length (Noda et al. 2009), carried through the subject's deformation;
* the subject's **true sites**: the same with the percentages drawn per subject, each
  N(definition, SITE_SD_PERCENT) (the spread of the published averages: Noda 2009 and Shen &
  Su 2019 differ by 1-2 % of length for the same sites; SITE_SD_PERCENT = 2 is a project
  assumption), the two ends of the central band kept in order; true widths of the mid-point
  ligaments (AB, DOAC, DOB, POC) drawn as the definition's width x exp(N(0, WIDTH_CV)) (Noda
  2009: CB width 9.7 +/- 3 mm, a coefficient of variation of 0.3, used for every band: a
  project assumption), and a thickness per subject N(1.3, 0.2) mm in [1.0, 1.6] (Noda 2009).
  A draw whose band would meet an insertion curve at less than MIN_OBLIQUITY_DEG = 3 degrees
  (an oblique cord drawn almost along a crest: where the crest turns past the fibres the sheet
  folds over) is drawn again (on the four sources the population bands meet their crests at
  5.8-65 degrees).

The training subjects' landmark files hold their true sites (a labeller marks the true
insertions on each training bone); so do the held-out subjects' (the truth of the landmark
errors). With site_sd=0 every subject's true sites are the population sites (for tests of the
registration alone).

Truth ligaments of the held-out subjects (truth_ligament) are made by a construction of their
own, not the project's LigamentSheet / ExtrudeLigament: each insertion is the crest curve of
the source between the true heights (CB: its two end sites; the others: the mid-site +/- the
true width / 2 along the length axis), smoothed as a labeller traces it (Gaussian, sigma
CREST_SMOOTH_MM = 1.5 mm along the height), resampled every 0.5 mm and carried through the
deformation; the fibres join the insertions end to end (proximal with proximal) as quadratic
curves that sag out of the ruled surface by a subject's sag (N(0, 0.04) x fibre length) along
the sheet's normal (of the plane fitted to the sheet within 3 mm along the insertions, made
perpendicular to each fibre: defined also for an oblique cord whose fibres run nearly along
its insertions); where the mid-surface would pass through a bone it is
laid onto its surface, moved along the sheet normal (a ligament drapes over a bone; point data
Wrapped marks those vertices; a point that would have to move more than 3 mm, where the sheet
meets the bone edge-on, stays); the
thickness, along the same normal, varies along each fibre (0.8 + 0.4 sin(pi u) times the
subject's thickness: thinner at the insertions); the solid is centred on this mid-surface and
closed by side walls.

Files (inline binary VTK XML, float32 points, millimetres):

    training/<subject>_<side>_<bone>.vtp              bone surface (field data: Subject, Side,
                                                      Source, Licence, Note)
    training/<subject>_<side>_<bone>_landmarks.csv    label,x,y,z: the subject's true sites
    heldout/...                                       the same for the held-out subjects
    truth/<subject>_truth_<LIG>_solid.vtp             truth ligament of a held-out subject
    cohort.json                                       manifest: seed, generator version, plan,
                                                      sources and licences, deformation
                                                      parameters, true sites, widths,
                                                      thickness, population sites per subject

Licences: every subject's files derive from its source's meshes and keep that licence (OpenSim
CC BY 3.0, openforge CC BY-SA 3.0; Data/bones/README.md); cohort.json and the files' field data
say which.

Regenerate the committed cohort (pvpython, the plugin built; about a minute):

    PYTHONPATH=Python pvpython Python/ligament_modeling/cohort.py --output Data/demo/cohort
"""

import copy
import json
import math
import os
import sys

import numpy as np

try:
    from . import deformation as dfm
    from . import realbones
except ImportError:  # run as a script
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from ligament_modeling import deformation as dfm
    from ligament_modeling import realbones

__all__ = ["GENERATOR_VERSION", "DEFAULT_SEED", "SOURCES", "SITE_SD_PERCENT", "WIDTH_CV",
           "MIN_OBLIQUITY_DEG", "obliquity_deg", "plan", "mirror_points", "mirror_triangles",
           "Source", "draw_truth",
           "truth_ligament", "write_cohort", "load_manifest", "subject_definition"]

GENERATOR_VERSION = 2
DEFAULT_SEED = 2009
DEFAULT_TRAINING = 16
DEFAULT_HELDOUT = 4
SOURCES = realbones.SOURCES
SITE_SD_PERCENT = 2.0
MIN_OBLIQUITY_DEG = 3.0  # smallest angle of a truth band's fibres to its insertions
CREST_SMOOTH_MM = 1.5  # truth insertions: the crest smoothed along the height (sigma, mm)
WIDTH_CV = 0.3
THICKNESS_MM = (1.3, 0.2, 1.0, 1.6)  # mean, sd, min, max (Noda et al. 2009)
SAG_SD = 0.04
SIDES = {"R": "right", "L": "left"}
LICENCES = {"opensim": "CC BY 3.0 (OpenSim geometry; Data/bones/opensim/README.md)",
            "openforge": "CC BY-SA 3.0 (openforge / HandOT; Data/bones/openforge/README.md)"}


def plan(n_training=DEFAULT_TRAINING, n_heldout=DEFAULT_HELDOUT, sources=SOURCES):
    """The subjects: list of dicts subject, index, source, mirrored, split. Subject i comes
    from sources[i % len(sources)]; every other subject of a source is mirrored (training:
    the second of each; held-out: the first)."""
    out = []
    n = len(sources)
    for i in range(n_training + n_heldout):
        training = i < n_training
        k = i if training else i - n_training
        mirrored = (k // n) % 2 == 1 if training else k % 2 == 0
        out.append({"subject": "subj%03d" % (i + 1), "index": i, "source": sources[i % n],
                    "mirrored": bool(mirrored),
                    "split": "training" if training else "heldout"})
    return out


def mirror_points(points, mirrored):
    """x -> -x for a mirrored subject."""
    p = np.array(points, float, copy=True)
    if mirrored:
        p[..., 0] = -p[..., 0]
    return p


def mirror_triangles(triangles, mirrored):
    """Reversed vertex order of each triangle of a mirrored mesh (a reflection turns outward
    normals inward otherwise)."""
    t = np.asarray(triangles, np.int64)
    return t[:, [0, 2, 1]].copy() if mirrored else t.copy()


def _source_side(name):
    return realbones.pair(name).side


def _licence(name):
    return LICENCES["openforge" if name.startswith("openforge") else "opensim"]


# --------------------------------------------------------------------------------------
# a source pair (needs pvpython and the plugin)

class Source:
    """A prepared real pair in its anatomical forearm frame (+x the subject's right: from the
    ulna to the radius on a right forearm; +y anterior; +z along the length axis, distal to
    proximal; the origin at the radius's distal tip): points and triangles of both bones,
    the pair frame (dfm.PairFrame), the crests facing each other (PlaceLandmarksByPercentage
    output 1, with their heights) and a PlaceLandmarksByPercentage runner for any percentages."""

    def __init__(self, simple, name, definition):
        from . import fetch
        from .ligaments import producer
        from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
        self.name = name
        self.simple = simple
        self.definition = definition
        prepared = realbones.prepared_pair(name, simple=simple)
        data = {b: fetch(prepared[b], "PrepareBone %s %s" % (name, b)) for b in ("radius", "ulna")}
        raw = {b: vtk_to_numpy(data[b].GetPoints().GetData()).astype(float) for b in data}
        axis = np.array(data["radius"].GetFieldData().GetArray("LengthAxis").GetTuple(0))
        # The forearm's own anatomical frame (the real pairs come in their models' frames):
        # z along the length axis (distal to proximal), x towards the subject's right (from
        # the ulna to the radius on a right forearm, from the radius to the ulna on a left
        # one), y = z x x anterior; the origin at the radius's distal tip. So a left source
        # mirrored (x -> -x) is a right forearm in the same frame, and the other way round.
        f = dfm.PairFrame(raw["radius"], raw["ulna"], axis)
        s = 1.0 if _source_side(name) == "right" else -1.0
        rot = np.vstack([s * f.across, s * f.normal, f.axis])
        tip = raw["radius"][np.argmin(raw["radius"] @ f.axis)]
        self.points, self.triangles, self.fields, self.proxies = {}, {}, {}, {}
        for bone in ("radius", "ulna"):
            d = data[bone]
            pts = (raw[bone] - tip) @ rot.T
            self.points[bone] = pts
            self.triangles[bone] = vtk_to_numpy(d.GetPolys().GetConnectivityArray()).reshape(-1, 3)
            fd = d.GetFieldData()
            distal = (np.array(fd.GetArray("DistalEnd").GetTuple(0)) - tip) @ rot.T
            self.fields[bone] = {"LengthAxis": np.array([0.0, 0.0, 1.0]), "DistalEnd": distal,
                                 "BoneLength": fd.GetArray("BoneLength").GetValue(0)}
            moved = d.NewInstance()
            moved.DeepCopy(d)
            moved.GetPoints().SetData(numpy_to_vtk(np.ascontiguousarray(pts), deep=True))
            mfd = moved.GetFieldData()
            for key, value in (("LengthAxis", rot @ np.array(fd.GetArray("LengthAxis").GetTuple(0))),
                               ("DistalEnd", distal)):
                a = mfd.GetArray(key)
                for k in range(3):
                    a.SetComponent(0, k, float(value[k]))
            self.proxies[bone] = producer(simple, moved)
        self.frame = dfm.PairFrame(self.points["radius"], self.points["ulna"],
                                   self.fields["radius"]["LengthAxis"])
        self.crest = {}
        specs = self._specs()
        population = self.place({b: [p for _, p in specs[b]] for b in specs},
                                {b: [l for l, _ in specs[b]] for b in specs}, keep_crest=True)
        self.population = population

    def _specs(self):
        roles = self.definition.bones  # {"BoneA": "radius", "BoneB": "ulna"}
        out = {"radius": [], "ulna": []}
        for label, role_bone, pct in self.definition.landmark_specs():
            out[role_bone.lower() if role_bone.lower() in out else roles[role_bone]].append(
                (label, float(pct)))
        return out

    def place(self, percentages, labels, keep_crest=False):
        """{label: point} of PlaceLandmarksByPercentage on the source pair."""
        from . import fetch
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from .placement import place_landmarks
        out = {}
        other = {"radius": "ulna", "ulna": "radius"}
        for bone in ("radius", "ulna"):
            proxy = place_landmarks(self.proxies[bone], self.proxies[other[bone]], labels[bone],
                                    percentages[bone])
            d = fetch(proxy, "landmarks on %s %s" % (self.name, bone))
            lab = d.GetPointData().GetAbstractArray("Label")
            for i in range(d.GetNumberOfPoints()):
                out[lab.GetValue(i)] = np.array(d.GetPoint(i))
            if keep_crest:
                c = fetch(self.simple.OutputPort(proxy, 1), "crest %s %s" % (self.name, bone))
                self.crest[bone] = (vtk_to_numpy(c.GetPoints().GetData()).astype(float),
                                    vtk_to_numpy(c.GetPointData().GetArray("Height")).astype(float))
            self.simple.Delete(proxy)
        return out

    def length(self, bone):
        return float(self.fields[bone]["BoneLength"])

    def crest_between(self, bone, h0, h1, spacing=0.5):
        """Points of the source's crest from height h0 to h1 (mm from the distal end), every
        `spacing` mm of arc or finer (linear interpolation of the crest polyline)."""
        pts, hs = self.crest[bone]
        # the crest as a labeller would trace an insertion: smooth at CREST_SMOOTH_MM (a
        # Gaussian along the height; the section-by-section crest has sub-millimetre steps)
        w = np.exp(-0.5 * ((hs[:, None] - hs[None, :]) / CREST_SMOOTH_MM) ** 2)
        pts = (w @ pts) / w.sum(axis=1, keepdims=True)
        t = np.linspace(0, 1, 2000)
        h = h0 + t * (h1 - h0)
        c = np.stack([np.interp(h, hs, pts[:, k]) for k in range(3)], axis=1)
        arc = float(np.linalg.norm(np.diff(c, axis=0), axis=1).sum())
        n = max(2, int(math.ceil(arc / spacing)) + 1)
        h = np.linspace(h0, h1, n)
        return np.stack([np.interp(h, hs, pts[:, k]) for k in range(3)], axis=1)


# --------------------------------------------------------------------------------------
# the subject's truth

def draw_truth(rng, definition, site_sd=SITE_SD_PERCENT, width_cv=WIDTH_CV):
    """A subject's true percentages {label: percent}, widths {ligament: (wA, wB)}, thickness
    (mm) and sag, drawn from the published variation (see the module docstring)."""
    pct = {}
    for lig in definition.ligaments:
        vals = {l.label: float(l.percent) + (rng.normal(0.0, site_sd) if site_sd > 0 else 0.0)
                for l in lig.landmarks}
        if lig.mode == "four_landmarks":
            # keep the ends in order on each bone (proximal above distal)
            role = {l.role: l.label for l in lig.landmarks}
            for p, d in (("BoneA1", "BoneA2"), ("BoneB1", "BoneB2")):
                hi, lo = vals[role[p]], vals[role[d]]
                if hi < lo + 2.0:
                    mid = 0.5 * (hi + lo)
                    vals[role[p]], vals[role[d]] = mid + 1.0, mid - 1.0
        pct.update(vals)
    widths = {}
    for lig in definition.ligaments:
        f = math.exp(rng.normal(0.0, width_cv)) if width_cv > 0 else 1.0
        f = min(2.0, max(0.5, f))
        widths[lig.name] = (float(lig.width_a * f), float(lig.width_b * f))
    m, s, lo, hi = THICKNESS_MM
    thickness = float(min(hi, max(lo, rng.normal(m, s))))
    sag = float(np.clip(rng.normal(0.0, SAG_SD), -2 * SAG_SD, 2 * SAG_SD))
    return {"percent": pct, "widths": widths, "thickness_mm": thickness, "sag": sag}


def subject_definition(definition, widths):
    """A copy of `definition` with the subject's true widths {ligament: (wA, wB)}."""
    import dataclasses
    d = copy.deepcopy(definition)
    d.ligaments = [dataclasses.replace(l, width_a=widths[l.name][0], width_b=widths[l.name][1])
                   if l.name in widths else l for l in d.ligaments]
    return d


def _insertion_heights(lig, role_prefix, percent, widths, lengths):
    """(proximal height, distal height) in mm of a ligament's true insertion on one bone."""
    marks = {l.role: l.label for l in lig.landmarks}
    L = lengths
    if lig.mode == "four_landmarks":
        return (percent[marks[role_prefix + "1"]] / 100.0 * L,
                percent[marks[role_prefix + "2"]] / 100.0 * L)
    h = percent[marks[role_prefix + "Mid"]] / 100.0 * L
    w = widths[lig.name][0 if role_prefix == "BoneA" else 1]
    return h + 0.5 * w, h - 0.5 * w


def _insertion_curves(source, lig, truth, spacing=0.5):
    """The two insertion curves of a truth ligament in the source frame (undeformed), each
    resampled to the same number of points by arc length (fibre i from ca[i] to cb[i])."""
    curves = []
    for role, bone in (("BoneA", "radius"), ("BoneB", "ulna")):
        h0, h1 = _insertion_heights(lig, role, truth["percent"], truth["widths"],
                                    source.length(bone))
        curves.append(source.crest_between(bone, h0, h1, spacing))
    n = max(2, max(len(c) for c in curves))
    return [_resample(c, n) for c in curves]


def _resample(c, n):
    s = np.r_[0, np.cumsum(np.linalg.norm(np.diff(c, axis=0), axis=1))]
    t = np.linspace(0, s[-1], n)
    return np.stack([np.interp(t, s, c[:, k]) for k in range(3)], axis=1)


def obliquity_deg(source, definition, truth):
    """{ligament: the smallest angle (degrees) between a fibre and the insertion curves it
    joins} of a truth draw on a source (undeformed). A band whose fibres run along its
    insertions (an oblique cord drawn almost parallel to the crests) is no sheet."""
    out = {}
    for lig in definition.ligaments:
        ca, cb = _insertion_curves(source, lig, truth)
        f = cb - ca
        f /= np.maximum(np.linalg.norm(f, axis=1, keepdims=True), 1e-12)
        worst = 90.0
        for c in (ca, cb):
            t = np.gradient(c, axis=0)
            t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
            worst = min(worst, float(np.degrees(np.arcsin(np.clip(
                np.linalg.norm(np.cross(t, f), axis=1), 0, 1))).min()))
        out[lig.name] = worst
    return out


def _sheet_normals(ca, cb, spacing, window_mm=3.0):
    """Unit normal per fibre of the ruled sheet between the insertion curves ca, cb (n x 3
    each, fibre i from ca[i] to cb[i]): the normal of the plane fitted (SVD) to the sheet
    within +/- window_mm along the insertions, made perpendicular to the fibre, oriented
    continuously. Well defined also where the fibres run nearly along the insertions (an
    oblique cord), where a tangent x fibre normal is not."""
    n = len(ca)
    k = max(2, int(math.ceil(window_mm / spacing)))
    u = np.linspace(0.0, 1.0, 5)[None, :, None]
    sheet = ca[:, None, :] + u * (cb - ca)[:, None, :]      # n x 5 x 3
    fibre = cb - ca
    fhat = fibre / np.maximum(np.linalg.norm(fibre, axis=1, keepdims=True), 1e-12)
    out = np.empty((n, 3))
    for i in range(n):
        w = k
        while True:  # widen the patch until it spans a plane (not nearly a line)
            patch = sheet[max(0, i - w):i + w + 1].reshape(-1, 3)
            _, sv, vt = np.linalg.svd(patch - patch.mean(axis=0), full_matrices=False)
            if sv[1] >= 0.25 * sv[0] or w >= n:
                break
            w *= 2
        normal = vt[2]
        normal = normal - (normal @ fhat[i]) * fhat[i]
        normal /= np.linalg.norm(normal)
        if i and normal @ out[i - 1] < 0:
            normal = -normal
        out[i] = normal
    return out


class _BoneDistance:
    """Signed distance to a closed bone surface (VTK's vtkImplicitPolyDataDistance, negative
    inside), the closest surface points, and where a ray from a point leaves the bone
    (vtkOBBTree)."""

    def __init__(self, points, triangles):
        from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance
        from vtkmodules.vtkFiltersGeneral import vtkOBBTree
        pd = _polydata(points, triangles, {})
        self.f = vtkImplicitPolyDataDistance()
        self.f.SetInput(pd)
        self.tree = vtkOBBTree()
        self.tree.SetDataSet(pd)
        self.tree.BuildLocator()

    def closest(self, pts):
        d = np.empty(len(pts))
        c = np.empty((len(pts), 3))
        q = [0.0, 0.0, 0.0]
        for i, x in enumerate(pts):
            d[i] = self.f.EvaluateFunctionAndGetClosestPoint([float(v) for v in x], q)
            c[i] = q
        return d, c

    def exit_along(self, p, direction, reach):
        """Distance from p (inside) along the unit direction to the bone surface, or None
        within `reach`."""
        from vtkmodules.vtkCommonCore import vtkPoints
        hits = vtkPoints()
        self.tree.IntersectWithLine([float(v) for v in p],
                                    [float(v) for v in p + reach * direction], hits, None)
        if hits.GetNumberOfPoints() == 0:
            return None
        return float(np.linalg.norm(np.array(hits.GetPoint(0)) - p))


WRAP_REACH_MM = 3.0


def _wrap(mid, normals, bones):
    """Lay the mid-surface (na x nc x 3, changed in place) onto the bones where it would pass
    through them (a ligament drapes over a bone, it does not cross it): an interior point
    inside a bone moves along its fibre's sheet normal (normals, na x 3), the shorter way
    out, onto the bone's surface; so the points keep their places within the sheet and the
    sheet cannot fold. Where neither way leaves the bone within WRAP_REACH_MM (the sheet
    meets the bone edge-on) the point stays. The insertion columns (the smoothed crests)
    stay. Returns the mask of moved points."""
    na, nc = mid.shape[:2]
    wrapped = np.zeros((na, nc), bool)
    for dist in bones.values():
        inner = mid[:, 1:-1].reshape(-1, 3)
        d, c = dist.closest(inner)
        for k in np.nonzero(d < 0)[0]:
            i, j = divmod(int(k), nc - 2)
            p, n = inner[k], normals[i]
            ways = [(t, sgn) for sgn in (1.0, -1.0)
                    for t in (dist.exit_along(p, sgn * n, WRAP_REACH_MM),) if t is not None]
            if ways:
                t, sgn = min(ways)
                mid[i, j + 1] = p + sgn * t * n
                wrapped[i, j + 1] = True
    return wrapped


def _tipped_cells(mid, n, half):
    """Grid cells ((na-1) x (nc-1)) of which a face triangle of the solid mid -/+ half n
    points the other way from most of its face's triangles (ignoring slivers, smallest angle
    below about 6 degrees): the face tips over there."""
    out = np.zeros((mid.shape[0] - 1, mid.shape[1] - 1), bool)
    for sign in (-1.0, 1.0):
        f = mid + sign * half * n
        a, b, c, d = f[:-1, :-1], f[1:, :-1], f[1:, 1:], f[:-1, 1:]
        for p, q, r in ((a, c, b), (a, d, c)):
            tn = np.cross(q - p, r - p)
            e = [np.linalg.norm(x, axis=-1) for x in (q - p, r - q, p - r)]
            area = np.linalg.norm(tn, axis=-1)
            sliver = area / np.max(e, axis=0) ** 2 < 0.05
            dot = (tn * n[:-1, :-1]).sum(axis=-1)
            major = 1.0 if (dot[~sliver] > 0).sum() >= (dot[~sliver] <= 0).sum() else -1.0
            out |= (dot * major <= 0) & ~sliver
    return out


def _cells_touching(mask):
    """Grid cells with at least one corner in the point mask."""
    return mask[:-1, :-1] | mask[1:, :-1] | mask[1:, 1:] | mask[:-1, 1:]


def truth_ligament(source, deform, mirrored, lig, truth, spacing=0.5, bones=None):
    """The truth solid of ligament `lig` on a subject: (points V x 3, triangles F x 3, info,
    wrapped: per vertex 1 where the mid-surface was laid onto a bone), in the subject's frame
    (deformed, mirrored). `bones` {"radius": (points, triangles), "ulna": ...} of the subject:
    the sheet wraps over them (none: no wrapping). See the
    module docstring."""
    curves, lens = [], []
    for role, bone in (("BoneA", "radius"), ("BoneB", "ulna")):
        h0, h1 = _insertion_heights(lig, role, truth["percent"], truth["widths"],
                                    source.length(bone))
        c = source.crest_between(bone, h0, h1, spacing)
        c = mirror_points(dfm.apply(deform, source.frame, c, bone), mirrored)
        curves.append(c)
        lens.append(float(np.linalg.norm(np.diff(c, axis=0), axis=1).sum()))
    n_along = max(2, int(math.ceil(max(lens) / spacing)) + 1)
    ca, cb = _resample(curves[0], n_along), _resample(curves[1], n_along)
    dist = None if bones is None else {b: _BoneDistance(*bones[b]) for b in ("radius", "ulna")}
    fibre = cb - ca
    flen = np.linalg.norm(fibre, axis=1)
    n_across = max(2, int(math.ceil(flen.max() / spacing)) + 1)
    nrm = _sheet_normals(ca, cb, spacing)
    ctrl = 0.5 * (ca + cb) + (truth["sag"] * flen)[:, None] * nrm
    u = np.linspace(0.0, 1.0, n_across)
    mid = ((1 - u) ** 2)[None, :, None] * ca[:, None, :] + \
        (2 * u * (1 - u))[None, :, None] * ctrl[:, None, :] + (u ** 2)[None, :, None] * cb[:, None, :]
    wrapped = np.zeros(mid.shape[:2], bool)
    n = np.repeat(nrm[:, None, :], n_across, axis=1)  # thickness across the fibres' normal
    thick = truth["thickness_mm"] * (0.8 + 0.4 * np.sin(np.pi * u))  # along each fibre
    half = 0.5 * thick[None, :, None]
    if dist is not None:
        free_mid = mid.copy()
        wrapped = _wrap(mid, nrm, dist)
        # where laying points onto the bone would tip a face triangle over (neighbouring
        # fibres with other normals moved by different amounts), those points stay free
        for _ in range(50):
            tipped = _tipped_cells(mid, n, half) & _cells_touching(wrapped)
            if not tipped.any():
                break
            back = np.zeros_like(wrapped)
            for i, j in zip(*np.nonzero(tipped)):
                back[i:i + 2, j:j + 2] = True
            back &= wrapped
            mid[back] = free_mid[back]
            wrapped &= ~back
    bottom, top = mid - half * n, mid + half * n
    na, nc = n_along, n_across
    points = np.vstack([bottom.reshape(-1, 3), top.reshape(-1, 3)])
    off = na * nc

    def vid(i, j, layer):
        return layer * off + i * nc + j

    tris = []
    for i in range(na - 1):
        for j in range(nc - 1):
            a, b, c, d = vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0)
            tris += [(a, c, b), (a, d, c)]
            a, b, c, d = (x + off for x in (a, b, c, d))
            tris += [(a, b, c), (a, c, d)]
    loop = ([(i, 0) for i in range(na - 1)] + [(na - 1, j) for j in range(nc - 1)]
            + [(i, nc - 1) for i in range(na - 1, 0, -1)] + [(0, j) for j in range(nc - 1, 0, -1)])
    for k in range(len(loop)):
        p, q = loop[k], loop[(k + 1) % len(loop)]
        a, b = vid(*p, 0), vid(*q, 0)
        c, d = vid(*q, 1), vid(*p, 1)
        tris += [(a, b, c), (a, c, d)]
    triangles = np.array(tris, np.int64)
    vol = _signed_volume(points, triangles)
    if vol < 0:
        triangles = triangles[:, [0, 2, 1]]
        vol = -vol
    info = {"ligament": lig.name, "spacing_mm": spacing, "samples_along": na,
            "samples_across": nc, "thickness_mm": truth["thickness_mm"], "sag": truth["sag"],
            "insertion_length_radius_mm": lens[0], "insertion_length_ulna_mm": lens[1],
            "fibre_length_mm": [float(flen.min()), float(flen.max())], "volume_mm3": float(vol),
            "wrapped_points": int(wrapped.sum())}
    return points, triangles, info, np.tile(wrapped.ravel(), 2).astype(np.uint8)


def _signed_volume(points, triangles):
    p = np.asarray(points, float)
    t = np.asarray(triangles, np.int64)
    return float(np.einsum("ij,ij->i", p[t[:, 0]], np.cross(p[t[:, 1]], p[t[:, 2]])).sum() / 6.0)


# --------------------------------------------------------------------------------------
# writing (needs VTK)

def _polydata(points, triangles, fields):
    """A triangle vtkPolyData with float32 points (the committed cohort stays small) and
    field data."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints, vtkStringArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float32), deep=True))
    pd.SetPoints(pts)
    tri = np.asarray(triangles, np.int64)
    conn = np.hstack([np.full((len(tri), 1), 3, np.int64), tri]).ravel()
    cells = vtkCellArray()
    cells.SetCells(len(tri), numpy_to_vtkIdTypeArray(conn, deep=True))
    pd.SetPolys(cells)
    for key, value in fields.items():
        if isinstance(value, str):
            a = vtkStringArray()
            a.InsertNextValue(value)
        else:
            a = vtkDoubleArray()
            a.InsertNextValue(float(value))
        a.SetName(key)
        pd.GetFieldData().AddArray(a)
    return pd


def _write_polydata(polydata, path):
    """Inline binary VTK XML (appended mode does not read back here), 32-bit ids, zlib 9.
    Atomic (temporary name, rename)."""
    from vtkmodules.vtkIOCore import vtkZLibDataCompressor
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    from .files import save_atomic
    from . import LigamentError

    def save(tmp):
        w = vtkXMLPolyDataWriter()
        w.SetFileName(tmp)
        w.SetInputData(polydata)
        w.SetDataModeToBinary()
        w.SetIdTypeToInt32()
        comp = vtkZLibDataCompressor()
        comp.SetCompressionLevel(9)
        w.SetCompressor(comp)
        if not w.Write():
            raise LigamentError("could not write %s" % path)
    save_atomic(path, save)


def _write_landmarks_csv(points, path):
    from .files import write_text
    write_text(path, "label,x,y,z\n" + "".join("%s,%.6f,%.6f,%.6f\n" % (l, *p)
                                               for l, p in points.items()))


def _intersect(pr, tr, pu, tu, frame):
    """True when a vertex of either bone between 12 and 88 % of the radius length (the shafts,
    where the IOM runs; the real pairs' joints overlap a little) lies inside the other bone
    (VTK's signed distance)."""
    from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance
    for a, (b, tb) in ((pr, (pu, tu)), (pu, (pr, tr))):
        f = vtkImplicitPolyDataDistance()
        f.SetInput(_polydata(b, tb, {}))
        t = frame.t(a)
        shaft = a[(t > 0.12) & (t < 0.88)]
        if len(shaft) and min(f.EvaluateFunction(*p) for p in shaft[::2]) < 0.0:
            return True
    return False


def write_cohort(output, definition=None, seed=DEFAULT_SEED, n_training=DEFAULT_TRAINING,
                 n_heldout=DEFAULT_HELDOUT, sources=SOURCES, site_sd=SITE_SD_PERCENT,
                 width_cv=WIDTH_CV, truth_spacing=0.5, progress=print):
    """Write the cohort into `output` (training/, heldout/, truth/, cohort.json). Returns the
    manifest dict. Deterministic for the arguments (floating point aside: regenerated values
    agree to about 1e-9 mm, not bit for bit across machines)."""
    from . import load_plugin
    from .definition import load_definition
    from .files import write_text
    load_plugin()
    from paraview import simple
    definition = definition if definition is not None and not isinstance(definition, str) \
        else load_definition(definition)
    folders = {k: os.path.join(output, k) for k in ("training", "heldout", "truth")}
    for f in folders.values():
        os.makedirs(f, exist_ok=True)
    rng = np.random.default_rng(seed)
    made = {}
    subjects = []
    for entry in plan(n_training, n_heldout, sources):
        name, src = entry["subject"], entry["source"]
        if src not in made:
            made[src] = Source(simple, src, definition)
            progress("[cohort] source %s prepared: radius %.1f mm, ulna %.1f mm"
                     % (src, made[src].length("radius"), made[src].length("ulna")))
        source = made[src]
        # draws whose band would run within MIN_OBLIQUITY_DEG of an insertion curve are drawn
        # again (the sheet would fold where the crest turns past its fibres)
        for attempt in range(50):
            truth = draw_truth(rng, definition, site_sd, width_cv)
            obliquity = obliquity_deg(source, definition, truth)
            if min(obliquity.values()) >= MIN_OBLIQUITY_DEG:
                break
        else:
            raise RuntimeError("%s: no truth draw on %s with every band at %g degrees or more to "
                               "its insertions in 50 draws" % (name, src, MIN_OBLIQUITY_DEG))
        for attempt in range(20):
            deform = dfm.sample(rng)
            pts = {b: dfm.apply(deform, source.frame, source.points[b], b) for b in source.points}
            if not _intersect(pts["radius"], source.triangles["radius"], pts["ulna"],
                              source.triangles["ulna"], source.frame):
                break
        else:
            raise RuntimeError("%s: no deformation of %s without touching bones in 20 draws"
                               % (name, src))
        mirrored = entry["mirrored"]
        side_name = {"left": "right", "right": "left"}[_source_side(src)] if mirrored \
            else _source_side(src)
        side = "R" if side_name == "right" else "L"
        specs = source._specs()
        true_sites = source.place({b: [truth["percent"][l] for l, _ in specs[b]] for b in specs},
                                  {b: [l for l, _ in specs[b]] for b in specs}) \
            if site_sd > 0 else dict(source.population)
        folder = folders[entry["split"]]
        files, sites, population = {}, {}, {}
        for bone in ("radius", "ulna"):
            labels = [l for l, _ in specs[bone]]
            p = mirror_points(pts[bone], mirrored)
            t = mirror_triangles(source.triangles[bone], mirrored)
            stem = "%s_%s_%s" % (name, side, bone)
            mesh_path = os.path.join(folder, stem + ".vtp")
            _write_polydata(_polydata(p, t, {
                "Subject": name, "Side": side_name, "Bone": bone, "Source": src,
                "Licence": _licence(src),
                "Note": "demo cohort: the real %s pair %s of Data/bones, deformed by "
                        "ligament_modeling.deformation%s" % (bone, src,
                                                             ", mirrored" if mirrored else "")}),
                mesh_path)
            moved = {l: mirror_points(dfm.apply(deform, source.frame, true_sites[l][None], bone)[0],
                                      mirrored) for l in labels}
            pop = {l: mirror_points(dfm.apply(deform, source.frame, source.population[l][None],
                                              bone)[0], mirrored) for l in labels}
            lm_path = os.path.join(folder, stem + "_landmarks.csv")
            _write_landmarks_csv(moved, lm_path)
            files[bone] = os.path.relpath(mesh_path, output)
            files[bone + "_landmarks"] = os.path.relpath(lm_path, output)
            sites.update({l: [round(float(v), 6) for v in moved[l]] for l in labels})
            population.update({l: [round(float(v), 6) for v in pop[l]] for l in labels})
        truth_files = {}
        if entry["split"] == "heldout":
            for lig in definition.ligaments:
                subject_bones = {b: (mirror_points(pts[b], mirrored),
                                     mirror_triangles(source.triangles[b], mirrored))
                                 for b in ("radius", "ulna")}
                p, t, info, wrapped = truth_ligament(source, deform, mirrored, lig, truth,
                                                     truth_spacing, subject_bones)
                path = os.path.join(folders["truth"], "%s_truth_%s_solid.vtp" % (name, lig.name))
                pd = _polydata(p, t, {
                    "Note": "truth ligament of the demo cohort (ligament_modeling.cohort."
                            "truth_ligament)", "LigamentName": lig.name, "Subject": name,
                    "Licence": _licence(src), "Thickness": truth["thickness_mm"]})
                from vtkmodules.util.numpy_support import numpy_to_vtk
                arr = numpy_to_vtk(wrapped, deep=True)
                arr.SetName("Wrapped")
                pd.GetPointData().AddArray(arr)
                _write_polydata(pd, path)
                info["file"] = os.path.relpath(path, output)
                info["vertices"] = int(len(p))
                truth_files[lig.name] = info
        lengths = {b: float(np.ptp(pts[b] @ source.frame.axis)) for b in pts}
        subjects.append(dict(
            entry, side=side, side_name=side_name, licence=_licence(src), files=files,
            truth=truth_files, deformation=deform.as_dict(),
            true_percent={k: round(v, 6) for k, v in truth["percent"].items()},
            true_widths_mm={k: [round(v[0], 6), round(v[1], 6)] for k, v in truth["widths"].items()},
            thickness_mm=round(truth["thickness_mm"], 6), sag=round(truth["sag"], 6),
            obliquity_deg={k: round(v, 4) for k, v in obliquity.items()},
            true_sites=sites, population_sites=population,
            radius_length_mm=round(lengths["radius"], 4), ulna_length_mm=round(lengths["ulna"], 4)))
        progress("[cohort] %s (%s from %s%s, %s): radius %.1f mm, ulna %.1f mm%s"
                 % (name, side_name, src, ", mirrored" if mirrored else "", entry["split"],
                    lengths["radius"], lengths["ulna"],
                    ", %d truth ligaments" % len(truth_files) if truth_files else ""))
    manifest = {
        "note": "demo cohort made by ligament_modeling.cohort: the real radius/ulna pairs of "
                "Data/bones deformed by ligament_modeling.deformation; true insertion sites "
                "drawn from published variation; truth ligaments by their own construction",
        "generator": "ligament_modeling.cohort", "generator_version": GENERATOR_VERSION,
        "seed": int(seed), "n_training": int(n_training), "n_heldout": int(n_heldout),
        "sources": {s: {"radius": realbones.pair(s).radius, "ulna": realbones.pair(s).ulna,
                        "side": realbones.pair(s).side, "licence": _licence(s)}
                    for s in sources},
        "site_sd_percent": site_sd, "width_cv": width_cv, "thickness_mm": list(THICKNESS_MM),
        "sag_sd": SAG_SD, "truth_spacing_mm": truth_spacing,
        "deformation_family": {k: [v[0], list(v[1]), list(v[2]) if v[2] is not None else None]
                               for k, v in dfm.DISTRIBUTIONS.items()},
        "definition": os.path.basename(definition.path) if getattr(definition, "path", None)
        else None,
        "sides": {"R": "right", "L": "left", "mirrored": "x -> -x, triangles reversed: a "
                  "forearm of the source's other side"},
        "frame": "millimetres; +x towards the subject's right (ulna to radius on a right "
                 "forearm, radius to ulna on a left one), +y anterior, +z proximal along the "
                 "length axis, origin at the radial styloid tip",
        "conventions": {"bone": "<split>/<subject>_<side>_<bone>.vtp",
                        "landmarks": "<split>/<subject>_<side>_<bone>_landmarks.csv (the "
                                     "subject's true sites, label,x,y,z)",
                        "truth": "truth/<subject>_truth_<LIG>_solid.vtp (held-out subjects)"},
        "training": [s["subject"] for s in subjects if s["split"] == "training"],
        "heldout": [s["subject"] for s in subjects if s["split"] == "heldout"],
        "subjects": subjects,
    }
    write_text(os.path.join(output, "cohort.json"), json.dumps(manifest, indent=1) + "\n")
    return manifest


def load_manifest(folder):
    """Read cohort.json of a cohort folder (a clear error when it is missing)."""
    from . import LigamentError
    path = os.path.join(folder, "cohort.json")
    if not os.path.isfile(path):
        raise LigamentError("%s: no cohort.json (make a cohort with "
                            "`pvpython Python/ligament_modeling/cohort.py --output DIR`)" % folder)
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description="Write the demo cohort (forearms made from the real "
                                 "pairs of Data/bones by smooth deformations, true sites, truth "
                                 "ligaments). Run under pvpython with the plugin built.")
    ap.add_argument("--output", required=True)
    ap.add_argument("--definition", default=None, help="default Data/iom_definition.json")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--training", type=int, default=DEFAULT_TRAINING)
    ap.add_argument("--heldout", type=int, default=DEFAULT_HELDOUT)
    ap.add_argument("--sources", default=",".join(SOURCES),
                    help="real pairs to draw from (ligament_modeling.realbones)")
    ap.add_argument("--site-sd", type=float, default=SITE_SD_PERCENT,
                    help="spread of the true insertion sites, %% of bone length (0: the "
                         "population sites)")
    ap.add_argument("--width-cv", type=float, default=WIDTH_CV)
    ap.add_argument("--truth-spacing", type=float, default=0.5)
    a = ap.parse_args(argv)
    write_cohort(a.output, a.definition, a.seed, a.training, a.heldout,
                 tuple(s for s in a.sources.split(",") if s), a.site_sd, a.width_cv,
                 a.truth_spacing)
    return 0


if __name__ == "__main__":
    if __package__ in (None, ""):
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        from ligament_modeling import cohort as _c
        sys.exit(_c.main())
    sys.exit(main())
