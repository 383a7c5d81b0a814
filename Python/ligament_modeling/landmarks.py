"""Landmark files through the plugin's Landmark Reader / Landmark Writer (pvpython / pvbatch,
builtin or connected to a pvserver). The formats and their rules are the C++ ones
(Filters/Core/io/LandmarkIO.cxx; docs/LandmarkFiles.md), chosen by the extension:

    .mrk.json  3D Slicer markups JSON      .fcsv  Slicer fiducial CSV
    .json      Scalismo landmarks          .pp    MeshLab picked points
    .csv       label,x,y,z with that header

Units are mm; Slicer files stating RAS are converted to LPS on reading; numbers are written
round-trip exact; writes are atomic (the writer's temporary file + rename). This module is
only the glue between those filters and Python dicts::

    read_landmarks(path)          -> {label: (x, y, z)} in file order
    write_landmarks(path, dict)   (or (label, xyz) pairs)
    save_landmarks(path, proxy)   a labelled point set straight from a pipeline proxy

Errors raise LandmarkError (a ligament_modeling.LigamentError) with the filter's message,
which names the file, the line or field, and what to do.
"""

import os

from . import LigamentError

__all__ = ["read_landmarks", "write_landmarks", "save_landmarks", "landmark_format",
           "LandmarkError", "FORMATS"]

FORMATS = ("mrk.json", "fcsv", "json", "pp", "csv")


class LandmarkError(LigamentError):
    """A landmark file is missing, malformed or holds invalid landmarks."""


def landmark_format(path):
    """'mrk.json', 'fcsv', 'json', 'pp' or 'csv' from the extension (case-insensitive), else
    None."""
    low = path.lower()
    for ext in FORMATS:
        if low.endswith("." + ext):
            return ext
    return None


def _simple():
    from . import load_plugin
    load_plugin()
    from paraview import simple
    return simple


def labelled_points(data):
    """{label: (x, y, z)} of a point set with a string point array Label, in point order."""
    arr = data.GetPointData().GetAbstractArray("Label")
    return {arr.GetValue(i): tuple(data.GetPoint(i)) for i in range(data.GetNumberOfPoints())}


def read_landmarks(path):
    """{label: (x, y, z)} (mm, mesh frame, file order) from a landmark file of any format,
    read by the plugin's LandmarkReader."""
    from . import fetch
    simple = _simple()
    reader = simple.LandmarkReader(FileName=path)
    try:
        data = fetch(reader, "reading landmarks %s" % path)
    except LigamentError as e:
        raise LandmarkError(_filter_message(e))
    finally:
        simple.Delete(reader)
    return labelled_points(data)


def save_landmarks(path, proxy):
    """Write the labelled points of a pipeline proxy (string point array Label) with the
    plugin's LandmarkWriter, in the format of the extension."""
    from . import _LOCAL, update
    from paraview import servermanager
    _simple()
    if _LOCAL[0]:   # every MPI rank its own subject (local_pipelines)
        from .files import write_local
        try:
            return write_local(os.path.abspath(path), proxy, "LandmarkWriter")
        except LigamentError as e:
            raise LandmarkError(_filter_message(e))
    pxm = servermanager.ProxyManager().SMProxyManager
    writer = servermanager._getPyProxy(pxm.NewProxy("writers", "LandmarkWriter"))
    writer.SMProxy.UnRegister(None)
    writer.Input = proxy   # before FileName: a writer without input complains
    writer.FileName = os.path.abspath(path)
    try:
        update(writer, "writing landmarks %s" % path)
    except LigamentError as e:
        raise LandmarkError(_filter_message(e))
    finally:
        from paraview import simple
        simple.Delete(writer)
    return path


def write_landmarks(path, landmarks):
    """Write {label: (x, y, z)} (or (label, xyz) pairs) in the format of the extension."""
    from .ligaments import landmark_polydata, producer
    items = list(landmarks.items()) if hasattr(landmarks, "items") else list(landmarks)
    points = []
    for label, p in items:
        try:
            points.append(tuple(float(v) for v in p))
        except (TypeError, ValueError):
            raise LandmarkError("landmark '%s': the position is not 3 numbers" % (label,))
        if len(points[-1]) != 3:
            raise LandmarkError("landmark '%s': the position is not 3 numbers" % (label,))
    simple = _simple()
    src = producer(simple, landmark_polydata([l for l, _ in items], points))
    try:
        return save_landmarks(path, src)
    finally:
        simple.Delete(src)


def _filter_message(error):
    """'reading landmarks X failed: <the filter's message>' -> the filter's message."""
    text = str(error)
    head, sep, rest = text.partition(" failed: ")
    return rest if sep and head.startswith(("reading landmarks", "writing landmarks")) else text
