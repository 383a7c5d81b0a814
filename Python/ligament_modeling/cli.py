"""Exit statuses and error printing shared by the command-line tools (Python/ligament_*.py).

Exit status: 0 success; 1 a step failed (LigamentError); 2 bad arguments or input
(InputError, DefinitionError, LandmarkError, argparse); 130 interrupted (SIGINT/SIGTERM).
Messages go to stderr as ``[<tool>] error: <message>``. On success the tools return without
sys.exit, because pvbatch under MPI must finalize."""

import sys

from . import LigamentError

__all__ = ["run_tool", "numbers", "EXIT_OK", "EXIT_FAILED", "EXIT_INPUT", "EXIT_INTERRUPTED"]

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def numbers(text, kind=int):
    """argparse type: comma-separated numbers, e.g. "10,15,20,30"."""
    import argparse
    try:
        return [kind(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError("expected comma-separated numbers, got %r" % text)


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
