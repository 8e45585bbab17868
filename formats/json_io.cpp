#include "formats/json_io.hpp"

#include <cctype>
#include <climits>
#include <cmath>
#include <fstream>

namespace offsetmesh::format_io {

namespace {

// What a JSON value is, for "expected a number, got null".
std::string describe(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    case Json::value_t::number_float: return "a non-integer number";
    default: return "a number";
  }
}

[[noreturn]] void fail_value(const JsonCursor& at, const std::string& expected, const Json& v) {
  at.fail("expected " + expected + ", got " + describe(v));
}

const Json::array_t& array_of(const JsonCursor& c) {
  if (!c.value().is_array()) fail_value(c, "an array", c.value());
  return c.value().get_ref<const Json::array_t&>();
}

// Number of an element, or a failure naming the element.
inline double number_at(const JsonCursor& parent, std::size_t i, const Json& v) {
  if (!v.is_number()) fail_value(parent.at(i), "a number", v);
  const double x = v.get<double>();
  if (!std::isfinite(x)) parent.at(i).fail("number is not finite");
  return x;
}

inline long long integer_value(const JsonCursor& parent, std::size_t i, const Json& v) {
  if (!v.is_number_integer()) fail_value(parent.at(i), "an integer", v);
  if (v.is_number_unsigned() && v.get<unsigned long long>() > (unsigned long long)LLONG_MAX)
    parent.at(i).fail("integer too large");
  return v.get<long long>();
}

inline int int_at(const JsonCursor& parent, std::size_t i, const Json& v) {
  const long long x = integer_value(parent, i, v);
  if (x < INT_MIN || x > INT_MAX) parent.at(i).fail("integer " + std::to_string(x) + " out of range");
  return int(x);
}

// A fixed-size row [v0, v1, ...] of the bulk array `parent` at index i.
inline const Json::array_t& row_at(const JsonCursor& parent, std::size_t i, const Json& v, std::size_t n,
                                   const char* shape) {
  if (!v.is_array() || v.size() != n) {
    if (v.is_array()) parent.at(i).fail("expected " + std::string(shape) + ", got an array of " + std::to_string(v.size()));
    fail_value(parent.at(i), shape, v);
  }
  return v.get_ref<const Json::array_t&>();
}

}  // namespace

Json read_stage_document(const std::string& path, const std::string& kind) {
  Json doc;
  try {
    doc = read_json_file(path);
  } catch (const Json::exception& e) {
    // Syntax errors come back from read_json_file as InputError; this is the rest (a number
    // literal that overflows a double, invalid UTF-8).
    throw InputError(path + ": unreadable JSON: " + e.what());
  }
  check_format_header(doc, path, "offsetmesh-" + kind, 1);
  return doc;
}

namespace {

// The keys whose arrays may be bulk blocks (see read_lean_document).
bool bulk_key(const std::string& key) {
  static const std::set<std::string> keys = {"nodes", "triangles", "triangle_material", "triangle_region",
                                             "boundary_edges", "h", "T", "grad", "origin", "layer",
                                             "boundary_ids", "points", "spacing", "segments"};
  return keys.count(key) > 0;
}

// A strict recursive-descent JSON parser building the lean document. Bulk blocks are stored as
// binary values (which JSON text cannot contain, so they are unambiguous) with
// subtype = 2 * width + all_integers. It gives up (returns false) on anything it does not handle
// exactly like nlohmann would - strings with escapes or non-ASCII bytes are handed to nlohmann,
// and numbers follow the JSON grammar, read with std::from_chars (correctly rounded) - and on
// every error, so that messages always come from the plain path.
class LeanParser {
 public:
  explicit LeanParser(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  static constexpr int max_nesting_depth = 512;

  bool parse(Json& root) {
    if (!value(root, false)) return false;
    skip_ws();
    return p_ == end_;
  }

 private:
  void skip_ws() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }

  bool literal(std::string_view word) {
    if (std::size_t(end_ - p_) < word.size() || std::string_view(p_, word.size()) != word) return false;
    p_ += word.size();
    return true;
  }

