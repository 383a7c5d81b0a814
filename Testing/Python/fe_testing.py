"""Shared helpers of the FE tests: run CalculiX (ccx, Debian calculix-ccx, installed by
setup.sh) on an Abaqus deck and read its reaction totals; check an FEBio 4.0 model's
structure (FEBio is no Debian package: CI cannot run it, docs/FEExport.md records a run by
hand). Used under pvpython / pvbatch and plain python3 (no ParaView imports here)."""

import os
import re
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET

import numpy as np


class FECheckError(AssertionError):
    pass


def _check(cond, message):
    if not cond:
        raise FECheckError(message)


def ccx_executable():
    exe = shutil.which("ccx")
    _check(exe is not None, "ccx (CalculiX, Debian package calculix-ccx) is not installed: "
                            "run ./setup.sh, which installs it")
    return exe


def dat_totals(text):
    """{SET: np.array([fx, fy, fz])} of the *NODE PRINT ... TOTALS blocks of a ccx .dat file
    (the last time of each set)."""
    out = {}
    pat = re.compile(r"total force \(fx,fy,fz\) for set (\S+) and time\s+(\S+)\s*\n\s*\n"
                     r"\s*(\S+)\s+(\S+)\s+(\S+)")
    for m in pat.finditer(text):
        out[m.group(1)] = np.array([float(m.group(k)) for k in (3, 4, 5)])
    return out


def run_ccx(inp, timeout=600):
    """Solve the deck `inp` with ccx in a temporary folder (ccx writes its .dat, .frd, .sta,
    spooles.out beside the job, which must not land in the tools' output folders). Returns
    {"returncode", "stdout", "dat", "totals", "finished"}; raises FECheckError with ccx's
    output when it fails."""
    exe = ccx_executable()
    with tempfile.TemporaryDirectory(prefix="ccx_") as tmp:
        job = "job"
        shutil.copy(inp, os.path.join(tmp, job + ".inp"))
        p = subprocess.run([exe, job], cwd=tmp, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=timeout)
        dat_path = os.path.join(tmp, job + ".dat")
        dat = open(dat_path).read() if os.path.isfile(dat_path) else ""
    finished = "Job finished" in p.stdout
    errors = [l for l in p.stdout.splitlines() if "*ERROR" in l]
    _check(p.returncode == 0 and finished and not errors,
           "ccx on %s: exit %d, %s\n%s" % (inp, p.returncode,
                                           "finished" if finished else "did not finish",
                                           "\n".join(errors) or p.stdout[-2000:]))
    return {"returncode": p.returncode, "stdout": p.stdout, "dat": dat,
            "totals": dat_totals(dat), "finished": finished}


def inp_static_info(inp):
    """What a static deck written by the Abaqus writer says: the material line, the node set
    names fixed / in the step, the fibre strain and mean fibre length of its comment."""
    text = open(inp).read()
    m = re.search(r"\*ELASTIC, TYPE=ENGINEERING CONSTANTS\n([^\n]*)\n", text)
    _check(m is not None, "%s: no *ELASTIC, TYPE=ENGINEERING CONSTANTS (not a static model)" % inp)
    constants = [float(v) for v in m.group(1).split(",")]
    s = re.search(r"fibre strain of (\S+) \(mean fibre length (\S+) mm\)", text)
    _check(s is not None, "%s: no strain / fibre length comment" % inp)
    fixed = re.search(r"\*BOUNDARY\n(\S+), 1, 3\n", text)
    prints = re.findall(r"\*NODE PRINT, NSET=(\S+), TOTALS=ONLY", text)
    step = text[text.index("*STEP"):]
    pull = np.zeros(3)
    for node, dof, _, value in re.findall(r"^(\d+), (\d), (\d), (\S+)$", step, re.M):
        pull[int(dof) - 1] += float(value)
    return {"E1": constants[0], "E2": constants[1], "constants": constants,
            "strain": float(s.group(1)),
            "fiber_length": float(s.group(2)), "fixed": fixed.group(1) if fixed else None,
            "printed": prints, "pull": pull}


def check_inp_numbers(inp):
    """CalculiX's reading rules on every data line: at most 16 fields, every number at most 20
    characters. Returns the number of data lines checked."""
    n = 0
    with open(inp) as f:
        lines = f.read().splitlines()
    heading = False
    for i, line in enumerate(lines):
        if line.startswith("*"):
            heading = line.upper().startswith("*HEADING")
            continue
        if heading or not line.strip():
            continue
        fields = [x.strip() for x in line.split(",")]
        _check(len(fields) <= 16, "%s line %d: %d fields (ccx reads at most 16)"
               % (inp, i + 1, len(fields)))
        for x in fields:
            if x and (x[0].isdigit() or x[0] in "-+."):
                _check(len(x) <= 20, "%s line %d: number %r has %d characters (ccx reads 20)"
                       % (inp, i + 1, x, len(x)))
        n += 1
    return n


