// Plain mesh types shared by every algorithm of LigamentCore. Units: millimetres.
#pragma once

#include <Eigen/Core>

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ligament
{

using Vec3 = Eigen::Vector3d;

/// A triangle surface: vertex positions and triangles as vertex-index triples.
struct TriMesh
{
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;

  std::size_t numPoints() const { return points.size(); }
  std::size_t numTriangles() const { return triangles.size(); }
};

/// A linear tetrahedral mesh.
struct TetMesh
{
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
};

/// Thrown for bad user input. The message says what is wrong, with which input, and what to
/// do; the vtkAlgorithm layer turns it into vtkErrorMacro output, the tools into exit codes.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Thrown when an algorithm fails on valid-looking input (for example TetGen gives up).
class AlgorithmError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Progress callback: fraction in [0,1]. May be empty.
using ProgressFn = std::function<void(double)>;

} // namespace ligament
