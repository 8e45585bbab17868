#include "tools/mesh2d/insertion_order.hpp"

#include <array>
#include <initializer_list>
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

namespace {
// Spreads the low 16 bits of v to the even bits.
std::uint32_t interleave_zeros(std::uint32_t v) {
  v = (v | (v << 8)) & 0x00FF00FFu;
  v = (v | (v << 4)) & 0x0F0F0F0Fu;
  v = (v | (v << 2)) & 0x33333333u;
  v = (v | (v << 1)) & 0x55555555u;
  return v;
}
}  // namespace

// The curve's orientation state of every level at once, by parallel prefix over the 16 bit levels
// (branch-free; the classic per-level loop with its data-dependent swaps cost 2.4% of mesh2d at 1M
// triangles). Equal to the per-level construction (insertion_order_test checks both).
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y, int bits) {
  x <<= 16 - bits;
  y <<= 16 - bits;
  std::uint32_t A, B, C, D;
  {
    const std::uint32_t a = x ^ y, b = 0xFFFFu ^ a, c = 0xFFFFu ^ (x | y), d = x & (y ^ 0xFFFFu);
    A = a | (b >> 1);
    B = (a >> 1) ^ a;
    C = ((c >> 1) ^ (b & (d >> 1))) ^ c;
    D = ((a & (c >> 1)) ^ (d >> 1)) ^ d;
  }
  for (int shift : {2, 4}) {
    const std::uint32_t a = A, b = B, c = C, d = D;
    A = (a & (a >> shift)) ^ (b & (b >> shift));
    B = (a & (b >> shift)) ^ (b & ((a ^ b) >> shift));
    C ^= (a & (c >> shift)) ^ (b & (d >> shift));
    D ^= (b & (c >> shift)) ^ ((a ^ b) & (d >> shift));
  }
  {
    const std::uint32_t a = A, b = B, c = C, d = D;
    C ^= (a & (c >> 8)) ^ (b & (d >> 8));
    D ^= (b & (c >> 8)) ^ ((a ^ b) & (d >> 8));
  }
  const std::uint32_t a = C ^ (C >> 1), b = D ^ (D >> 1);
  const std::uint32_t i0 = x ^ y, i1 = b | (0xFFFFu ^ (i0 | a));
  return ((interleave_zeros(i1) << 1) | interleave_zeros(i0)) >> (32 - 2 * bits);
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