  bool value(Json& out, bool bulk) {
    skip_ws();
    if (p_ == end_) return false;
    switch (*p_) {
      case '{':
      case '[': {
        // Recursion depth is bounded: a deeper document goes to the plain parser (which copes),
        // instead of overflowing the stack here.
        if (depth_ >= max_nesting_depth) return false;
        ++depth_;
        const bool ok = *p_ == '{' ? object(out) : bulk ? bulk_array(out) : array(out);
        --depth_;
        return ok;
      }
      case '"': {
        std::string s;
        if (!string(s)) return false;
        out = std::move(s);
        return true;
      }
      case 't': out = true; return literal("true");
      case 'f': out = false; return literal("false");
      case 'n': out = nullptr; return literal("null");
      default: {
        double d;
        long long i;
        unsigned long long u;
        switch (number(d, i, u)) {
          case number_kind::signed_integer: out = i; return true;
          case number_kind::unsigned_integer: out = u; return true;
          case number_kind::floating: out = d; return true;
          default: return false;
        }
      }
    }
  }

  bool object(Json& out) {
    out = Json::object();
    ++p_;
    skip_ws();
    if (p_ != end_ && *p_ == '}') { ++p_; return true; }
    while (true) {
      skip_ws();
      std::string key;
      if (p_ == end_ || *p_ != '"' || !string(key)) return false;
      skip_ws();
      if (p_ == end_ || *p_ != ':') return false;
      ++p_;
      const bool bulk = bulk_key(key);
      Json& slot = out[key];
      if (!value(slot, bulk)) return false;
      skip_ws();
      if (p_ == end_) return false;
      if (*p_ == ',') { ++p_; continue; }
      if (*p_ == '}') { ++p_; return true; }
      return false;
    }
  }

  bool array(Json& out) {
    out = Json::array();
    ++p_;
    skip_ws();
    if (p_ != end_ && *p_ == ']') { ++p_; return true; }
    while (true) {
      Json item;
      if (!value(item, false)) return false;
      out.push_back(std::move(item));
      skip_ws();
      if (p_ == end_) return false;
      if (*p_ == ',') { ++p_; continue; }
      if (*p_ == ']') { ++p_; return true; }
      return false;
    }
  }

  // [n, n, ...] or [[n, n], [n, n], ...] with equal rows; anything else is not a block.
  bool bulk_array(Json& out) {
    ++p_;
    std::vector<std::uint8_t> bytes;  // grows geometrically; shrunk at the end (many small blocks)
    std::size_t width = 0;
    bool all_integers = true;
    auto push = [&](double v) {
      unsigned char b[sizeof(double)];
      std::memcpy(b, &v, sizeof v);
      bytes.insert(bytes.end(), b, b + sizeof v);
    };
    auto one_number = [&]() {
      skip_ws();
      double d;
      long long i;
      unsigned long long u;
      switch (number(d, i, u)) {
        case number_kind::signed_integer: push(double(i)); return true;
        case number_kind::unsigned_integer: push(double(u)); return true;
        case number_kind::floating: all_integers = false; push(d); return true;
        default: return false;
      }
    };
    skip_ws();
    if (p_ == end_) return false;
    if (*p_ == ']') {
      ++p_;
    } else if (*p_ == '[') {
      while (true) {
        skip_ws();
        if (p_ == end_ || *p_ != '[') return false;
        ++p_;
        std::size_t row = 0;
        while (true) {
          if (!one_number()) return false;
          ++row;
          skip_ws();
          if (p_ == end_) return false;
          if (*p_ == ',') { ++p_; continue; }
          if (*p_ == ']') { ++p_; break; }
          return false;
        }
        if (width != 0 && row != width) return false;
        width = row;
        skip_ws();
        if (p_ == end_) return false;
        if (*p_ == ',') { ++p_; continue; }
        if (*p_ == ']') { ++p_; break; }
        return false;
      }
    } else {
      while (true) {
        if (!one_number()) return false;
        skip_ws();
        if (p_ == end_) return false;
        if (*p_ == ',') { ++p_; continue; }
        if (*p_ == ']') { ++p_; break; }
        return false;
      }
    }
    bytes.shrink_to_fit();
    out = Json::binary(std::move(bytes), std::uint64_t(2 * width + (all_integers ? 1 : 0)));
    return true;
  }

  // A string without escapes or non-ASCII bytes is copied; any other goes through nlohmann, which
  // decodes escapes and validates UTF-8.
  bool string(std::string& out) {
    const char* start = p_;
    ++p_;
    bool simple = true;
    while (p_ != end_ && *p_ != '"') {
      const unsigned char c = static_cast<unsigned char>(*p_);
      if (c < 0x20) return false;
      if (c == '\\') {
        simple = false;
        ++p_;
        if (p_ == end_) return false;
      } else if (c >= 0x80) {
        simple = false;
      }
      ++p_;
    }
    if (p_ == end_) return false;
    ++p_;
    if (simple) {
      out.assign(start + 1, p_ - 1);
      return true;
    }
    try {
      out = Json::parse(std::string_view(start, std::size_t(p_ - start))).get<std::string>();
      return true;
    } catch (const Json::exception&) {
      return false;
    }
  }

