#include "libcommon/json_file.hpp"

#include <climits>
#include <cmath>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"

namespace offsetmesh {

Json read_json_file(const std::string& path) { return parse_json_text(read_file_text(path), path); }

Json parse_json_text(std::string_view text, const std::string& path) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // Translate the byte offset into line:column for the user.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": invalid JSON: " + e.what());
  } catch (const Json::exception& e) {  // e.g. a number out of range such as 1e999
    throw InputError(path + ": invalid JSON: " + e.what());
  }
}

void check_format_header(const Json& doc, const std::string& path, const std::string& format, int max_version) {
  if (!doc.is_object()) throw InputError(path + ": expected a JSON object with \"format\": \"" + format + "\"");
  auto f = doc.find("format");
  if (f == doc.end() || !f->is_string())
    throw InputError(path + ": missing \"format\" header (expected \"" + format + "\")");
  if (f->get<std::string>() != format)
    throw InputError(path + ": is a \"" + f->get<std::string>() + "\" file, expected \"" + format + "\"");
  auto v = doc.find("version");
  if (v == doc.end() || !v->is_number_integer())
    throw InputError(path + ": missing integer \"version\" in the " + format + " header");
  const bool too_large = v->is_number_unsigned() && v->get<unsigned long long>() > (unsigned long long)max_version;
  if (too_large || v->get<long long>() < 1 || v->get<long long>() > max_version)
    throw InputError(path + ": " + format + " version " + v->dump() +
                     " is not supported (this build reads versions 1.." + std::to_string(max_version) + ")");
}

JsonCursor::JsonCursor(const Json& value, std::string file, std::string where)
    : value_(&value), file_(std::move(file)), where_(std::move(where)) {}

void JsonCursor::fail(const std::string& message) const {
  throw InputError(file_ + ": " + (where_.empty() ? std::string("top level") : where_) + ": " + message);
}

bool JsonCursor::has(const std::string& key) const { return value_->is_object() && value_->contains(key); }

JsonCursor JsonCursor::at(const std::string& key) const {
  if (!value_->is_object()) fail("expected an object");
  auto it = value_->find(key);
  const std::string child = where_.empty() ? key : where_ + "." + key;
  if (it == value_->end()) fail("missing required key \"" + key + "\"");
  return JsonCursor(*it, file_, child);
}

JsonCursor JsonCursor::at(std::size_t index) const {
  if (!value_->is_array()) fail("expected an array");
  if (index >= value_->size()) fail("index " + std::to_string(index) + " out of range");
  return JsonCursor((*value_)[index], file_, where_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonCursor::size() const {
  if (!value_->is_array()) fail("expected an array");
  return value_->size();
}

double JsonCursor::number() const {
  if (!value_->is_number()) fail("expected a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("number is not finite");
  return x;
}

long long JsonCursor::integer() const {
  if (!value_->is_number_integer()) fail("expected an integer");
  if (value_->is_number_unsigned() && value_->get<unsigned long long>() > (unsigned long long)LLONG_MAX)
    fail("integer " + value_->dump() + " is too large (at most " + std::to_string(LLONG_MAX) + ")");
  return value_->get<long long>();
}

long long JsonCursor::integer_in(long long lo, long long hi) const {
  const long long x = integer();
  if (x < lo || x > hi)
    fail("integer " + std::to_string(x) + " is out of range (expected " + std::to_string(lo) + " to " +
         std::to_string(hi) + ")");
  return x;
}

std::string JsonCursor::string() const {
  if (!value_->is_string()) fail("expected a string");
  return value_->get<std::string>();
}

bool JsonCursor::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false");
  return value_->get<bool>();
}

double JsonCursor::number_or(const std::string& key, double fallback) const {
  return has(key) ? at(key).number() : fallback;
}

std::string JsonCursor::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? at(key).string() : fallback;
}

}  // namespace offsetmesh
