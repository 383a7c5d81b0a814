"""Exit statuses and error printing shared by the command-line tools (Python/ligament_*.py).

Exit status: 0 success; 1 a step failed (LigamentError); 2 bad arguments or input
(InputError, DefinitionError, LandmarkError, argparse); 130 interrupted (SIGINT/SIGTERM).
Messages go to stderr as ``[<tool>] error: <message>``. On success the tools return without
sys.exit, because pvbatch under MPI must finalize."""

import sys

from . import LigamentError

__all__ = ["run_tool", "parser", "arguments", "numbers", "add_threads_argument",
           "add_server_argument", "connect", "progress_logger", "EXIT_OK", "EXIT_FAILED",
           "EXIT_INPUT", "EXIT_INTERRUPTED"]

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
EXIT_EPILOG = "Exit status: 0 ok, 1 a step failed, 2 bad arguments or input, 130 interrupted."


def parser(tool, description, epilog=EXIT_EPILOG, show_defaults=True):
    """The argparse parser of the command-line tool Python/<tool>.py: its prog as it is run
    (pvpython), `description`, the exit statuses (or `epilog`) after the options and, with
    show_defaults, each option's default in --help."""
    import argparse
    return argparse.ArgumentParser(
        prog="pvpython Python/%s.py" % tool, description=description, epilog=epilog,
        formatter_class=(argparse.ArgumentDefaultsHelpFormatter if show_defaults
                         else argparse.HelpFormatter))


def progress_logger(prefix):
    """The progress-line function of a tool: log(message) prints "[prefix] message" (flushed)."""
    def log(message):
        print("[%s] %s" % (prefix, message), flush=True)
    return log


def numbers(text, kind=int):
    """argparse type: comma-separated numbers, e.g. "10,15,20,30"."""
    import argparse
    try:
        return [kind(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError("expected comma-separated numbers, got %r" % text)


def arguments(parse_args, argv=None):
    """(parse_args(argv, default sys.argv[1:]), None), or (None, exit status) when argparse
    exits (--help: 0, bad arguments: 2)."""
    try:
        return parse_args(sys.argv[1:] if argv is None else argv), None
    except SystemExit as e:
        return None, e.code


def add_threads_argument(ap, help="threads per filter (default all)"):
    """--threads N: the filters' NumberOfThreads (default None: all)."""
    ap.add_argument("--threads", type=int, default=None, help=help)


def add_server_argument(ap):
    """--server HOST:PORT: run the tool's pipelines on a pvserver (ParaView's client-server
    mode) instead of in this process."""
    ap.add_argument("--server", metavar="HOST:PORT", default=None,
                    help="connect to a running pvserver (e.g. localhost:11111) and run the "
                         "filters there; the server loads the plugin from LIGAMENT_PLUGIN and "
                         "must see the same file system (input and output paths)")


def connect(server):
    """Connect this pvpython to the pvserver HOST:PORT (None: the builtin session) and load
    the plugin on it. Raises InputError when the address is malformed or nobody answers."""
    if not server:
        return
    from .ligaments import InputError
    host, sep, port = server.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise InputError("--server expects HOST:PORT, e.g. localhost:11111, got %r" % server)
    from paraview import simple
    try:
        conn = simple.Connect(host, int(port), timeout=30)
    except RuntimeError as e:
        conn, why = None, e
    else:
        why = "no answer"
    if conn is None:
        raise InputError("--server %s: cannot connect to a pvserver there (%s); start one "
                         "with `pvserver --server-port=%s`" % (server, why, port))
    from . import load_plugin
    load_plugin()


def run_tool(prefix, fn, *args):
    """Call fn(*args); map exceptions to an exit status with a message on stderr."""
    from .definition import DefinitionError
    from .landmarks import LandmarkError
    from .ligaments import InputError
    from .pipeline import Interrupted

    def err(message):
        print("[%s] error: %s" % (prefix, message), file=sys.stderr, flush=True)

    try:
        fn(*args)
    except (InputError, DefinitionError, LandmarkError) as e:
        err(e)
        return EXIT_INPUT
    except Interrupted as e:
        err(e)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        err("interrupted")
        return EXIT_INTERRUPTED
    except LigamentError as e:
        err(e)
        return EXIT_FAILED
    except Exception as e:  # a bug: say so, with the details for the report
        import traceback
        traceback.print_exc()
        err("internal error %s: %s (please report it with the lines above)"
            % (type(e).__name__, e))
        return EXIT_FAILED
    return EXIT_OK
