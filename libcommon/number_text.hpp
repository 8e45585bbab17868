// Numbers and points as messages show them: the shortest text that reads back to the same double
// (std::to_chars), so a user can find the value in the file it came from.
#pragma once

#include <string>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

std::string number_text(double v);
std::string point_text(Vec2 p);  // "(x, y)"

}  // namespace offsetmesh
