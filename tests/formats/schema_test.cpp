// The JSON schemas in formats/schemas/ are valid JSON (draft 2020-12) and agree with the readers:
// each key a schema requires is one the reader cannot do without, and no key the writer emits
// that the schema leaves optional is reported missing when left out.
#include <gtest/gtest.h>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/formats/format_samples.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

Json load_schema(const std::string& kind) {
  return read_json_file(source_dir() + "/formats/schemas/" + kind + ".schema.json");
}

// Follows a local "$ref": "#/$defs/name".
const Json& resolve(const Json& schema, const Json& node) {
  if (node.is_object() && node.contains("$ref")) {
    const std::string ref = node["$ref"];
    const std::string prefix = "#/$defs/";
    EXPECT_EQ(ref.rfind(prefix, 0), 0u) << "only local $defs references are used: " << ref;
    return schema.at("$defs").at(ref.substr(prefix.size()));
  }
  return node;
}

bool reads(const std::string& kind, const std::string& path, std::string* message = nullptr) {
  try {
    read_with(kind, path);
    return true;
  } catch (const InputError& e) {
    if (message) *message = e.what();
    return false;
  }
}

class SchemaMatchesReader : public ::testing::TestWithParam<std::string> {};

TEST_P(SchemaMatchesReader, HeaderAndTopLevelKeys) {
  const std::string kind = GetParam();
  const Json schema = load_schema(kind);
  EXPECT_EQ(schema.value("$schema", ""), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.value("type", ""), "object");
  EXPECT_EQ(schema.at("properties").at("format").at("const"), "offsetmesh-" + kind);
  EXPECT_EQ(schema.at("properties").at("version").at("const"), 1);
  const Json required = schema.at("required");
  ASSERT_TRUE(required.is_array());
  EXPECT_NE(std::find(required.begin(), required.end(), "format"), required.end());
  EXPECT_NE(std::find(required.begin(), required.end(), "version"), required.end());

  const std::string dir = scratch_dir("formats_schema_" + kind);
  const std::string good = dir + "/" + kind + ".json";
  write_sample(kind, good);
  const Json doc = read_json_file(good);
  for (const auto& [key, value] : doc.items())
    EXPECT_TRUE(schema.at("properties").contains(key)) << kind << ": written key \"" << key << "\" is not in the schema";

  for (const auto& key_json : required) {
    const std::string key = key_json;
    EXPECT_TRUE(schema.at("properties").contains(key)) << kind << ": required \"" << key << "\" has no property";
    Json broken = doc;
    ASSERT_TRUE(broken.contains(key)) << kind << ": the writer does not write required \"" << key << "\"";
    broken.erase(key);
    const std::string path = dir + "/without-" + key + ".json";
    write_json_text(path, broken);
    std::string message;
    EXPECT_FALSE(reads(kind, path, &message)) << kind << ": schema requires \"" << key << "\" but the reader does without";
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
  for (const auto& [key, value] : doc.items()) {
    if (std::find(required.begin(), required.end(), key) != required.end()) continue;
    Json trimmed = doc;
    trimmed.erase(key);
    const std::string path = dir + "/optional-" + key + ".json";
    write_json_text(path, trimmed);
    // Leaving it out may break a reference (segments name groups), but never as a missing key.
    std::string message;
    if (!reads(kind, path, &message)) {
      EXPECT_EQ(message.find("missing required key \"" + key + "\""), std::string::npos)
          << kind << ": \"" << key << "\" is optional in the schema but: " << message;
    }
  }
}

TEST_P(SchemaMatchesReader, NestedRequiredKeys) {
  // For arrays of objects (loops, materials, steps, ...): each key the item schema requires is one
  // the reader insists on in the first item.
  const std::string kind = GetParam();
  const Json schema = load_schema(kind);
  const std::string dir = scratch_dir("formats_schema_nested_" + kind);
  const std::string good = dir + "/" + kind + ".json";
  write_sample(kind, good);
  const Json doc = read_json_file(good);
  for (const auto& [key, prop_ref] : schema.at("properties").items()) {
    const Json& prop = resolve(schema, prop_ref);
    if (!doc.contains(key)) continue;
    const Json* item_schema = nullptr;
    Json::json_pointer first;
    if (prop.value("type", "") == "array" && prop.contains("items") && doc[key].is_array() && !doc[key].empty()) {
      item_schema = &resolve(schema, prop["items"]);
      first = Json::json_pointer("/" + key + "/0");
    } else if (prop.value("type", "") == "object") {
      item_schema = &prop;
      first = Json::json_pointer("/" + key);
    }
    if (!item_schema || !item_schema->contains("required")) continue;
    for (const auto& sub_json : item_schema->at("required")) {
      const std::string sub = sub_json;
      Json broken = doc;
      ASSERT_TRUE(broken[first].contains(sub)) << kind << ": " << first << " lacks required \"" << sub << "\"";
      broken[first].erase(sub);
      const std::string path = dir + "/without-" + key + "-" + sub + ".json";
      write_json_text(path, broken);
      std::string message;
      EXPECT_FALSE(reads(kind, path, &message)) << kind << ": schema requires " << first << "/" << sub << " but the reader does without";
      EXPECT_NE(message.find(sub), std::string::npos) << message;
    }
  }
}

TEST(Schemas, IndexListsEveryKind) {
  const std::string index = read_file_text(source_dir() + "/formats/README.md");
  for (const std::string kind : all_kinds) {
    std::string spec = kind;
    std::replace(spec.begin(), spec.end(), '-', '_');
    EXPECT_NE(index.find(spec + ".md"), std::string::npos) << "formats/README.md does not list " << spec << ".md";
    EXPECT_NE(index.find("schemas/" + kind + ".schema.json"), std::string::npos) << kind;
    EXPECT_NO_THROW(read_file_text(source_dir() + "/formats/" + spec + ".md")) << spec;
  }
}

TEST_P(SchemaMatchesReader, SpecExampleIsAValidFile) {
  // The first ```json block of formats/<kind>.md is read by the kind's reader.
  const std::string kind = GetParam();
  std::string spec = kind;
  std::replace(spec.begin(), spec.end(), '-', '_');
  const std::string text = read_file_text(source_dir() + "/formats/" + spec + ".md");
  const std::size_t open = text.find("```json\n");
  ASSERT_NE(open, std::string::npos) << spec << ".md has no ```json example";
  const std::size_t close = text.find("```", open + 8);
  ASSERT_NE(close, std::string::npos);
  const std::string path = scratch_dir("formats_spec_example_" + kind) + "/" + kind + ".json";
  write_file_atomic(path, text.substr(open + 8, close - open - 8));
  std::string message;
  EXPECT_TRUE(reads(kind, path, &message)) << spec << ".md example: " << message;
}

INSTANTIATE_TEST_SUITE_P(Formats, SchemaMatchesReader, ::testing::Values("geometry", "boundary", "region-mesh", "grid", "density", "solution", "system"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace offsetmesh::test
