"""LigamentModeling: Python side of the ParaView plugin.

Units are millimetres throughout. Use from pvpython or pvbatch::

    import ligament_modeling as lm
    lm.load_plugin()            # loads the built LigamentModeling plugin
    from paraview.simple import LigamentSheet, ExtrudeLigament, ...
"""

import contextlib
import os

__all__ = ["plugin_path", "load_plugin", "project_root", "LigamentError", "Interrupted",
           "update", "fetch", "local_pipelines", "local_output", "is_remote", "status_text",
           "observer", "install_signal_handlers", "restore_signal_handlers",
           "raise_if_interrupted"]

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


_loaded = [None]   # the connection the plugin was loaded for


def active_connection():
    """paraview.servermanager's active connection (None before paraview.simple is used)."""
    from paraview import servermanager
    return servermanager.ActiveConnection


def is_remote():
    """True when this pvpython is connected to a pvserver (simple.Connect(host, port)): the
    pipeline objects live in the server process, the client holds proxies only."""
    conn = active_connection()
    return conn is not None and bool(conn.IsRemote())


def load_plugin():
    """Load the LigamentModeling plugin into the running session: into this process for the
    builtin session of pvpython / pvbatch, on the server (remote=True; its proxy definitions
    come to the client with it) when connected to a pvserver. The path ($LIGAMENT_PLUGIN or
    the default build folder) is the server's: a local test server shares this file system."""
    from paraview import simple   # creates the builtin session unless connected
    conn = active_connection()
    if _loaded[0] is conn:
        return
    path = plugin_path()
    remote = is_remote()
    if not remote and not os.path.exists(path):
        raise LigamentError(
            "LigamentModeling plugin not found at %s: build it first (./setup.sh) or set "
            "LIGAMENT_PLUGIN to the built LigamentModeling.so" % path)
    # Register the filters in paraview.simple itself, so `from paraview.simple import *`
    # and `simple.LigamentSheet(...)` both see them.
    simple.LoadPlugin(path, remote=remote, ns=vars(simple))
    if remote and not hasattr(simple, "LigamentSheet"):
        raise LigamentError("the server could not load the LigamentModeling plugin %s (see "
                            "the pvserver's output); give the server's path of the built "
                            "LigamentModeling.so in LIGAMENT_PLUGIN" % path)
    _loaded[0] = conn


def _local_object(proxy):
    """The VTK object of a proxy in this process. Builtin sessions only (pvpython, pvbatch,
    also `pvbatch --symmetric` under MPI, where every rank holds its own objects): the MPI
    cohort's local pipelines, the error / warning observers and in-memory producers need it.
    Connected to a pvserver the objects live on the server: callers take the remote path
    (ErrorText / WarningText, servermanager.Fetch, programmable sources) instead."""
    if is_remote():
        raise LigamentError("internal: %s has no object in this process when connected to a "
                            "pvserver" % proxy.GetXMLName())
    return proxy.GetClientSideObject()


def local_output(proxy, port=0):
    """The output data object of `proxy` in this process (builtin sessions: under MPI this
    rank's own result, e.g. rank 0's gathered shape model), no copy, no update."""
    return _local_object(proxy).GetOutputDataObject(port)


def _upstream(proxy):
    """The proxy (an output port: its proxy) and every proxy upstream of it."""
    from paraview import servermanager
    out, stack, seen = [], [proxy], set()
    while stack:
        p = stack.pop()
        if p is None:
            continue
        if id(p.SMProxy) in seen:
            continue
        seen.add(id(p.SMProxy))
        out.append(p)
        for name in p.ListProperties():
            prop = p.GetProperty(name)
            if isinstance(prop, servermanager.InputProperty):
                for i in range(len(prop)):
                    stack.append(prop[i])
    return out


def status_text(proxy, name):
    """The information-only string property `name` ("ErrorText" or "WarningText") of a plugin
    proxy after its last update, "" when empty, None when the proxy has no such property.
    The plugin's filters set them on the server, so this works builtin and remote."""
    sm = getattr(proxy, "SMProxy", None)
    if sm is None or sm.GetProperty(name) is None:
        return None
    sm.UpdatePropertyInformation()
    prop = sm.GetProperty(name)
    return prop.GetElement(0) if prop.GetNumberOfElements() else ""


