"""SYNTHETIC demo bones: a deterministic, parametric right forearm (radius and ulna).

THE DATA MADE HERE ARE SYNTHETIC. They are not the bones of any person, not segmented from any
image and not fitted to any data set; they are smooth parametric shapes with roughly
realistic proportions, made so that the LigamentModeling demo and tests run without real
data. Do not use them for anatomical conclusions.

Shape (all in millimetres, one subject = one radius + one ulna):
  * Frame (RAS-like for a right arm in supination): +x lateral (from the ulna towards the
    radius), +y anterior (palmar), +z proximal. The length axis is +z, distal ends at low z;
    the distal tip of the radius (styloid) is at z = 0.
  * Each bone is a stack of horizontal (constant-z) rings of NTHETA vertices plus one pole
    vertex at each end: a closed, manifold, outward-oriented triangle mesh with
    NTHETA * NRINGS + 2 = 2,978 vertices by default (the paper's ~3K resolution), edges of
    about 2 mm both around and along the bone.
  * The ring centres follow a bowed centreline (radius: lateral bow, apex at ~60% of the
    length; ulna: a small bow, also away from the radius). The cross-section is four
    quarter-ellipses (semi-axes towards / away from the other bone, anterior, posterior)
    interpolated along the length from a per-bone profile table: radial head, neck and
    tuberosity, shaft, distal flare with the styloid; ulnar olecranon, coronoid, trochlear
    notch, proximal widening, neck and distal head.
  * The interosseous crest is a sharp-ish ridge added to the section on the side facing the
    other bone (radius: -x, ulna: +x), strongest on the middle of the shaft. One vertex
    column of each bone lies exactly on the crest line, so a crest landmark at a given
    percentage of the bone length lies exactly on the mesh (crest_landmark()).
  * Bone length = extent along z from the distal tip to the proximal tip; landmark
    percentages are measured from the distal end, as in Noda et al. 2009.

Subjects: nominal_parameters() is the "demo01" subject; sample_parameters(rng) and
make_cohort(n, seed) vary length, bow, radii, spacing, crest height and ulnar offset with a
seeded numpy RNG, deterministically (same seed -> identical meshes).

The generator needs numpy only. Writing .vtp files (write_subject, the command line) needs
VTK, i.e. run it under pvpython:

    PYTHONPATH=Python pvpython Python/ligament_modeling/demo_bones.py \\
        --subject demo01 --definition Data/iom_definition.json --output Data/demo
"""

import math
import os
import sys
from dataclasses import dataclass, field, asdict, replace

import numpy as np

__all__ = ["NTHETA", "NRINGS", "BoneParameters", "ForearmParameters", "Bone", "Forearm",
           "nominal_parameters", "sample_parameters", "cohort_parameters", "make_forearm",
           "make_cohort", "crest_landmark", "signed_volume", "edge_report", "x_gap",
           "write_subject"]

SYNTHETIC_NOTE = ("SYNTHETIC data made by ligament_modeling.demo_bones (parametric shapes, "
                  "not from any person or image)")

NTHETA = 24   # vertices per ring
NRINGS = 124  # rings per bone (plus two poles): 24 * 124 + 2 = 2,978 vertices, edges ~2 mm

# Cross-section profile tables, per bone, for the reference length. Columns:
# t (0 distal tip .. 1 proximal tip), semi-axes in mm: facing (towards the other bone),
# away, anterior (+y), posterior (-y). Interpolated with a monotone cubic (PCHIP).
RADIUS_PROFILE = (
    # t      facing away  ant   post
    (0.000,  9.0,  17.0, 11.0, 10.0),   # distal end: ulnar notch side flat, styloid side wide
    (0.040,  9.5,  15.5, 11.0, 10.0),
    (0.100,  8.0,  11.0,  8.5,  8.0),   # distal flare
    (0.200,  7.0,   8.0,  6.5,  6.5),
    (0.500,  6.0,   6.5,  5.5,  5.5),   # shaft
    (0.780,  5.5,   6.0,  5.5,  5.5),
    (0.850,  6.0,   6.0,  6.0,  5.5),   # tuberosity level (bump added separately)
    (0.915,  5.4,   5.4,  5.4,  5.4),   # neck
    (0.955, 10.5,  10.5, 10.5, 10.5),   # radial head
    (1.000, 10.5,  10.5, 10.5, 10.5),
)
ULNA_PROFILE = (
    (0.000,  8.0,   8.0,  8.0,  8.0),   # ulnar head
    (0.040,  8.5,   8.5,  8.5,  8.0),
    (0.095,  6.0,   5.5,  6.0,  5.5),   # neck
    (0.300,  6.0,   6.0,  6.5,  6.0),   # shaft
    (0.600,  7.0,   7.0,  8.0,  7.5),   # proximal widening
    (0.800,  8.5,   8.5, 10.0,  9.0),
    (0.880,  8.0,  11.0, 15.0, 11.0),   # coronoid (anterior), radial notch (facing, shallow)
    (0.930,  9.0,  11.0,  7.0, 12.0),   # trochlear notch (anterior concavity)
    (0.975,  9.0,  10.0,  9.5, 13.0),   # olecranon
    (1.000,  8.0,   9.0,  7.0, 12.0),
)


