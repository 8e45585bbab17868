// Numbers and points as messages show them: the shortest text that reads back to the same double
// (std::to_chars), so a user can find the value in the file it came from; or, with a digit count,
// rounded to that many significant digits as printf's %.Ng (a coordinate of a mesh node, a step
// size in a stability message).
#pragma once

#include <string>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

std::string number_text(double v);
std::string point_text(Vec2 p);  // "(x, y)"
std::string number_text(double v, int significant_digits);
std::string point_text(Vec2 p, int significant_digits);

}  // namespace offsetmesh
