// A large grid survives the round trip in both encodings; the DISABLED_ case measures the 1M-node
// write and read, text and binary:
//   build-*/bin/formats_test --gtest_also_run_disabled_tests --gtest_filter='*MillionNode*'
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "formats/grid_file.hpp"
#include "tests/formats/format_samples.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

// An n x n node structured grid of the unit square, two CCW triangles per cell, slightly perturbed
// coordinates so that every double has 17 significant digits.
Grid structured_grid(int n) {
  Grid g = perturbed_square_grid(n);
  g.materials = {{1, "tissue"}, {2, "tumour"}};
  g.regions = {{1, "outside"}, {2, "inside"}};
  g.groups = {{1, "skin"}};
  g.triangle_material.resize(g.triangles.size());
  g.triangle_region.resize(g.triangles.size());
  for (std::size_t t = 0; t < g.triangles.size(); ++t) g.triangle_material[t] = g.triangle_region[t] = 1 + int(t % 2);
  // The four sides (node i + n j): every border edge is a boundary edge.
  for (int i = 0; i + 1 < n; ++i) {
    g.boundary_edges.push_back({i, i + 1, 1});
    g.boundary_edges.push_back({n * (n - 1) + i, n * (n - 1) + i + 1, 1});
    g.boundary_edges.push_back({n * i, n * (i + 1), 1});
    g.boundary_edges.push_back({n * i + n - 1, n * (i + 1) + n - 1, 1});
  }
  return g;
}

void round_trip(int n, bool report, Encoding encoding) {
  const Grid a = structured_grid(n);
  const char* name = encoding == Encoding::binary ? "binary" : "text";
  const std::string path = scratch_dir("formats_grid_large_" + std::to_string(n) + "_" + name) + "/grid.json";
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  write_grid_file(path, a, encoding);
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  const Grid b = read_grid_file(path);
  const auto t2 = std::chrono::steady_clock::now();
  const std::clock_t c2 = std::clock();
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_TRUE(a.nodes == b.nodes);
  EXPECT_TRUE(a.triangles == b.triangles);
  EXPECT_TRUE(a.triangle_material == b.triangle_material);
  if (report) {
    std::printf("%s: grid %zu nodes, %zu triangles, %.1f MB: write %.2f s (cpu %.2f s), read %.2f s (cpu %.2f s)\n", name, a.nodes.size(),
                a.triangles.size(), double(std::filesystem::file_size(path)) / 1e6, std::chrono::duration<double>(t1 - t0).count(),
                double(c1 - c0) / CLOCKS_PER_SEC, std::chrono::duration<double>(t2 - t1).count(), double(c2 - c1) / CLOCKS_PER_SEC);
    if (encoding == Encoding::text) {
      // For comparison: the plain nlohmann tree of the same file (what the reader falls back to).
      const std::clock_t c3 = std::clock();
      const Json plain = read_json_file(path);
      std::printf("plain nlohmann parse of the same file: cpu %.2f s\n", double(std::clock() - c3) / CLOCKS_PER_SEC);
    }
  }
  std::filesystem::remove(path);
}

TEST(GridFile, LargeRoundTripIsExact) { round_trip(150, false, Encoding::text); }
TEST(GridFile, LargeBinaryRoundTripIsExact) { round_trip(150, false, Encoding::binary); }

TEST(GridFile, DISABLED_MillionNodeWriteAndRead) {
  round_trip(1000, true, Encoding::text);
  round_trip(1000, true, Encoding::binary);
}

}  // namespace
}  // namespace offsetmesh::test
