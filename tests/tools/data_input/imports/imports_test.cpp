// CAD and drawing imports: the IGES plate written by OpenCASCADE (loops, area against the exact
// plate, points on the exact circles), an open IGES wire (clear error), the SVG bracket (area,
// orientation, points on its arcs), SVG Beziers (points on the exact curve), Gmsh 1D meshes in MSH
// 4.1 and 2.2 (group names kept).
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Pnt.hxx>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/data_input/data_input.hpp"
#include "tools/data_input/gmsh_import.hpp"
#include "tools/data_input/iges_import.hpp"
#include "tools/data_input/svg_import.hpp"

namespace offsetmesh::data_input::test {
namespace {

using offsetmesh::test::run_command;
using offsetmesh::test::scratch_dir;
using offsetmesh::test::source_dir;

constexpr double pi = std::numbers::pi;

// Area of a geometry whose segments form disjoint loops, one outer loop and holes: the largest
// loop's area minus the others' (segment directions are not relied on).
double net_area(const GeometryFile& g) {
  std::vector<std::vector<int>> next(g.points.size());
  for (const GeometrySegment& s : g.segments) {
    next[s.a].push_back(s.b);
    next[s.b].push_back(s.a);
  }
  std::vector<bool> seen(g.points.size(), false);
  std::vector<double> areas;
  for (std::size_t start = 0; start < g.points.size(); ++start) {
    if (seen[start] || next[start].size() != 2) continue;
    double a = 0;
    int prev = -1, at = int(start);
    do {
      seen[at] = true;
      const int to = next[at][0] != prev ? next[at][0] : next[at][1];
      a += cross(g.points[at], g.points[to]) / 2;
      prev = at;
      at = to;
    } while (at != int(start));
    areas.push_back(std::fabs(a));
  }
  std::sort(areas.begin(), areas.end());
  double total = areas.empty() ? 0 : areas.back();
  for (std::size_t i = 0; i + 1 < areas.size(); ++i) total -= areas[i];
  return total;
}

double circular_segment_area(double chord, double sagitta) {
  const double r = (chord * chord / 4 + sagitta * sagitta) / (2 * sagitta);
  return r * r * std::acos((r - sagitta) / r) - (r - sagitta) * std::sqrt(2 * r * sagitta - sagitta * sagitta);
}

DataInputResult run(const std::string& input) {
  DataInputOptions options;
  options.input = input;
  return run_data_input(options);
}

TEST(IgesImport, PlateHasSixLoopsItsAreaAndPointsOnTheExactCircles) {
  const LoopImport imported = import_iges(source_dir() + "/data/plate/plate.igs");
  EXPECT_EQ(imported.model.loops.size(), 6u);  // rim, two round holes, crescent, ell, slot
  EXPECT_EQ(imported.model.regions.size(), 1u);

  const DataInputResult result = run(source_dir() + "/data/plate/plate.igs");
  const GeometryFile& g = result.geometry;
  const double exact = pi * (50 * 50 - 8 * 8 - 6 * 6) - (circular_segment_area(24, 14) - circular_segment_area(24, 7)) -
                       144 - (68 + pi);
  // Chords of spacing h on radius r lose about h^2/(12 r^2) of the disc: well below 0.5 % here.
  EXPECT_NEAR(net_area(g), exact, 5e-3 * exact);
  const DataInputResult reference = run(source_dir() + "/data/plate/problem.json");
  EXPECT_NEAR(net_area(g), net_area(reference.geometry), 2e-3 * exact);

  int on_rim = 0, on_hole_a = 0;
  for (Vec2 p : g.points) {
    if (std::hypot(p.x, p.y) > 45) {
      EXPECT_NEAR(std::hypot(p.x, p.y), 50, 1e-6);
      ++on_rim;
    }
    if (std::hypot(p.x + 25, p.y - 15) < 9) {
      EXPECT_NEAR(std::hypot(p.x + 25, p.y - 15), 8, 1e-6);
      ++on_hole_a;
    }
  }
  EXPECT_GE(on_rim, 140);  // 2 pi 50 / h0 (h0 = 2) ~ 157
  EXPECT_GE(on_hole_a, 20);
}

TEST(IgesImport, OpenWireIsAClearError) {
  const std::string dir = scratch_dir("iges_open_wire");
  const std::string path = dir + "/open.igs";
  const TopoDS_Edge line = BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(10, 0, 0));
  const TopoDS_Edge arc =
      BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(gp_Pnt(10, 0, 0), gp_Pnt(12, 5, 0), gp_Pnt(10, 10, 0)).Value());
  BRepBuilderAPI_MakeWire wire(line, arc);
  IGESControl_Controller::Init();
  IGESControl_Writer writer("MM", 0);
  writer.AddShape(wire.Wire());
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(path.c_str()));
  try {
    import_iges(path);
    FAIL() << "an open wire was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("open.igs"), std::string::npos) << message;
    EXPECT_NE(message.find("IGES edge"), std::string::npos) << message;
    EXPECT_NE(message.find("open"), std::string::npos) << message;
  }
}

