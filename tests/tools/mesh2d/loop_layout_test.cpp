// check_loop_layout on rows of holes: every hole of a valid layout is accepted, and a hole inside
// another hole or outside the outer loop is refused naming the first such hole and the loop
// around it, wherever it sits in a row of holes whose rays cross one another.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "libcommon/error.hpp"
#include "tools/mesh2d/loop_layout.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"

namespace offsetmesh::mesh2d {
namespace {

std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1, bool clockwise) {
  std::vector<Vec2> p{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};  // counter-clockwise
  if (clockwise) p = {p[0], p[3], p[2], p[1]};
  return p;
}

// The outer rectangle [0, 100] x [0, 10] with `count` small holes along y = 5, and `extra` loops.
BoundaryFile row_of_holes(int count, const std::vector<std::vector<Vec2>>& extra) {
  std::vector<std::vector<Vec2>> loops{rectangle(0, 0, 100, 10, true)};
  for (int i = 0; i < count; ++i) loops.push_back(test::circle({1.0 + 1.5 * i, 5.1 + 0.01 * (i % 7)}, 0.4, 6, false));
  loops.insert(loops.end(), extra.begin(), extra.end());
  return test::make_boundary(loops);
}

std::string message_of(const BoundaryFile& b) {
  try {
    check_loop_layout(b, "f.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LoopLayout, RowsOfHolesAreAcceptedAndANestedOrOutsideHoleIsNamed) {
  EXPECT_EQ(message_of(row_of_holes(60, {})), "");
  // A big hole right of the row, a small hole inside it (loops[62]), another beyond the outer loop.
  const auto big = rectangle(94, 2, 99, 8, false);
  const auto inner = test::circle({96.5, 5.05}, 0.5, 6, false);
  EXPECT_EQ(message_of(row_of_holes(60, {big})), "");
  EXPECT_NE(message_of(row_of_holes(60, {big, inner})).find("f.json: loops[62] (a hole, first point"), std::string::npos);
  EXPECT_NE(message_of(row_of_holes(60, {big, inner})).find("lies inside the hole loops[61]: holes must not nest"),
            std::string::npos);
  // The nested hole first in the file: it is the one named.
  std::vector<std::vector<Vec2>> loops{rectangle(0, 0, 100, 10, true), inner, big};
  for (int i = 0; i < 60; ++i) loops.push_back(test::circle({1.0 + 1.5 * i, 5.1}, 0.4, 6, false));
  EXPECT_NE(message_of(test::make_boundary(loops)).find("loops[1] (a hole, first point"), std::string::npos);
  EXPECT_NE(message_of(test::make_boundary(loops)).find("inside the hole loops[2]"), std::string::npos);
  const auto outside = test::circle({105, 5.1}, 0.4, 6, false);
  EXPECT_NE(message_of(row_of_holes(60, {outside})).find("loops[61] (a hole, first point (105.4"), std::string::npos);
  EXPECT_NE(message_of(row_of_holes(60, {outside})).find("lies outside the outer loop loops[0]"), std::string::npos);
  // Rays through a vertex: the probes of these rectangles are 1e-7 above their first segment, and
  // the diamond's left vertex lies on their rays.
  std::vector<std::vector<Vec2>> aligned{rectangle(0, 0, 100, 10, true)};
  for (int i = 0; i < 29; ++i) aligned.push_back(rectangle(1 + 3 * i, 4, 2 + 3 * i, 6, false));
  const double y = 4 + 1e-7;
  aligned.push_back({{90, y}, {91, y - 1}, {92, y}, {91, y + 1}});  // counter-clockwise
  aligned.push_back(rectangle(95, 4.5, 96, 5.5, false));
  EXPECT_EQ(message_of(test::make_boundary(aligned)), "");
  aligned.push_back(rectangle(95.2, 4.8, 95.8, 5.2, false));
  EXPECT_NE(message_of(test::make_boundary(aligned)).find("loops[32] (a hole, first point (95.2"), std::string::npos);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
