// The shared region index reader/writer (formats/region_index_file.hpp): exact round trip, stable
// bytes, the documented defaults of the optional keys, the schema's required keys are exactly
// the reader's, and every rejection names the file and the key.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "formats/region_index_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

RegionIndex sample_index() {
  RegionIndex x;
  x.geometry = "W/geometry.json";
  RegionIndexEntry a{1, "plate", "steel", 1, "region-1.boundary.json", "region-1.mesh.json", 1.0 / 3.0, 0.2};
  RegionIndexEntry b{2, "tumour", "tumour tissue", 2, "region-2.boundary.json", "region-2.mesh.json", 0.1, std::nullopt};
  x.regions = {a, b};
  x.domain_area = 1.0 / 3.0 + 0.1;
  x.groups = {{1, "outer"}, {3, "hole wall"}};
  x.sources = {{"antenna", SourceType::disc, {0.5, 1.0 / 7.0}, 0.05, 2}, {"probe", SourceType::point, {9, 9}, 0, 0}};
  return x;
}

Json sample_json(const std::string& dir) {
  write_region_index_file(dir + "/index.json", sample_index());
  return read_json_file(dir + "/index.json");
}

TEST(RegionIndexFile, RoundTripsExactlyWithStableBytes) {
  const std::string dir = scratch_dir("region_index_round_trip");
  const RegionIndex a = sample_index();
  write_region_index_file(dir + "/index.json", a);
  const RegionIndex b = read_region_index_file(dir + "/index.json");
  EXPECT_EQ(b.geometry, a.geometry);
  ASSERT_EQ(b.regions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(b.regions[i].id, a.regions[i].id);
    EXPECT_EQ(b.regions[i].name, a.regions[i].name);
    EXPECT_EQ(b.regions[i].material, a.regions[i].material);
    EXPECT_EQ(b.regions[i].material_id, a.regions[i].material_id);
    EXPECT_EQ(b.regions[i].boundary, a.regions[i].boundary);
    EXPECT_EQ(b.regions[i].mesh, a.regions[i].mesh);
    EXPECT_EQ(b.regions[i].area, a.regions[i].area);
    EXPECT_EQ(b.regions[i].max_size, a.regions[i].max_size);
  }
  EXPECT_EQ(b.domain_area, a.domain_area);
  ASSERT_EQ(b.groups.size(), 2u);
  EXPECT_EQ(b.groups[1].name, "hole wall");
  ASSERT_EQ(b.sources.size(), 2u);
  EXPECT_EQ(b.sources[0].type, SourceType::disc);
  EXPECT_EQ(b.sources[0].center.y, 1.0 / 7.0);
  EXPECT_EQ(b.sources[0].radius, 0.05);
  EXPECT_EQ(b.sources[0].region, 2);
  EXPECT_EQ(b.sources[1].type, SourceType::point);
  EXPECT_EQ(b.sources[1].region, 0);
  write_region_index_file(dir + "/again.json", b);
  EXPECT_EQ(read_file_text(dir + "/index.json"), read_file_text(dir + "/again.json"));
  EXPECT_EQ(resolve_region_file(dir + "/index.json", b.regions[0].mesh), dir + "/region-1.mesh.json");
}

TEST(RegionIndexFile, OptionalKeysTakeTheirDocumentedDefaults) {
  const std::string dir = scratch_dir("region_index_defaults");
  Json doc = sample_json(dir);
  doc.erase("geometry");
  doc.erase("groups");
  doc.erase("sources");
  doc["regions"][0].erase("name");
  doc["regions"][0].erase("material_id");
  doc["regions"][0].erase("max_size");
  write_file_atomic(dir + "/index.json", doc.dump());
  const RegionIndex x = read_region_index_file(dir + "/index.json");
  EXPECT_EQ(x.geometry, "");
  EXPECT_TRUE(x.groups.empty());
  EXPECT_TRUE(x.sources.empty());
  EXPECT_EQ(x.regions[0].name, "region-1");
  EXPECT_EQ(x.regions[0].material_id, 0);
  EXPECT_FALSE(x.regions[0].max_size);
}

