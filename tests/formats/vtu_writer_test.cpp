// The shared VTU writer (formats/vtu_writer.hpp): ASCII for small meshes, appended raw binary for
// large ones (or when asked), read by meshio and VTK with the same points, triangles and arrays
// bit for bit, and the same bytes on every run.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "formats/vtu_writer.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"
#include "tests/formats/format_samples.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

// n x n nodes of the unit square, two triangles per cell, two materials and regions, irrational
// coordinates so that every digit counts.
Grid square_grid(int n) {
  Grid g = perturbed_square_grid(n);
  g.materials = {{1, "a"}, {2, "b"}};
  g.regions = {{3, "left"}, {4, "right"}};
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    g.triangle_material.push_back(1 + int(t % 2));
    g.triangle_region.push_back(3 + int(t % 2));
  }
  return g;
}

VtuContent solution_like(const Grid& g) {
  VtuContent c;
  c.point_scalars = "temperature";
  c.point_vectors = "gradient";
  VtuArray temperature{"temperature", 1, {}}, gradient{"gradient", 3, {}}, flux{"flux", 2, {}};
  for (const Vec2& p : g.nodes) {
    temperature.values.push_back(std::exp(p.x) * std::sin(3 * p.y) - 1.0 / 3.0);
    gradient.values.insert(gradient.values.end(), {std::exp(p.x), -0.0, 0.0});
  }
  for (std::size_t t = 0; t < g.triangles.size(); ++t) flux.values.insert(flux.values.end(), {1e-300 * double(t), 0.1 * double(t)});
  c.point_data = {temperature, gradient};
  c.cell_data = {flux};
  return c;
}

TEST(VtuWriter, MeshioAndVtkReadAsciiAndBinaryAlike) {
  const std::string dir = scratch_dir("vtu_writer_readers");
  const Grid g = square_grid(40);
  const VtuContent c = solution_like(g);
  write_vtu_file(dir + "/ascii.vtu", g, c, Encoding::text);
  write_vtu_file(dir + "/binary.vtu", g, c, Encoding::binary);
  write_vtu_file(dir + "/binary2.vtu", g, c, Encoding::binary);
  const std::string ascii = read_file_text(dir + "/ascii.vtu"), binary = read_file_text(dir + "/binary.vtu");
  EXPECT_EQ(ascii.find("AppendedData"), std::string::npos);
  EXPECT_NE(binary.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_EQ(binary, read_file_text(dir + "/binary2.vtu"));  // byte-identical across runs
  EXPECT_LT(binary.size(), ascii.size());

  ASSERT_EQ(run_command("/usr/bin/python3 '" + source_dir() + "/tests/formats/vtu_read_back.py' '" + dir + "/ascii.vtu' '" + dir +
                            "/binary.vtu' > '" + dir + "/read_back.json'",
                        dir + "/read_back.log"),
            0)
      << read_file_text(dir + "/read_back.log");
  const Json r = read_json_file(dir + "/read_back.json");
  for (const char* reader : {"meshio", "vtk"}) {
    const Json& s = r.at(reader);
    EXPECT_TRUE(s.at("identical").get<bool>()) << reader << ": " << s.dump();
    const Json& b = s.at("binary");
    EXPECT_EQ(b.at("points").at("shape"), Json::array({g.nodes.size(), 3})) << reader;
    EXPECT_EQ(b.at("triangles").at("shape"), Json::array({g.triangles.size(), 3})) << reader;
    EXPECT_EQ(b.at("triangles").at("max").get<double>(), double(g.nodes.size() - 1)) << reader;
    EXPECT_EQ(b.at("cell:material").at("min").get<double>(), 1.0) << reader;
    EXPECT_EQ(b.at("cell:material").at("max").get<double>(), 2.0) << reader;
    EXPECT_EQ(b.at("cell:region").at("max").get<double>(), 4.0) << reader;
    EXPECT_EQ(b.at("point:gradient").at("shape"), Json::array({g.nodes.size(), 3})) << reader;
    EXPECT_EQ(b.at("cell:flux").at("shape"), Json::array({g.triangles.size(), 2})) << reader;
    double tmin = 1e300, tmax = -1e300;
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      tmin = std::min(tmin, c.point_data[0].values[i]);
      tmax = std::max(tmax, c.point_data[0].values[i]);
    }
    EXPECT_EQ(b.at("point:temperature").at("min").get<double>(), tmin) << reader;  // exact
    EXPECT_EQ(b.at("point:temperature").at("max").get<double>(), tmax) << reader;
  }
}

TEST(VtuWriter, AutomaticIsAsciiForSmallBinaryForLarge) {
  const Grid small = square_grid(10), large = square_grid(200);  // 500 vs 278k entries
  std::ostringstream a, b;
  write_vtu(a, small, {}, Encoding::automatic);
  write_vtu(b, large, {}, Encoding::automatic);
  EXPECT_EQ(a.str().find("format=\"appended\""), std::string::npos);
  EXPECT_NE(b.str().find("format=\"appended\""), std::string::npos);
}

TEST(VtuWriter, RejectsWronglySizedArray) {
  const Grid g = square_grid(4);
  VtuContent c;
  c.point_data = {{"bad", 1, {1.0}}};
  std::ostringstream out;
  try {
    write_vtu(out, g, c, Encoding::binary);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"bad\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace offsetmesh::test