@dataclass
class BoneParameters:
    """Parameters of one synthetic bone (mm unless stated)."""
    name: str                      # "radius" or "ulna"
    length: float                  # extent along z, distal tip to proximal tip
    z_distal: float                # z of the distal tip
    bow: float                     # centreline bow (away from the other bone) at its apex
    bow_apex: float                # apex position, fraction of length from distal
    size: float                    # scale factor on the profile semi-axes
    crest_height: float            # height of the interosseous ridge on the shaft
    crest_half_width_deg: float = 40.0
    cap_distal: float = 6.0        # length of the rounded distal end cap
    cap_proximal: float = 4.0
    tip_offset: tuple = (0.0, 0.0)  # (away, anterior) shift of the distal tip (styloid)
    top_offset: tuple = (0.0, 0.0)  # (away, anterior) shift of the proximal tip


@dataclass
class ForearmParameters:
    """One synthetic subject: both bones and their placement."""
    subject: str
    radius: BoneParameters
    ulna: BoneParameters
    spacing: float                 # radius-ulna centreline distance at the radius mid-length
    min_gap: float = 1.5           # the spacing is raised if the bones come closer than this
    seed: object = None            # (cohort seed, index) or None for the nominal subject


def nominal_parameters(subject="demo01"):
    """The nominal (average) synthetic subject, used for the built-in demo data."""
    radius = BoneParameters(name="radius", length=240.0, z_distal=0.0, bow=4.5, bow_apex=0.60,
                            size=1.0, crest_height=2.5, cap_distal=7.0, cap_proximal=3.5,
                            tip_offset=(5.0, 0.0), top_offset=(0.0, 0.0))
    ulna = BoneParameters(name="ulna", length=260.0, z_distal=9.0, bow=1.5, bow_apex=0.50,
                          size=1.0, crest_height=2.0, cap_distal=6.0, cap_proximal=7.0,
                          tip_offset=(1.5, -2.0), top_offset=(0.0, -4.0))
    return ForearmParameters(subject=subject, radius=radius, ulna=ulna, spacing=27.0)


def sample_parameters(rng, subject="subject"):
    """Random subject parameters from a numpy Generator (deterministic for a given state).
    Ranges (about +/- 2 SD, clipped): radius length 240 +/- 24 mm, ulna/radius length ratio
    1.083 +/- 0.03, size with length^0.8 +/- 8%, radial bow 4.5 +/- 1.6 mm, ulnar bow
    1.5 +/- 0.8 mm, mid-shaft spacing 27 +/- 3 mm (22..30), crest heights 2.5 / 2.0 +/- 0.8 mm,
    ulnar head 9 +/- 3 mm proximal to the radial styloid."""
    p = nominal_parameters(subject)

    def n(mean, sd, lo, hi):
        return float(np.clip(rng.normal(mean, sd), lo, hi))

    length_r = n(240.0, 12.0, 210.0, 270.0)
    length_u = length_r * n(1.083, 0.015, 1.05, 1.12)
    size = (length_r / 240.0) ** 0.8
    radius = replace(p.radius, length=length_r, bow=n(4.5, 0.8, 2.5, 6.5),
                     bow_apex=n(0.60, 0.03, 0.52, 0.68), size=size * n(1.0, 0.04, 0.9, 1.1),
                     crest_height=n(2.5, 0.4, 1.5, 3.5))
    ulna = replace(p.ulna, length=length_u, z_distal=n(9.0, 1.5, 5.0, 13.0),
                   bow=n(1.5, 0.4, 0.5, 2.5), bow_apex=n(0.50, 0.04, 0.40, 0.60),
                   size=size * n(1.0, 0.04, 0.9, 1.1), crest_height=n(2.0, 0.35, 1.2, 3.0))
    return replace(p, radius=radius, ulna=ulna, spacing=n(27.0, 1.5, 22.0, 30.0))