  enum class number_kind { invalid, signed_integer, unsigned_integer, floating };

  // JSON number grammar: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?. Integers that overflow
  // 64 bits become doubles, as in nlohmann; a double that overflows is invalid.
  number_kind number(double& d, long long& i, unsigned long long& u) {
    const char* start = p_;
    const char* q = p_;
    if (q != end_ && *q == '-') ++q;
    if (q == end_ || !std::isdigit(static_cast<unsigned char>(*q))) return number_kind::invalid;
    if (*q == '0') {
      ++q;
    } else {
      while (q != end_ && std::isdigit(static_cast<unsigned char>(*q))) ++q;
    }
    bool integer = true;
    if (q != end_ && *q == '.') {
      integer = false;
      ++q;
      if (q == end_ || !std::isdigit(static_cast<unsigned char>(*q))) return number_kind::invalid;
      while (q != end_ && std::isdigit(static_cast<unsigned char>(*q))) ++q;
    }
    if (q != end_ && (*q == 'e' || *q == 'E')) {
      integer = false;
      ++q;
      if (q != end_ && (*q == '+' || *q == '-')) ++q;
      if (q == end_ || !std::isdigit(static_cast<unsigned char>(*q))) return number_kind::invalid;
      while (q != end_ && std::isdigit(static_cast<unsigned char>(*q))) ++q;
    }
    p_ = q;
    if (integer) {
      if (*start == '-') {
        if (std::from_chars(start, q, i).ec == std::errc()) return number_kind::signed_integer;
      } else if (std::from_chars(start, q, u).ec == std::errc()) {
        return number_kind::unsigned_integer;
      }
    }
    const auto r = std::from_chars(start, q, d);
    if (r.ec != std::errc() || r.ptr != q || !std::isfinite(d)) return number_kind::invalid;
    return number_kind::floating;
  }

  const char* p_;
  const char* end_;
  int depth_ = 0;
};

// The whole file in one string, without the stringstream copy.
std::optional<std::string> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  const std::streamoff size = in.tellg();
  if (size < 0) return std::nullopt;
  std::string text(std::size_t(size), '\0');
  in.seekg(0);
  if (!in.read(text.data(), size)) return std::nullopt;
  return text;
}

}  // namespace

std::optional<Json> read_lean_document(const std::string& path) {
  const std::optional<std::string> text = slurp(path);
  if (!text) return std::nullopt;
  Json root;
  LeanParser parser(*text);
  if (!parser.parse(root) || !root.is_object()) return std::nullopt;
  return root;
}

std::optional<BulkShape> bulk_shape(const Json& value) {
  if (!value.is_binary()) return std::nullopt;
  const Json::binary_t& b = value.get_binary();
  BulkShape shape;
  shape.width = std::size_t(b.subtype() / 2);
  shape.all_integers = b.subtype() % 2 == 1;
  shape.count = b.size() / sizeof(double);
  shape.bytes = b.data();
  return shape;
}

namespace {

// A bulk block of `width`-wide rows (0: flat), or nullopt for a plain array; a block of another
// width sends the caller to the plain document. An empty block fits every width.
std::optional<BulkShape> block(const JsonCursor& c, std::size_t width, bool integers) {
  std::optional<BulkShape> shape = bulk_shape(c.value());
  if (!shape) return std::nullopt;
  if (shape->count == 0) return shape;
  if (shape->width != width || (integers && !shape->all_integers)) throw NeedPlainDocument{};
  return shape;
}

inline int block_int(const BulkShape& b, std::size_t i) {
  const double v = b.value(i);
  if (!(v >= double(INT_MIN) && v <= double(INT_MAX))) throw NeedPlainDocument{};
  return int(v);
}

}  // namespace

Vec2 read_point(const JsonCursor& pair) {
  const auto& r = array_of(pair);
  if (r.size() != 2) pair.fail("expected a point [x, y], got an array of " + std::to_string(r.size()));
  return {number_at(pair, 0, r[0]), number_at(pair, 1, r[1])};
}

