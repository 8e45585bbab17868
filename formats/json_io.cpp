#include "formats/json_io.hpp"

#include <bit>
#include <cctype>
#include <climits>
#include <cmath>
#include <fstream>

#include "libcommon/atomic_file.hpp"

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

Json read_stage_document(const StageText& text, const std::string& path, const std::string& kind) {
  Json doc;
  try {
    doc = parse_json_text(text.json(), path);
  } catch (const Json::exception& e) {
    // Syntax errors come back from parse_json_text as InputError; this is the rest (a number
    // literal that overflows a double, invalid UTF-8).
    throw InputError(path + ": unreadable JSON: " + e.what());
  }
  check_format_header(doc, path, "offsetmesh-" + kind, 1);
  return doc;
}

Json read_stage_document(const std::string& path, const std::string& kind) {
  return read_stage_document(read_stage_text(path), path, kind);
}

namespace {

// A bulk block's Json::binary subtype: width, storage type and (text blocks) all-integers.
std::uint64_t bulk_subtype(std::size_t width, BulkType type, bool all_integers) {
  return std::uint64_t(width) * 8 + std::uint64_t(type) * 2 + (all_integers ? 1 : 0);
}

std::size_t bulk_type_size(BulkType type) { return type == BulkType::i32 ? 4 : 8; }

// The keys whose arrays may be bulk blocks (see read_lean_document).
bool bulk_key(const std::string& key) {
  static const std::set<std::string> keys = {"nodes", "triangles", "triangle_material", "triangle_region",
                                             "boundary_edges", "h", "T", "grad", "origin", "layer",
                                             "boundary_ids", "points", "spacing", "segments", "metric"};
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
    out = Json::binary(std::move(bytes), bulk_subtype(width, BulkType::text_f64, all_integers));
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

std::optional<Json> parse_lean_document(std::string_view json_text) {
  Json root;
  LeanParser parser(json_text);
  if (!parser.parse(root) || !root.is_object()) return std::nullopt;
  return root;
}

std::optional<Json> read_lean_document(const std::string& path) {
  const std::optional<std::string> text = slurp(path);
  if (!text) return std::nullopt;
  return parse_lean_document(*text);
}

StageText read_stage_text(const std::string& path) {
  StageText t;
  if (std::optional<std::string> bytes = slurp(path)) {
    t.bytes = std::move(*bytes);
  } else {
    t.bytes = read_file_text(path);  // throws the usual "cannot open" InputError
  }
  const void* nul = std::memchr(t.bytes.data(), '\0', t.bytes.size());
  if (nul == nullptr) {
    t.json_size = t.bytes.size();
    return t;
  }
  const std::size_t at = std::size_t(static_cast<const char*>(nul) - t.bytes.data());
  if (t.bytes.compare(at, binary_marker.size(), binary_marker) != 0)
    throw InputError(path + ": byte " + std::to_string(at) +
                     ": a NUL byte that does not start the raw-le marker (neither JSON text nor JSON + binary block; damaged file?)");
  t.json_size = at;
  t.block_offset = at + binary_marker.size();
  t.has_block = true;
  return t;
}

std::optional<BulkShape> bulk_shape(const Json& value) {
  if (!value.is_binary()) return std::nullopt;
  const Json::binary_t& b = value.get_binary();
  BulkShape shape;
  shape.width = std::size_t(b.subtype() / 8);
  shape.type = BulkType((b.subtype() / 2) % 4);
  shape.all_integers = b.subtype() % 2 == 1;
  shape.count = b.size() / bulk_type_size(shape.type);
  shape.bytes = b.data();
  return shape;
}

namespace {

constexpr int max_reference_depth = 8;  // steps[k].T, loops[i].points: references sit near the top
constexpr std::uint64_t max_reference_count = std::uint64_t(1) << 40;  // per dimension: no overflow below

bool is_reference(const Json& v) { return v.is_object() && v.contains("encoding"); }

std::string dtype_name(BulkType t) {
  switch (t) {
    case BulkType::f64: return "f64";
    case BulkType::i32: return "i32";
    case BulkType::i64: return "i64";
    default: return "text";
  }
}

std::string shape_text(std::size_t width) { return width == 0 ? "[n]" : "[n, " + std::to_string(width) + "]"; }

std::uint64_t reference_integer(const JsonCursor& ref, const std::string& key) {
  const JsonCursor c = ref.at(key);
  if (!c.value().is_number_integer() || (c.value().is_number_integer() && !c.value().is_number_unsigned() &&
                                         c.value().get<long long>() < 0))
    c.fail("expected an integer >= 0");
  return c.value().get<std::uint64_t>();
}

// One reference resolved into a bulk block (see attach_binary_blocks).
void resolve_reference(Json& v, const JsonCursor& ref, std::string_view block) {
  const std::string encoding = ref.at("encoding").string();
  if (encoding != "raw-le") ref.at("encoding").fail("encoding \"" + encoding + "\" is not supported (expected \"raw-le\")");
  const std::string dtype = ref.at("dtype").string();
  BulkType type;
  if (dtype == "f64") type = BulkType::f64;
  else if (dtype == "i32") type = BulkType::i32;
  else if (dtype == "i64") type = BulkType::i64;
  else ref.at("dtype").fail("dtype \"" + dtype + "\" is not one of f64, i32, i64");
  const JsonCursor shape = ref.at("shape");
  const std::size_t dims = shape.size();
  if (dims != 1 && dims != 2) shape.fail("expected [n] or [n, width], got " + std::to_string(dims) + " dimensions");
  std::uint64_t extent[2] = {0, 1};
  for (std::size_t d = 0; d < dims; ++d) {
    const JsonCursor e = shape.at(d);
    if (!e.value().is_number_unsigned() || e.value().get<std::uint64_t>() > max_reference_count)
      e.fail("expected an integer between 0 and 2^40");
    extent[d] = e.value().get<std::uint64_t>();
  }
  if (dims == 2 && extent[1] == 0) shape.at(1).fail("a row width must be >= 1");
  const std::uint64_t offset = reference_integer(ref, "offset");
  const std::uint64_t bytes = reference_integer(ref, "bytes");
  // extent[1] is a row width (small) in practice; the product is checked against overflow anyway.
  if (extent[1] > max_reference_count / (extent[0] == 0 ? 1 : extent[0])) shape.fail("too many entries");
  const std::uint64_t expected = extent[0] * extent[1] * bulk_type_size(type);
  if (bytes != expected)
    ref.at("bytes").fail(std::to_string(bytes) + " bytes do not match shape and dtype (" + std::to_string(expected) + " bytes of " + dtype + ")");
  if (offset > block.size() || bytes > block.size() - offset)
    ref.at("offset").fail("offset " + std::to_string(offset) + " + " + std::to_string(bytes) +
                          " bytes run past the end of the binary block (" + std::to_string(block.size()) + " bytes)");
  const auto* first = reinterpret_cast<const std::uint8_t*>(block.data() + offset);
  v = Json::binary(std::vector<std::uint8_t>(first, first + bytes),
                   bulk_subtype(dims == 2 ? std::size_t(extent[1]) : 0, type, true));
}

void resolve_references(Json& v, const JsonCursor& at, std::string_view block, int depth) {
  if (depth > max_reference_depth) return;
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (depth == 0 && it.key() == "binary_block") continue;  // the block's own record
      if (is_reference(*it)) {
        resolve_reference(*it, at.at(it.key()), block);
      } else if (it->is_object() || it->is_array()) {
        resolve_references(*it, at.at(it.key()), block, depth + 1);
      }
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      Json& e = v[i];
      if (is_reference(e)) {
        resolve_reference(e, at.at(i), block);
      } else if (e.is_object() || e.is_array()) {
        resolve_references(e, at.at(i), block, depth + 1);
      }
    }
  }
}

}  // namespace

