"""Build an atlas of statistical shape models from a folder of training bones and landmarks.

    pvpython Python/ligament_build_atlas.py --training DIR --output DIR [options]

Training folder: meshes <subject>_<side>_<bone>.<ext> (ext .vtp .vtk .stl .ply .obj, in mm;
side left/right or L/R) and their landmarks <subject>_<side>_<bone>_landmarks.<fmt> (.csv
label,x,y,z; .mrk.json, .fcsv (3D Slicer); .json (Scalismo); .pp (MeshLab); .vtp with a string
point array Label). One PCA model per bone and side (BuildShapeModel) -> <bone>_<side>.h5
(Statismo) and atlas.json; a bone with one side only serves the other side mirrored.
See docs/Pipeline.md.

Exit status: 0 atlas written; 1 a step failed; 2 bad arguments or input (message on stderr).
"""

import sys

from ligament_modeling import cli, pipeline
from ligament_modeling.ligaments import InputError


def parse_args(argv):
    ap = cli.parser("ligament_build_atlas",
                    "Build one statistical shape model per bone and side from training meshes "
                    "and landmark files, and the atlas.json describing them.")
    ap.add_argument("--training", required=True,
                    help="folder of <subject>_<side>_<bone>.<ext> meshes and "
                         "<subject>_<side>_<bone>_landmarks.<fmt> files")
    ap.add_argument("--output", required=True, help="atlas folder (created)")
    ap.add_argument("--definition", default=None,
                    help="ligament definition JSON whose landmarks every training file must "
                         "have (default Data/iom_definition.json)")
    ap.add_argument("--bones", default=None, help="comma-separated bones to build (default all)")
    ap.add_argument("--modes", type=int, default=None,
                    help="number of PCA modes kept (BuildShapeModel NumberOfModes; default all)")
    ap.add_argument("--rank", type=int, default=pipeline.DEFAULT_MODEL_OPTIONS["Rank"],
                    help="low-rank basis of the registration model (BuildShapeModel Rank)")
    ap.add_argument("--iterations", type=cli.numbers,
                    default=pipeline.DEFAULT_MODEL_OPTIONS["IterationCounts"],
                    help="L-BFGS iterations per registration stage, comma-separated "
                         "(BuildShapeModel IterationCounts)")
    cli.add_threads_argument(ap, "threads (BuildShapeModel NumberOfThreads; default all)")
    ap.add_argument("--pool-sides", action="store_true",
                    help="one model per bone from both sides: the bones of the less frequent "
                         "side mirrored into the other (twice the shapes); it serves the other "
                         "side mirrored")
    cli.add_server_argument(ap)
    return ap.parse_args(argv)


def main(argv=None):
    args, status = cli.arguments(parse_args, argv)
    if args is None:
        return status
    options = {"Rank": args.rank, "IterationCounts": args.iterations}
    if args.modes is not None:
        if args.modes < 1:
            print("[atlas] error: --modes must be >= 1", file=sys.stderr)
            return cli.EXIT_INPUT
        options["NumberOfModes"] = args.modes
    if args.threads is not None:
        options["NumberOfThreads"] = args.threads

    def run():
        if args.rank < 1:
            raise InputError("--rank must be >= 1, got %d" % args.rank)
        if args.server:
            cli.connect(args.server)
            print("[atlas] pipelines on the pvserver %s" % args.server, flush=True)
        pipeline.build_atlas(args.training, args.output, definition=args.definition,
                             bones=args.bones, pool_sides=args.pool_sides, **options)
        print("[atlas] finished", flush=True)

    return cli.run_tool("atlas", run)


if __name__ == "__main__":
    status = main()
    if status:  # no sys.exit on success: pvbatch under MPI must finalize
        sys.exit(status)
