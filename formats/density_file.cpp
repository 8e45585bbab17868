// Density file reader and writer. Layout and constraints: formats/density.md.
#include "formats/density_file.hpp"

#include "formats/json_io.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

std::string metric_text(const Metric& m) {
  return "[" + double_text(m.m11) + ", " + double_text(m.m12) + ", " + double_text(m.m22) + "]";
}

void validate_metrics(const DensityField& d, const std::string& file) {
  check_length(file, "metric", d.metric.size(), d.nodes.size(), "one metric [m11, m12, m22] per node");
  for (std::size_t i = 0; i < d.metric.size(); ++i) {
    const Metric& m = d.metric[i];
    if (!is_positive_definite(m))
      fail(file, item("metric", i),
           "metric " + metric_text(m) + " is not symmetric positive definite (eigenvalues " +
               double_text(eigenvalues(m).low) + " and " + double_text(eigenvalues(m).high) +
               "; both must be > 0 and finite)");
    const double h = shortest_spacing(m);
    if (!(h > 0) || !std::isfinite(h))
      fail(file, item("metric", i), "metric " + metric_text(m) + " asks for a spacing that is not a finite length > 0");
  }
}

void validate_background(const DensityField& d, const std::string& file) {
  if (d.nodes.size() < 3) fail(file, "nodes", "a background triangulation needs at least 3 nodes");
  if (d.triangles.empty()) fail(file, "triangles", "a background triangulation needs at least one triangle");
}

void validate_density(const DensityField& d, const std::string& file) {
  check_finite(file, "nodes", d.nodes);
  check_triangles(file, "triangles", d.triangles, d.nodes.size());
  if (d.anisotropic()) validate_metrics(d, file);
  if (d.anisotropic() && d.h.empty()) return validate_background(d, file);  // a writer's metric alone
  check_length(file, "h", d.h.size(), d.nodes.size(), "one target edge length per node");
  for (std::size_t i = 0; i < d.h.size(); ++i)
    if (!(d.h[i] > 0) || !std::isfinite(d.h[i]))
      fail(file, item("h", i), "target edge length " + double_text(d.h[i]) + " must be finite and > 0");
  validate_background(d, file);
}

// The scalar view of a metric density: each node's shortest spacing.
std::vector<double> shortest_spacings(const std::vector<Metric>& metric) {
  std::vector<double> h(metric.size());
  for (std::size_t i = 0; i < metric.size(); ++i) h[i] = shortest_spacing(metric[i]);
  return h;
}

}  // namespace

DensityField read_density_file(const std::string& path) {
  return read_stage_file(path, "density", [&](const JsonCursor& root) {
    DensityField d;
    d.nodes = read_points(root.at("nodes"));
    d.triangles = read_triangles(root.at("triangles"));
    if (!root.has("metric") && !root.has("h"))
      root.fail("gives neither \"h\" nor \"metric\"; a density file gives one of them (formats/density.md)");
    if (root.has("metric") && root.has("h"))
      root.fail("has both \"h\" and \"metric\"; a density file gives one of them");
    if (root.has("metric")) {
      d.metric = read_metrics(root.at("metric"));
      d.h = shortest_spacings(d.metric);  // validate_density checks the metrics before this view
    } else {
      d.h = read_doubles(root.at("h"));
    }
    validate_density(d, path);
    return d;
  });
}

void write_density_file(const std::string& path, const DensityField& density, Encoding encoding) {
  validate_density(density, path + ": not written");
  write_file_atomic(path, [&](std::ostream& out) {
    JsonWriter w(out, writes_binary(encoding, entries_in(density.nodes) + entries_in(density.triangles) +
                                                     (density.anisotropic() ? density.metric.size() : density.h.size())));
    w.header("density");
    w.key("nodes"); w.points(density.nodes);
    w.key("triangles"); w.triangles(density.triangles);
    if (density.anisotropic()) {
      w.key("metric"); w.metrics(density.metric);
    } else {
      w.key("h"); w.doubles(density.h);
    }
    w.finish();
  });
}

}  // namespace offsetmesh