def cohort_parameters(n, seed=0, prefix="synth"):
    """Parameters of n subjects; subject i uses numpy.random.default_rng([seed, i]), so a
    subject does not depend on how many others are generated."""
    out = []
    for i in range(int(n)):
        rng = np.random.default_rng([int(seed), i])
        p = sample_parameters(rng, "%s%03d" % (prefix, i + 1))
        p.seed = (int(seed), i)
        out.append(p)
    return out


# --------------------------------------------------------------------------------------
# geometry

def _pchip(xk, yk, x):
    """Monotone piecewise cubic Hermite interpolation (Fritsch-Carlson), numpy only."""
    xk = np.asarray(xk, float)
    yk = np.asarray(yk, float)
    x = np.clip(np.asarray(x, float), xk[0], xk[-1])
    h = np.diff(xk)
    d = np.diff(yk) / h
    m = np.zeros_like(yk)
    for i in range(1, len(xk) - 1):
        if d[i - 1] * d[i] > 0:
            w1, w2 = 2 * h[i] + h[i - 1], h[i] + 2 * h[i - 1]
            m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i])
    m[0], m[-1] = d[0], d[-1]
    i = np.clip(np.searchsorted(xk, x, side="right") - 1, 0, len(xk) - 2)
    s = (x - xk[i]) / h[i]
    h00 = (1 + 2 * s) * (1 - s) ** 2
    h10 = s * (1 - s) ** 2
    h01 = s * s * (3 - 2 * s)
    h11 = s * s * (s - 1)
    return h00 * yk[i] + h10 * h[i] * m[i] + h01 * yk[i + 1] + h11 * h[i] * m[i + 1]


def _smoothstep(e0, e1, x):
    u = np.clip((np.asarray(x, float) - e0) / (e1 - e0), 0.0, 1.0)
    return u * u * (3 - 2 * u)


