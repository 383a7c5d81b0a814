"""Bone checks before any work, through the plugin's Check Bone filter (vtkCheckBone: the
core's requireBoneSurface and boneMainAxis, Filters/Core/mesh): triangles present, finite
coordinates, millimetres (coordinates within 1e6 mm, largest extent 10..3000 mm, with the
metre / centimetre / micrometre advice). Builtin and remote sessions::

    from ligament_modeling.bones import check_bone
    size = check_bone(simple, reader, "BoneA (radius)", path)   # InputError if unusable
    size.max_extent, size.main_axis_length                        # mm
"""

from collections import namedtuple

__all__ = ["BoneSize", "check_bone", "main_axis_length"]

BoneSize = namedtuple("BoneSize", "max_extent main_axis_length")   # mm


def check_bone(simple, source, what, path=None):
    """Bad bones are bad input (InputError: exit 2, nothing written), found before any work.
    source: a pipeline proxy (or output port) of the bone surface, or a vtkPolyData (served
    by ligaments.producer). what, path: how the messages name the bone ("BoneA (radius)",
    its file). Returns BoneSize (MaxExtent, MainAxisLength of the filter's field data)."""
    import contextlib
    from . import LigamentError, fetch, is_remote, local_pipelines, status_text
    from .ligaments import InputError, producer
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    own = None
    if isinstance(source, vtkDataObject):   # in-memory data, not a proxy
        source = own = producer(simple, source)
    check = simple.CheckBone(Input=source, BoneName=" ".join(s for s in (what, path) if s))
    # the whole bone on every process (under MPI each rank checks it itself)
    whole = contextlib.nullcontext() if is_remote() else local_pipelines()
    try:
        try:
            with whole:
                data = fetch(check, "Check Bone %s" % what)
        except LigamentError as e:
            raise InputError(status_text(check, "ErrorText") or str(e)) from None
        fd = data.GetFieldData()
        return BoneSize(fd.GetArray("MaxExtent").GetValue(0),
                        fd.GetArray("MainAxisLength").GetValue(0))
    finally:
        simple.Delete(check)
        if own is not None:
            simple.Delete(own)


def main_axis_length(simple, source, what="bone"):
    """Extent of a bone along its principal axis (mm), by Check Bone."""
    return check_bone(simple, source, what).main_axis_length
