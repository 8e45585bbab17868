// The physics dialect shared by the problem file and the system file: formats/physics_json.hpp.
#include "formats/physics_json.hpp"

#include <climits>

namespace offsetmesh::physics_json {

namespace {

Vec2 read_xy(const JsonCursor& c) {
  if (!c.value().is_array() || c.size() != 2) c.fail("expected a point [x, y]");
  return {c.at(std::size_t(0)).number(), c.at(std::size_t(1)).number()};
}

}  // namespace

void read_bc_values(const JsonCursor& b, const std::string& label, ScalarReader scalar, BoundaryCondition& bc) {
  const std::string type = b.at("type").string();
  if (type == "dirichlet") {
    bc.type = BcType::dirichlet;
    bc.value = scalar(b.has("T") ? b.at("T") : b.at("value"));
  } else if (type == "neumann") {
    bc.type = BcType::neumann;
    bc.value = scalar(b.has("q") ? b.at("q") : b.at("value"));
  } else if (type == "robin") {
    bc.type = BcType::robin;
    bc.h = scalar(b.at("h"));
    bc.Tamb = scalar(b.at("Tamb"));
  } else {
    b.at("type").fail(label + ": unknown type '" + type + "' (dirichlet, neumann or robin)");
  }
}

void read_source_values(const JsonCursor& s, const std::string& label, ScalarReader scalar, Source& src) {
  const std::string type = s.at("type").string();
  src.strength = scalar(s.at("strength"));
  if (type == "area") {
    src.type = SourceType::area;
    src.material = s.string_or("material", "");
  } else if (type == "disc") {
    src.type = SourceType::disc;
    src.center = read_xy(s.at("center"));
    src.radius = s.at("radius").number();
  } else if (type == "point") {
    src.type = SourceType::point;
    src.center = read_xy(s.has("at") ? s.at("at") : s.at("center"));
  } else {
    s.at("type").fail(label + ": unknown type '" + type + "' (area, disc or point)");
  }
}

TimeSettings read_time(const JsonCursor& t, ScalarReader scalar) {
  TimeSettings ts;
  const std::string mode = t.string_or("mode", "steady");
  if (mode != "steady" && mode != "transient") t.at("mode").fail("time mode '" + mode + "' is steady or transient");
  ts.transient = mode == "transient";
  ts.theta = t.number_or("theta", 1.0);
  if (!(ts.theta >= 0 && ts.theta <= 1)) t.at("theta").fail("theta must lie in [0, 1]");
  if (t.has("dt")) ts.dt = t.at("dt").number();
  if (t.has("fourier")) ts.fourier = t.at("fourier").number();
  if (t.has("steps")) ts.steps = int(t.at("steps").integer_in(1, INT_MAX));
  if (t.has("end_time")) ts.end_time = t.at("end_time").number();
  if (t.has("initial")) ts.initial = scalar(t.at("initial"));
  ts.initial_solution = t.string_or("initial_solution", "");
  if (t.has("output_every")) ts.output_every = int(t.at("output_every").integer_in(1, INT_MAX));
  if (ts.output_every < 1) t.at("output_every").fail("output_every must be >= 1");
  if (ts.dt && !(*ts.dt > 0)) t.at("dt").fail("dt must be > 0");
  if (ts.fourier && !(*ts.fourier > 0)) t.at("fourier").fail("fourier must be > 0");
  if (ts.steps && *ts.steps < 1) t.at("steps").fail("steps must be >= 1");
  if (ts.end_time && !(*ts.end_time > 0)) t.at("end_time").fail("end_time must be > 0");
  if (ts.transient) {
    if (ts.dt.has_value() == ts.fourier.has_value()) t.fail("a transient run needs exactly one of \"dt\" and \"fourier\"");
    if (!ts.steps && !ts.end_time) t.fail("a transient run needs \"steps\" or \"end_time\"");
  }
  return ts;
}

Json time_json(const TimeSettings& t, Json (*scalar_json)(const ScalarExpr&)) {
  Json time = {{"mode", t.transient ? "transient" : "steady"}, {"theta", t.theta}};
  if (t.dt) time["dt"] = *t.dt;
  if (t.fourier) time["fourier"] = *t.fourier;
  if (t.steps) time["steps"] = *t.steps;
  if (t.end_time) time["end_time"] = *t.end_time;
  time["initial"] = scalar_json(t.initial);
  if (!t.initial_solution.empty()) time["initial_solution"] = t.initial_solution;
  time["output_every"] = t.output_every;
  return time;
}

}  // namespace offsetmesh::physics_json