void attach_binary_blocks(Json& doc, const StageText& text, const std::string& path) {
  const JsonCursor root(doc, path);
  if (!text.has_block) {
    // A text file: references, if any, are reported by the read_* functions (no walk over a
    // text document's large arrays here).
    if (root.has("binary_block"))
      root.at("binary_block").fail("the file has no raw-le block after its JSON text (truncated file?)");
    return;
  }
  if (!root.has("binary_block"))
    root.fail("a raw-le block follows the JSON text, but there is no \"binary_block\" record");
  const JsonCursor record = root.at("binary_block");
  const std::string encoding = record.at("encoding").string();
  if (encoding != "raw-le") record.at("encoding").fail("encoding \"" + encoding + "\" is not supported (expected \"raw-le\")");
  const std::uint64_t bytes = reference_integer(record, "bytes");
  const std::string_view block = text.block();
  if (bytes != block.size())
    record.at("bytes").fail("says " + std::to_string(bytes) + " bytes, the block after the JSON text has " +
                            std::to_string(block.size()) + " (truncated or damaged file)");
  resolve_references(doc, root, block, 0);
}

namespace {

// A bulk block of `width`-wide rows (0: flat), or nullopt for a plain array. A text block of
// another width sends the caller to the plain document (an empty one fits every width); a raw-le
// block must have exactly `binary_type` and `width`, else the reader fails naming the key.
std::optional<BulkShape> block(const JsonCursor& c, std::size_t width, bool integers, BulkType binary_type) {
  if (is_reference(c.value()))
    c.fail("a raw-le reference that the file's binary block does not resolve (no block after the JSON text)");
  std::optional<BulkShape> shape = bulk_shape(c.value());
  if (!shape) return std::nullopt;
  if (shape->type != BulkType::text_f64) {
    if (shape->type != binary_type || shape->width != width)
      c.fail("expected a raw-le block of dtype " + dtype_name(binary_type) + " and shape " + shape_text(width) +
             ", got dtype " + dtype_name(shape->type) + " and shape " + shape_text(shape->width));
    return shape;
  }
  if (shape->count == 0) return shape;
  if (shape->width != width || (integers && !shape->all_integers)) throw NeedPlainDocument{};
  return shape;
}

inline int block_int(const BulkShape& b, std::size_t i) {
  const double v = b.value(i);
  if (!(v >= double(INT_MIN) && v <= double(INT_MAX))) throw NeedPlainDocument{};
  return int(v);
}

// A raw-le block copied into a vector of T (whose layout is the block's rows).
template <class T>
std::vector<T> copy_block(const BulkShape& b, std::size_t numbers_per_item) {
  std::vector<T> out(b.count / numbers_per_item);
  if (!out.empty()) std::memcpy(out.data(), b.bytes, out.size() * sizeof(T));
  return out;
}

static_assert(std::endian::native == std::endian::little, "the raw-le blocks are read and written by memcpy");
static_assert(sizeof(Vec2) == 16 && sizeof(Triangle) == 12 && sizeof(GroupedEdge) == 12 && sizeof(long) == 8,
              "the raw-le rows map onto these types");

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
  if (const auto b = block(array, 2, false, BulkType::f64)) {
    if (b->type == BulkType::f64) {
      std::vector<Vec2> out = copy_block<Vec2>(*b, 2);
      for (std::size_t i = 0; i < out.size(); ++i)
        if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
          array.fail("entry " + std::to_string(i) + ": coordinate is not finite");
      return out;
    }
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
  if (const auto b = block(array, 0, false, BulkType::f64)) {
    if (b->type == BulkType::f64) {
      std::vector<double> out = copy_block<double>(*b, 1);
      for (std::size_t i = 0; i < out.size(); ++i)
        if (!std::isfinite(out[i])) array.fail("entry " + std::to_string(i) + ": value is not finite");
      return out;
    }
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
  if (const auto b = block(array, 0, true, BulkType::i32)) {
    if (b->type == BulkType::i32) return copy_block<int>(*b, 1);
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
  if (const auto b = block(array, 0, true, BulkType::i64)) {
    if (b->type == BulkType::i64) return copy_block<long>(*b, 1);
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

std::vector<Metric> read_metrics(const JsonCursor& array) {
  if (const auto b = block(array, 3, false, BulkType::f64)) {
    std::vector<Metric> out(b->count / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {b->value(3 * i), b->value(3 * i + 1), b->value(3 * i + 2)};
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i].m11) || !std::isfinite(out[i].m12) || !std::isfinite(out[i].m22)) {
        if (b->type != BulkType::text_f64) array.fail("entry " + std::to_string(i) + ": a component is not finite");
        throw NeedPlainDocument{};
      }
    return out;
  }
  const auto& a = array_of(array);
  std::vector<Metric> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& r = row_at(array, i, a[i], 3, "a metric [m11, m12, m22]");
    const JsonCursor e = array.at(i);
    out[i] = {number_at(e, 0, r[0]), number_at(e, 1, r[1]), number_at(e, 2, r[2])};
  }
  return out;
}

std::vector<Triangle> read_triangles(const JsonCursor& array) {
  if (const auto b = block(array, 3, true, BulkType::i32)) {
    if (b->type == BulkType::i32) return copy_block<Triangle>(*b, 3);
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
  if (const auto b = block(array, 3, true, BulkType::i32)) {
    if (b->type == BulkType::i32) return copy_block<GroupedEdge>(*b, 3);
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

JsonWriter::JsonWriter(std::ostream& out, bool binary) : out_(out), binary_(binary) {
  buffer_.reserve(writer_flush_bytes + 4096);
}

JsonWriter::~JsonWriter() = default;

void JsonWriter::flush_if_full() {
  if (buffer_.size() >= writer_flush_bytes) {
    out_.write(buffer_.data(), std::streamsize(buffer_.size()));
    written_ += buffer_.size();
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

void JsonWriter::reference(const char* dtype, std::size_t rows, std::size_t width, const void* data,
                           std::size_t bytes) {
  buffer_ += "{\"encoding\": \"raw-le\", \"dtype\": \"";
  buffer_ += dtype;
  buffer_ += "\", \"shape\": [";
  append_int(buffer_, (long long)rows);
  if (width != 0) {
    buffer_ += ", ";
    append_int(buffer_, (long long)width);
  }
  buffer_ += "], \"offset\": ";
  append_int(buffer_, (long long)block_bytes_);
  buffer_ += ", \"bytes\": ";
  append_int(buffer_, (long long)bytes);
  buffer_ += "}";
  blocks_.push_back({data, bytes});
  block_bytes_ += (bytes + binary_alignment - 1) / binary_alignment * binary_alignment;
}

void JsonWriter::points(const std::vector<Vec2>& p) {
  if (binary_) return reference("f64", p.size(), 2, p.data(), p.size() * sizeof(Vec2));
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

void JsonWriter::doubles(const std::vector<double>& v) {
  if (binary_) return reference("f64", v.size(), 0, v.data(), v.size() * sizeof(double));
  OFFSETMESH_WRITE_SCALARS(v, append_double(buffer_, v[i]))
}
void JsonWriter::metrics(const std::vector<Metric>& m) {
  static_assert(sizeof(Metric) == 3 * sizeof(double));
  if (binary_) return reference("f64", m.size(), 3, m.data(), m.size() * sizeof(Metric));
  OFFSETMESH_WRITE_ARRAY(m, {
    buffer_ += '[';
    append_double(buffer_, m[i].m11);
    buffer_ += ',';
    append_double(buffer_, m[i].m12);
    buffer_ += ',';
    append_double(buffer_, m[i].m22);
    buffer_ += ']';
  })
}

void JsonWriter::ints(const std::vector<int>& v) {
  if (binary_) return reference("i32", v.size(), 0, v.data(), v.size() * sizeof(int));
  OFFSETMESH_WRITE_SCALARS(v, append_int(buffer_, v[i]))
}
void JsonWriter::longs(const std::vector<long>& v) {
  if (binary_) return reference("i64", v.size(), 0, v.data(), v.size() * sizeof(long));
  OFFSETMESH_WRITE_SCALARS(v, append_int(buffer_, v[i]))
}

#undef OFFSETMESH_WRITE_SCALARS

void JsonWriter::triangles(const std::vector<Triangle>& t) {
  if (binary_) return reference("i32", t.size(), 3, t.data(), t.size() * sizeof(Triangle));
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
  if (binary_) return reference("i32", e.size(), 3, e.data(), e.size() * sizeof(GroupedEdge));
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
  if (!binary_) {
    buffer_ += "\n}\n";
    out_.write(buffer_.data(), std::streamsize(buffer_.size()));
    buffer_.clear();
    out_.flush();
    return;
  }
  // The record of the block, the JSON text padded with spaces to the alignment, the marker, then
  // every array at its offset with zero padding: the same bytes for the same data, every run.
  key("binary_block");
  buffer_ += "{\"encoding\": \"raw-le\", \"bytes\": ";
  append_int(buffer_, (long long)block_bytes_);
  buffer_ += "}\n}";
  while ((written_ + buffer_.size() + 1) % binary_alignment != 0) buffer_ += ' ';
  buffer_ += '\n';
  buffer_ += binary_marker;
  out_.write(buffer_.data(), std::streamsize(buffer_.size()));
  buffer_.clear();
  static constexpr char zeros[binary_alignment] = {};
  for (const PendingBlock& b : blocks_) {
    if (b.bytes != 0) out_.write(static_cast<const char*>(b.data), std::streamsize(b.bytes));
    const std::size_t pad = (binary_alignment - b.bytes % binary_alignment) % binary_alignment;
    out_.write(zeros, std::streamsize(pad));
  }
  blocks_.clear();
  out_.flush();
}

Json groups_json(const std::vector<BoundaryGroup>& groups) {
  Json a = Json::array();
  for (const auto& g : groups) a.push_back({{"id", g.id}, {"name", g.name}});
  return a;
}

Json material_ref_json(const MaterialRef& ref) { return {{"id", ref.id}, {"name", ref.name}}; }

}  // namespace offsetmesh::format_io
