#include "tools/mesh2d/deployment_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"

namespace offsetmesh::mesh2d {

namespace {

std::vector<Vec2> oriented(std::vector<Vec2> pts, bool clockwise) {
  const double a = signed_area(pts);
  if ((clockwise && a > 0) || (!clockwise && a < 0)) std::reverse(pts.begin(), pts.end());
  return pts;
}

// The zero-area loop around a slit p0..pm: out along one side, back along the other.
std::vector<Vec2> slit_loop(const std::vector<Vec2>& chain) {
  std::vector<Vec2> loop(chain.begin(), chain.end());
  for (std::size_t i = chain.size() - 1; i-- > 1;) loop.push_back(chain[i]);
  return loop;
}

}  // namespace

BoundaryStart::BoundaryStart(const BoundaryFile& boundary, std::vector<DeployedNode>& nodes, ActiveRow& row) {
  for (std::size_t k = 0; k < boundary.loops.size(); ++k) {
    const BoundaryLoop& loop = boundary.loops[k];
    require(loop.points.size() >= 3, "boundary of region " + std::to_string(boundary.region_id) + ": loop " +
                                         std::to_string(k) + " has fewer than 3 points");
    for (std::size_t i = 0; i < loop.points.size(); ++i) {
      const long id = i < loop.point_ids.size() ? loop.point_ids[i] : -1;
      require(std::isfinite(loop.points[i].x) && std::isfinite(loop.points[i].y),
              "boundary of region " + std::to_string(boundary.region_id) + ": loop " + std::to_string(k) +
                  ", point " + std::to_string(i) + " has a non-finite coordinate");
      nodes.push_back({loop.points[i], NodeOrigin::boundary, 0, id});
      box.add(loop.points[i]);
    }
    const bool outer = k == 0;
    region_loops.push_back(oriented(loop.points, outer));
    row.loops.push_back({region_loops.back(), outer, 0.0});
  }
  for (const BoundarySlit& slit : boundary.slits) {
    for (std::size_t i = 0; i < slit.points.size(); ++i) {
      const long id = i < slit.point_ids.size() ? slit.point_ids[i] : -1;
      nodes.push_back({slit.points[i], NodeOrigin::boundary, 0, id});
    }
    if (slit.points.size() >= 2) {
      region_slits.push_back(slit.points);
      row.loops.push_back({slit_loop(slit.points), false, 0.0});
    }
  }
  for (std::size_t i = 0; i < boundary.fixed_nodes.size(); ++i) {
    const long id = i < boundary.fixed_ids.size() ? boundary.fixed_ids[i] : -1;
    nodes.push_back({boundary.fixed_nodes[i], NodeOrigin::fixed, 0, id});
  }
  guard = std::make_unique<RegionGuard>(region_loops, region_slits);
}

void StepCollapse::operator()(const std::vector<Vec2>& polygon, int layer, std::vector<Vec2>& secondary) {
  ++stats_.collapsed_regions;
  if (!previous_grid_) {
    std::vector<GridSegment> segs;
    for (std::size_t k = 0; k < previous_row_->loops.size(); ++k) {
      const auto& p = previous_row_->loops[k].points;
      for (std::size_t i = 0; i < p.size(); ++i)
        segs.push_back({p[i], p[(i + 1) % p.size()], static_cast<int>(k), static_cast<int>(i)});
    }
    previous_grid_ = std::make_unique<SegmentGrid>(std::move(segs));
  }
  const auto pts = collapse_overlap(polygon, size_, layer, options_, previous_grid_.get());
  secondary.insert(secondary.end(), pts.begin(), pts.end());
}

RowCrossings find_row_crossings(const std::vector<RowLoop>& advancing) {
  const SegmentGrid grid(closed_loop_segments(advancing));
  RowCrossings out;
  out.self.resize(advancing.size());
  for (const SegmentCrossing& c : grid.crossings([&](const GridSegment& s, const GridSegment& u) {
         if (s.loop != u.loop) return false;
         const int d = std::abs(s.index - u.index), n = static_cast<int>(advancing[s.loop].size());
         return d == 1 || d == n - 1;  // neighbours share a vertex
       })) {
    const GridSegment &s = grid.segments()[c.first], &u = grid.segments()[c.second];
    if (s.loop == u.loop)
      out.self[s.loop].push_back({s.index, u.index, c.t_first, c.t_second, c.point});
    else
      out.pairs.emplace_back(s.loop, u.loop);
  }
  return out;
}

void log_step_progress(const BoundaryFile& boundary, int layer, std::size_t nodes, const ActiveRow& row) {
  log_progress("region " + std::to_string(boundary.region_id) + ": layer " + std::to_string(layer) + ", " +
               std::to_string(nodes) + " nodes deployed, " + std::to_string(row.loops.size()) + " active loops");
}

void warn_if_unfinished(const BoundaryFile& boundary, const DeploymentOptions& options, const ActiveRow& row,
                        const std::string& field) {
  if (!row.loops.empty())
    log_warning("region " + std::to_string(boundary.region_id) + ": node deployment stopped after " +
                std::to_string(options.max_layers) + " layers with " + std::to_string(row.loops.size()) +
                " loops still active (raise max_layers, or check " + field + ")");
}

}  // namespace offsetmesh::mesh2d
