"""LigamentModeling: Python side of the ParaView plugin.

Units are millimetres throughout. Use from pvpython or pvbatch::

    import ligament_modeling as lm
    lm.load_plugin()            # loads the built LigamentModeling plugin
    from paraview.simple import LigamentSheet, ExtrudeLigament, ...
"""

import os

__all__ = ["plugin_path", "load_plugin", "project_root", "LigamentError"]


class LigamentError(RuntimeError):
    """A LigamentModeling step failed; the message says what, with which input, what to do."""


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
    simple.LoadPlugin(path, remote=False, ns=globals())
    _loaded = True