// The schema's required keys are exactly those the reader cannot do without.
TEST(RegionIndexFile, SchemaRequiredKeysAreTheReaders) {
  const std::string dir = scratch_dir("region_index_schema");
  const Json schema = read_json_file(source_dir() + "/formats/schemas/region-index.schema.json");
  const Json doc = sample_json(dir);
  auto rejected = [&](const Json& d) {
    write_file_atomic(dir + "/index.json", d.dump());
    try {
      read_region_index_file(dir + "/index.json");
      return false;
    } catch (const InputError&) {
      return true;
    }
  };
  auto required = [](const Json& s, const std::string& key) {
    for (const auto& r : s.at("required")) if (r == key) return true;
    return false;
  };
  for (const auto& [key, _] : doc.items()) {
    Json d = doc;
    d.erase(key);
    EXPECT_EQ(rejected(d), required(schema, key)) << key;
  }
  for (const auto& [key, _] : doc["regions"][0].items()) {
    Json d = doc;
    d["regions"][0].erase(key);
    EXPECT_EQ(rejected(d), required(schema["$defs"]["region"], key)) << "regions[0]." << key;
  }
  for (const auto& [key, _] : doc["sources"][1].items()) {  // the point source
    Json d = doc;
    d["sources"][1].erase(key);
    EXPECT_EQ(rejected(d), required(schema["$defs"]["source"], key)) << "sources[1]." << key;
  }
}

struct Bad {
  const char* name;
  std::function<void(Json&)> edit;
  const char* expected;
};

class RegionIndexRejects : public ::testing::TestWithParam<Bad> {};

TEST_P(RegionIndexRejects, NamingFileAndKey) {
  const Bad& b = GetParam();
  const std::string dir = scratch_dir(std::string("region_index_rejects_") + b.name);
  Json doc = sample_json(dir);
  b.edit(doc);
  write_file_atomic(dir + "/index.json", doc.dump());
  try {
    read_region_index_file(dir + "/index.json");
    ADD_FAILURE() << b.name << ": accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(dir + "/index.json: ", 0), 0u) << m;
    EXPECT_NE(m.find(b.expected), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Formats, RegionIndexRejects,
    ::testing::Values(
        Bad{"wrong_format", [](Json& d) { d["format"] = "offsetmesh-grid"; }, "expected \"offsetmesh-region-index\""},
        Bad{"no_regions_key", [](Json& d) { d.erase("regions"); }, "missing required key \"regions\""},
        Bad{"material_number", [](Json& d) { d["regions"][0]["material"] = 3; }, "regions[0].material: expected the material's name"},
        Bad{"material_object", [](Json& d) { d["regions"][1]["material"] = {{"id", 2}, {"name", "x"}}; }, "regions[1].material"},
        Bad{"material_empty", [](Json& d) { d["regions"][1]["material"] = ""; }, "regions[1].material: must name"},
        Bad{"ids_out_of_order", [](Json& d) { d["regions"][1]["id"] = 3; }, "regions[1].id: region ids must be 1, 2"},
        Bad{"no_mesh", [](Json& d) { d["regions"][1].erase("mesh"); }, "regions[1]: missing required key \"mesh\""},
        Bad{"negative_area", [](Json& d) { d["regions"][0]["area"] = -1.0; }, "regions[0].area"},
        Bad{"zero_max_size", [](Json& d) { d["regions"][0]["max_size"] = 0.0; }, "regions[0].max_size"},
        Bad{"null_domain_area", [](Json& d) { d["domain_area"] = nullptr; }, "domain_area: expected a number"},
        Bad{"duplicate_group", [](Json& d) { d["groups"][1]["id"] = 1; }, "groups[1]"},
        Bad{"disc_without_radius", [](Json& d) { d["sources"][0].erase("radius"); }, "sources[0]: missing required key \"radius\""},
        Bad{"area_source", [](Json& d) { d["sources"][0]["type"] = "area"; }, "sources[0].type"},
        Bad{"source_region", [](Json& d) { d["sources"][1]["region"] = 7; }, "sources[1].region"},
        Bad{"centre_shape", [](Json& d) { d["sources"][1]["center"] = {1.0}; }, "sources[1].center"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RegionIndexFile, WriterRefusesWhatTheReaderRejects) {
  const std::string dir = scratch_dir("region_index_writer_refuses");
  RegionIndex x = sample_index();
  x.regions[1].id = 5;
  EXPECT_THROW(write_region_index_file(dir + "/index.json", x), InputError);
  EXPECT_FALSE(std::ifstream(dir + "/index.json").good());
}

}  // namespace
}  // namespace offsetmesh::test
