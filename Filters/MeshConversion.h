// Conversions between VTK data sets and the plain meshes of LigamentCore, and the small
// pieces every LigamentModeling vtkAlgorithm shares (error guard, field-data helpers).
#pragma once

#include "BoneRefinement.h"
#include "Mesh.h"

#include <vtkAlgorithm.h>
#include <vtkSmartPointer.h>

#include <string>
#include <utility>
#include <vector>

class vtkDataSet;
class vtkFieldData;
class vtkPolyData;
class vtkPointSet;
class vtkUnstructuredGrid;
class vtkInformationVector;

namespace ligament
{
namespace vtk
{

/// Triangle surface from a vtkPolyData (polygons fan-triangulated, strips split; vertices and
/// lines ignored). Throws InputError naming `what` when the input is missing or not a surface.
TriMesh toTriMesh(vtkPolyData* input, const std::string& what);

/// Points of any point set (for landmark sets and similarity inputs).
std::vector<Vec3> toPoints(vtkPointSet* input, const std::string& what);

/// vtkPolyData with the mesh's points and triangles.
vtkSmartPointer<vtkPolyData> toPolyData(const TriMesh& mesh);

/// The refined copy of `input` (BoneRefinement): the original points with their point data,
/// the new ones with it interpolated in their triangle, the triangles with the cell data of
/// the triangle they are part of, the field data. The point array `LigamentContact` (1 at
/// every vertex in `contacts`, kept from an earlier refinement of the input, else 0) marks
/// where ligaments insert.
vtkSmartPointer<vtkPolyData> toRefinedPolyData(
  vtkPolyData* input, const RefinedSurface& refined, const std::vector<int>& contacts);

/// Landmarks: (label, position) pairs, in order.
using LabelledPoints = std::vector<std::pair<std::string, Vec3>>;

/// The one landmarks -> vtkPolyData conversion (LandmarkReader, TransferLandmarks,
/// PlaceLandmarksByPercentage, ShapeModelReader): double points, one vertex cell each and the
/// string point array Label; the filters add their own point arrays.
vtkSmartPointer<vtkPolyData> landmarksToPolyData(const LabelledPoints& landmarks);

/// The one vtkPointSet -> landmarks conversion: the points with their string point array
/// `Label` (empty for a missing or empty input); throws InputError naming `what` when the
/// array is missing or a label repeats.
LabelledPoints labelledPoints(vtkPointSet* ps, const std::string& what);

/// vtkUnstructuredGrid of VTK_TETRA cells.
vtkSmartPointer<vtkUnstructuredGrid> toUnstructuredGrid(const TetMesh& mesh);

/// Field-data helpers: one-tuple arrays of a double, an int or a string.
void addField(vtkFieldData* fd, const char* name, double value);
void addField(vtkFieldData* fd, const char* name, const std::string& value);
/// A one-tuple vtkIntArray (counts, ranks).
void addIntField(vtkFieldData* fd, const char* name, long long value);
/// A one-tuple, three-component field-data array (a point or a direction).
void addField(vtkFieldData* fd, const char* name, const Vec3& value);
/// Reads a one-tuple, three-component numeric field-data array (as addField writes it, for
/// example PrepareBone's LengthAxis and DistalEnd). False when absent, of another shape or
/// not finite.
bool readField(vtkFieldData* fd, const char* name, Vec3& value);

/// Appends `line` to a newline-separated `text` (WarningText).
inline void appendLine(std::string& text, const std::string& line)
{
  text += (text.empty() ? "" : "\n") + line;
}

/// Runs `body`, turning InputError / AlgorithmError / any std::exception into a VTK error on
/// `self` (shown in ParaView's Output Messages, raised in pvpython), the message in
/// `errorText` and a 0 return, so that a failing filter never crashes the application. Clears
/// `errorText` and `warningText` first (the ErrorText / WarningText of vtkLigamentAlgorithm
/// and vtkLigamentWriter, which call it).
template <class Body>
int runGuarded(vtkAlgorithm* self, std::string& errorText, std::string& warningText, Body&& body)
{
  errorText.clear();
  warningText.clear();
  try
  {
    return body();
  }
  catch (const std::exception& e)
  {
    errorText = e.what();
  }
  catch (...)
  {
    errorText = std::string(self->GetClassName()) + ": unexpected non-standard exception";
  }
  vtkErrorWithObjectMacro(self, << errorText);
  return 0;
}

/// LigamentModeling filters are not data parallel: a ligament needs whole bones. Under MPI
/// (pvbatch --symmetric), piece 0 asks every input for the whole data set and computes the
/// result; the other pieces are left empty. Call from RequestUpdateExtent.
int requestWholeInputs(vtkAlgorithm* self, vtkInformationVector** inputVector,
  vtkInformationVector* outputVector);

/// True when this execution is for a piece other than 0 (nothing to compute, see above).
bool isSecondaryPiece(vtkInformationVector* outputVector);

/// Reports progress on `self` from a LigamentCore progress callback; when the run was aborted
/// (self->GetAbortExecute(), e.g. ParaView's Abort), clears the flag and throws AlgorithmError
/// to stop the loop.
ProgressFn progressOf(vtkAlgorithm* self, double from = 0.0, double to = 1.0);

} // namespace vtk
} // namespace ligament
