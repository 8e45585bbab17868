// Helpers of the data_input tests: a problem from JSON text, segment lengths, error messages.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "libcommon/error.hpp"
#include "tools/data_input/curve_discretisation.hpp"
#include "tools/data_input/problem_reader.hpp"

namespace offsetmesh::data_input::test {

inline ProblemImport problem_from_text(const std::string& text, const std::string& name = "test-problem.json") {
  return read_problem(name, Json::parse(text));
}

inline GeometryFile geometry_from_text(const std::string& text, DiscretisationReport* report = nullptr) {
  return discretise(problem_from_text(text).model, {}, report);
}

inline double segment_length(const GeometryFile& g, const GeometrySegment& s) {
  return distance(g.points[s.a], g.points[s.b]);
}

// The segments of one entity, in file order.
inline std::vector<GeometrySegment> entity_segments(const GeometryFile& g, int entity) {
  std::vector<GeometrySegment> out;
  for (const auto& s : g.segments)
    if (s.entity == entity) out.push_back(s);
  return out;
}

// Segment lengths in order along the boundary of a geometry that is one closed loop (every point
// on two segments), starting at segment 0; empty when the segments are not one such loop.
inline std::vector<double> loop_segment_lengths(const GeometryFile& g) {
  std::vector<std::vector<int>> at(g.points.size());
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    at[g.segments[k].a].push_back(int(k));
    at[g.segments[k].b].push_back(int(k));
  }
  std::vector<double> lengths;
  if (g.segments.empty()) return lengths;
  int segment = 0, point = g.segments[0].b;
  for (std::size_t step = 0; step < g.segments.size(); ++step) {
    lengths.push_back(segment_length(g, g.segments[segment]));
    if (at[point].size() != 2) return {};
    segment = at[point][0] == segment ? at[point][1] : at[point][0];
    const GeometrySegment& s = g.segments[segment];
    point = s.a == point ? s.b : s.a;
  }
  if (segment != 0) return {};
  return lengths;
}

// Expects an InputError whose message contains every one of `parts`.
inline void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown; expected a message with '" << parts.front() << "'";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& part : parts) EXPECT_NE(message.find(part), std::string::npos) << "message: " << message << "\nmissing: " << part;
  }
}

}  // namespace offsetmesh::data_input::test
