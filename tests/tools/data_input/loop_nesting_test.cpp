// Nesting of imported loops: a grid of square holes, each holding an island that holds a hole,
// handed to build_loop_model in a scrambled order; every loop must be classified by its depth.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>

#include "tools/data_input/curves.hpp"
#include "tools/data_input/imported_loops.hpp"

namespace offsetmesh::data_input::test {
namespace {

// A square loop of four lines, counter-clockwise or clockwise.
ImportedLoop square_loop(Vec2 centre, double half, bool ccw, const std::string& name) {
  std::vector<Vec2> c = {{centre.x - half, centre.y - half}, {centre.x + half, centre.y - half},
                         {centre.x + half, centre.y + half}, {centre.x - half, centre.y + half}};
  if (!ccw) std::swap(c[1], c[3]);
  ImportedLoop loop;
  for (int k = 0; k < 4; ++k) loop.push_back({std::make_shared<LineCurve>(c[k], c[(k + 1) % 4]), name + " side " + std::to_string(k), ""});
  return loop;
}

double loop_area(const BoundaryModel& m, const LoopRef& ref) {
  std::vector<Vec2> polygon;
  for (int p : ref.pieces) polygon.push_back(m.vertices[m.pieces[p].start]);
  return signed_area(polygon);
}

void expect_classified_by_depth(FillRule rule, bool alternate_orientation) {
  constexpr int per_row = 12;
  std::vector<ImportedLoop> ordered;
  std::map<std::string, int> depth_of;  // loop name -> nesting depth
  auto add = [&](Vec2 centre, double half, int depth, const std::string& name) {
    const bool ccw = !alternate_orientation || depth % 2 == 1;
    ordered.push_back(square_loop(centre, half, ccw, name));
    depth_of[name] = depth;
  };
  add({50, 50}, 50, 1, "outer");
  for (int i = 0; i < per_row; ++i)
    for (int j = 0; j < per_row; ++j) {
      const Vec2 c{(i + 0.5) * 100.0 / per_row, (j + 0.5) * 100.0 / per_row};
      const std::string id = std::to_string(i) + "," + std::to_string(j);
      add(c, 3.0, 2, "hole " + id);
      add(c, 2.0, 3, "island " + id);
      add(c, 1.0, 4, "inner hole " + id);
    }
  std::vector<ImportedLoop> scrambled;  // a fixed permutation: stride 7 through the list, coprime to its size
  const std::size_t n = ordered.size();
  ASSERT_NE(n % 7, 0u);
  for (std::size_t k = 0; k < n; ++k) scrambled.push_back(ordered[(k * 7 + 3) % n]);

  const BoundaryModel m = build_loop_model("grid.svg", scrambled, rule);
  ASSERT_EQ(m.loops.size(), n);
  ASSERT_EQ(m.seed_requests.size(), n);
  EXPECT_EQ(m.regions.size(), 1u + per_row * per_row);  // the plate around the holes and every island
  std::map<int, std::string> group_name;
  for (const auto& g : m.groups) group_name[g.id] = g.name;
  for (const LoopSeedRequest& request : m.seed_requests) {
    const LoopRef& ref = m.loops[request.loop];
    const std::string& first_entity = m.entities[m.pieces[ref.pieces.front()].entity];  // "<loop name> side K"
    const std::string name = first_entity.substr(0, first_entity.rfind(" side "));
    ASSERT_TRUE(depth_of.count(name)) << ref.name;
    const int depth = depth_of[name];
    const bool material_inside = depth % 2 == 1;
    EXPECT_EQ(request.region >= 0, material_inside) << ref.name << " at depth " << depth;
    EXPECT_EQ(loop_area(m, ref) > 0, material_inside) << ref.name << ": material must lie on the left";
    EXPECT_EQ(group_name[m.pieces[ref.pieces.front()].group], material_inside ? "outer" : "holes") << ref.name;
  }
}

TEST(LoopNesting, EvenOddGridOfHolesWithIslandsWithHoles) { expect_classified_by_depth(FillRule::evenodd, false); }

TEST(LoopNesting, NonzeroGridOfAlternatelyOrientedNestedSquares) { expect_classified_by_depth(FillRule::nonzero, true); }

}  // namespace
}  // namespace offsetmesh::data_input::test