def solve_static(inp, rel_tolerance=None, area=None, volume=None):
    """Run ccx on a static deck and check the result: the fixed and the displaced set carry
    opposite total reaction forces (equilibrium, 1e-6 relative) and the force is a pull (its
    component along the fixed set's force points towards the fixed bone, i.e. the ligament is
    in tension). With `rel_tolerance` and `area` (mm^2; or `volume`, then area = volume /
    fibre length): |F| within rel_tolerance of E1 * area * strain. Returns a dict with the
    totals, |F|, the expected force and their ratio."""
    info = inp_static_info(inp)
    check_inp_numbers(inp)
    r = run_ccx(inp)
    sets = [s.upper() for s in info["printed"]]
    _check(len(sets) == 2 and all(s in r["totals"] for s in sets),
           "%s: the .dat lacks the totals of %s (has %s)" % (inp, sets, sorted(r["totals"])))
    fa, fb = r["totals"][sets[0]], r["totals"][sets[1]]
    size = max(np.linalg.norm(fa), np.linalg.norm(fb))
    _check(size > 0, "%s: zero reaction force" % inp)
    _check(np.linalg.norm(fa + fb) <= 1e-6 * size,
           "%s: reactions not in equilibrium: %s and %s" % (inp, fa, fb))
    _check(fb @ info["pull"] > 0, "%s: the displaced set's reaction %s does not point along "
           "its pull %s: the ligament is not in tension" % (inp, fb, info["pull"]))
    out = {"fixed": fa, "moved": fb, "force": float(np.linalg.norm(fa)), "info": info}
    if area is None and volume is not None:
        area = volume / info["fiber_length"]
    if area is not None:
        expected = info["E1"] * area * info["strain"]
        out.update(expected=expected, ratio=out["force"] / expected)
        if rel_tolerance is not None:
            _check(abs(out["ratio"] - 1.0) <= rel_tolerance,
                   "%s: reaction %.4g N, E1 A strain = %.4g N (ratio %.3f, tolerance %g)"
                   % (inp, out["force"], expected, out["ratio"], rel_tolerance))
    return out


# ---------------------------------------------------------------------------------------
# FEBio 4.0 structure

def _ids(text):
    return [int(v) for v in re.split(r"[,\s]+", (text or "").strip()) if v]


