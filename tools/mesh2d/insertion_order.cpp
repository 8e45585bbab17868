#include "tools/mesh2d/insertion_order.hpp"

#include <array>
#include <utility>

namespace offsetmesh::mesh2d {

namespace {

// BRIO as CGAL's spatial_sort: rounds until a round would hold at most this many points; each
// round before the last holds this fraction of the points up to it.
constexpr double brio_smallest_round = 16;
constexpr double brio_round_ratio = 0.25;
constexpr int max_rounds = 15;  // the round takes 4 bits of the 32-bit key
// Radix sort digits over the 32-bit key (LSD, stable): 11 + 11 + 10 bits, 2048 counters (L1).
constexpr int radix_bits = 11;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits) {
  std::uint32_t d = 0;
  const std::uint32_t n = std::uint32_t{1} << bits;
  for (std::uint32_t s = n >> 1; s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant so that the sub-curves join end to start
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

int brio_round_count(std::size_t count) {
  int rounds = 1;
  for (double n = static_cast<double>(count); n * brio_round_ratio > brio_smallest_round && rounds < max_rounds; n *= brio_round_ratio)
    ++rounds;
  return rounds;
}

std::uint32_t brio_round(std::size_t index, int rounds) {
  // Each point climbs one round earlier with probability brio_round_ratio, at most to round 0.
  constexpr std::uint64_t threshold = static_cast<std::uint64_t>(brio_round_ratio * 0x1p32);
  std::uint64_t h = splitmix64(index);
  int level = 0;
  while (level < rounds - 1 && (h & 0xFFFFFFFFull) < threshold) {
    ++level;
    h = splitmix64(h);
  }
  return static_cast<std::uint32_t>(rounds - 1 - level);
}

void sort_by_key(std::vector<std::uint64_t>& items) {
  std::vector<std::uint64_t> buffer(items.size());
  constexpr std::size_t buckets = std::size_t{1} << radix_bits;
  for (int shift = 32; shift < 64; shift += radix_bits) {
    std::array<std::size_t, buckets> start{};
    for (std::uint64_t v : items) ++start[(v >> shift) & (buckets - 1)];
    std::size_t sum = 0;
    for (std::size_t& s : start) sum += std::exchange(s, sum);
    for (std::uint64_t v : items) buffer[start[(v >> shift) & (buckets - 1)]++] = v;
    items.swap(buffer);
  }
}

}  // namespace offsetmesh::mesh2d
