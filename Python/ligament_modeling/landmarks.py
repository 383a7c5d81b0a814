"""Landmark files in pure Python (json, csv, xml.etree), no plugin needed.

The same formats and rules as the plugin's LandmarkReader / LandmarkWriter
(Filters/Core/LandmarkIO.cxx; see docs/LandmarkFiles.md), chosen by the extension:

    .mrk.json  3D Slicer markups JSON  {"markups": [{"coordinateSystem": "LPS",
               "controlPoints": [{"label": ..., "position": [x, y, z]}, ...]}]}
    .fcsv      Slicer fiducial CSV (# Markups fiducial file version = 4.x,
               # CoordinateSystem = ..., # columns = id,x,y,z,...,label,desc,associatedNodeID)
    .json      Scalismo landmarks [{"id": label, "coordinates": [x, y, z]}, ...]
    .pp        MeshLab picked points <PickedPoints><point x= y= z= name= active=/>
    .csv       label,x,y,z with that header

Units are mm (no conversion). Coordinates are in the frame of the bone meshes, taken as LPS:
Slicer files stating RAS are converted on reading (x and y negated: RAS <-> LPS flips x and y);
Slicer files are written as LPS; the other formats carry no frame and are read unchanged.
Numbers are written round-trip exact (repr). Writes are atomic (temporary file + rename).

    read_landmarks(path)         -> {label: (x, y, z)} in file order
    write_landmarks(path, dict)

Errors raise LandmarkError (a ligament_modeling.LigamentError) naming the file, the line or
field, and what to do.
"""

import csv
import io
import json
import math
import os
import re
import tempfile
import xml.etree.ElementTree as ET

from . import LigamentError

__all__ = ["read_landmarks", "write_landmarks", "landmark_format", "LandmarkError", "FORMATS"]

FORMATS = ("mrk.json", "fcsv", "json", "pp", "csv")
SUPPORTED = ("supported landmark files: .mrk.json (3D Slicer markups), .fcsv (Slicer fiducial "
             "CSV), .json (Scalismo landmarks), .pp (MeshLab picked points), .csv (label,x,y,z)")
SLICER_SCHEMA = ("https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/"
                 "Markups/Resources/Schema/markups-schema-v1.0.3.json#")
FORMAT_NAMES = {"mrk.json": "Slicer markups JSON", "fcsv": "Slicer fiducial CSV",
                "json": "Scalismo landmark JSON", "pp": "MeshLab picked points",
                "csv": "CSV label,x,y,z"}
_WS = " \t\n\r\v\f"  # ASCII white space, as C isspace
_NUMBER = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?\Z")


class LandmarkError(LigamentError):
    """A landmark file is missing, malformed or holds invalid landmarks."""


def landmark_format(path):
    """'mrk.json', 'fcsv', 'json', 'pp' or 'csv' from the extension (case-insensitive)."""
    low = path.lower()
    for ext in FORMATS:
        if low.endswith("." + ext):
            return ext
    raise LandmarkError("landmark file %s: unknown extension; %s" % (path, SUPPORTED))


def _number(text, where):
    t = text.strip(_WS)
    if t.lower() in ("nan", "+nan", "-nan"):
        raise LandmarkError("%s: coordinate is NaN; every landmark needs a finite position "
                            "(place the landmark, or remove it)" % where)
    if not _NUMBER.match(t):
        raise LandmarkError("%s: '%s' is not a number; coordinates are decimal numbers in mm"
                            % (where, t))
    v = float(t)
    if not math.isfinite(v):
        raise LandmarkError("%s: coordinate '%s' is out of range (not finite)" % (where, t))
    return v


def _validate(items, what):
    """items: list of (label, (x, y, z)). Same rules as ligament::validateLandmarks."""
    if not items:
        raise LandmarkError("%s holds no landmarks; place at least one" % what)
    seen = set()
    for i, (label, p) in enumerate(items):
        if not isinstance(label, str) or label == "":
            raise LandmarkError("%s: landmark %d has an empty label" % (what, i))
        if label != label.strip(_WS) or label[0] in _WS or label[-1] in _WS:
            raise LandmarkError("%s: label '%s' starts or ends with white space; remove it"
                                % (what, label))
        if any(ord(c) < 0x20 or ord(c) == 0x7f for c in label):
            raise LandmarkError("%s: label '%s' contains a control character (new line, tab "
                                "...); rename the landmark" % (what, label))
        if label in seen:
            raise LandmarkError("%s: the label '%s' appears more than once; landmark labels "
                                "must be unique (rename or remove one)" % (what, label))
        seen.add(label)
        if len(p) != 3 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in p):
            raise LandmarkError("%s: landmark '%s' has a NaN or infinite coordinate; every "
                                "landmark needs a finite position" % (what, label))