int read_int(const JsonCursor& value) {
  const long long x = value.integer();
  if (x < INT_MIN || x > INT_MAX) value.fail("integer " + std::to_string(x) + " out of range");
  return int(x);
}

std::vector<Vec2> read_points(const JsonCursor& array) {
  if (const auto b = block(array, 2, false)) {
    std::vector<Vec2> out(b->count / 2);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {b->value(2 * i), b->value(2 * i + 1)};
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y)) throw NeedPlainDocument{};
    return out;
  }
  const auto& a = array_of(array);
  std::vector<Vec2> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& r = row_at(array, i, a[i], 2, "a point [x, y]");
    // Cheap path first; a bad coordinate is reported through the element's own cursor.
    if (!r[0].is_number() || !r[1].is_number()) {
      const JsonCursor e = array.at(i);
      number_at(e, 0, r[0]);
      number_at(e, 1, r[1]);
    }
    out[i] = {r[0].get<double>(), r[1].get<double>()};
    if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y)) array.at(i).fail("coordinate is not finite");
  }
  return out;
}

std::vector<double> read_doubles(const JsonCursor& array) {
  if (const auto b = block(array, 0, false)) {
    std::vector<double> out(b->count);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i] = b->value(i))) throw NeedPlainDocument{};
    return out;
  }
  const auto& a = array_of(array);
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = number_at(array, i, a[i]);
  return out;
}

std::vector<int> read_ints(const JsonCursor& array) {
  if (const auto b = block(array, 0, true)) {
    std::vector<int> out(b->count);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = block_int(*b, i);
    return out;
  }
  const auto& a = array_of(array);
  std::vector<int> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = int_at(array, i, a[i]);
  return out;
}

std::vector<long> read_longs(const JsonCursor& array) {
  if (const auto b = block(array, 0, true)) {
    std::vector<long> out(b->count);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double v = b->value(i);
      if (!(std::fabs(v) < 9007199254740992.0)) throw NeedPlainDocument{};  // beyond 2^53: not exact
      out[i] = long(v);
    }
    return out;
  }
  const auto& a = array_of(array);
  std::vector<long> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = long(integer_value(array, i, a[i]));
  return out;
}

std::vector<Triangle> read_triangles(const JsonCursor& array) {
  if (const auto b = block(array, 3, true)) {
    std::vector<Triangle> out(b->count / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {block_int(*b, 3 * i), block_int(*b, 3 * i + 1), block_int(*b, 3 * i + 2)};
    return out;
  }
  const auto& a = array_of(array);
  std::vector<Triangle> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& r = row_at(array, i, a[i], 3, "a triangle [a, b, c]");
    if (r[0].is_number_unsigned() && r[1].is_number_unsigned() && r[2].is_number_unsigned() &&
        r[0].get<unsigned long long>() <= INT_MAX && r[1].get<unsigned long long>() <= INT_MAX &&
        r[2].get<unsigned long long>() <= INT_MAX) {
      out[i] = {int(r[0].get<unsigned long long>()), int(r[1].get<unsigned long long>()),
                int(r[2].get<unsigned long long>())};
    } else {
      const JsonCursor e = array.at(i);
      out[i] = {int_at(e, 0, r[0]), int_at(e, 1, r[1]), int_at(e, 2, r[2])};
    }
  }
  return out;
}

std::vector<GroupedEdge> read_edges(const JsonCursor& array) {
  if (const auto b = block(array, 3, true)) {
    std::vector<GroupedEdge> out(b->count / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {block_int(*b, 3 * i), block_int(*b, 3 * i + 1), block_int(*b, 3 * i + 2)};
    return out;
  }
  const auto& a = array_of(array);
  std::vector<GroupedEdge> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& r = row_at(array, i, a[i], 3, "an edge [a, b, group]");
    const JsonCursor e = array.at(i);
    out[i] = {int_at(e, 0, r[0]), int_at(e, 1, r[1]), int_at(e, 2, r[2])};
  }
  return out;
}

std::vector<BoundaryGroup> read_groups(const JsonCursor& array) {
  const std::size_t n = array.size();
  std::vector<BoundaryGroup> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const JsonCursor g = array.at(i);
    out[i].id = read_int(g.at("id"));
    out[i].name = g.string_or("name", "");
  }
  return out;
}

MaterialRef read_material_ref(const JsonCursor& object) {
  MaterialRef m;
  m.id = read_int(object.at("id"));
  m.name = object.string_or("name", "");
  return m;
}

// ---- semantic checks ------------------------------------------------------------------------

