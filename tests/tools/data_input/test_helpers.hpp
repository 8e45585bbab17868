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
