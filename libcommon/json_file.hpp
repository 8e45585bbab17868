// Reading JSON files with messages that name the file and the entity.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace offsetmesh {

using Json = nlohmann::json;

// Parses a JSON file; a syntax error names the file, line and column.
Json read_json_file(const std::string& path);

// Parses JSON text read from `path` (named in messages, with line and column of a syntax error).
Json parse_json_text(std::string_view text, const std::string& path);

// Checks the "format" and "version" header of a stage file: format must equal `format`, version
// must be an integer <= max_version. Throws InputError naming the file otherwise.
void check_format_header(const Json& doc, const std::string& path, const std::string& format, int max_version);

// Context for error messages while walking a JSON document: "file.json: regions[2].material".
class JsonCursor {
 public:
  JsonCursor(const Json& value, std::string file, std::string where = "");
  const Json& value() const { return *value_; }
  const std::string& where() const { return where_; }
  const std::string& file() const { return file_; }
  // "<file>: <where>" (or "<file>: top level"), the prefix of this cursor's messages.
  std::string context() const { return file_ + ": " + (where_.empty() ? std::string("top level") : where_); }

  bool has(const std::string& key) const;
  JsonCursor at(const std::string& key) const;      // required key; error names it
  JsonCursor at(std::size_t index) const;            // array element
  std::size_t size() const;                          // array size; error if not an array
  double number() const;                             // finite number
  long long integer() const;                         // an integer that fits in 64 bits
  long long integer_in(long long lo, long long hi) const;  // and lies in [lo, hi]
  std::string string() const;
  bool boolean() const;
  double number_or(const std::string& key, double fallback) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;

  // Throws InputError("<file>: <where>: <message>").
  [[noreturn]] void fail(const std::string& message) const;

 private:
  const Json* value_;
  std::string file_;
  std::string where_;
};

}  // namespace offsetmesh