void fail(const std::string& file, const std::string& where, const std::string& problem) {
  throw InputError(file + ": " + where + ": " + problem);
}

std::string item(const std::string& key, std::size_t index) { return key + "[" + std::to_string(index) + "]"; }

void check_finite(const std::string& file, const std::string& key, const std::vector<Vec2>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y))
      fail(file, item(key, i), "coordinate is not finite");
}

void check_finite(const std::string& file, const std::string& key, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) fail(file, item(key, i), "value is not finite");
}

void check_length(const std::string& file, const std::string& key, std::size_t actual, std::size_t expected,
                  const std::string& what) {
  if (actual != expected)
    fail(file, key, "has " + std::to_string(actual) + " entries, expected " + std::to_string(expected) + " (" + what + ")");
}

void check_triangles(const std::string& file, const std::string& key, const std::vector<Triangle>& triangles,
                     std::size_t node_count) {
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    for (int v : t)
      if (v < 0 || std::size_t(v) >= node_count)
        fail(file, item(key, i), "node index " + std::to_string(v) + " out of range (" + std::to_string(node_count) + " nodes)");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      fail(file, item(key, i), "repeats a node (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                                   std::to_string(t[2]) + ")");
  }
}

void check_group_ref(const std::string& file, const std::string& where, int group, const std::set<int>& group_ids) {
  if (!reserved_group(group) && !group_ids.count(group))
    fail(file, where, "boundary group " + std::to_string(group) + " is not listed in \"groups\"");
}

void check_edges(const std::string& file, const std::string& key, const std::vector<GroupedEdge>& edges,
                 std::size_t node_count, const std::set<int>& group_ids) {
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const GroupedEdge& e = edges[i];
    for (int v : {e.a, e.b})
      if (v < 0 || std::size_t(v) >= node_count)
        fail(file, item(key, i), "node index " + std::to_string(v) + " out of range (" + std::to_string(node_count) + " nodes)");
    if (e.a == e.b) fail(file, item(key, i), "joins node " + std::to_string(e.a) + " to itself");
    check_group_ref(file, item(key, i), e.group, group_ids);
  }
}

std::set<int> check_groups(const std::string& file, const std::string& key, const std::vector<BoundaryGroup>& groups) {
  std::set<int> ids;
  for (std::size_t i = 0; i < groups.size(); ++i)
    if (!ids.insert(groups[i].id).second)
      fail(file, item(key, i), "group id " + std::to_string(groups[i].id) + " appears twice");
  return ids;
}

std::set<int> check_unique_ids(const std::string& file, const std::string& key, const std::vector<MaterialRef>& refs) {
  std::set<int> ids;
  for (std::size_t i = 0; i < refs.size(); ++i)
    if (!ids.insert(refs[i].id).second) fail(file, item(key, i), "id " + std::to_string(refs[i].id) + " appears twice");
  return ids;
}

// ---- writing --------------------------------------------------------------------------------

namespace {
constexpr std::size_t writer_flush_bytes = 1 << 20;  // buffer size before handing text to the stream
constexpr std::size_t scalars_per_line = 16;          // flat arrays: values per line
}

void append_double(std::string& out, double x) {
  char buf[40];
  auto r = std::to_chars(buf, buf + 32, x);
  // "3" would read back as an integer and "-0" as integer zero, losing the sign: keep a float form.
  bool integral_text = true;
  for (const char* p = buf; p != r.ptr; ++p)
    if (*p == '.' || *p == 'e' || *p == 'n' || *p == 'i') { integral_text = false; break; }
  if (integral_text) { *r.ptr++ = '.'; *r.ptr++ = '0'; }
  out.append(buf, r.ptr);
}

std::string double_text(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

namespace {
inline void append_int(std::string& out, long long i) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, i);
  out.append(buf, r.ptr);
}
}  // namespace

JsonWriter::JsonWriter(std::ostream& out) : out_(out) { buffer_.reserve(writer_flush_bytes + 4096); }

JsonWriter::~JsonWriter() = default;

void JsonWriter::flush_if_full() {
  if (buffer_.size() >= writer_flush_bytes) {
    out_.write(buffer_.data(), std::streamsize(buffer_.size()));
    buffer_.clear();
  }
}

void JsonWriter::header(const std::string& kind, int version) {
  buffer_ += "{";
  key("format");
  string("offsetmesh-" + kind);
  key("version");
  integer(version);
}

