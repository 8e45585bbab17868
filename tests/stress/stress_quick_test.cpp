// The CI subset of the stress suite: 40 random multiply connected domains (seeds 0..39: star and
// random-walk outers, holes, nested regions, resolutions 20..80), each meshed stage by stage and
// checked (conformity, holes empty, domain and region areas to 1e-9). scripts/stress runs 2,000.
#include <gtest/gtest.h>

#include <set>

#include "tests/stress/stress_check.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;

namespace {
constexpr int k_quick_domains = 40;
constexpr int k_chunk_domains = 10;
}

TEST(StressDomains, GeneratorIsReproducibleAndVaried) {
  std::set<int> resolutions;
  int with_holes = 0, with_inclusions = 0, walks = 0;
  for (int s = 0; s < 100; ++s) {
    const auto d = stress::make_domain(s);
    EXPECT_EQ(d.problem_json(), stress::make_domain(s).problem_json());
    EXPECT_GE(d.boundary_resolution, 20);
    EXPECT_LE(d.boundary_resolution, 80);
    EXPECT_GT(d.matrix_area(), 0);
    EXPECT_GT(signed_area(d.outer.points), 0);
    resolutions.insert(d.boundary_resolution);
    with_holes += !d.holes.empty();
    with_inclusions += !d.inclusions.empty();
    walks += d.kind == "walk";
    // Loops strictly apart: no vertex of one loop within the clearance of another loop.
    std::vector<const stress::StressPolygon*> loops{&d.outer};
    for (const auto* list : {&d.holes, &d.inclusions, &d.inclusion_holes})
      for (const auto& p : *list) loops.push_back(&p);
    for (std::size_t i = 0; i < loops.size(); ++i)
      for (std::size_t j = 0; j < loops.size(); ++j) {
        if (i == j) continue;
        const auto& q = loops[j]->points;
        for (const Vec2& p : loops[i]->points)
          for (std::size_t k = 0; k < q.size(); ++k)
            ASSERT_GT(point_segment_distance(p, q[k], q[(k + 1) % q.size()]), 0.99 * d.clearance) << "seed " << s;
      }
  }
  EXPECT_GT(resolutions.size(), 25u);
  EXPECT_GT(with_holes, 50);
  EXPECT_GT(with_inclusions, 40);
  EXPECT_EQ(walks, 50);
}

// Four chunks of ten seeds, one ctest test each, so that `ctest -j` spreads the subset over the
// cores (under the sanitizers the whole subset is the suite's slowest test).
class StressQuickChunk : public ::testing::TestWithParam<int> {};

TEST_P(StressQuickChunk, AllValid) {
  const int first = GetParam() * k_chunk_domains;
  const std::string work = test::scratch_dir("StressDomains.Quick." + std::to_string(GetParam()));
  int valid = 0;
  std::size_t triangles = 0;
  for (int s = first; s < first + k_chunk_domains; ++s) {
    const auto d = stress::make_domain(s);
    const auto r = stress::run_case(d, work + "/seed-" + std::to_string(s), test::bin_dir());
    EXPECT_TRUE(r.ok) << "seed " << s << " (" << d.kind << ", N " << d.boundary_resolution << ", " << d.holes.size()
                      << " holes, " << d.inclusions.size() << " inclusions): " << r.failed_stage << ": " << r.message
                      << "\n  reproduce: build/bin/stress_runner --bin build/bin --first " << s << " --count 1 --keep";
    valid += r.ok;
    triangles += r.triangles;
  }
  std::cout << "[stress] quick subset seeds " << first << ".." << first + k_chunk_domains - 1 << ": " << valid << "/"
            << k_chunk_domains << " valid, " << triangles << " triangles\n";
}

INSTANTIATE_TEST_SUITE_P(StressDomains, StressQuickChunk, ::testing::Range(0, k_quick_domains / k_chunk_domains));
