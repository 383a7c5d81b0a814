"""LigamentModeling: Python side of the ParaView plugin.

Units are millimetres throughout. Use from pvpython or pvbatch::

    import ligament_modeling as lm
    lm.load_plugin()            # loads the built LigamentModeling plugin
    from paraview.simple import LigamentSheet, ExtrudeLigament, ...
"""

import contextlib
import os

__all__ = ["plugin_path", "load_plugin", "project_root", "LigamentError", "Interrupted",
           "update", "fetch", "local_pipelines", "observer", "install_signal_handlers",
           "restore_signal_handlers", "raise_if_interrupted"]

# True inside local_pipelines(): update() and fetch() run the VTK pipeline of this process
# alone (piece 0 of 1), not ParaView's parallel update (piece = rank, data information
# gathered over all ranks).
_LOCAL = [False]


@contextlib.contextmanager
def local_pipelines():
    """Within this block, update() and fetch() compute the whole data set on this process,
    independently of the other MPI ranks of `pvbatch --symmetric`: ParaView's own update
    would ask each rank for its piece (our filters compute on piece 0 only) and gather data
    information collectively (a rank working alone would wait forever). Used by the cohort
    runner, which gives every rank its own subjects. Without MPI it changes nothing."""
    old = _LOCAL[0]
    _LOCAL[0] = True
    try:
        yield
    finally:
        _LOCAL[0] = old


class LigamentError(RuntimeError):
    """A LigamentModeling step failed; the message says what, with which input, what to do."""


class Interrupted(LigamentError):
    """SIGTERM / SIGINT during a run (the partial output is removed); exit status 130."""


# ----------------------------------------------------------------------------------------
# SIGTERM / SIGINT. Python runs a signal handler at the next bytecode of the main thread. If
# VTK is executing a filter, that bytecode is often inside one of our VTK observers (a
# warning or error callback), and an exception raised there is printed by VTK and dropped:
# the run would go on. So the handler defers while an observer is on the stack and
# update() / fetch() / the writers raise the pending interruption once VTK has returned.

_OBSERVER_CODES = set()
_PENDING_SIGNAL = [None]


def observer(function):
    """Mark a Python function that VTK calls (AddObserver): a signal that arrives while it
    runs is deferred to raise_if_interrupted() instead of being lost inside VTK."""
    _OBSERVER_CODES.add(function.__code__)
    return function


def _in_observer(frame):
    while frame is not None:
        if frame.f_code in _OBSERVER_CODES:
            return True
        frame = frame.f_back
    return False


def raise_if_interrupted():
    """Raise Interrupted for a signal that arrived inside a VTK observer."""
    signum = _PENDING_SIGNAL[0]
    if signum is not None:
        _PENDING_SIGNAL[0] = None
        raise Interrupted("interrupted by signal %d" % signum)


def _on_signal(signum, frame):
    if _in_observer(frame):
        _PENDING_SIGNAL[0] = signum
        return
    raise Interrupted("interrupted by signal %d" % signum)


def install_signal_handlers():
    """SIGTERM/SIGINT raise Interrupted (so that partial outputs are removed). Returns the
    previous handlers for restore_signal_handlers()."""
    import signal
    old = {}
    for sig in (signal.SIGTERM, signal.SIGINT):
        try:
            old[sig] = signal.signal(sig, _on_signal)
        except (ValueError, OSError):  # not the main thread
            pass
    return old


def restore_signal_handlers(old):
    import signal
    for sig, h in old.items():
        signal.signal(sig, h if h is not None else signal.SIG_DFL)


def project_root():
    """The source tree this package belongs to."""
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def plugin_path():
    """Path of the built plugin: $LIGAMENT_PLUGIN, else the default build folder."""
    env = os.environ.get("LIGAMENT_PLUGIN")
    if env:
        return env
    build = os.environ.get("LIGAMENT_BUILD_DIR", os.path.join(project_root(), "build"))
    return os.path.join(build, "lib", "paraview-5.11", "plugins", "LigamentModeling",
                        "LigamentModeling.so")


_loaded = False


