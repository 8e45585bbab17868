// The coordinate range the stages compute in, one rule for data_input (the model it builds) and
// the geometry file reader (a hand-written geometry.json handed straight to pre_process).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

// |x|, |y| at most max_coordinate_magnitude and a domain extent of at least min_domain_extent and
// at least min_relative_extent times the largest |coordinate|. Beyond it, products of four
// coordinates (circumcircles, areas squared) overflow or underflow and the digits of the points
// are lost; 1e+-30 leaves a factor 1e30 of headroom below what was seen to fail (1e+-100 to
// 1e+-150; docs/tools/data_input.md, "Coordinate range").
inline constexpr double max_coordinate_magnitude = 1e30;
inline constexpr double min_domain_extent = 1e-30;
inline constexpr double min_relative_extent = 1e-9;

// Throws InputError "FILE: ENTITY: the point (x, y) lies beyond ..." for the first point out of
// range (point_name(i) names what holds point i), then "FILE: the domain ..." when `domain` (the
// bounding box of everything, at least of the points; nullopt: nothing to check) reaches beyond
// the range or its extent is too small. Every message says to rescale.
void check_coordinate_range(const std::string& file, const std::vector<Vec2>& points, const std::optional<BoundingBox>& domain,
                            const std::function<std::string(std::size_t)>& point_name);

}  // namespace offsetmesh