def update(proxy, what=None, warnings=None):
    """Update a pipeline proxy and raise LigamentError with the filter's own message if it
    (or anything upstream) reported an error. paraview.simple only logs such errors; the
    command-line tools and tests use this so that a failure is an exception and an exit code.
    `proxy` may be an output port (paraview.simple.OutputPort(proxy, n)): its proxy is updated.
    warnings: a list that receives the proxy's own warnings (then not printed as console WARN
    lines).

    Builtin session (pvpython, pvbatch, also under MPI): ErrorEvent / WarningEvent observers
    on the VTK objects (the algorithms, their executives, the inner readers and writers of
    ParaView's wrappers). Connected to a pvserver: the plugin proxies' ErrorText / WarningText
    properties, read after the update (ParaView's own readers and writers have none: their
    failures show as empty outputs or missing files, which the callers check)."""
    upstream = _upstream(proxy)
    messages, warned = [], []
    if is_remote():
        _update_remote(proxy, upstream, messages, warned)
    else:
        _update_observed(proxy, upstream, messages, warned if warnings is not None else None)
    raise_if_interrupted()
    if warnings is not None:
        warnings += [_strip_vtk_prefix(w) for w in warned]
    if messages:
        label = what or proxy.GetXMLLabel()
        # the executive's "Algorithm ... returned failure for request" only says that some
        # algorithm failed: report the algorithm's own message when there is one
        specific = [m for m in messages if "returned failure for request" not in m]
        raise LigamentError("%s failed: %s" % (label, _strip_vtk_prefix((specific or
                                                                          messages)[0])))
    return proxy


def _update_remote(proxy, upstream, messages, warned):
    """Update on the server. Errors: the ErrorText of every upstream plugin proxy; warnings:
    the proxy's WarningText. Where a proxy has no such property (ParaView's own readers and
    writers; a plugin built before they existed) the server's error and warning messages,
    which the client session receives and passes to its vtkOutputWindow during the update,
    stand in (warnings: those of the proxy's own VTK class)."""
    from vtkmodules.vtkCommonCore import vtkOutputWindow
    from vtkmodules.util.vtkConstants import VTK_STRING
    forwarded = {"ErrorEvent": [], "WarningEvent": []}

    @observer
    def on_message(obj, event, data=None):
        forwarded[event].append(str(data) if data is not None else "")

    on_message.CallDataType = VTK_STRING
    # A round trip to the server first: messages it sent before this update (e.g. while a
    # proxy was being set up) reach the client now, printed but not taken for this update's.
    _server_round_trip()
    window = vtkOutputWindow.GetInstance()
    tags = [window.AddObserver(e, on_message) for e in forwarded]
    try:
        proxy.UpdatePipeline()
    finally:
        for t in tags:
            window.RemoveObserver(t)
    texts = [status_text(p, "ErrorText") for p in upstream]
    messages += [t for t in texts if t]
    if not messages:
        messages += forwarded["ErrorEvent"]
    own = status_text(upstream[0], "WarningText")
    if own is not None:
        warned += [w for w in own.split("\n") if w.strip()]
    else:
        cls = upstream[0].SMProxy.GetVTKClassName() or ""
        warned += [w for w in forwarded["WarningEvent"] if cls and ("%s (0x" % cls) in w]


def _server_round_trip():
    """A request the server answers (its information): everything it sent before arrives
    first."""
    from paraview import servermanager
    from paraview.modules.vtkRemotingCore import vtkPVServerInformation, vtkPVSession
    servermanager.ActiveConnection.Session.GatherInformation(
        vtkPVSession.DATA_SERVER, vtkPVServerInformation(), 0)


def _update_observed(proxy, upstream, messages, warned):
    """Builtin update with ErrorEvent observers on every upstream VTK object (and WarningEvent
    on the proxy's own algorithm when `warned` is a list)."""
    @observer
    def on_error(obj, event, data=None):
        messages.append(str(data) if data is not None else obj.GetClassName())

    @observer
    def on_warning(obj, event, data=None):
        warned.append(str(data) if data is not None else "warning")

    from vtkmodules.util.vtkConstants import VTK_STRING
    on_error.CallDataType = VTK_STRING  # receive the message text
    on_warning.CallDataType = VTK_STRING
    observed = []
    for p in upstream:
        for o in _error_sources(_local_object(p)):
            observed.append((o, o.AddObserver("ErrorEvent", on_error)))
    if warned is not None:
        own = _local_object(upstream[0])
        observed.append((own, own.AddObserver("WarningEvent", on_warning)))
    try:
        if _LOCAL[0]:
            _local_object(upstream[0]).UpdatePiece(0, 1, 0)
        else:
            proxy.UpdatePipeline()
    finally:
        for obj, tag in observed:
            obj.RemoveObserver(tag)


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


def fetch(proxy, what=None, port=None, warnings=None):
    """update() then return a copy of the data object of output `port` in this process; by
    default the proxy's own port (0, or n for paraview.simple.OutputPort(proxy, n)).
    servermanager.Fetch (builtin and remote); inside local_pipelines() this process's own
    result (every MPI rank its own subject)."""
    from paraview import servermanager
    if port is None:
        port = getattr(proxy, "Port", 0) or 0
    update(proxy, what, warnings)
    if _LOCAL[0]:
        out = local_output(proxy, port)
        copy = out.NewInstance()
        copy.ShallowCopy(out)
        return copy
    return servermanager.Fetch(proxy, idx=port)
