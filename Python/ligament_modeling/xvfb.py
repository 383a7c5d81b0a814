"""Run a command with a private virtual X display (Xvfb), for ParaView renders on machines
without a display (the report's images, the GUI tests).

Unlike `xvfb-run -a`, which looks for a free display number by checking lock files and so can
hand the same number to two runs started at once ("bad X server connection"), the X server
here chooses its display itself (`Xvfb -displayfd`: it takes the first number whose socket it
can bind) and tells us which one, so any number of runs can start together.

    python3 -m ligament_modeling.xvfb [--screen 1600x1200x24] -- COMMAND [ARGS...]

Exit status: the command's; 127 when Xvfb is missing or does not start.
"""

import os
import subprocess
import sys

__all__ = ["XvfbError", "run"]


class XvfbError(RuntimeError):
    """Xvfb is missing or did not start."""


def _start(screen, timeout):
    import shutil
    import select
    exe = shutil.which("Xvfb")
    if not exe:
        raise XvfbError("Xvfb is not installed (Debian package xvfb): it gives ParaView an X "
                        "display to render into on a machine without one")
    r, w = os.pipe()
    try:
        proc = subprocess.Popen([exe, "-displayfd", str(w), "-screen", "0", screen, "-nolisten",
                                 "tcp", "-noreset"], pass_fds=(w,), stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE)
    finally:
        os.close(w)
    text = b""
    try:
        while not text.endswith(b"\n"):
            ready, _, _ = select.select([r], [], [], timeout)
            chunk = os.read(r, 64) if ready else b""
            if not chunk:
                proc.kill()
                err = proc.communicate()[1].decode(errors="replace").strip()
                raise XvfbError("Xvfb did not start within %g s%s" % (
                    timeout, (": " + err.splitlines()[-1]) if err else ""))
            text += chunk
    finally:
        os.close(r)
    return proc, ":" + text.decode().strip()


def run(cmd, screen="1600x1200x24", env=None, timeout=30.0):
    """Run cmd (a list) with DISPLAY set to a new Xvfb; returns its exit status. The X
    server is stopped afterwards, also when the command fails or is interrupted."""
    proc, display = _start(screen, timeout)
    try:
        child_env = dict(os.environ if env is None else env, DISPLAY=display)
        return subprocess.call(cmd, env=child_env)
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    screen = "1600x1200x24"
    if argv[:1] == ["--screen"] and len(argv) > 1:
        screen, argv = argv[1], argv[2:]
    if argv[:1] == ["--"]:
        argv = argv[1:]
    if not argv:
        print("usage: python3 -m ligament_modeling.xvfb [--screen WxHxD] -- COMMAND [ARGS...]",
              file=sys.stderr)
        return 2
    try:
        return run(argv, screen)
    except XvfbError as e:
        print("xvfb: error: %s" % e, file=sys.stderr)
        return 127


if __name__ == "__main__":
    sys.exit(main())
