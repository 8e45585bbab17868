// Shared machinery of the stage-file readers and writers (internal to formats/; the tools use the
// per-kind headers). Reading: typed extraction of the bulk arrays (points, triangles, edges, per-item
// values) straight from the parsed document, with messages "<file>: <key>[i]: <problem>" built only
// on failure. Writing: a buffered streaming writer, so that a million-node grid is not first built as
// a JSON tree and then as one huge string. Doubles are written with std::to_chars (shortest text
// that reads back to the same double), so every value round-trips exactly.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::format_io {

// ---- reading --------------------------------------------------------------------------------

// A stage file split into its two parts: the JSON text and, in the binary encoding, the raw
// little-endian block after it (formats/README.md, "Binary encoding"): the JSON text, padded with
// spaces to a multiple of 8 bytes, then the 8-byte marker "\0raw-le\n" (a NUL never occurs in
// JSON text), then the block. `block` is empty with has_block false for a text file.
struct StageText {
  std::string bytes;             // the whole file
  std::size_t json_size = 0;     // bytes [0, json_size) are the JSON text
  std::size_t block_offset = 0;  // bytes [block_offset, end) are the block (has_block)
  bool has_block = false;
  std::string_view json() const { return std::string_view(bytes).substr(0, json_size); }
  std::string_view block() const {
    return has_block ? std::string_view(bytes).substr(block_offset) : std::string_view();
  }
};
inline constexpr std::string_view binary_marker{"\0raw-le\n", 8};
inline constexpr std::size_t binary_alignment = 8;
StageText read_stage_text(const std::string& path);

// The parsed document with its header checked ("format": "offsetmesh-<kind>", version <= 1).
Json read_stage_document(const std::string& path, const std::string& kind);
Json read_stage_document(const StageText& text, const std::string& path, const std::string& kind);

// The fast path for large files. A strict JSON parser builds the document except for the bulk
// arrays (keys "nodes", "triangles", "points", "T", ... holding numbers or equal-length rows of
// numbers), which become compact binary blocks of doubles that the read_* functions below decode
// directly: several times faster and about half the memory of a full nlohmann tree for a
// million-node grid. Anything unusual (a null, a ragged row, a syntax error) makes it return
// nothing, and the caller parses the plain way, which produces the precise error message.
std::optional<Json> read_lean_document(const std::string& path);
std::optional<Json> parse_lean_document(std::string_view json_text);

// Replaces every raw-le reference {"encoding": "raw-le", "dtype": .., "shape": .., "offset": ..,
// "bytes": ..} in `doc` by a bulk block holding the referenced bytes, after checking dtype, shape,
// offset and length against the block and the document's "binary_block" record; a file with a
// block but no record, or references but no block, is rejected. InputError names file and key.
void attach_binary_blocks(Json& doc, const StageText& text, const std::string& path);

// Thrown by a read_* function that finds a bulk block it cannot decode exactly (a float where an
// index belongs, rows of the wrong width): the caller retries on the plain document.
struct NeedPlainDocument {};

// Reads a stage file with `parse(root cursor)`: lean document first, plain document on
// NeedPlainDocument. Both paths give the same result and the same messages; both encodings
// (text, or JSON + raw-le block) are accepted.
template <class Parse>
auto read_stage_file(const std::string& path, const std::string& kind, Parse&& parse) {
  const StageText text = read_stage_text(path);
  if (std::optional<Json> lean = parse_lean_document(text.json())) {
    check_format_header(*lean, path, "offsetmesh-" + kind, 1);
    attach_binary_blocks(*lean, text, path);
    try {
      return parse(JsonCursor(*lean, path));
    } catch (const NeedPlainDocument&) {
    }
  }
  Json doc = read_stage_document(text, path, kind);
  attach_binary_blocks(doc, text, path);
  return parse(JsonCursor(doc, path));
}

// How a bulk block's numbers are stored: as doubles parsed from JSON text, or as one of the
// raw-le dtypes of the binary encoding.
enum class BulkType : std::uint8_t { text_f64 = 0, f64 = 1, i32 = 2, i64 = 3 };

// A bulk block's shape: 0 for a flat array of numbers, else the row width; and whether every
// number was written as an integer (text blocks). nullopt when the value is not a block.
struct BulkShape {
  std::size_t width = 0;
  bool all_integers = false;
  BulkType type = BulkType::text_f64;
  std::size_t count = 0;                 // numbers in the block
  const unsigned char* bytes = nullptr;  // count numbers of `type`, native (= little-endian) order
  double value(std::size_t i) const {    // text_f64 and f64 blocks
    double d;
    std::memcpy(&d, bytes + sizeof(double) * i, sizeof(double));
    return d;
  }
};
std::optional<BulkShape> bulk_shape(const Json& value);

