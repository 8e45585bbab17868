#include "formats/vtu_writer.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <functional>
#include <ostream>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"

namespace offsetmesh {
namespace {

static_assert(std::endian::native == std::endian::little, "the appended blocks are written by memcpy");

constexpr int vtk_triangle = 5;
constexpr std::size_t ascii_values_per_line = 16;  // flat integer arrays
constexpr std::size_t flush_bytes = 1 << 20;
// Entries converted per chunk when an appended block is not the caller's array as it stands
// (points padded to 3D, integers narrowed): 4096 points are 96 kB on the stack.
constexpr std::size_t stream_chunk_entries = 4096;

// Buffered text with exact numbers: the shortest text that reads back as the same double, "-0"
// written as "0" (VTK readers and older tools parse both; the ASCII output has always done so).
class Out {
 public:
  explicit Out(std::ostream& out) : out_(out) { buffer_.reserve(flush_bytes + 256); }
  ~Out() { flush(); }
  Out& operator<<(std::string_view s) { buffer_.append(s); return maybe_flush(); }
  Out& operator<<(char c) { buffer_ += c; return maybe_flush(); }
  Out& operator<<(double v) {
    if (v == 0) v = 0;
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buffer_.append(tmp, r.ptr);
    return maybe_flush();
  }
  Out& operator<<(long long v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buffer_.append(tmp, r.ptr);
    return maybe_flush();
  }
  Out& operator<<(int v) { return *this << (long long)v; }
  Out& operator<<(std::size_t v) { return *this << (long long)v; }
  void bytes(const void* data, std::size_t n) {
    flush();
    if (n) out_.write(static_cast<const char*>(data), std::streamsize(n));
  }
  void flush() {
    out_.write(buffer_.data(), std::streamsize(buffer_.size()));
    buffer_.clear();
  }

 private:
  Out& maybe_flush() {
    if (buffer_.size() >= flush_bytes) flush();
    return *this;
  }
  std::ostream& out_;
  std::string buffer_;
};

// XML attribute values: the few characters that would end or break the attribute.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void check_array(const VtuArray& a, std::size_t entries, const char* kind) {
  if (a.components < 1 || a.values.size() != entries * std::size_t(a.components))
    throw InputError(std::string("vtu export: ") + kind + " array \"" + a.name + "\" has " + std::to_string(a.values.size()) +
                     " values; expected " + std::to_string(entries) + " x " + std::to_string(a.components));
}

// The arrays in file order. ASCII: written in place. Binary: each DataArray gets an offset into
// the appended block, and the bytes are written after the XML.
class Arrays {
 public:
  Arrays(Out& out, bool binary) : out_(out), binary_(binary) {}

  void floats(const std::string& indent, const std::string& attributes, const double* v, std::size_t n,
              std::size_t components) {
    open(indent, "Float64", attributes, n * sizeof(double));
    if (binary_) return queue_copy(v, n * sizeof(double));
    for (std::size_t i = 0; i < n; ++i)
      out_ << (i % components == 0 ? std::string_view("          ") : std::string_view(" ")) << v[i]
           << ((i + 1) % components == 0 ? std::string_view("\n") : std::string_view());
    close(indent);
  }

  // Flat integers, 16 to a line in ASCII; `type` names the VTK type of the binary form (Int32,
  // UInt8); ASCII keeps `ascii_type` (Int64 for the cell arrays, as written since the start).
  template <class T, class Get>
  void integers(const std::string& indent, const char* ascii_type, const char* binary_type, const std::string& attributes,
                std::size_t n, Get get) {
    if (binary_) {
      open(indent, binary_type, attributes, n * sizeof(T));
      // Converted when the appended block is written, a chunk at a time: no copy of the array.
      return queue_stream(n * sizeof(T), [n, get](Out& out) {
        T chunk[stream_chunk_entries];
        for (std::size_t k0 = 0; k0 < n; k0 += stream_chunk_entries) {
          const std::size_t m = std::min(stream_chunk_entries, n - k0);
          for (std::size_t k = 0; k < m; ++k) chunk[k] = T(get(k0 + k));
          out.bytes(chunk, m * sizeof(T));
        }
      });
    }
    open(indent, ascii_type, attributes, 0);
    for (std::size_t k = 0; k < n; ++k)
      out_ << (k % ascii_values_per_line == 0 ? std::string_view("          ") : std::string_view(" ")) << (long long)get(k)
           << (k % ascii_values_per_line == ascii_values_per_line - 1 || k + 1 == n ? std::string_view("\n") : std::string_view());
    close(indent);
  }

  // Rows of three integers, one per line in ASCII (connectivity).
  void triangles(const std::string& indent, const std::vector<Triangle>& t) {
    if (binary_) {
      open(indent, "Int32", " Name=\"connectivity\"", t.size() * sizeof(Triangle));
      return queue_copy(t.data(), t.size() * sizeof(Triangle));
    }
    open(indent, "Int64", " Name=\"connectivity\"", 0);
    for (const auto& tri : t) out_ << "          " << tri[0] << ' ' << tri[1] << ' ' << tri[2] << "\n";
    close(indent);
  }

