// Shared machinery of the stage-file readers and writers (internal to formats/; the tools use the
// per-kind headers). Reading: typed extraction of the bulk arrays (points, triangles, edges, per-item
// values) straight from the parsed document, with messages "<file>: <key>[i]: <problem>" built only
// on failure. Writing: a buffered streaming writer, so that a million-node grid is not first built as
// a JSON tree and then as one huge string. Doubles are written with std::to_chars (shortest text
// that reads back to the same double), so every value round-trips exactly.
#pragma once

#include <charconv>
#include <cstring>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "formats/common_types.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::format_io {

// ---- reading --------------------------------------------------------------------------------

// The parsed document with its header checked ("format": "offsetmesh-<kind>", version <= 1).
Json read_stage_document(const std::string& path, const std::string& kind);

// The fast path for large files. A strict JSON parser builds the document except for the bulk
// arrays (keys "nodes", "triangles", "points", "T", ... holding numbers or equal-length rows of
// numbers), which become compact binary blocks of doubles that the read_* functions below decode
// directly: several times faster and about half the memory of a full nlohmann tree for a
// million-node grid. Anything unusual (a null, a ragged row, a syntax error) makes it return
// nothing, and the caller parses the plain way, which produces the precise error message.
std::optional<Json> read_lean_document(const std::string& path);

// Thrown by a read_* function that finds a bulk block it cannot decode exactly (a float where an
// index belongs, rows of the wrong width): the caller retries on the plain document.
struct NeedPlainDocument {};

// Reads a stage file with `parse(root cursor)`: lean document first, plain document on
// NeedPlainDocument. Both paths give the same result and the same messages.
template <class Parse>
auto read_stage_file(const std::string& path, const std::string& kind, Parse&& parse) {
  if (std::optional<Json> lean = read_lean_document(path)) {
    check_format_header(*lean, path, "offsetmesh-" + kind, 1);
    try {
      return parse(JsonCursor(*lean, path));
    } catch (const NeedPlainDocument&) {
    }
  }
  const Json doc = read_stage_document(path, kind);
  return parse(JsonCursor(doc, path));
}

// A bulk block's shape: 0 for a flat array of numbers, else the row width; and whether every
// number was written as an integer. nullopt when the value is not a block.
struct BulkShape {
  std::size_t width = 0;
  bool all_integers = false;
  std::size_t count = 0;                 // numbers in the block
  const unsigned char* bytes = nullptr;  // count doubles, native byte order
  double value(std::size_t i) const {
    double d;
    std::memcpy(&d, bytes + sizeof(double) * i, sizeof(double));
    return d;
  }
};
std::optional<BulkShape> bulk_shape(const Json& value);

std::vector<Vec2> read_points(const JsonCursor& array);             // [[x,y],...], finite
std::vector<double> read_doubles(const JsonCursor& array);          // [v,...], finite
std::vector<int> read_ints(const JsonCursor& array);                // [i,...], fits in int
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
// arrays one item per line. The caller writes keys in the order of the spec.
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out);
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
  void ints(const std::vector<int>& values);
  void longs(const std::vector<long>& values);
  void triangles(const std::vector<Triangle>& triangles);
  void edges(const std::vector<GroupedEdge>& edges);
  void groups(const std::vector<BoundaryGroup>& groups);
  void raw(std::string_view text);
  void finish();  // closes the object and flushes

 private:
  void flush_if_full();
  std::ostream& out_;
  std::string buffer_;
  bool first_key_ = true;
};

// Shortest text that reads back as exactly x (x finite).
void append_double(std::string& out, double x);
std::string double_text(double x);

Json groups_json(const std::vector<BoundaryGroup>& groups);
Json material_ref_json(const MaterialRef& ref);

}  // namespace offsetmesh::format_io
