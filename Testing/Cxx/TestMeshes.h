// Shared by the C++ tests: analytic test geometry (exact areas, volumes and normals known) and
// a helper to catch the message of an InputError.
#pragma once

#include "Mesh.h"

#include <cmath>
#include <string>

namespace ligament
{
namespace testing
{

/// Flat grid sheet over [x0,x1] x [y0,y1] at height z, nx x ny cells, normals +z.
inline TriMesh gridSheet(double x0, double x1, double y0, double y1, double z, int nx, int ny)
{
  TriMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.points.emplace_back(x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, z);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      m.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      m.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  return m;
}

/// Square grid over [x0,x1] x [y0,y1] at height z with n x n cells.
inline TriMesh gridSheet(double x0, double x1, double y0, double y1, double z, int n)
{
  return gridSheet(x0, x1, y0, y1, z, n, n);
}

/// nx x ny grid of size w x h in the z = 0 plane.
inline TriMesh gridSheet(int nx, int ny, double w, double h)
{
  return gridSheet(0.0, w, 0.0, h, 0.0, nx, ny);
}

/// Cylindrical patch of radius R (angle span a, height h), normals pointing outward.
inline TriMesh cylinderPatch(double R, double a, double h, int nu, int nv)
{
  TriMesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
    {
      const double t = a * i / nu;
      m.points.emplace_back(R * std::cos(t), R * std::sin(t), h * j / nv);
    }
  auto id = [&](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
    {
      m.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      m.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  return m;
}

/// Connects the `nz` + 1 rings of `nt` points already in `m` (ring k, point i at k nt + i,
/// counter-clockwise seen from +z, rings going up) into a closed, outward tube capped by fans
/// to the poles `bottomPole` and `topPole`, which are appended.
inline void closeRings(TriMesh& m, int nt, int nz, const Vec3& bottomPole, const Vec3& topPole)
{
  auto id = [&](int i, int k) { return k * nt + (i % nt); };
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nt; ++i)
    {
      m.triangles.push_back({ id(i, k), id(i + 1, k), id(i + 1, k + 1) });
      m.triangles.push_back({ id(i, k), id(i + 1, k + 1), id(i, k + 1) });
    }
  const int bottom = static_cast<int>(m.points.size());
  m.points.push_back(bottomPole);
  const int top = static_cast<int>(m.points.size());
  m.points.push_back(topPole);
  for (int i = 0; i < nt; ++i)
  {
    m.triangles.push_back({ bottom, id(i + 1, 0), id(i, 0) });
    m.triangles.push_back({ top, id(i, nz), id(i + 1, nz) });
  }
}

/// Closed cylinder around the z axis through (cx, 0), radius r, z in [0, h], with `nt`
/// vertices around (one column at angle `phase`) and `nz` + 1 rings; capped by fans; outward.
inline TriMesh cylinder(double cx, double r, double h, int nt, int nz, double phase = 0.0)
{
  TriMesh m;
  for (int k = 0; k <= nz; ++k)
    for (int i = 0; i < nt; ++i)
    {
      const double t = phase + 2 * M_PI * i / nt;
      m.points.emplace_back(cx + r * std::cos(t), r * std::sin(t), h * k / nz);
    }
  closeRings(m, nt, nz, Vec3(cx, 0, 0), Vec3(cx, 0, h));
  return m;
}

/// A bone-like closed surface along z in [0, length]: `nz` + 1 rings of `nt` vertices plus a
/// pole at each end, outward. The centreline bows in x (bow * sin(pi z / length)), the
/// elliptical section (semi-axes 1 : 0.75) widens towards z = 0 (a distal flare of `flare`
/// times the shaft radius `r`) and, less, at the top (a head of 0.4 r), and carries a ridge
/// of height `ridge` off the -x direction, so that the three principal axes are distinct and
/// no rotation or reflection other than the identity maps the shape onto itself.
inline TriMesh boneLike(double length, double r, double bow, double flare, double ridge,
  int nt = 32, int nz = 60)
{
  TriMesh m;
  for (int k = 0; k <= nz; ++k)
  {
    const double z = length * k / nz;
    const double u = z / length;
    const double scale =
      r * (1.0 + flare * std::exp(-u * u / 0.02) + 0.4 * std::exp(-(1 - u) * (1 - u) / 0.01));
    const double cx = bow * std::sin(M_PI * u);
    for (int i = 0; i < nt; ++i)
    {
      const double t = 2 * M_PI * i / nt;
      const double c = std::cos(t - M_PI + 0.6);
      const double bump = c > 0 ? ridge * std::pow(c, 8) * std::sin(M_PI * u) : 0.0;
      m.points.emplace_back(
        cx + (scale + bump) * std::cos(t), 0.75 * (scale + bump) * std::sin(t), z);
    }
  }
  closeRings(m, nt, nz, Vec3(0, 0, -0.3 * r), Vec3(bow * std::sin(M_PI), 0, length + 0.3 * r));
  return m;
}

/// The message of the InputError that f() throws, or "<no InputError>".
template <class F>
std::string messageOf(F&& f)
{
  try
  {
    f();
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "<no InputError>";
}

inline bool contains(const std::string& s, const std::string& w)
{
  return s.find(w) != std::string::npos;
}

} // namespace testing
} // namespace ligament
