// The binary encoding (JSON text + raw-le block): every kind with bulk arrays round-trips exactly in
// both encodings, the choice follows Encoding and OFFSETMESH_ENCODING, the bytes are the same every
// run, and a damaged block (truncated, bad offset, wrong dtype, length mismatch) is an InputError
// naming the file and the key - never a crash.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/formats/format_samples.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

const char* const bulk_kinds[] = {"geometry", "boundary", "region-mesh", "grid", "density", "solution"};

void write_as(const std::string& kind, const std::string& path, Encoding e) {
  if (kind == "geometry") write_geometry_file(path, sample_geometry(), e);
  else if (kind == "boundary") write_boundary_file(path, sample_boundary(), e);
  else if (kind == "region-mesh") write_region_mesh_file(path, sample_region_mesh(), e);
  else if (kind == "grid") write_grid_file(path, sample_grid(), e);
  else if (kind == "density") write_density_file(path, sample_density(), e);
  else if (kind == "solution") write_solution_file(path, sample_solution(), e);
  else FAIL() << kind;
}

// Reads `from` with the kind's reader and writes what it read to `to` in encoding e.
void rewrite(const std::string& kind, const std::string& from, const std::string& to, Encoding e) {
  if (kind == "geometry") write_geometry_file(to, read_geometry_file(from), e);
  else if (kind == "boundary") write_boundary_file(to, read_boundary_file(from), e);
  else if (kind == "region-mesh") write_region_mesh_file(to, read_region_mesh_file(from), e);
  else if (kind == "grid") write_grid_file(to, read_grid_file(from), e);
  else if (kind == "density") write_density_file(to, read_density_file(from), e);
  else if (kind == "solution") write_solution_file(to, read_solution_file(from), e);
  else FAIL() << kind;
}

bool is_binary(const std::string& path) {
  const std::string bytes = read_file_text(path);
  return bytes.find(std::string_view("\0raw-le\n", 8)) != std::string::npos;
}

// Atomic replace (rename), not truncate-and-write: ext4 flushes a truncated file on close.
void write_bytes(const std::string& path, const std::string& bytes) { write_file_atomic(path, bytes); }

class BinaryEncoding : public ::testing::TestWithParam<const char*> {};

// text(sample) == text(read(binary(sample))) and binary(sample) == binary(read(text(sample))):
// the text encoding is exact (round_trip_test), so equal text proves every double and index survived.
TEST_P(BinaryEncoding, RoundTripsExactlyBothWays) {
  const std::string kind = GetParam();
  const std::string dir = scratch_dir("binary_round_trip_" + kind);
  write_as(kind, dir + "/a.text.json", Encoding::text);
  write_as(kind, dir + "/a.binary.json", Encoding::binary);
  EXPECT_FALSE(is_binary(dir + "/a.text.json"));
  EXPECT_TRUE(is_binary(dir + "/a.binary.json"));
  rewrite(kind, dir + "/a.binary.json", dir + "/b.text.json", Encoding::text);
  rewrite(kind, dir + "/a.text.json", dir + "/b.binary.json", Encoding::binary);
  EXPECT_EQ(read_file_text(dir + "/a.text.json"), read_file_text(dir + "/b.text.json"));
  EXPECT_EQ(read_file_text(dir + "/a.binary.json"), read_file_text(dir + "/b.binary.json"));
  // The block starts aligned, after the JSON text and the marker.
  const std::string bytes = read_file_text(dir + "/a.binary.json");
  const std::size_t marker = bytes.find('\0');
  EXPECT_EQ(marker % 8, 0u);
}

INSTANTIATE_TEST_SUITE_P(Formats, BinaryEncoding, ::testing::ValuesIn(bulk_kinds),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) if (c == '-') c = '_';
                           return n;
                         });

TEST(BinaryEncodingChoice, AutomaticByThresholdAndEnvironmentOverride) {
  const std::string dir = scratch_dir("binary_choice");
  EXPECT_FALSE(writes_binary(Encoding::automatic, binary_threshold_entries - 1));
  EXPECT_TRUE(writes_binary(Encoding::automatic, binary_threshold_entries));
  EXPECT_TRUE(writes_binary(Encoding::binary, 0));
  EXPECT_FALSE(writes_binary(Encoding::text, 1u << 30));
  ::unsetenv("OFFSETMESH_ENCODING");
  write_as("grid", dir + "/auto.json", Encoding::from_environment);
  EXPECT_FALSE(is_binary(dir + "/auto.json"));  // a small file stays text
  ::setenv("OFFSETMESH_ENCODING", "binary", 1);
  write_as("grid", dir + "/env.json", Encoding::from_environment);
  EXPECT_TRUE(is_binary(dir + "/env.json"));
  write_as("grid", dir + "/forced.json", Encoding::text);  // an explicit choice wins
  EXPECT_FALSE(is_binary(dir + "/forced.json"));
  ::setenv("OFFSETMESH_ENCODING", "yaml", 1);
  try {
    write_as("grid", dir + "/bad.json", Encoding::from_environment);
    ADD_FAILURE() << "no UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("OFFSETMESH_ENCODING=yaml"), std::string::npos) << e.what();
  }
  ::unsetenv("OFFSETMESH_ENCODING");
  EXPECT_EQ(parse_encoding("auto"), Encoding::automatic);
  EXPECT_THROW(parse_encoding("Binary"), UsageError);
}

