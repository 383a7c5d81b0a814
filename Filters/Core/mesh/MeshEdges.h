// Hash keys of triangle-mesh edges (vertex indices >= 0, < 2^32) for the edge maps of the
// surface checks and of bone preparation.
#pragma once

#include <algorithm>
#include <cstdint>

namespace ligament
{

/// The edge {a, b} whatever its direction.
inline std::uint64_t edgeKey(int a, int b)
{
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

/// The halfedge a -> b.
inline std::uint64_t directedEdgeKey(int a, int b)
{
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
    static_cast<std::uint64_t>(static_cast<std::uint32_t>(b));
}

} // namespace ligament