TEST(SvgImport, BracketWithHoleHasItsAreaOrientationAndExactArcs) {
  const DataInputResult result = run(source_dir() + "/data/svg/bracket.svg");
  const GeometryFile& g = result.geometry;
  EXPECT_NEAR(net_area(g), 5600, 0.01 * 5600);  // positive: outer loop counter-clockwise, hole clockwise
  EXPECT_EQ(g.holes.size(), 1u);
  // y flipped: the hole's centre (80, 30) + layer translate (10, 10) -> (90, -40); radius 10.
  int on_hole = 0;
  for (Vec2 p : g.points)
    if (std::hypot(p.x - 90, p.y + 40) < 11) {
      EXPECT_NEAR(std::hypot(p.x - 90, p.y + 40), 10, 1e-9);
      ++on_hole;
    }
  EXPECT_GE(on_hole, 25);
  // The rounded corner: centre (80, 20) + (10, 10) -> (90, -30), radius 20.
  int on_corner = 0;
  for (Vec2 p : g.points)
    if (p.x > 90.5 && p.y > -29.5) {
      EXPECT_NEAR(std::hypot(p.x - 90, p.y + 30), 20, 1e-9);
      ++on_corner;
    }
  EXPECT_GE(on_corner, 10);
}

TEST(SvgImport, BeziersEvenOddNestingAndTransforms) {
  // A lens of two cubic Beziers (C then S) with a hole of quadratic Beziers (q then t), relative
  // moveto, a matrix transform on the group; even-odd makes the inner loop a hole.
  const std::string svg = R"svg(<svg xmlns="http://www.w3.org/2000/svg"><g transform="matrix(2,0,0,2,0,0)">
    <path fill-rule="evenodd" d="M 0 0 C 10 -10 30 -10 40 0 S 10 10 0 0 Z m 15 -2 q 5 3 10 0 t -10 0 z"/></g></svg>)svg";
  const LoopImport imported = import_svg("lens.svg", svg);
  ASSERT_EQ(imported.model.loops.size(), 2u);
  ASSERT_EQ(imported.model.regions.size(), 1u);
  // Points of the outer loop lie on one of its two exact Beziers (scaled by 2, y flipped): the
  // closest point of each curve, by sampling and then ternary refinement, is within 1e-9.
  auto cubic = [](Vec2 p0, Vec2 c1, Vec2 c2, Vec2 p1) {
    return [=](double t) {
      const double u = 1 - t;
      const Vec2 q{u * u * u * p0.x + 3 * u * u * t * c1.x + 3 * u * t * t * c2.x + t * t * t * p1.x,
                   u * u * u * p0.y + 3 * u * u * t * c1.y + 3 * u * t * t * c2.y + t * t * t * p1.y};
      return Vec2{2 * q.x, -2 * q.y};
    };
  };
  const auto first_curve = cubic({0, 0}, {10, -10}, {30, -10}, {40, 0});
  const auto second_curve = cubic({40, 0}, {50, 10}, {10, 10}, {0, 0});  // S reflects the control point
  auto distance_to = [](const auto& curve, Vec2 p) {
    constexpr int coarse = 2000;
    int best = 0;
    for (int i = 1; i <= coarse; ++i)
      if (distance(curve(double(i) / coarse), p) < distance(curve(double(best) / coarse), p)) best = i;
    double lo = std::max(0.0, (best - 1.0) / coarse), hi = std::min(1.0, (best + 1.0) / coarse);
    for (int k = 0; k < 100; ++k) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      (distance(curve(m1), p) < distance(curve(m2), p) ? hi : lo) = distance(curve(m1), p) < distance(curve(m2), p) ? m2 : m1;
    }
    return distance(curve((lo + hi) / 2), p);
  };
  const LoopRef& outer = imported.model.loops.front();
  for (int piece : outer.pieces) {
    const Curve& curve = *imported.model.pieces[piece].curve;
    for (int i = 1; i < 10; ++i) {
      const Vec2 p = curve.point_at(curve.length() * i / 10);
      EXPECT_LT(std::min(distance_to(first_curve, p), distance_to(second_curve, p)), 1e-9) << "piece " << piece << " point " << i;
    }
  }
}

TEST(GmshImport, OneDimensionalMeshKeepsPhysicalGroupNames) {
  const std::string dir = scratch_dir("gmsh_import");
  {
    std::ofstream geo(dir + "/square.geo");
    geo << "lc = 0.1;\nPoint(1) = {0,0,0,lc}; Point(2) = {1,0,0,lc}; Point(3) = {1,1,0,lc}; Point(4) = {0,1,0,lc};\n"
           "Point(5) = {0.5,0.5,0,lc}; Point(6) = {0.7,0.5,0,lc}; Point(7) = {0.3,0.5,0,lc};\n"
           "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n"
           "Circle(5) = {6,5,7}; Circle(6) = {7,5,6};\n"
           "Physical Curve(\"wall\") = {1,3,4}; Physical Curve(\"inlet\") = {2}; Physical Curve(\"pipe\") = {5,6};\n";
  }
  for (const std::string format : {"msh41", "msh22"}) {
    const std::string msh = dir + "/square-" + format + ".msh";
    ASSERT_EQ(run_command("gmsh -1 -format " + format + " " + dir + "/square.geo -o " + msh, dir + "/gmsh.log"), 0);
    const DataInputResult result = run(msh);
    std::set<std::string> names;
    for (const BoundaryGroup& group : result.geometry.groups) names.insert(group.name);
    EXPECT_EQ(names, (std::set<std::string>{"wall", "inlet", "pipe"})) << format;
    EXPECT_EQ(result.geometry.holes.size(), 1u) << format;
    EXPECT_NEAR(net_area(result.geometry), 1 - pi * 0.04, 0.01) << format;
  }
}

}  // namespace
}  // namespace offsetmesh::data_input::test