std::vector<Vec2> read_points(const JsonCursor& array);             // [[x,y],...], finite
std::vector<double> read_doubles(const JsonCursor& array);          // [v,...], finite
std::vector<int> read_ints(const JsonCursor& array);                // [i,...], fits in int
std::vector<Metric> read_metrics(const JsonCursor& array);          // [[m11,m12,m22],...], finite
std::vector<long> read_longs(const JsonCursor& array);
std::vector<Triangle> read_triangles(const JsonCursor& array);      // [[a,b,c],...]
std::vector<GroupedEdge> read_edges(const JsonCursor& array);       // [[a,b,group],...]
std::vector<BoundaryGroup> read_groups(const JsonCursor& array);    // [{"id":1,"name":".."},...]
MaterialRef read_material_ref(const JsonCursor& object);             // {"id":1,"name":".."}
Vec2 read_point(const JsonCursor& pair);                             // [x,y]
int read_int(const JsonCursor& value);                               // integer that fits in int

// ---- semantic checks shared by readers and writers ------------------------------------------
// `file` is the path for a reader, "<path>: not written" for a writer; messages are
// "<file>: <where>: <problem>".

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& problem);
std::string item(const std::string& key, std::size_t index);  // "key[index]"

void check_finite(const std::string& file, const std::string& key, const std::vector<Vec2>& points);
void check_finite(const std::string& file, const std::string& key, const std::vector<double>& values);
void check_length(const std::string& file, const std::string& key, std::size_t actual, std::size_t expected,
                  const std::string& what);
void check_triangles(const std::string& file, const std::string& key, const std::vector<Triangle>& triangles,
                     std::size_t node_count);
// Edge node indices in range and distinct; group ids in `group_ids` or reserved (0, -1).
void check_edges(const std::string& file, const std::string& key, const std::vector<GroupedEdge>& edges,
                 std::size_t node_count, const std::set<int>& group_ids);
// Ids unique; returns the set of ids.
std::set<int> check_groups(const std::string& file, const std::string& key, const std::vector<BoundaryGroup>& groups);
std::set<int> check_unique_ids(const std::string& file, const std::string& key, const std::vector<MaterialRef>& refs);
void check_group_ref(const std::string& file, const std::string& where, int group, const std::set<int>& group_ids);

// Group ids every file accepts without listing them: 0 = interface, -1 = internal constraint.
inline bool reserved_group(int id) { return id == 0 || id == -1; }

// ---- writing --------------------------------------------------------------------------------

// A minimal streaming JSON writer for the stage files: top-level object, one key per line, bulk
// arrays one item per line. The caller writes keys in the order of the spec. With binary = true
// every bulk array (points ... edges) is written as a raw-le reference instead, and finish()
// appends the block; the arrays must stay alive and unchanged until finish().
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out, bool binary = false);
  ~JsonWriter();
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  void header(const std::string& kind, int version = 1);  // opens the object
  void key(std::string_view name);                          // writes "name": (with comma handling)
  void value(const Json& small);                            // any small value via nlohmann, one line
  void pretty(const Json& small);                           // the same, indented over several lines
  void number(double x);
  void integer(long long i);
  void string(std::string_view s);
  void boolean(bool b);
  void points(const std::vector<Vec2>& points);
  void doubles(const std::vector<double>& values);
  void metrics(const std::vector<Metric>& metrics);
  void ints(const std::vector<int>& values);
  void longs(const std::vector<long>& values);
  void triangles(const std::vector<Triangle>& triangles);
  void edges(const std::vector<GroupedEdge>& edges);
  void groups(const std::vector<BoundaryGroup>& groups);
  void raw(std::string_view text);
  void finish();  // closes the object and flushes

 private:
  void flush_if_full();
  // Writes the reference to `bytes` bytes at `data` and queues them for the block.
  void reference(const char* dtype, std::size_t rows, std::size_t width, const void* data, std::size_t bytes);
  struct PendingBlock {
    const void* data;
    std::size_t bytes;
  };
  std::ostream& out_;
  std::string buffer_;
  bool first_key_ = true;
  bool binary_ = false;
  std::size_t written_ = 0;  // bytes handed to out_ so far
  std::vector<PendingBlock> blocks_;
  std::size_t block_bytes_ = 0;
};

// Entries (rows: a point, a triangle, an edge, a value) of a bulk array, for writes_binary(): a
// writer sums these over its arrays.
template <class T>
std::size_t entries_in(const std::vector<T>& v) { return v.size(); }

// Shortest text that reads back as exactly x (x finite).
void append_double(std::string& out, double x);
std::string double_text(double x);

Json groups_json(const std::vector<BoundaryGroup>& groups);
Json material_ref_json(const MaterialRef& ref);

}  // namespace offsetmesh::format_io
