"""Report of an evaluation: renders, plots and report.md / report.html.

    pvbatch Python/ligament_report.py --evaluation EVAL --output REPORT [--loo LOO.csv]

EVAL is the output folder of ligament_evaluate.py (results.json, tables, distances/). Writes
into REPORT (atomically): <subject>[_<condition>]_render.png (bones, landmarks, ligaments
coloured by their distance to the truth, with a colour bar), distances_boxplot.png,
landmark_errors.png, report.md and report.html (the tables beside the paper's values).

Rendering needs an X display; without DISPLAY the tool runs itself again under pvbatch
--force-offscreen-rendering with a private Xvfb display (ligament_modeling.xvfb, package xvfb). --no-render writes
only the plots and the text.

Exit status: 0 done; 1 rendering or plotting failed; 2 bad arguments or missing inputs.
"""

import argparse
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

from ligament_modeling import report  # noqa: E402

WRAPPED = "LIGAMENT_REPORT_XVFB"


def log(message):
    print("[report] %s" % message, flush=True)


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="pvbatch Python/ligament_report.py",
        description="Renders (bones, landmarks, ligaments coloured by distance to the truth), "
                    "error plots and report.md / report.html from an evaluation folder.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--evaluation", required=True, help="folder written by ligament_evaluate.py")
    ap.add_argument("--output", required=True, help="folder for the report (created)")
    ap.add_argument("--loo", help="CSV with a column error_mm of leave-one-out landmark errors")
    ap.add_argument("--title", default="Ligament modelling report")
    ap.add_argument("--note", action="append", default=[], help="a line for the report's top")
    ap.add_argument("--notes-file", help="Markdown file inserted after the title")
    ap.add_argument("--size", type=int, nargs=2, default=[1200, 900], metavar=("W", "H"),
                    help="render size in pixels")
    ap.add_argument("--no-render", action="store_true", help="plots and text only")
    return ap.parse_args(argv)


def needs_display(args):
    return not args.no_render and not os.environ.get("DISPLAY") and not os.environ.get(WRAPPED)


def rerun_under_xvfb(argv):
    """Run this tool again under pvbatch with a private Xvfb display
    (ligament_modeling.xvfb); returns its exit status."""
    from ligament_modeling import xvfb
    pvbatch = shutil.which("pvbatch")
    if not pvbatch:
        raise report.ReportError("rendering needs an X display: DISPLAY is not set and pvbatch "
                                 "is missing (install paraview, or use --no-render)")
    env = dict(os.environ, **{WRAPPED: "1"})
    cmd = [pvbatch, "--force-offscreen-rendering", os.path.abspath(__file__)] + list(argv)
    log("no DISPLAY: rendering under pvbatch with a private Xvfb display")
    try:
        return xvfb.run(cmd, env=env)
    except xvfb.XvfbError as e:
        raise report.ReportError("rendering needs an X display: DISPLAY is not set and %s "
                                 "(or use --no-render)" % e)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parse_args(argv)
    from ligament_modeling.cli import run_tool
    status = run_tool("report", check_args, args)
    if status == 0 and needs_display(args):
        child = []   # the child's exit status (it prints its own messages)
        status = run_tool("report", lambda: child.append(rerun_under_xvfb(argv)))
        return child[0] if status == 0 else status
    if status == 0:
        status = run_tool("report", job, args)
    if status == 0:
        log("finished")
    return status


def check_args(args):
    if not os.path.isdir(args.evaluation):
        raise report.ReportError("evaluation folder not found: %s" % args.evaluation)
    if args.loo and not os.path.isfile(args.loo):
        raise report.ReportError("--loo: file not found: %s" % args.loo)
    if args.notes_file and not os.path.isfile(args.notes_file):
        raise report.ReportError("--notes-file: file not found: %s" % args.notes_file)


def job(args):
    sections = []
    if args.notes_file:
        with open(args.notes_file, encoding="utf-8") as f:
            sections.append(f.read().splitlines())
    out = report.make_report(args.evaluation, args.output, args.loo, args.title, args.note,
                             tuple(args.size), not args.no_render, extra_sections=sections,
                             progress=log)
    log("wrote %s in %s" % (", ".join(sorted(out["files"])), args.output))


if __name__ == "__main__":
    status = main()
    if status:
        sys.exit(status)
