// Solution file reader and writer. Layout and constraints: formats/solution.md.
#include "formats/solution_file.hpp"

#include "formats/json_io.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

void validate_solution(const Solution& s, const std::string& file) {
  if (s.steps.empty()) fail(file, "steps", "a solution needs at least one step");
  for (std::size_t k = 0; k < s.steps.size(); ++k) {
    const SolutionStep& step = s.steps[k];
    const std::string where = item("steps", k);
    if (!std::isfinite(step.time)) fail(file, where + ".time", "value is not finite");
    check_length(file, where + ".T", step.T.size(), s.node_count, "one value per grid node, node_count");
    check_length(file, where + ".grad", step.grad.size(), s.node_count, "one gradient per grid node, node_count");
    check_finite(file, where + ".T", step.T);
    check_finite(file, where + ".grad", step.grad);
    if (k > 0 && !(step.time > s.steps[k - 1].time))
      fail(file, where + ".time", "times must increase (" + double_text(step.time) + " after " +
                                      double_text(s.steps[k - 1].time) + ")");
  }
}

}  // namespace

Solution read_solution_file(const std::string& path) {
  return read_stage_file(path, "solution", [&](const JsonCursor& root) {
    Solution s;
    const long long n = root.at("node_count").integer();
    if (n < 0) root.at("node_count").fail("must be >= 0");
    s.node_count = std::size_t(n);
    s.grid = root.string_or("grid", "");
    s.solver = root.string_or("solver", "");
    const JsonCursor steps = root.at("steps");
    s.steps.resize(steps.size());
    for (std::size_t k = 0; k < s.steps.size(); ++k) {
      const JsonCursor step = steps.at(k);
      s.steps[k].time = step.at("time").number();
      s.steps[k].T = read_doubles(step.at("T"));
      s.steps[k].grad = read_points(step.at("grad"));
    }
    validate_solution(s, path);
    return s;
  });
}

void write_solution_file(const std::string& path, const Solution& solution, Encoding encoding) {
  validate_solution(solution, path + ": not written");
  write_file_atomic(path, [&](std::ostream& out) {
    std::size_t entries = 0;
    for (const SolutionStep& step : solution.steps) entries += entries_in(step.T) + entries_in(step.grad);
    JsonWriter w(out, writes_binary(encoding, entries));
    w.header("solution");
    w.key("node_count"); w.integer((long long)solution.node_count);
    w.key("grid"); w.string(solution.grid);
    w.key("solver"); w.string(solution.solver);
    w.key("steps");
    w.raw("[");
    for (std::size_t k = 0; k < solution.steps.size(); ++k) {
      const SolutionStep& step = solution.steps[k];
      w.raw(k ? ",\n  {\"time\": " : "\n  {\"time\": ");
      w.number(step.time);
      w.raw(",\n  \"T\": ");
      w.doubles(step.T);
      w.raw(",\n  \"grad\": ");
      w.points(step.grad);
      w.raw("}");
    }
    w.raw("\n  ]");
    w.finish();
  });
}

}  // namespace offsetmesh