class Bone:
    """A synthetic bone surface: `points` (V x 3, mm), `triangles` (F x 3, outward
    oriented), and the analytic description it was sampled from."""

    def __init__(self, params, facing_sign, x_chord, ntheta=NTHETA, nrings=NRINGS):
        self.params = params
        self.name = params.name
        # facing_sign: +1 if the other bone lies towards +x (ulna), -1 if towards -x (radius)
        self.facing_sign = float(facing_sign)
        self.x_chord = float(x_chord)   # x of the straight chord the bowed centreline bends off
        self.ntheta = int(ntheta)
        self.nrings = int(nrings)
        table = np.array(RADIUS_PROFILE if params.name == "radius" else ULNA_PROFILE)
        self._table = table
        # crest column angle: pointing at the other bone
        self.crest_theta = 0.0 if self.facing_sign > 0 else math.pi
        self.thetas = self.crest_theta + 2 * math.pi * np.arange(self.ntheta) / self.ntheta
        self.ring_t = self._ring_parameters()
        self.points, self.triangles = self._build()

    # -- analytic description -----------------------------------------------------------
    @property
    def length(self):
        return self.params.length

    @property
    def z_distal(self):
        return self.params.z_distal

    @property
    def z_proximal(self):
        return self.params.z_distal + self.params.length

    def z_at(self, t):
        return self.params.z_distal + np.asarray(t, float) * self.params.length

    def t_at(self, z):
        return (np.asarray(z, float) - self.params.z_distal) / self.params.length

    def _bow(self, t):
        p = self.params
        alpha = math.log(0.5) / math.log(p.bow_apex)  # sin(pi t^alpha) peaks at t = apex
        return p.bow * np.sin(math.pi * np.clip(t, 0, 1) ** alpha)

    def centre(self, t):
        """Ring centre (x, y) at length fraction t: bowed centreline plus the end shifts."""
        t = np.asarray(t, float)
        p = self.params
        away = -self.facing_sign
        x = self.x_chord + away * self._bow(t)
        y = np.zeros_like(t)
        wd = (1 - np.clip(t / 0.06, 0, 1)) ** 2            # distal tip shift (styloid)
        wp = (1 - np.clip((1 - t) / 0.06, 0, 1)) ** 2      # proximal tip shift (olecranon)
        x = x + away * (p.tip_offset[0] * wd + p.top_offset[0] * wp)
        y = y + p.tip_offset[1] * wd + p.top_offset[1] * wp
        return x, y

    def _cap(self, t):
        p = self.params
        tcd, tcp = p.cap_distal / p.length, p.cap_proximal / p.length
        t = np.asarray(t, float)
        e = np.ones_like(t)
        u = np.clip(t / tcd, 0, 1)
        e = np.where(t < tcd, np.sqrt(np.clip(u * (2 - u), 0, 1)), e)
        v = np.clip((1 - t) / tcp, 0, 1)
        e = np.where(t > 1 - tcp, np.sqrt(np.clip(v * (2 - v), 0, 1)), e)
        return e

    def semi_axes(self, t):
        """(facing, away, anterior, posterior) semi-axes in mm at length fraction t,
        before the end caps."""
        s = self.params.size
        return [s * _pchip(self._table[:, 0], self._table[:, c], t) for c in range(1, 5)]

    def crest_envelope(self, t):
        if self.name == "radius":
            e = _smoothstep(0.05, 0.20, t) * (1 - _smoothstep(0.74, 0.88, t))
        else:
            e = _smoothstep(0.05, 0.18, t) * (1 - _smoothstep(0.72, 0.87, t))
        return self.params.crest_height * self.params.size * e

    def section_radius(self, t, theta):
        """Distance from the ring centre to the surface at (t, theta); theta measured in the
        x-y plane from +x towards +y. Broadcasts t against theta."""
        t = np.asarray(t, float)
        theta = np.asarray(theta, float)
        facing, away, ant, post = self.semi_axes(t)
        c, s = np.cos(theta), np.sin(theta)
        towards_facing = (c * self.facing_sign) >= 0
        ax = np.where(towards_facing, facing, away)
        ay = np.where(s >= 0, ant, post)
        r = 1.0 / np.sqrt((c / ax) ** 2 + (s / ay) ** 2)
        # interosseous crest: a sharp-ish ridge centred on crest_theta
        w = math.radians(self.params.crest_half_width_deg)
        d = np.abs((theta - self.crest_theta + math.pi) % (2 * math.pi) - math.pi)
        r = r + self.crest_envelope(t) * np.clip(1 - d / w, 0, 1) ** 1.5
        if self.name == "radius":
            # radial (bicipital) tuberosity: anteromedial bump around 85% of the length
            tc = math.pi - 0.6 if self.facing_sign < 0 else 0.6
            dt = np.abs((theta - tc + math.pi) % (2 * math.pi) - math.pi)
            r = r + 2.5 * self.params.size * np.exp(-((t - 0.85) / 0.025) ** 2) \
                * np.clip(1 - dt / 0.9, 0, 1) ** 2
        return r * self._cap(t)

    def surface_point(self, t, theta):
        t = np.asarray(t, float)
        theta = np.asarray(theta, float)
        r = self.section_radius(t, theta)
        cx, cy = self.centre(t)
        return np.stack(np.broadcast_arrays(cx + r * np.cos(theta), cy + r * np.sin(theta),
                                            self.z_at(t)), axis=-1)

    # -- meshing ----------------------------------------------------------------------
    def _ring_parameters(self):
        """Ring positions spread evenly along the meridian arc length (so the rounded ends
        get as fine a spacing as the shaft)."""
        t = np.linspace(0.0, 1.0, 4001)
        rmean = np.mean([self.section_radius(t, th) for th in self.thetas[::3]], axis=0)
        cx, cy = self.centre(t)
        z = self.z_at(t)
        ds = np.sqrt(np.diff(z) ** 2 + np.diff(rmean) ** 2 + np.diff(cx) ** 2 + np.diff(cy) ** 2)
        s = np.concatenate([[0.0], np.cumsum(ds)])
        targets = s[-1] * np.arange(1, self.nrings + 1) / (self.nrings + 1)
        return np.interp(targets, s, t)

    def _build(self):
        n, k = self.ntheta, self.nrings
        tt, th = np.meshgrid(self.ring_t, self.thetas, indexing="ij")
        rings = self.surface_point(tt, th).reshape(-1, 3)
        bottom = np.array([[*np.ravel(self.centre(0.0)), self.z_distal]], float).reshape(1, 3)
        top = np.array([[*np.ravel(self.centre(1.0)), self.z_proximal]], float).reshape(1, 3)
        points = np.vstack([bottom, rings, top])
        tris = []
        j = np.arange(n)
        jn = (j + 1) % n
        first, last = 1, 1 + (k - 1) * n
        tris.append(np.stack([np.zeros(n, int), first + jn, first + j], axis=1))  # distal cap
        for r in range(k - 1):
            a = 1 + r * n + j
            b = 1 + r * n + jn
            c = 1 + (r + 1) * n + jn
            d = 1 + (r + 1) * n + j
            tris.append(np.stack([a, b, c], axis=1))
            tris.append(np.stack([a, c, d], axis=1))
        tris.append(np.stack([np.full(n, len(points) - 1), last + j, last + jn], axis=1))
        triangles = np.vstack(tris).astype(np.int64)
        if signed_volume(points, triangles) <= 0:  # cannot happen by construction; guard
            raise RuntimeError("demo_bones: %s mesh came out inward oriented" % self.name)
        return points, triangles

    def ring_vertex(self, ring, j):
        return 1 + ring * self.ntheta + (j % self.ntheta)

    def crest_column(self):
        """Vertex ids of the crest column, distal to proximal (poles excluded)."""
        return np.array([self.ring_vertex(r, 0) for r in range(self.nrings)])


