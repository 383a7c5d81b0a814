// A statistical shape model (PCA / low-rank Gaussian process model) over a reference
// triangle mesh, as in Statismo and Scalismo: shape(alpha) = mean + basis * diag(sqrt(var)) * alpha.
// Units: millimetres.
#pragma once

#include "Mesh.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ligament
{

/// A landmark carried by a model: a label and the reference point it is attached to.
struct ModelLandmark
{
  std::string label;
  int pointId = -1;     ///< reference vertex id
  Vec3 position = Vec3::Zero(); ///< as labelled on the reference (may be off the vertex)
};

struct ShapeModel
{
  TriMesh reference;            ///< topology (triangles) and the reference points
  Eigen::VectorXd mean;         ///< 3N, absolute coordinates, interleaved x0 y0 z0 x1 ...
  Eigen::MatrixXd basis;        ///< 3N x k, orthonormal columns
  Eigen::VectorXd variance;     ///< k, non-increasing, > 0
  double noiseVariance = 0;     ///< isotropic noise variance (mm^2)
  std::vector<ModelLandmark> landmarks;
  std::string buildTime;        ///< ISO 8601
  std::string builderName = "LigamentModeling";
  std::vector<std::pair<std::string, std::string>> builderParameters;

  int numberOfPoints() const { return static_cast<int>(mean.size() / 3); }
  int rank() const { return static_cast<int>(variance.size()); }

  /// mean + basis * diag(sqrt(variance)) * coefficients (missing coefficients are 0).
  Eigen::VectorXd instanceVector(const Eigen::VectorXd& coefficients) const
  {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(rank());
    c.head(std::min<Eigen::Index>(coefficients.size(), rank())) =
      coefficients.head(std::min<Eigen::Index>(coefficients.size(), rank()));
    return mean + basis * (variance.cwiseSqrt().cwiseProduct(c));
  }

  /// The mesh of an instance: reference triangles, instance points.
  TriMesh instance(const Eigen::VectorXd& coefficients) const
  {
    const Eigen::VectorXd v = instanceVector(coefficients);
    TriMesh m;
    m.triangles = reference.triangles;
    m.points.resize(static_cast<std::size_t>(numberOfPoints()));
    for (int i = 0; i < numberOfPoints(); ++i)
    {
      m.points[static_cast<std::size_t>(i)] = v.segment<3>(3 * i);
    }
    return m;
  }
};

} // namespace ligament
