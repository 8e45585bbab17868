#include "tools/assess/convergence.hpp"

#include <algorithm>
#include <cmath>

#include "libcommon/error.hpp"

namespace offsetmesh::assess {

ChangeNorm parse_change_norm(const std::string& name) {
  if (name == "l2") return ChangeNorm::l2;
  if (name == "linf") return ChangeNorm::linf;
  if (name == "nodes") return ChangeNorm::nodes;
  throw UsageError("--norm must be l2, linf or nodes (got '" + name + "')");
}

std::string change_norm_name(ChangeNorm norm) {
  switch (norm) {
    case ChangeNorm::l2: return "l2";
    case ChangeNorm::linf: return "linf";
    case ChangeNorm::nodes: return "nodes";
  }
  return "l2";
}

double relative_size_change(const std::vector<double>& h_new, const std::vector<double>& h_old,
                            const std::vector<double>& node_area, ChangeNorm norm) {
  require(h_new.size() == h_old.size() && h_new.size() == node_area.size(),
          "convergence: the new and previous size fields have different lengths (" + std::to_string(h_new.size()) +
              " and " + std::to_string(h_old.size()) + ")");
  if (norm == ChangeNorm::linf) {
    double worst = 0;
    for (std::size_t i = 0; i < h_new.size(); ++i)
      if (h_old[i] > 0) worst = std::max(worst, std::fabs(h_new[i] - h_old[i]) / h_old[i]);
    return worst;
  }
  if (norm == ChangeNorm::nodes) {
    double sum = 0, weight = 0;
    for (std::size_t i = 0; i < h_new.size(); ++i) {
      if (!(h_old[i] > 0)) continue;
      const double w = node_area[i] / (h_old[i] * h_old[i]);
      const double r = (h_new[i] - h_old[i]) / h_old[i];
      sum += w * r * r;
      weight += w;
    }
    return weight > 0 ? std::sqrt(sum / weight) : 0.0;
  }
  double diff = 0, base = 0;
  for (std::size_t i = 0; i < h_new.size(); ++i) {
    const double d = h_new[i] - h_old[i];
    diff += node_area[i] * d * d;
    base += node_area[i] * h_old[i] * h_old[i];
  }
  return base > 0 ? std::sqrt(diff / base) : 0.0;
}

ConvergenceDecision decide_convergence(const std::vector<double>& h_new, const std::optional<std::vector<double>>& h_old,
                                       const std::vector<double>& node_area, ChangeNorm norm, double tolerance) {
  ConvergenceDecision decision;
  if (!h_old) return decision;
  decision.size_change = relative_size_change(h_new, *h_old, node_area, norm);
  decision.converged = *decision.size_change < tolerance;
  return decision;
}

bool error_target_met(double estimate, double target) {
  return std::fabs(estimate - target) <= target_error_band * target;
}

}  // namespace offsetmesh::assess