@dataclass
class Forearm:
    params: ForearmParameters
    radius: Bone
    ulna: Bone

    @property
    def subject(self):
        return self.params.subject

    def bone(self, name):
        if name in ("radius", "BoneA", "R"):
            return self.radius
        if name in ("ulna", "BoneB", "U"):
            return self.ulna
        raise KeyError("no bone %r (radius/ulna)" % (name,))


def _place(params):
    rp, up = params.radius, params.ulna
    z_mid = rp.z_distal + 0.5 * rp.length
    # chord x so that the centrelines are +/- spacing/2 at z_mid
    r0 = Bone(rp, -1.0, 0.0, ntheta=8, nrings=8)
    u0 = Bone(up, +1.0, 0.0, ntheta=8, nrings=8)
    xr = params.spacing / 2 - float(r0.centre(r0.t_at(z_mid))[0])
    xu = -params.spacing / 2 - float(u0.centre(u0.t_at(z_mid))[0])
    return xr, xu


def make_forearm(params=None):
    """Build the synthetic radius and ulna of one subject (nominal if params is None). If the
    bones would come closer than params.min_gap anywhere, the spacing is raised until they
    do not (the returned params hold the spacing used)."""
    params = nominal_parameters() if params is None else params
    for _ in range(10):
        xr, xu = _place(params)
        radius = Bone(params.radius, -1.0, xr)
        ulna = Bone(params.ulna, +1.0, xu)
        gap = x_gap(radius.points, radius.triangles, ulna.points, ulna.triangles)
        if gap >= params.min_gap - 1e-9:
            return Forearm(params, radius, ulna)
        params = replace(params, spacing=params.spacing + (params.min_gap - gap) + 0.05)
    raise RuntimeError("demo_bones: could not separate the bones of %s" % params.subject)


def make_cohort(n, seed=0, prefix="synth"):
    """n synthetic subjects, deterministic for a seed (see cohort_parameters)."""
    return [make_forearm(p) for p in cohort_parameters(n, seed, prefix)]


# --------------------------------------------------------------------------------------
# landmarks