// One damaged binary grid: `damage` edits the file's bytes; the reader must throw InputError
// whose message names the file and contains `expected`.
struct Damage {
  const char* name;
  std::function<void(std::string&)> damage;
  const char* expected;
};

void replace_once(std::string& s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

// The JSON text of the "nodes" reference, up to its closing brace.
std::string nodes_reference(const std::string& s) {
  const std::size_t at = s.find("\"nodes\": {");
  return s.substr(at, s.find('}', at) + 1 - at);
}

std::vector<Damage> damages() {
  return {
      {"truncated", [](std::string& s) { s.resize(s.size() - 8); }, "binary_block.bytes"},
      {"truncated_to_json", [](std::string& s) { s.resize(s.find('\0')); }, "binary_block"},
      {"extended", [](std::string& s) { s += std::string(8, '\x7f'); }, "truncated or damaged"},
      {"bad_offset", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, "\"offset\": 0", "\"offset\": 123456789");
         replace_once(s, r, d);
       }, "nodes.offset"},
      {"negative_offset", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, "\"offset\": 0", "\"offset\": -8");
         replace_once(s, r, d);
       }, "nodes.offset"},
      {"wrong_dtype", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, "\"f64\"", "\"i64\"");
         replace_once(s, r, d);
       }, "nodes: expected a raw-le block of dtype f64"},
      {"unknown_dtype", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, "\"f64\"", "\"f32\"");
         replace_once(s, r, d);
       }, "nodes.dtype"},
      {"length_mismatch", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, "\"bytes\": ", "\"bytes\": 1");
         replace_once(s, r, d);
       }, "nodes.bytes"},
      {"huge_shape", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, "\"shape\": [", "\"shape\": [99999999999999999");
         replace_once(s, r, d);
       }, "nodes.shape"},
      {"wrong_width", [](std::string& s) {
         std::string r = nodes_reference(s);
         std::string d = r;
         replace_once(d, ", 2]", ", 1]");
         replace_once(d, "\"shape\": [", "\"shape\": [2*");
         replace_once(s, r, d);
       }, "nodes"},
      {"bad_marker", [](std::string& s) { s[s.find('\0') + 1] = 'X'; }, "NUL byte"},
      {"stray_reference_in_text", [](std::string& s) {
         // JSON text only, with the record removed: the references resolve to nothing.
         s.resize(s.find('\0'));
         replace_once(s, ",\n  \"binary_block\"", ",\n  \"unused\"");
       }, "raw-le reference"},
  };
}

class BinaryRejects : public ::testing::TestWithParam<Damage> {};

TEST_P(BinaryRejects, NamingFileAndKey) {
  const Damage& d = GetParam();
  const std::string dir = scratch_dir(std::string("binary_rejects_") + d.name);
  const std::string path = dir + "/grid.json";
  write_as("grid", path, Encoding::binary);
  std::string bytes = read_file_text(path);
  d.damage(bytes);
  if (std::string(d.name) == "wrong_width") {
    // "2*N" is not JSON: rebuild the shape as [2N, 1] with the same byte count.
    const std::size_t at = bytes.find("[2*");
    const std::size_t end = bytes.find(',', at);
    const long n = std::stol(bytes.substr(at + 3, end - at - 3));
    bytes.replace(at, end - at, "[" + std::to_string(2 * n));
  }
  write_bytes(path, bytes);
  try {
    read_grid_file(path);
    ADD_FAILURE() << d.name << ": accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path, 0), 0u) << m;
    EXPECT_NE(m.find(d.expected), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, BinaryRejects, ::testing::ValuesIn(damages()),
                         [](const auto& info) { return std::string(info.param.name); });

// A non-finite double inside a block is rejected like one in text.
TEST(BinaryRejects, NonFiniteCoordinate) {
  const std::string path = scratch_dir("binary_rejects_nan") + "/density.json";
  write_as("density", path, Encoding::binary);
  std::string bytes = read_file_text(path);
  const std::size_t block = bytes.find('\0') + 8;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(bytes.data() + block + 8, &nan, 8);  // nodes[0].y
  write_bytes(path, bytes);
  try {
    read_density_file(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

// Random damage to binary files of every kind (truncation, a changed byte in the JSON text or in
// the block, an inserted byte): a reader reads the file or throws InputError naming it; never
// another exception, never a crash.
TEST(BinaryMutations, ReadersFailOnlyWithInputError) {
  std::mt19937 rng(20261215);
  const std::string dir = scratch_dir("binary_mutations");
  const std::string alphabet = std::string("[]{},:\"-.0123456789eE+ntrufals \\", 31) + std::string("\0\x01\xff\x7f", 4);
  for (const std::string kind : bulk_kinds) {
    const std::string good = dir + "/good-" + kind + ".json";
    write_as(kind, good, Encoding::binary);
    const std::string bytes = read_file_text(good);
    for (int m = 0; m < 200; ++m) {
      std::string damaged = bytes;
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, damaged.size() - 1)(rng);
      const char c = alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
      switch (m % 4) {
        case 0: damaged.resize(at); break;
        case 1: damaged[at] = c; break;
        case 2: damaged.insert(damaged.begin() + std::ptrdiff_t(at), c); break;
        default: damaged[at] = char(std::uniform_int_distribution<int>(0, 255)(rng)); break;
      }
      const std::string path = dir + "/" + kind + ".json";
      write_bytes(path, damaged);
      try {
        read_with(kind, path);
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << kind << " mutation " << m << " at byte " << at << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace offsetmesh::test
