"""Replays a ParaView Python trace in pvbatch and saves the results (used by
test_trace_replay.py): pvbatch trace_replay.py TRACE DEMO_DIR OUT.npz SOURCE [SOURCE ...]

The trace is exec'd as ParaView's GUI would play it back, after loading the plugin; the
placeholder LIGAMENT_DEMO_DIR in it is replaced by DEMO_DIR (the committed trace is
independent of the checkout's location). For every named SOURCE (registration name) the
points and cells of its output (every block of a multiblock) go to OUT.npz."""

import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import ligament_modeling as lm


def leaves(data):
    if data.IsA("vtkMultiBlockDataSet"):
        out = []
        for i in range(data.GetNumberOfBlocks()):
            out.append((data.GetMetaData(i).Get(data.NAME()), data.GetBlock(i)))
        return out
    return [("", data)]


def arrays_of(name, data):
    out = {}
    for block, d in leaves(data):
        key = "%s/%s" % (name, block)
        out[key + "/points"] = vtk_to_numpy(d.GetPoints().GetData()).astype(float)
        cells = d.GetPolys() if d.IsA("vtkPolyData") else d.GetCells()
        out[key + "/cells"] = vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    return out


def main(argv):
    trace, demo, out, names = argv[0], argv[1], argv[2], argv[3:]
    lm.load_plugin()
    from paraview import simple
    code = open(trace).read().replace("LIGAMENT_DEMO_DIR", demo)
    exec(compile(code, trace, "exec"), {"__name__": "__main__"})
    result = {}
    for n in names:
        src = simple.FindSource(n)
        if src is None:
            raise RuntimeError("the trace made no source %r" % n)
        result.update(arrays_of(n, lm.fetch(src, n)))
    np.savez(out, **result)
    print("replayed %s: %d arrays" % (trace, len(result)))


if __name__ == "__main__":
    main(sys.argv[1:])
