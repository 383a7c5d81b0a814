"""A subject's output folder: written as a hidden partial sibling, renamed into place when
complete; partial folders of killed runs removed (see ligament_modeling.pipeline)."""

import json
import os
import shutil

from .ligaments import InputError


def _prepare_output(output_dir):
    """Check that output_dir can be written and create its partial sibling folder. Returns
    (final path, partial path). Nothing is written into output_dir itself."""
    out = os.path.abspath(output_dir)
    parent, name = os.path.split(out)
    if not name:
        raise InputError("output folder %r has no name" % output_dir)
    if os.path.exists(out) and not os.path.isdir(out):
        raise InputError("output %s exists and is not a folder" % out)
    try:
        os.makedirs(parent, exist_ok=True)
    except OSError as e:
        raise InputError("output folder %s cannot be written: cannot create %s (%s)"
                         % (out, parent, e.strerror))
    if not os.access(parent, os.W_OK | os.X_OK) or (os.path.isdir(out)
                                                    and not os.access(out, os.W_OK | os.X_OK)):
        raise InputError("output folder %s cannot be written (no write permission in %s); "
                         "choose another --output" % (out, parent if not os.path.isdir(out)
                                                      else out))
    _remove_stale_partials(parent, name)
    partial = os.path.join(parent, ".%s.partial-%d" % (name, os.getpid()))
    if os.path.exists(partial):
        shutil.rmtree(partial)
    try:
        os.mkdir(partial)
    except OSError as e:
        raise InputError("output folder %s cannot be written: %s (%s)"
                         % (out, partial, e.strerror))
    return out, partial


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_stale_partials(parent, name):
    """Remove .<name>.partial-<pid> folders left by killed runs (pid no longer running)."""
    prefix = ".%s.partial-" % name
    for entry in os.listdir(parent):
        if entry.startswith(prefix):
            try:
                pid = int(entry[len(prefix):])
            except ValueError:
                continue
            if pid != os.getpid() and not _pid_alive(pid):
                shutil.rmtree(os.path.join(parent, entry), ignore_errors=True)


def _commit_output(partial, out):
    """Rename the finished partial folder into place (replacing an older result)."""
    old = None
    if os.path.exists(out):
        old = "%s.old-%d" % (os.path.join(os.path.dirname(out), "." + os.path.basename(out)),
                             os.getpid())
        os.replace(out, old)
    os.replace(partial, out)
    if old:
        shutil.rmtree(old, ignore_errors=True)


def _complete(folder):
    try:
        with open(os.path.join(folder, "run.json"), "r", encoding="utf-8") as f:
            return json.load(f).get("status") == "ok"
    except (OSError, ValueError):
        return False