void JsonWriter::key(std::string_view name) {
  buffer_ += first_key_ ? "\n  " : ",\n  ";
  first_key_ = false;
  string(name);
  buffer_ += ": ";
}

void JsonWriter::value(const Json& small) {
  buffer_ += small.dump(-1, ' ', false, Json::error_handler_t::replace);
  flush_if_full();
}

void JsonWriter::pretty(const Json& small) {
  const std::string text = small.dump(2, ' ', false, Json::error_handler_t::replace);
  for (char ch : text) {
    buffer_ += ch;
    if (ch == '\n') buffer_ += "  ";
  }
  flush_if_full();
}

void JsonWriter::number(double x) { append_double(buffer_, x); }
void JsonWriter::integer(long long i) { append_int(buffer_, i); }
void JsonWriter::string(std::string_view s) { buffer_ += Json(std::string(s)).dump(-1, ' ', false, Json::error_handler_t::replace); }
void JsonWriter::boolean(bool b) { buffer_ += b ? "true" : "false"; }
void JsonWriter::raw(std::string_view text) {
  buffer_ += text;
  flush_if_full();
}

// Bulk arrays: "[\n    item,\n    item\n  ]".
#define OFFSETMESH_WRITE_ARRAY(container, emit)            \
  buffer_ += "[";                                         \
  for (std::size_t i = 0; i < (container).size(); ++i) {  \
    buffer_ += i ? ",\n    " : "\n    ";                  \
    emit;                                                 \
    flush_if_full();                                      \
  }                                                       \
  buffer_ += (container).empty() ? "]" : "\n  ]";

void JsonWriter::points(const std::vector<Vec2>& p) {
  OFFSETMESH_WRITE_ARRAY(p, {
    buffer_ += '[';
    append_double(buffer_, p[i].x);
    buffer_ += ',';
    append_double(buffer_, p[i].y);
    buffer_ += ']';
  })
}

// Flat arrays of scalars: scalars_per_line to a line.
#define OFFSETMESH_WRITE_SCALARS(container, emit)                                          \
  buffer_ += "[";                                                                         \
  for (std::size_t i = 0; i < (container).size(); ++i) {                                  \
    buffer_ += i == 0 ? "\n    " : (i % scalars_per_line == 0 ? ",\n    " : ", ");        \
    emit;                                                                                 \
    flush_if_full();                                                                      \
  }                                                                                       \
  buffer_ += (container).empty() ? "]" : "\n  ]";

void JsonWriter::doubles(const std::vector<double>& v) { OFFSETMESH_WRITE_SCALARS(v, append_double(buffer_, v[i])) }
void JsonWriter::ints(const std::vector<int>& v) { OFFSETMESH_WRITE_SCALARS(v, append_int(buffer_, v[i])) }
void JsonWriter::longs(const std::vector<long>& v) { OFFSETMESH_WRITE_SCALARS(v, append_int(buffer_, v[i])) }

#undef OFFSETMESH_WRITE_SCALARS

void JsonWriter::triangles(const std::vector<Triangle>& t) {
  OFFSETMESH_WRITE_ARRAY(t, {
    buffer_ += '[';
    append_int(buffer_, t[i][0]);
    buffer_ += ',';
    append_int(buffer_, t[i][1]);
    buffer_ += ',';
    append_int(buffer_, t[i][2]);
    buffer_ += ']';
  })
}

void JsonWriter::edges(const std::vector<GroupedEdge>& e) {
  OFFSETMESH_WRITE_ARRAY(e, {
    buffer_ += '[';
    append_int(buffer_, e[i].a);
    buffer_ += ',';
    append_int(buffer_, e[i].b);
    buffer_ += ',';
    append_int(buffer_, e[i].group);
    buffer_ += ']';
  })
}

#undef OFFSETMESH_WRITE_ARRAY

void JsonWriter::groups(const std::vector<BoundaryGroup>& g) { value(groups_json(g)); }

void JsonWriter::finish() {
  buffer_ += "\n}\n";
  out_.write(buffer_.data(), std::streamsize(buffer_.size()));
  buffer_.clear();
  out_.flush();
}

Json groups_json(const std::vector<BoundaryGroup>& groups) {
  Json a = Json::array();
  for (const auto& g : groups) a.push_back({{"id", g.id}, {"name", g.name}});
  return a;
}

Json material_ref_json(const MaterialRef& ref) { return {{"id", ref.id}, {"name", ref.name}}; }

}  // namespace offsetmesh::format_io
