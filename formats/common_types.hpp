// Types that several stage files share.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "libcommon/geometry.hpp"
#include "libcommon/metric.hpp"

namespace offsetmesh {

// A named boundary group: boundary conditions attach to groups, one group per boundary marker /
// named group in the problem. Id 0 is reserved for "interface" (a segment between two regions) and
// id -1 for "internal constraint" only where a stage needs it; real groups start at 1.
struct BoundaryGroup {
  int id = 0;
  std::string name;
};

// A material as the mesh knows it (properties live in the system file).
struct MaterialRef {
  int id = 0;
  std::string name;
};

// An edge of a mesh on a boundary or interface, with its boundary group.
struct GroupedEdge {
  int a = 0, b = 0;  // node indices
  int group = 0;
};

using Triangle = std::array<int, 3>;  // node indices, counter-clockwise

}  // namespace offsetmesh
