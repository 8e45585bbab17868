#include "libcommon/number_text.hpp"

#include <charconv>
#include <cstdio>

namespace offsetmesh {

std::string number_text(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string point_text(Vec2 p) { return "(" + number_text(p.x) + ", " + number_text(p.y) + ")"; }

std::string number_text(double v, int significant_digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, v);
  return buffer;
}

std::string point_text(Vec2 p, int significant_digits) {
  std::string text = "(";  // appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that form
  text += number_text(p.x, significant_digits);
  text += ", ";
  text += number_text(p.y, significant_digits);
  text += ")";
  return text;
}

}  // namespace offsetmesh
