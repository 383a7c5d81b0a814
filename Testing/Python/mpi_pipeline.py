"""Run by CTest under `mpirun -np 2 pvbatch --symmetric`: the filters run in ParaView's parallel
engine without errors; piece 0 holds the whole result (the filters are not data parallel), the
other ranks' pieces are empty; the FE writers write the file once (from piece 0)."""

import os

import numpy as np

import ligament_modeling as lm
from ligament_testing import check, close, cylinder, landmarks, polydata, producer, run_main, setup


def main():
    simple = setup()
    from paraview import servermanager as sm
    rank = sm.vtkProcessModule.GetProcessModule().GetPartitionId()
    a = producer(polydata(*cylinder(0, 8.0, 100, 96, 200)))
    b = producer(polydata(*cylinder(30, 7.0, 100, 96, 200, np.pi)))
    lms = producer(landmarks({"P_R": (8, 0, 55), "D_R": (8, 0, 45),
                              "P_U": (23, 0, 55), "D_U": (23, 0, 45)}))
    sheet = simple.LigamentSheet(BoneA=a, BoneB=b, Landmarks=lms, BoneALandmark1="P_R",
                                 BoneALandmark2="D_R", BoneBLandmark1="P_U", BoneBLandmark2="D_U")
    solid = simple.ExtrudeLigament(Input=sheet, Thickness=1.3)
    lm.update(solid)
    local = solid.GetClientSideObject().GetOutputDataObject(0)
    if rank == 0:
        check(local.GetNumberOfPoints() == 240, "rank 0: %d points" % local.GetNumberOfPoints())
        close(local.GetFieldData().GetArray("Volume").GetValue(0), 10.0 * 15.0 * 1.3, 1e-6, "volume")
    else:
        check(local.GetNumberOfPoints() == 0, "rank %d should hold an empty piece" % rank)
    if rank == 0:  # data information is gathered to the root
        info = solid.GetDataInformation()
        check(info.GetNumberOfPoints() == 240, "gathered point count %d" % info.GetNumberOfPoints())
    tets = simple.TetrahedralizeLigament(Input=solid)
    lm.update(tets)
    out = os.path.join(os.environ.get("LIGAMENT_TEST_TMP", "."), "mpi_cb.feb")
    if rank == 0 and os.path.exists(out):
        os.remove(out)
    lm.update(simple.CreateWriter(out, tets))
    if rank == 0:
        text = open(out).read()
        n = tets.GetClientSideObject().GetOutputDataObject(0).GetNumberOfCells()
        check(text.count("<elem id=") == n, "the .feb holds %d elements, the mesh %d"
              % (text.count("<elem id="), n))
    print("rank %d ok" % rank)


run_main(main)