def load_plugin():
    """Load the LigamentModeling plugin into the running pvpython/pvbatch session."""
    global _loaded
    if _loaded:
        return
    path = plugin_path()
    if not os.path.exists(path):
        raise LigamentError(
            "LigamentModeling plugin not found at %s: build it first (./setup.sh) or set "
            "LIGAMENT_PLUGIN to the built LigamentModeling.so" % path)
    from paraview import simple
    # Register the filters in paraview.simple itself, so `from paraview.simple import *`
    # and `simple.LigamentSheet(...)` both see them.
    simple.LoadPlugin(path, remote=False, ns=vars(simple))
    _loaded = True


def update(proxy, what=None):
    """Update a pipeline proxy and raise LigamentError with the filter's own message if it
    (or anything upstream) reported a VTK error. paraview.simple only logs such errors; the
    command-line tools and tests use this so that a failure is an exception and an exit code.
    Works in the builtin session of pvpython and pvbatch (also under MPI). `proxy` may be an
    output port (paraview.simple.OutputPort(proxy, n)): its proxy is updated."""
    from paraview import servermanager
    messages = []

    @observer
    def on_error(obj, event, data=None):
        messages.append(str(data) if data is not None else obj.GetClassName())

    from vtkmodules.util.vtkConstants import VTK_STRING
    on_error.CallDataType = VTK_STRING  # receive the message text
    observed = []
    # Observe the proxy and all its upstream proxies.
    stack, seen = [proxy], set()
    while stack:
        p = stack.pop()
        if id(p) in seen or p is None:
            continue
        seen.add(id(p))
        obj = p.GetClientSideObject()
        for o in _error_sources(obj):
            observed.append((o, o.AddObserver("ErrorEvent", on_error)))
        for name in p.ListProperties():
            prop = p.GetProperty(name)
            if isinstance(prop, servermanager.InputProperty):
                for i in range(len(prop)):
                    stack.append(prop[i])
    try:
        if _LOCAL[0]:
            proxy.GetClientSideObject().UpdatePiece(0, 1, 0)
        else:
            proxy.UpdatePipeline()
    finally:
        for obj, tag in observed:
            obj.RemoveObserver(tag)
    raise_if_interrupted()
    if messages:
        label = what or proxy.GetXMLLabel()
        # the executive's "Algorithm ... returned failure for request" only says that some
        # algorithm failed: report the algorithm's own message when there is one
        specific = [m for m in messages if "returned failure for request" not in m]
        raise LigamentError("%s failed: %s" % (label, _strip_vtk_prefix((specific or
                                                                          messages)[0])))
    return proxy


def _error_sources(obj):
    """The VTK objects whose ErrorEvents belong to a proxy's algorithm `obj`: the algorithm,
    its executive (the pipeline's own errors: a required input port left unconnected, an
    input of the wrong data type), and the inner reader or writer of ParaView's wrappers
    (vtkFileSeriesReader, vtkParallelSerialWriter), which report errors on themselves."""
    out = []
    if obj is None:
        return out
    out.append(obj)
    if hasattr(obj, "GetExecutive") and obj.GetExecutive() is not None:
        out.append(obj.GetExecutive())
    for getter in ("GetWriter", "GetReader"):
        inner = getattr(obj, getter)() if hasattr(obj, getter) else None
        if inner is not None and hasattr(inner, "AddObserver"):
            out.append(inner)
    return out


def _strip_vtk_prefix(message):
    """'ERROR: In file, line N\nvtkClass (0x...): text' -> 'text'."""
    import re
    m = re.search(r"\(0x[0-9a-fA-F]+\):\s*(.*)", message, re.S)
    return (m.group(1) if m else message).strip()


def fetch(proxy, what=None, port=None):
    """update() then return the data object of output `port` (builtin session); by default
    the proxy's own port (0, or n for paraview.simple.OutputPort(proxy, n))."""
    from paraview import servermanager
    if port is None:
        port = getattr(proxy, "Port", 0) or 0
    update(proxy, what)
    if _LOCAL[0]:
        out = proxy.GetClientSideObject().GetOutputDataObject(port)
        copy = out.NewInstance()
        copy.ShallowCopy(out)
        return copy
    return servermanager.Fetch(proxy, idx=port)
