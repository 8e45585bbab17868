// Seed points for regions and holes named by a loop: a point well inside the loop and outside every
// other loop nested in it, i.e. inside the face that the loop bounds directly.
#pragma once

#include <optional>
#include <vector>

#include "formats/geometry_file.hpp"
#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

// A point strictly inside `outer` and outside each polygon of `excluded`, as far from all their
// edges as a set of horizontal scan lines finds; nullopt when no such point exists.
std::optional<Vec2> interior_point(const std::vector<Vec2>& outer, const std::vector<const std::vector<Vec2>*>& excluded);

// The closed polygon of a loop through the discretised points of its pieces.
std::vector<Vec2> loop_polygon(const BoundaryModel& model, const LoopRef& loop,
                               const std::vector<std::vector<int>>& piece_points, const std::vector<Vec2>& points);

// Fills in the seeds of model.seed_requests: sets geometry.regions[r].seed or appends a hole point.
void resolve_loop_seeds(const BoundaryModel& model, const std::vector<std::vector<int>>& piece_points,
                        GeometryFile& geometry);

}  // namespace offsetmesh::data_input
