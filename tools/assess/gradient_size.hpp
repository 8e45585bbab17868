// The paper's physics criterion (Sullivan & Zhang 1997, Module 6): with physics resolution R the
// user asks for R elements along the solution's range, so each element should see a temperature
// change of dT* = (max T - min T) / R. With the recovered nodal gradient, the element length that
// gives that change is hp = dT* / |grad T|. "Range 0-100 and R = 20: a node about every 5 degrees;
// a 10 degree drop across an element halves the size there."
#pragma once

#include <vector>

#include "formats/grid_file.hpp"
#include "tools/assess/size_gradation.hpp"

namespace offsetmesh::assess {

// Target temperature change per element, dT* = (max T - min T) / R. Throws InputError for R < 1.
double target_value_change(const std::vector<double>& T, int physics_resolution);

// Nodal physics size hp_i = dT* / |grad T_i| clamped to [limits.min_size, limits.max_size]; a zero
// gradient gives max_size. grad: #nodes recovered gradients. No gradation here (size_gradation.hpp).
std::vector<double> gradient_size(const std::vector<Vec2>& grad, double target_change, const SizeLimits& limits);

// How even the per-element temperature change dT (max - min nodal T over a triangle) is: the
// paper's aim is dT = dT* everywhere, so p95 / mean near 1 and a small coefficient of variation.
struct ValueChangeStatistics {
  double max = 0, mean = 0, p95 = 0;
  double cv = 0;  // standard deviation / mean (0 when the mean is 0)
};

// Statistics over the triangles of `change` (#triangles); p95 is the nearest-rank 95th percentile.
ValueChangeStatistics value_change_statistics(std::vector<double> change);

}  // namespace offsetmesh::assess
