// Fast text output for the mesh exports: numbers formatted with std::to_chars (the shortest text
// that reads back to the same double, so exports round-trip exactly) straight into a fixed buffer
// that is written to the stream in large blocks. A million-triangle mesh is written in well under
// a second.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::post_process {

class TextWriter {
 public:
  explicit TextWriter(std::ostream& out) : out_(out), buffer_(new char[block_size + slack]), pos_(buffer_.get()) {}
  ~TextWriter() { flush(); }
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  TextWriter& operator<<(double v) {
    if (v == 0) v = 0;  // no "-0"
    pos_ = std::to_chars(pos_, pos_ + slack, v).ptr;
    return after_write();
  }
  TextWriter& operator<<(long long v) {
    pos_ = std::to_chars(pos_, pos_ + slack, v).ptr;
    return after_write();
  }
  TextWriter& operator<<(int v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(long v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(unsigned long v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(char c) {
    *pos_++ = c;
    return after_write();
  }
  TextWriter& operator<<(std::string_view s) { return append(s); }
  TextWriter& operator<<(const char* s) { return append(s); }
  TextWriter& operator<<(const std::string& s) { return append(s); }

  void flush() {
    out_.write(buffer_.get(), std::streamsize(pos_ - buffer_.get()));
    pos_ = buffer_.get();
  }

 private:
  // The buffer holds block_size bytes plus room for one number (at most 24 characters for a
  // double or a 64-bit integer); a write that reaches block_size flushes.
  static constexpr std::size_t block_size = 1 << 20;
  static constexpr std::size_t slack = 64;
  TextWriter& after_write() {
    if (std::size_t(pos_ - buffer_.get()) >= block_size) flush();
    return *this;
  }
  TextWriter& append(std::string_view s) {
    if (s.size() <= slack) {
      std::memcpy(pos_, s.data(), s.size());
      pos_ += s.size();
      return after_write();
    }
    flush();
    out_.write(s.data(), std::streamsize(s.size()));
    return *this;
  }
  std::ostream& out_;
  std::unique_ptr<char[]> buffer_;
  char* pos_;
};

// The node lines "x y 0\n" of mesh.msh and mesh.mesh (the same in both), formatted once: the
// coordinates are the exports' costliest numbers, and mesh.node takes them from here too ("x y"
// of each line). Exactly the text TextWriter writes for the same numbers.
class NodeLines {
 public:
  explicit NodeLines(const Grid& grid) {
    text_.reserve(grid.nodes.size() * typical_line_bytes);
    char line[2 * 32 + 4];
    for (const auto& p : grid.nodes) {
      char* at = number(line, p.x);
      *at++ = ' ';
      at = number(at, p.y);
      std::memcpy(at, " 0\n", 3);
      text_.append(line, std::size_t(at + 3 - line));
    }
  }
  const std::string& text() const { return text_; }

  // Calls row(i, "x y") for every node in order.
  template <class Row>
  void for_each_coordinate_pair(Row&& row) const {
    std::size_t begin = 0, i = 0;
    while (begin < text_.size()) {
      const std::size_t end = text_.find('\n', begin);
      row(i++, std::string_view(text_.data() + begin, end - 2 - begin));  // without " 0"
      begin = end + 1;
    }
  }

 private:
  static constexpr std::size_t typical_line_bytes = 40;
  static char* number(char* at, double v) {
    if (v == 0) v = 0;  // no "-0", as TextWriter
    return std::to_chars(at, at + 32, v).ptr;
  }
  std::string text_;
};

}  // namespace offsetmesh::post_process
