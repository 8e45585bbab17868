// The interface between data_input and its OpenCASCADE module (liboffsetmesh_iges.so, iges_occt.cpp).
// OCCT's libraries take about 20 MB and 0.03 CPU s to load, and only an IGES import needs them, so
// they are linked by that module alone, which iges_import.cpp opens on the first IGES file. The module
// throws nothing across this boundary: it returns the model's edges or an error sentence.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::data_input {

struct IgesEdge {
  std::string name;  // "IGES edge K (circular arc)"
  bool line = false;
  double t0 = 0, t1 = 0;
  std::function<Vec2(double)> eval;  // exact, through OCCT (the module stays loaded)
};

struct IgesRead {
  std::string error;  // empty on success: then edges and tolerance are set
  std::vector<IgesEdge> edges;
  double tolerance = 0;  // iges_relative_tolerance times the model's x-y bounding-box diagonal
};

// The module's one entry point, looked up by this name.
using IgesReadFunction = void (*)(const char* path, double relative_tolerance, IgesRead* result);
inline constexpr const char* iges_read_symbol = "offsetmesh_iges_read";

}  // namespace offsetmesh::data_input
