// The order in which the CDT receives the deployed nodes: along a Hilbert curve over the points'
// bounding box, in biased randomised insertion rounds (BRIO, Amenta, Choi & Rote 2003) as CGAL's
// spatial_sort does, but with integer curve keys and a radix sort: linear work instead of CGAL's
// median splits (O(n log n) comparisons, 8-10% of mesh2d's time at 1M triangles). The CDT of the
// same points is the same whatever the order (up to the diagonal of cocircular quads); the order
// only decides how fast each point is located and how many flips its insertion takes.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::mesh2d {

// Bits per axis of the Hilbert curve's grid over the bounding box: 2^14 cells a side, about ten
// cells per node spacing at 5M triangles on a uniform field. Points in one cell keep their input
// order (for deployed rows: along the row). With the round in the top 4 bits the key is 32 bits.
inline constexpr int hilbert_bits = 14;

// Index along the Hilbert curve of order `bits` of the cell (x, y), 0 <= x, y < 2^bits, bits <= 16.
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits = hilbert_bits);

// A point with its index in the input.
struct OrderedPoint {
  Vec2 position;
  std::uint32_t index = 0;
};

// The BRIO round of point `index` among `count` points, 0 first: from a hash of the index, so the
// same input gives the same order everywhere. The last round holds about 3/4 of the points, each
// earlier round about 1/4 of what the later ones hold, the first at most 16 (as CGAL's).
int brio_round_count(std::size_t count);
std::uint32_t brio_round(std::size_t index, int rounds);

// Sorts (key << 32 | index) items by key, stably (equal keys keep index order).
void sort_by_key(std::vector<std::uint64_t>& items);

// The points position(0..count-1) in insertion order: round by round, each along the Hilbert
// curve. Non-finite points are kept (at the start of their round) for the caller to reject.
template <class Position>
std::vector<OrderedPoint> insertion_order(std::size_t count, Position&& position, bool brio = true) {
  std::vector<OrderedPoint> out;
  if (count == 0) return out;
  BoundingBox box;
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2 p = position(i);
    if (std::isfinite(p.x) && std::isfinite(p.y)) box.add(p);
  }
  if (box.empty()) box.add({0, 0});
  const std::uint32_t cells = std::uint32_t{1} << hilbert_bits;
  const double extent = box.largest_extent();
  const double scale = extent > 0 ? cells / extent : 0.0;
  auto cell = [&](double v, double lo) -> std::uint32_t {
    const double c = (v - lo) * scale;
    if (!(c >= 0)) return 0;  // also NaN
    return c >= cells ? cells - 1 : static_cast<std::uint32_t>(c);
  };
  const int rounds = brio ? brio_round_count(count) : 1;
  std::vector<std::uint64_t> items(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2 p = position(i);
    const std::uint32_t key = (brio_round(i, rounds) << (2 * hilbert_bits)) | hilbert_index(cell(p.x, box.min.x), cell(p.y, box.min.y));
    items[i] = (static_cast<std::uint64_t>(key) << 32) | static_cast<std::uint32_t>(i);
  }
  sort_by_key(items);
  out.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = static_cast<std::uint32_t>(items[k]);
    out[k] = {position(i), i};
  }
  return out;
}

}  // namespace offsetmesh::mesh2d