def _read_text(path):
    if not os.path.exists(path):
        raise LandmarkError("landmark file %s not found: check the file name" % path)
    if not os.path.isfile(path):
        raise LandmarkError("landmark file %s is not a regular file" % path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise LandmarkError("cannot open landmark file %s: %s" % (path, e.strerror))
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise LandmarkError("landmark file %s: not UTF-8 text (%s)" % (path, e))
    if not text.strip(_WS):
        raise LandmarkError("landmark file %s is empty: save the landmarks again (%s)"
                            % (path, SUPPORTED))
    return text


def _lines(text):
    """Lines split at \\n (a trailing \\r removed), as the C++ reader."""
    out = [l[:-1] if l.endswith("\r") else l for l in text.split("\n")]
    if out and out[-1] == "":
        out.pop()
    return out


def _csv_rows(text, path):
    """(line number, fields) for every line; fields stripped unless quoted (as the C++ reader)."""
    out = []
    for n, line in enumerate(_lines(text), start=1):
        where = "landmark file %s line %d" % (path, n)
        out.append((n, line, _split_csv(line, where)))
    return out


def _split_csv(line, where):
    fields, field, quoted, was_quoted = [], "", False, False
    i = 0
    while i < len(line):
        c = line[i]
        if quoted:
            if c == '"':
                if i + 1 < len(line) and line[i + 1] == '"':
                    field += '"'
                    i += 1
                else:
                    quoted = False
            else:
                field += c
        elif c == '"' and field.strip(_WS) == "":
            quoted = was_quoted = True
            field = ""
        elif c == ",":
            fields.append(field if was_quoted else field.strip(_WS))
            field, was_quoted = "", False
        elif was_quoted and c not in _WS:
            raise LandmarkError("%s: text after a closing quote" % where)
        else:
            field += c
        i += 1
    if quoted:
        raise LandmarkError("%s: unterminated quote" % where)
    fields.append(field if was_quoted else field.strip(_WS))
    return fields


def _csv_field(s):
    if "," in s or '"' in s:
        return '"' + s.replace('"', '""') + '"'
    return s


def _read_csv(path, text):
    rows = [r for r in _csv_rows(text, path) if r[1].strip(_WS)]
    n, _, header = rows[0]
    where0 = "landmark file %s line %d" % (path, n)
    if [h.lower() for h in header] != ["label", "x", "y", "z"]:
        raise LandmarkError("%s: the first line must be the header label,x,y,z (CSV landmarks: "
                            "one line label,x,y,z per landmark, in mm)" % where0)
    out = []
    for n, _, f in rows[1:]:
        where = "landmark file %s line %d" % (path, n)
        if len(f) != 4:
            raise LandmarkError("%s: %d fields, expected 4 (label,x,y,z)" % (where, len(f)))
        if not f[0]:
            raise LandmarkError("%s: empty label; every landmark needs a name" % where)
        out.append((f[0], tuple(_number(f[d + 1], "%s field %s" % (where, "xyz"[d]))
                                for d in range(3))))
    return out


def _is_ras(value, where):
    v = value.strip(_WS).lower()
    if v in ("ras", "0"):
        return True
    if v in ("lps", "1"):
        return False
    raise LandmarkError("%s: coordinate system '%s' is not supported; expected LPS or RAS"
                        % (where, value.strip(_WS)))


def _read_fcsv(path, text):
    ras = True  # Slicer 4.x files without the line are RAS
    col = {"x": 1, "y": 2, "z": 3, "label": 11}
    saw_version = False
    out = []
    for n, line in enumerate(_lines(text), start=1):
        where = "landmark file %s line %d" % (path, n)
        t = line.strip(_WS)
        if not t:
            continue
        if t.startswith("#"):
            body = t[1:].strip(_WS)
            if "=" not in body:
                continue
            key, value = body.split("=", 1)
            key, value = key.strip(_WS).lower(), value.strip(_WS)
            if key.startswith("markups fiducial file version"):
                saw_version = True
            elif key == "coordinatesystem":
                ras = _is_ras(value, where)
            elif key == "columns":
                names = _split_csv(value, where)
                col = {c.lower(): i for i, c in enumerate(names)}
                for need in ("x", "y", "z", "label"):
                    if need not in col:
                        raise LandmarkError(
                            "%s: the columns line lacks '%s' (Slicer writes id,x,y,z,ow,ox,oy,"
                            "oz,vis,sel,lock,label,desc,associatedNodeID)" % (where, need))
            continue
        if not saw_version:
            raise LandmarkError("%s: not a Slicer fiducial file; it must start with "
                                "'# Markups fiducial file version = 4.x'" % where)
        f = _split_csv(line, where)
        need = max(col["x"], col["y"], col["z"], col["label"]) + 1
        if len(f) < need:
            raise LandmarkError("%s: %d fields, expected at least %d (id,x,y,z,ow,ox,oy,oz,vis,"
                                "sel,lock,label,...)" % (where, len(f), need))
        label = f[col["label"]]
        if not label:
            raise LandmarkError("%s: empty label; every landmark needs a name" % where)
        p = [_number(f[col[a]], "%s field %s" % (where, a)) for a in "xyz"]
        if ras:
            p[0], p[1] = -p[0], -p[1]
        out.append((label, tuple(p)))
    if not saw_version:
        raise LandmarkError("landmark file %s: no '# Markups fiducial file version' line; not a "
                            "Slicer .fcsv file" % path)
    return out


def _json_constant(name):
    raise ValueError("'%s' is not a JSON number; every landmark needs a finite position" % name)


def _load_json(path, text):
    try:
        return json.loads(text, parse_constant=_json_constant, parse_int=float)
    except ValueError as e:
        line = getattr(e, "lineno", None)
        where = " line %d column %d" % (line, e.colno) if line else ""
        raise LandmarkError("landmark file %s%s: invalid JSON: %s" % (
            path, where, getattr(e, "msg", str(e))))


def _is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _read_slicer_json(path, text):
    doc = _load_json(path, text)
    f = "landmark file " + path
    expected = ('; expected a Slicer markups file {"markups": [{"coordinateSystem": "LPS", '
                '"controlPoints": [{"label": ..., "position": [x, y, z]}, ...]}]}')
    if not isinstance(doc, dict):
        raise LandmarkError(f + ": the top level is not a JSON object" + expected)
    markups = doc.get("markups")
    if not isinstance(markups, list):
        raise LandmarkError(f + ': no "markups" array' + expected)
    if not markups:
        raise LandmarkError(f + ': the "markups" array is empty; it holds no landmarks')
    out = []
    for m, mk in enumerate(markups):
        wm = "%s markups[%d]" % (f, m)
        if not isinstance(mk, dict):
            raise LandmarkError(wm + " is not an object" + expected)
        ras = False  # the schema's default is LPS
        if "coordinateSystem" in mk:
            cs = mk["coordinateSystem"]
            if not isinstance(cs, str):
                raise LandmarkError(wm + '.coordinateSystem is not a string; expected "LPS" or '
                                         '"RAS"')
            ras = _is_ras(cs, wm + ".coordinateSystem")
        if "coordinateUnits" in mk and mk["coordinateUnits"] != "mm":
            raise LandmarkError(wm + '.coordinateUnits is not "mm"; LigamentModeling works in mm '
                                     'and does not convert units: save the markups in mm')
        cps = mk.get("controlPoints")
        if not isinstance(cps, list):
            raise LandmarkError(wm + ' has no "controlPoints" array' + expected)
        for i, cp in enumerate(cps):
            wc = "%s.controlPoints[%d]" % (wm, i)
            if not isinstance(cp, dict):
                raise LandmarkError(wc + " is not an object" + expected)
            label = cp.get("label")
            if not isinstance(label, str):
                raise LandmarkError(wc + ' has no string "label"; name every control point')
            if "position" not in cp:
                raise LandmarkError("%s ('%s') has no \"position\"; place the point in Slicer "
                                    "or remove it" % (wc, label))
            pos = cp["position"]
            if not isinstance(pos, list) or len(pos) != 3:
                raise LandmarkError("%s.position ('%s') is not an array of 3 numbers"
                                    % (wc, label))
            for d, v in enumerate(pos):
                if not _is_num(v):
                    raise LandmarkError("%s.position[%d] ('%s') is not a number" % (wc, d, label))
            p = [float(v) for v in pos]
            if ras:
                p[0], p[1] = -p[0], -p[1]
            out.append((label, tuple(p)))
    return out


def _read_scalismo(path, text):
    doc = _load_json(path, text)
    hint = ('; expected Scalismo landmark JSON: [{"id": "label", "coordinates": [x, y, z]}, '
            '...]')
    f = "landmark file " + path
    if not isinstance(doc, list):
        raise LandmarkError(f + ": the top level is not a JSON array" + hint)
    out = []
    for i, lm in enumerate(doc):
        w = "%s entry %d" % (f, i)
        if not isinstance(lm, dict):
            raise LandmarkError(w + " is not an object" + hint)
        if "id" not in lm or "coordinates" not in lm:
            raise LandmarkError(w + ' lacks "id" or "coordinates"' + hint)
        label, c = lm["id"], lm["coordinates"]
        if not isinstance(label, str):
            raise LandmarkError(w + ': "id" is not a string' + hint)
        if not isinstance(c, list) or len(c) != 3 or not all(_is_num(v) for v in c):
            raise LandmarkError("%s ('%s'): \"coordinates\" is not an array of 3 numbers%s"
                                % (w, label, hint))
        out.append((label, tuple(float(v) for v in c)))
    return out


def _read_pp(path, text):
    f = "landmark file " + path
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise LandmarkError("%s line %d: invalid XML: %s" % (f, e.position[0], e))
    if root.tag != "PickedPoints":
        raise LandmarkError("%s: the root element is <%s>, expected <PickedPoints> (MeshLab "
                            "picked points)" % (f, root.tag))
    out = []
    for p in root.findall("point"):
        where = "%s <point>" % f
        name = p.get("name")
        if name is None:
            raise LandmarkError(where + " has no name attribute; name every picked point")
        if (p.get("active") or "").strip(_WS) == "0":
            continue  # unticked in MeshLab's PickPoints: not used
        xyz = []
        for a in "xyz":
            v = p.get(a)
            if v is None:
                raise LandmarkError("%s ('%s') has no %s attribute" % (where, name, a))
            xyz.append(_number(v, "%s ('%s') attribute %s" % (where, name, a)))
        out.append((name, tuple(xyz)))
    return out


_READERS = {"mrk.json": _read_slicer_json, "fcsv": _read_fcsv, "json": _read_scalismo,
            "pp": _read_pp, "csv": _read_csv}


def read_landmarks(path):
    """{label: (x, y, z)} (mm, mesh frame, file order) from a landmark file of any format."""
    fmt = landmark_format(path)
    items = _READERS[fmt](path, _read_text(path))
    _validate(items, "landmark file %s (%s)" % (path, FORMAT_NAMES[fmt]))
    return dict(items)


def _items_of(landmarks):
    items = list(landmarks.items()) if hasattr(landmarks, "items") else list(landmarks)
    out = []
    for label, p in items:
        try:
            p = tuple(float(v) for v in p)
        except (TypeError, ValueError):
            raise LandmarkError("landmark '%s': the position is not 3 numbers" % (label,))
        out.append((label, p))
    return out


def _r(v):
    return repr(float(v))


def write_landmarks(path, landmarks):
    """Write {label: (x, y, z)} (or (label, xyz) pairs) in the format of the extension."""
    fmt = landmark_format(path)
    items = _items_of(landmarks)
    _validate(items, "landmarks to write to %s" % path)
    if fmt == "mrk.json":
        doc = {"@schema": SLICER_SCHEMA,
               "markups": [{"type": "Fiducial", "coordinateSystem": "LPS",
                            "coordinateUnits": "mm",
                            "controlPoints": [{"id": str(i + 1), "label": label,
                                               "position": list(p),
                                               "positionStatus": "defined"}
                                              for i, (label, p) in enumerate(items)]}]}
        text = json.dumps(doc, indent=1, ensure_ascii=False) + "\n"
    elif fmt == "json":
        text = json.dumps([{"id": label, "coordinates": list(p)} for label, p in items],
                          indent=1, ensure_ascii=False) + "\n"
    elif fmt == "fcsv":
        lines = ["# Markups fiducial file version = 4.11", "# CoordinateSystem = LPS",
                 "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID"]
        for i, (label, p) in enumerate(items):
            lines.append("%d,%s,%s,%s,0,0,0,1,1,1,0,%s,," % (i + 1, _r(p[0]), _r(p[1]), _r(p[2]),
                                                             _csv_field(label)))
        text = "\n".join(lines) + "\n"
    elif fmt == "pp":
        root = ET.Element("PickedPoints")
        doc = ET.SubElement(root, "DocumentData")
        ET.SubElement(doc, "DataFileName", name="")
        ET.SubElement(doc, "templateName", name="")
        for label, p in items:
            e = ET.SubElement(root, "point")
            e.set("x", _r(p[0]))
            e.set("y", _r(p[1]))
            e.set("z", _r(p[2]))
            e.set("active", "1")
            e.set("name", label)
        ET.indent(root, space=" ")
        text = "<!DOCTYPE PickedPoints>\n" + ET.tostring(root, encoding="unicode") + "\n"
    else:
        lines = ["label,x,y,z"] + ["%s,%s,%s,%s" % (_csv_field(label), _r(p[0]), _r(p[1]),
                                                    _r(p[2])) for label, p in items]
        text = "\n".join(lines) + "\n"
    _write_atomic(path, text)


def _write_atomic(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp-", dir=folder)
    except OSError as e:
        raise LandmarkError("writing landmark file %s: cannot create a temporary file (%s); "
                            "check that the folder exists and is writable" % (path, e.strerror))
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise LandmarkError("writing landmark file %s failed (%s)" % (path, e.strerror))