def crest_landmark(bone, percent):
    """A landmark on the interosseous crest of `bone` at `percent` of its length from the
    distal end. Returns a dict:
      point          the crest point at exactly that height, on the mesh (it lies on an edge
                     of the crest vertex column)
      analytic_point the point of the smooth analytic crest curve at that height (differs
                     from `point` by the chord error of the mesh, well under 0.1 mm)
      vertex_id, vertex  the mesh vertex closest to `point`
      z_target       z of the requested height
    """
    percent = float(percent)
    if not 0.0 <= percent <= 100.0:
        raise ValueError("crest_landmark: percent must be in 0..100, got %r" % percent)
    t = percent / 100.0
    z = float(bone.z_at(t))
    col = bone.crest_column()
    zc = bone.points[col, 2]
    pts = bone.points[col]
    # extend the column with the poles so that every height is covered
    zc = np.concatenate([[bone.z_distal], zc, [bone.z_proximal]])
    pts = np.vstack([bone.points[0], pts, bone.points[-1]])
    i = int(np.clip(np.searchsorted(zc, z, side="right") - 1, 0, len(zc) - 2))
    w = (z - zc[i]) / (zc[i + 1] - zc[i])
    point = (1 - w) * pts[i] + w * pts[i + 1]
    point[2] = z
    analytic = bone.surface_point(t, bone.crest_theta).reshape(3)
    d = np.linalg.norm(bone.points - point, axis=1)
    vid = int(np.argmin(d))
    return {"bone": bone.name, "percent": percent, "z_target": z, "point": point,
            "analytic_point": analytic, "vertex_id": vid, "vertex": bone.points[vid].copy(),
            "vertex_distance": float(d[vid])}


def landmarks(forearm, specs):
    """specs: iterable of (label, bone name ("radius"/"ulna"), percent). Returns a list of
    dicts as crest_landmark() plus 'label'."""
    out = []
    for label, bone, percent in specs:
        lm = crest_landmark(forearm.bone(bone), percent)
        lm["label"] = label
        out.append(lm)
    return out


# --------------------------------------------------------------------------------------
# checks (numpy only)

def signed_volume(points, triangles):
    p = np.asarray(points, float)[np.asarray(triangles)]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


def edge_report(triangles):
    """Counts of boundary edges (1 triangle), non-manifold edges (3+) and inconsistently
    oriented interior edges (both triangles traverse it in the same direction)."""
    t = np.asarray(triangles, np.int64)
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    und = np.sort(directed, axis=1)
    _, inv, counts = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    inv = inv.ravel()
    _, dcounts = np.unique(directed, axis=0, return_counts=True)
    return {"edges": int(len(counts)), "boundary": int((counts == 1).sum()),
            "non_manifold": int((counts > 2).sum()),
            "inconsistent": int((dcounts > 1).sum())}


def x_gap(points_r, tris_r, points_u, tris_u):
    """A lower bound of the x-distance between the radius (at larger x) and the ulna, over
    the heights where both exist: per horizontal slab between two consecutive vertex
    heights, the radius surface is at x >= the smaller ring minimum and the ulna at x <= the
    larger ring maximum."""
    def slab_bounds(points, fn):
        z = points[:, 2]
        levels = np.unique(np.round(z, 9))
        ext = np.array([fn(points[np.abs(z - lv) < 1e-6, 0]) for lv in levels])
        return levels, ext

    zr, minr = slab_bounds(np.asarray(points_r), np.min)
    zu, maxu = slab_bounds(np.asarray(points_u), np.max)
    lo, hi = max(zr[0], zu[0]), min(zr[-1], zu[-1])
    zs = np.unique(np.concatenate([zr, zu, [lo, hi]]))
    zs = zs[(zs >= lo) & (zs <= hi)]
    mids = 0.5 * (zs[:-1] + zs[1:])
    gaps = []
    for zm in mids:
        i = np.clip(np.searchsorted(zr, zm) - 1, 0, len(zr) - 2)
        k = np.clip(np.searchsorted(zu, zm) - 1, 0, len(zu) - 2)
        gaps.append(min(minr[i], minr[i + 1]) - max(maxu[k], maxu[k + 1]))
    return float(min(gaps))


# --------------------------------------------------------------------------------------
# writing (needs VTK: pvpython / pvbatch)

def _atomic(path):
    """files.atomic_path (the package's one temporary-file-then-rename)."""
    try:
        from .files import atomic_path
    except ImportError:  # run as a plain script
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        from ligament_modeling.files import atomic_path
    return atomic_path(path)


