// Density file reader and writer. Layout and constraints: formats/density.md.
#include "formats/density_file.hpp"

#include "formats/json_io.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

void validate_density(const DensityField& d, const std::string& file) {
  check_finite(file, "nodes", d.nodes);
  check_triangles(file, "triangles", d.triangles, d.nodes.size());
  check_length(file, "h", d.h.size(), d.nodes.size(), "one target edge length per node");
  for (std::size_t i = 0; i < d.h.size(); ++i)
    if (!(d.h[i] > 0) || !std::isfinite(d.h[i]))
      fail(file, item("h", i), "target edge length " + double_text(d.h[i]) + " must be finite and > 0");
  if (d.nodes.size() < 3) fail(file, "nodes", "a background triangulation needs at least 3 nodes");
  if (d.triangles.empty()) fail(file, "triangles", "a background triangulation needs at least one triangle");
}

}  // namespace

DensityField read_density_file(const std::string& path) {
  return read_stage_file(path, "density", [&](const JsonCursor& root) {
    DensityField d;
    d.nodes = read_points(root.at("nodes"));
    d.triangles = read_triangles(root.at("triangles"));
    d.h = read_doubles(root.at("h"));
    validate_density(d, path);
    return d;
  });
}

void write_density_file(const std::string& path, const DensityField& density, Encoding encoding) {
  validate_density(density, path + ": not written");
  write_file_atomic(path, [&](std::ostream& out) {
    JsonWriter w(out, writes_binary(encoding, entries_in(density.nodes) + entries_in(density.triangles) +
                                                     entries_in(density.h)));
    w.header("density");
    w.key("nodes"); w.points(density.nodes);
    w.key("triangles"); w.triangles(density.triangles);
    w.key("h"); w.doubles(density.h);
    w.finish();
  });
}

}  // namespace offsetmesh
