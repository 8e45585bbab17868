// Fast text output for the mesh exports: numbers formatted with std::to_chars (the shortest text
// that reads back to the same double, so exports round-trip exactly) into a buffer written to the
// stream in large blocks. A million-triangle mesh is written in well under a second.
#pragma once

#include <charconv>
#include <ostream>
#include <string>
#include <string_view>

namespace offsetmesh::post_process {

class TextWriter {
 public:
  explicit TextWriter(std::ostream& out) : out_(out) { buffer_.reserve(block_size + 256); }
  ~TextWriter() { flush(); }
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  TextWriter& operator<<(double v) {
    if (v == 0) v = 0;  // no "-0"
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    return append({tmp, std::size_t(r.ptr - tmp)});
  }
  TextWriter& operator<<(long long v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    return append({tmp, std::size_t(r.ptr - tmp)});
  }
  TextWriter& operator<<(int v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(long v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(unsigned long v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(char c) { return append({&c, 1}); }
  TextWriter& operator<<(std::string_view s) { return append(s); }
  TextWriter& operator<<(const char* s) { return append(s); }
  TextWriter& operator<<(const std::string& s) { return append(s); }

  void flush() {
    out_.write(buffer_.data(), std::streamsize(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t block_size = 1 << 20;
  TextWriter& append(std::string_view s) {
    buffer_.append(s);
    if (buffer_.size() >= block_size) flush();
    return *this;
  }
  std::ostream& out_;
  std::string buffer_;
};

}  // namespace offsetmesh::post_process
