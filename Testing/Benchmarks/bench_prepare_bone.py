"""Benchmark: PrepareBone on a dense CT bone, the manske radius ControlSample1_R (35,847
vertices, open at the cut), to about 3,000 vertices, with both resolution methods: isotropic
remeshing (the default; dense meshes are first coarsened by edge collapse) and decimation
(Garland-Heckbert edge collapse). Timed as the bare vtkAlgorithm update (Modified(); Update())
in this process, minimum of the repeats (median in parentheses); the report's numbers
(vertices, Hausdorff distance to the repaired bone, open edges) are printed with them.

Run:  cmake --build <build> --target bench_prepare_bone
or:   LIGAMENT_PLUGIN=<build>/lib/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so \\
      LIGAMENT_BONE_DATA=<src>/Data/bones PYTHONPATH=<src>/Python:<src>/Testing/Python \\
      pvpython --force-offscreen-rendering Testing/Benchmarks/bench_prepare_bone.py [repeats (5)]
Exit status 1 if a run fails or ends outside 2,400..3,600 vertices.
"""

import statistics
import sys

import ligament_modeling as lm

lm.load_plugin()
from bench_common import machine, read_manske, update_times  # noqa: E402
from ligament_testing import producer  # noqa: E402
from paraview import simple  # noqa: E402


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    return a.GetValue(0)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    print("machine: " + machine())
    bone = read_manske("ControlSample1_R_Radius_Mesh.vtp")
    src = producer(bone)
    print("input: ControlSample1_R_Radius_Mesh.vtp, %d vertices, %d triangles" % (
        bone.GetNumberOfPoints(), bone.GetNumberOfCells()))
    status = 0
    for method, label in ((1, "isotropic remeshing"), (2, "decimation")):
        proxy = simple.PrepareBone(Input=src, BoneType=0, ResolutionMethod=method)
        alg = proxy.GetClientSideObject()
        times = update_times(alg, repeats)
        out = alg.GetOutput()
        n = out.GetNumberOfPoints()
        if n == 0 or not 2400 <= n <= 3600:
            status = 1
        print("PrepareBone (%s) 35,847 -> %d vertices: %.3f s (median %.3f s), Hausdorff %.3f mm, "
              "mean distance %.3f mm, %d open edges, length %.1f mm" % (
                  label, n, min(times), statistics.median(times),
                  field(out, "HausdorffDistance"), field(out, "MeanDistance"),
                  field(out, "BoundaryEdges"), field(out, "BoneLength")))
    print("load average after: %.2f" % __import__("os").getloadavg()[0])
    sys.exit(status)


if __name__ == "__main__":
    main()