def check_feb(path, static=True):
    """Structural check of an FEBio 4.0 file (what CI can check without FEBio): well-formed
    XML, febio_spec version 4.0, the Module section first (FEBio: "First tag must be the
    Module section"), node / element / facet ids contiguous from 1, element nodes inside the
    mesh, and (static) every referenced node set, element set, material, domain, map and load
    controller defined, one unit fibre per element of its set, one value per node of its set.
    Returns a summary dict (with the static model's materials: {name: {c1, ..., k}})."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise FECheckError("%s is not well-formed XML: %s" % (path, e))
    _check(root.tag == "febio_spec" and root.get("version") == "4.0",
           "%s: root <%s version=%s>, expected febio_spec 4.0" % (path, root.tag, root.get("version")))
    sections = [c.tag for c in root]
    mesh = root.find("Mesh")
    _check(mesh is not None, "%s: no <Mesh>" % path)
    nodes = mesh.findall("Nodes/node")
    ids = [int(n.get("id")) for n in nodes]
    _check(ids == list(range(1, len(ids) + 1)), "%s: node ids not 1..%d" % (path, len(ids)))
    coords = np.array([[float(v) for v in n.text.split(",")] for n in nodes])
    _check(coords.shape == (len(ids), 3) and np.isfinite(coords).all(), "%s: bad coordinates" % path)
    parts = {}
    for el in mesh.findall("Elements"):
        rows = el.findall("elem")
        eids = [int(e.get("id")) for e in rows]
        conn = np.array([_ids(e.text) for e in rows])
        _check(eids == list(range(1, len(eids) + 1)), "%s: element ids of %s not contiguous"
               % (path, el.get("name")))
        _check(conn.shape[1] == 4 and conn.min() >= 1 and conn.max() <= len(ids),
               "%s: tet4 elements with nodes outside 1..%d" % (path, len(ids)))
        parts[el.get("name")] = len(rows)
    node_sets = {ns.get("name"): _ids(ns.text) for ns in mesh.findall("NodeSet")}
    for name, s in node_sets.items():
        _check(s and min(s) >= 1 and max(s) <= len(ids) and len(set(s)) == len(s),
               "%s: node set %s has ids outside the mesh or repeated" % (path, name))
    surfaces = {}
    for sf in mesh.findall("Surface"):
        tris = sf.findall("tri3")
        tids = [int(t.get("id")) for t in tris]
        _check(tids == list(range(1, len(tids) + 1)), "%s: surface ids not contiguous" % path)
        surfaces[sf.get("name")] = len(tris)
    summary = {"sections": sections, "nodes": len(ids), "elements": parts,
               "node_sets": {k: len(v) for k, v in node_sets.items()}, "surfaces": surfaces}
    if not static:
        return summary
    _check(sections and sections[0] == "Module", "%s: first section is <%s>, FEBio needs "
           "<Module> first" % (path, sections[0] if sections else None))
    _check(root.find("Module").get("type") == "solid", "%s: Module type is not solid" % path)
    for s in ("Material", "Mesh", "MeshDomains", "MeshData", "Boundary", "Step", "Output"):
        _check(s in sections, "%s: no <%s> section" % (path, s))
    mats = root.findall("Material/material")
    _check([int(m.get("id")) for m in mats] == list(range(1, len(mats) + 1)),
           "%s: material ids not contiguous" % path)
    mat_names = {m.get("name") for m in mats}
    materials = {}
    for m in mats:
        params = {}
        for p in ("c1", "c2", "c3", "c4", "c5", "lam_max", "k"):
            v = m.find(p)
            _check(v is not None and np.isfinite(float(v.text)), "%s: material %s lacks %s"
                   % (path, m.get("name"), p))
            params[p] = float(v.text)
        _check(params["c1"] > 0 and params["k"] > 0, "%s: material %s has c1 %g and k %g; both "
               "must be positive" % (path, m.get("name"), params["c1"], params["k"]))
        materials[m.get("name")] = params
    summary["materials"] = materials
    domains = root.findall("MeshDomains/SolidDomain")
    _check(domains, "%s: no SolidDomain" % path)
    for d in domains:
        _check(d.get("name") in parts, "%s: domain %s is no Elements part" % (path, d.get("name")))
        _check(d.get("mat") in mat_names, "%s: domain material %s undefined" % (path, d.get("mat")))
    maps = {}
    for ed in root.findall("MeshData/ElementData"):
        es = ed.get("elem_set")
        _check(es in parts, "%s: ElementData elem_set %s undefined" % (path, es))
        rows = list(ed)
        lids = [int(r.get("lid")) for r in rows]
        _check(lids == list(range(1, parts[es] + 1)), "%s: ElementData %s: lids not 1..%d"
               % (path, es, parts[es]))
        vec = np.array([[float(v) for v in r.text.split(",")] for r in rows])
        if ed.get("type") == "fiber":
            _check(np.allclose(np.linalg.norm(vec, axis=1), 1.0, atol=1e-9),
                   "%s: fibre vectors are not unit vectors" % path)
            summary["fibers"] = vec
    for nd in root.findall("MeshData/NodeData"):
        ns = nd.get("node_set")
        _check(ns in node_sets, "%s: NodeData node_set %s undefined" % (path, ns))
        rows = list(nd)
        _check([int(r.get("lid")) for r in rows] == list(range(1, len(node_sets[ns]) + 1)),
               "%s: NodeData %s lids not 1..%d" % (path, nd.get("name"), len(node_sets[ns])))
        maps[nd.get("name")] = np.array([float(r.text) for r in rows])
    summary["maps"] = maps
    controllers = {lc.get("id") for lc in root.findall("LoadData/load_controller")}
    bcs = root.findall("Boundary/bc") + root.findall("Step/step/Boundary/bc")
    _check(bcs, "%s: no boundary conditions" % path)
    for bc in bcs:
        ns = bc.get("node_set")
        if ns.startswith("@surface:"):
            _check(ns[9:] in surfaces, "%s: bc surface %s undefined" % (path, ns))
        elif ns.startswith("@elem_set:"):
            _check(ns[10:] in parts, "%s: bc element set %s undefined" % (path, ns))
        else:
            _check(ns in node_sets, "%s: bc node_set %s undefined" % (path, ns))
        v = bc.find("value")
        if v is not None:
            if v.get("lc") is not None:
                _check(v.get("lc") in controllers, "%s: load controller %s undefined"
                       % (path, v.get("lc")))
            if v.get("type") == "map":
                _check(v.text.strip() in maps, "%s: map %s undefined" % (path, v.text))
    steps = root.findall("Step/step")
    _check([int(s.get("id")) for s in steps] == list(range(1, len(steps) + 1)),
           "%s: step ids not contiguous" % path)
    for s in steps:
        c = s.find("Control")
        _check(c is not None and c.findtext("analysis") == "STATIC" and
               c.find("solver") is not None and
               int(c.findtext("time_steps")) >= 1 and float(c.findtext("step_size")) > 0,
               "%s: step %s lacks a static Control" % (path, s.get("id")))
    for nd in root.findall("Output/logfile/node_data"):
        _check(nd.get("node_set") in node_sets, "%s: logfile node_set %s undefined"
               % (path, nd.get("node_set")))
    _check(root.find("Output/plotfile") is not None, "%s: no plotfile output" % path)
    return summary