  void points(const std::string& indent, const std::vector<Vec2>& p) {
    if (binary_) {
      open(indent, "Float64", " NumberOfComponents=\"3\"", p.size() * 3 * sizeof(double));
      return queue_stream(p.size() * 3 * sizeof(double), [&p](Out& out) {
        double chunk[3 * stream_chunk_entries];
        for (std::size_t i0 = 0; i0 < p.size(); i0 += stream_chunk_entries) {
          const std::size_t m = std::min(stream_chunk_entries, p.size() - i0);
          for (std::size_t i = 0; i < m; ++i) {
            chunk[3 * i] = p[i0 + i].x;
            chunk[3 * i + 1] = p[i0 + i].y;
            chunk[3 * i + 2] = 0.0;
          }
          out.bytes(chunk, m * 3 * sizeof(double));
        }
      });
    }
    open(indent, "Float64", " NumberOfComponents=\"3\"", 0);
    for (const auto& q : p) out_ << "          " << q.x << ' ' << q.y << " 0\n";
    close(indent);
  }

  // <AppendedData encoding="raw">_<UInt64 length><bytes>...</AppendedData>
  void appended() {
    if (!binary_) return;
    out_ << "  <AppendedData encoding=\"raw\">\n   _";
    for (const Block& b : blocks_) {
      const std::uint64_t n = b.bytes;
      out_.bytes(&n, sizeof n);
      if (b.data) out_.bytes(b.data, b.bytes);
      else b.stream(out_);
    }
    out_ << "\n  </AppendedData>\n";
  }

 private:
  struct Block {
    const void* data = nullptr;  // borrowed, or
    std::function<void(Out&)> stream;  // writes the block's bytes (converted from the caller's array)
    std::size_t bytes = 0;
  };
  void open(const std::string& indent, const char* type, const std::string& attributes, std::size_t bytes) {
    out_ << indent << "<DataArray type=\"" << std::string_view(type) << '"' << std::string_view(attributes);
    if (binary_) {
      out_ << " format=\"appended\" offset=\"" << (long long)offset_ << "\"/>\n";
      offset_ += sizeof(std::uint64_t) + bytes;
    } else {
      out_ << " format=\"ascii\">\n";
    }
  }
  void close(const std::string& indent) { out_ << indent << "</DataArray>\n"; }
  void queue_copy(const void* data, std::size_t bytes) { blocks_.push_back({data, {}, bytes}); }
  void queue_stream(std::size_t bytes, std::function<void(Out&)> stream) {
    blocks_.push_back({nullptr, std::move(stream), bytes});
  }

  Out& out_;
  bool binary_;
  std::size_t offset_ = 0;
  std::vector<Block> blocks_;
};

void float_arrays(Arrays& a, const std::vector<VtuArray>& arrays, std::size_t entries) {
  for (const auto& v : arrays)
    a.floats("        ", " Name=\"" + xml_escaped(v.name) + "\" NumberOfComponents=\"" + std::to_string(v.components) + "\"",
             v.values.data(), v.values.size(), std::size_t(v.components));
  (void)entries;
}

// Entries: points, cells (connectivity, material, region) and the tuples of the caller's arrays.
std::size_t entries_in(const Grid& g, const VtuContent& c) {
  return g.nodes.size() * (1 + c.point_data.size()) + g.triangles.size() * (3 + c.cell_data.size());
}

}  // namespace

void write_vtu(std::ostream& stream, const Grid& grid, const VtuContent& content, Encoding encoding) {
  const std::size_t n = grid.nodes.size(), t = grid.triangles.size();
  for (const auto& a : content.point_data) check_array(a, n, "point");
  for (const auto& a : content.cell_data) check_array(a, t, "cell");
  const bool binary = writes_binary(encoding, entries_in(grid, content));
  auto per_triangle = [](const std::vector<int>& v) {
    return [&v](std::size_t k) { return k < v.size() ? v[k] : 0; };
  };
  Out out(stream);
  Arrays arrays(out, binary);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << t << "\">\n";
  out << "      <PointData";
  if (!content.point_scalars.empty()) out << " Scalars=\"" << xml_escaped(content.point_scalars) << '"';
  if (!content.point_vectors.empty()) out << " Vectors=\"" << xml_escaped(content.point_vectors) << '"';
  out << ">\n";
  float_arrays(arrays, content.point_data, n);
  out << "      </PointData>\n";
  out << "      <CellData Scalars=\"material\">\n";
  arrays.integers<std::int32_t>("        ", "Int32", "Int32", " Name=\"material\"", t, per_triangle(grid.triangle_material));
  if (content.region_array)
    arrays.integers<std::int32_t>("        ", "Int32", "Int32", " Name=\"region\"", t, per_triangle(grid.triangle_region));
  float_arrays(arrays, content.cell_data, t);
  out << "      </CellData>\n";
  out << "      <Points>\n";
  arrays.points("        ", grid.nodes);
  out << "      </Points>\n";
  out << "      <Cells>\n";
  arrays.triangles("        ", grid.triangles);
  arrays.integers<std::int32_t>("        ", "Int64", "Int32", " Name=\"offsets\"", t, [](std::size_t k) { return 3 * (k + 1); });
  arrays.integers<std::uint8_t>("        ", "UInt8", "UInt8", " Name=\"types\"", t, [](std::size_t) { return vtk_triangle; });
  out << "      </Cells>\n";
  out << "    </Piece>\n  </UnstructuredGrid>\n";
  arrays.appended();
  out << "</VTKFile>\n";
}

void write_vtu_file(const std::string& path, const Grid& grid, const VtuContent& content, Encoding encoding) {
  write_file_atomic(path, [&](std::ostream& out) { write_vtu(out, grid, content, encoding); });
}

}  // namespace offsetmesh