def _write_polydata(polydata, path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    with _atomic(path) as tmp:
        w = vtkXMLPolyDataWriter()
        w.SetFileName(tmp)
        w.SetInputData(polydata)
        w.SetDataModeToBinary()   # inline binary: appended mode does not read back here
        if not w.Write():
            raise RuntimeError("could not write %s" % path)


def bone_polydata(bone, subject=""):
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(bone.points), deep=True))
    pd.SetPoints(pts)
    tri = np.asarray(bone.triangles, np.int64)
    conn = np.hstack([np.full((len(tri), 1), 3, np.int64), tri]).ravel()
    cells = vtkCellArray()
    cells.SetCells(len(tri), numpy_to_vtkIdTypeArray(conn, deep=True))
    pd.SetPolys(cells)
    for key, value in (("Note", SYNTHETIC_NOTE), ("Bone", bone.name), ("Subject", subject)):
        a = vtkStringArray()
        a.SetName(key)
        a.InsertNextValue(value)
        pd.GetFieldData().AddArray(a)
    return pd


def landmarks_polydata(lms):
    from vtkmodules.vtkCommonCore import vtkStringArray, vtkDoubleArray
    try:
        from .ligaments import landmark_polydata
    except ImportError:  # run as a plain script
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        from ligament_modeling.ligaments import landmark_polydata
    pd = landmark_polydata([lm["label"] for lm in lms], [lm["point"] for lm in lms])
    bone = vtkStringArray()
    bone.SetName("Bone")
    pct = vtkDoubleArray()
    pct.SetName("PercentOfLength")
    for lm in lms:
        bone.InsertNextValue(lm["bone"])
        pct.InsertNextValue(lm["percent"])
    for a in (bone, pct):
        pd.GetPointData().AddArray(a)
    note = vtkStringArray()
    note.SetName("Note")
    note.InsertNextValue(SYNTHETIC_NOTE)
    pd.GetFieldData().AddArray(note)
    return pd


def write_landmarks_csv(lms, path):
    with _atomic(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write("label,x,y,z\n")
            for lm in lms:
                x, y, z = (float(v) for v in lm["point"])
                f.write("%s,%.6f,%.6f,%.6f\n" % (lm["label"], x, y, z))


def write_subject(forearm, folder, landmark_specs=()):
    """Write <subject>_radius.vtp, <subject>_ulna.vtp and, if landmark_specs are given,
    <subject>_landmarks.vtp / .csv and <subject>_parameters.json into folder. Needs VTK."""
    import json
    os.makedirs(folder, exist_ok=True)
    s = forearm.subject
    files = []
    for bone in (forearm.radius, forearm.ulna):
        path = os.path.join(folder, "%s_%s.vtp" % (s, bone.name))
        _write_polydata(bone_polydata(bone, s), path)
        files.append(path)
    if landmark_specs:
        lms = landmarks(forearm, landmark_specs)
        path = os.path.join(folder, "%s_landmarks.vtp" % s)
        _write_polydata(landmarks_polydata(lms), path)
        files.append(path)
        path = os.path.join(folder, "%s_landmarks.csv" % s)
        write_landmarks_csv(lms, path)
        files.append(path)
    path = os.path.join(folder, "%s_parameters.json" % s)
    with _atomic(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump({"note": SYNTHETIC_NOTE, "parameters": asdict(forearm.params)}, f,
                      indent=2)
            f.write("\n")
    files.append(path)
    return files


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(
        description="Write SYNTHETIC demo forearm bones (radius, ulna) and IOM crest landmarks. "
                    "Needs VTK for writing (run under pvpython).")
    ap.add_argument("--output", required=True, help="folder to write into")
    ap.add_argument("--subject", default="demo01",
                    help="name of the nominal subject (default demo01)")
    ap.add_argument("--cohort", type=int, default=0,
                    help="instead of the nominal subject, write N random subjects")
    ap.add_argument("--seed", type=int, default=0, help="cohort seed (default 0)")
    ap.add_argument("--definition", help="ligament definition JSON; its landmarks are placed "
                    "on the crest and written as <subject>_landmarks.vtp/.csv")
    args = ap.parse_args(argv)

    specs = ()
    if args.definition:
        try:
            from ligament_modeling.definition import load_definition
        except ImportError:
            sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
            from ligament_modeling.definition import load_definition
        specs = load_definition(args.definition).landmark_specs()
    forearms = (make_cohort(args.cohort, args.seed) if args.cohort > 0
                else [make_forearm(nominal_parameters(args.subject))])
    for fa in forearms:
        for path in write_subject(fa, args.output, specs):
            print("[demo_bones] wrote %s" % path)
    return 0


if __name__ == "__main__":
    status = main()
    if status:
        sys.exit(status)
