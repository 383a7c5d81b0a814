"""Atomic file writing for the command-line tools (pvpython / pvbatch).

Every file is first written under a temporary name in its own folder (``.<name>.tmp-<pid>``)
and then renamed with os.replace, so a reader never sees a half-written file and an
interrupted run leaves no file under the final name::

    from ligament_modeling.files import write_text, save_data
    write_text("out/metrics.csv", text)
    save_data(simple, "out/CB_sheet.vtp", sheet_proxy)        # VTK XML, inline binary

Connected to a pvserver, save_data's writer proxy writes on the server; the temporary file is
checked and renamed by this process, so the server and the client must see the same file
system at the same paths (a local pvserver, or a shared file system); so must write_text.
"""

import contextlib
import os
import re

from . import (LigamentError, _LOCAL, _local_object, fetch, observer, raise_if_interrupted,
               update)

__all__ = ["tmp_name", "atomic_path", "make_output_folder", "write_text", "save_atomic",
           "save_data",
           "writer_for"]


def tmp_name(path):
    """The temporary sibling name of path: same folder, hidden, with the pid."""
    folder, name = os.path.split(os.path.abspath(path))
    base, ext = os.path.splitext(name)
    return os.path.join(folder, ".%s.tmp-%d%s" % (base, os.getpid(), ext))


def make_output_folder(path, error=LigamentError, what="output folder"):
    """Create the folder `path` (and parents) and check it is writable; raises `error` (e.g.
    an InputError class) with a message naming it as `what` otherwise. Returns the absolute
    path."""
    out = os.path.abspath(path)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise error("cannot create the %s %s: %s" % (what, out, e.strerror))
    if not os.access(out, os.W_OK):
        raise error("%s %s is not writable" % (what, out))
    return out


@contextlib.contextmanager
def atomic_path(path, error=LigamentError, check=True):
    """The one temporary-file-then-rename of the package: yields the temporary name of path
    (tmp_name); when the block ends normally (and, with check, the file is there and not
    empty) it is renamed to path with os.replace; the temporary file never outlives the
    block. Connected to a pvserver the server writes the file: this rename needs the server
    and this process to see the same file system (module docstring)."""
    tmp = tmp_name(path)
    try:
        yield tmp
        if check and (not os.path.isfile(tmp) or os.path.getsize(tmp) == 0):
            raise error("writing %s failed (no output written)" % path)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_text(path, text):
    """Write text (UTF-8, \\n line ends) atomically."""
    with atomic_path(path, check=False) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
    return path


# Writers used inside local_pipelines() (see _save_local): extension -> writer proxy name.
LOCAL_WRITERS = {"feb": "FEBioWriter", "inp": "AbaqusWriter"}
LOCAL_XML = ("vtp", "vtu")


def _extension(path):
    return os.path.splitext(path)[1].lstrip(".").lower()


def _save_local(path, tmp, proxy, props, writer_name=None):
    """Inside local_pipelines(): write this process's whole output with a plain VTK writer
    (VTK XML in inline binary mode, the plugin's FE writer, or the plugin writer proxy
    `writer_name`), not ParaView's writer factory, which would choose a parallel writer (one
    piece per MPI rank) from gathered data information, nor a writer proxy's update, which
    under MPI is ParaView's parallel one."""
    data = fetch(proxy, "writing %s" % os.path.basename(path))
    ext = _extension(path)
    messages = []

    @observer
    def on_error(obj, event, text=None):
        messages.append(str(text))
    from vtkmodules.util.vtkConstants import VTK_STRING
    on_error.CallDataType = VTK_STRING
    if ext in LOCAL_XML and writer_name is None:
        from vtkmodules.vtkIOXML import vtkXMLDataSetWriter
        writer, wproxy = vtkXMLDataSetWriter(), None
        writer.SetDataModeToBinary()
    elif writer_name or ext in LOCAL_WRITERS:
        from paraview import servermanager
        writer_name = writer_name or LOCAL_WRITERS[ext]
        sm = servermanager.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager() \
            .NewProxy("writers", writer_name)
        if sm is None:
            raise LigamentError("no %s for %s: load the LigamentModeling plugin"
                                % (writer_name, path))
        wproxy = servermanager._getPyProxy(sm)
        sm.UnRegister(None)
        writer = _local_object(wproxy)   # local pipelines: builtin sessions only
        # the input first: setting a property updates the writer's pipeline information,
        # which without an input is an error ("Input port 0 ... has 0 connections")
        writer.SetInputData(data)
        names = wproxy.ListProperties()
        for key, value in props.items():
            if key in names:
                wproxy.SetPropertyWithName(key, value)
        wproxy.SetPropertyWithName("FileName", tmp)  # the plugin's classes have no Python
        wproxy.UpdateVTKObjects()                    # wrapping: set through the proxy
    else:
        raise LigamentError("no writer for %s inside local pipelines (have: %s)"
                            % (path, ", ".join(LOCAL_XML + tuple(LOCAL_WRITERS))))
    tag = writer.AddObserver("ErrorEvent", on_error)
    try:
        if wproxy is None:
            writer.SetInputData(data)
            writer.SetFileName(tmp)
        ok = writer.Write()
    finally:
        writer.RemoveObserver(tag)
        if wproxy is not None:
            from paraview import simple
            simple.Delete(wproxy)
    raise_if_interrupted()
    if messages or not ok:
        from . import _strip_vtk_prefix
        raise LigamentError("writing %s failed: %s" % (
            os.path.basename(path), _strip_vtk_prefix(messages[0]) if messages else "the writer failed"))


def write_local(path, proxy, writer_name, **props):
    """Inside local_pipelines(): the plugin writer `writer_name` (e.g. LandmarkWriter, which
    writes atomically itself) on this process's whole output of proxy, straight to path."""
    _save_local(path, path, proxy, props, writer_name)
    return path


def save_atomic(path, save, error=LigamentError):
    """Call save(tmp) with a temporary name in path's folder, check that it wrote something,
    then rename it to path (atomic_path). Returns path."""
    with atomic_path(path, error) as tmp:
        save(tmp)
    return path


def save_data(simple, path, proxy, xml=True, **props):
    """Write proxy's output into a temporary name in the same folder, then os.replace.
    XML files in inline binary mode; props are set on the writer where it has them. The
    writer proxy runs where the data is (this process, or the pvserver)."""
    if _LOCAL[0]:
        return save_atomic(path, lambda tmp: _save_local(path, tmp, proxy, props))
    with atomic_path(path) as tmp:
        writer = simple.CreateWriter(tmp, proxy)
        if writer is None:
            raise LigamentError("no ParaView writer for %s" % path)
        try:
            names = writer.ListProperties()
            if xml:
                writer.DataMode = "Binary"
            for key, value in props.items():
                if key in names:
                    writer.SetPropertyWithName(key, value)
            update(writer, "writing %s" % os.path.basename(path))
        finally:
            simple.Delete(writer)
    return path


def writer_for(proxy, path):
    """Does ParaView have a writer for this proxy's data and the extension of path?"""
    if _LOCAL[0]:
        return _extension(path) in LOCAL_XML + tuple(LOCAL_WRITERS)
    from paraview import servermanager
    factory = servermanager.vtkSMProxyManager.GetProxyManager().GetWriterFactory()
    factory.UpdateAvailableWriters()
    types = factory.GetSupportedFileTypes(proxy.SMProxy, 0) or ""
    ext = os.path.splitext(path)[1].lstrip(".")
    return re.search(r"\*\.%s\b" % re.escape(ext), types, re.I) is not None
