#include "tools/data_input/shared_edges.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <optional>
#include <cstdint>
#include <unordered_map>

#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"

namespace offsetmesh::data_input {

int merge_shared_edges(BoundaryModel& model) {
  const std::size_t n = model.pieces.size();
  std::unordered_map<std::uint64_t, int> first_of;  // unordered vertex pair -> kept piece
  std::vector<int> new_index(n, -1);
  std::vector<bool> flip(n, false);
  std::vector<Piece> kept;
  kept.reserve(n);
  int dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Piece& p = model.pieces[i];
    if (p.start != p.end && p.curve->is_straight()) {
      const auto lo = static_cast<std::uint64_t>(std::min(p.start, p.end));
      const auto hi = static_cast<std::uint64_t>(std::max(p.start, p.end));
      const auto [it, inserted] = first_of.try_emplace((lo << 32) | hi, static_cast<int>(kept.size()));
      if (!inserted) {
        const Piece& k = kept[it->second];
        new_index[i] = it->second;
        flip[i] = k.start != p.start;
        ++dropped;
        log_verbose(model.source + ": " + model.entities[p.entity] + " and " + model.entities[k.entity] +
                    " share the edge " + point_text(model.vertices[p.start]) + " - " + point_text(model.vertices[p.end]) +
                    "; meshed once, the interface between their regions");
        continue;
      }
    }
    new_index[i] = static_cast<int>(kept.size());
    kept.push_back(p);
  }
  if (dropped == 0) return 0;
  model.pieces.swap(kept);
  for (LoopRef& loop : model.loops)
    for (std::size_t k = 0; k < loop.pieces.size(); ++k) {
      const int old = loop.pieces[k];
      loop.pieces[k] = new_index[old];
      if (flip[old]) loop.reversed[k] = !loop.reversed[k];
    }
  return dropped;
}

namespace {

constexpr double tangent_tolerance = 1e-12;

struct Circle {
  int piece;
  const ArcCurve* arc;
  BoundingBox box;  // a little larger than the circle
};

// The pieces that are full circles.
std::vector<Circle> full_circles(const BoundaryModel& model) {
  std::vector<Circle> circles;
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    const Piece& p = model.pieces[i];
    const auto* arc = dynamic_cast<const ArcCurve*>(p.curve.get());
    if (!arc || p.start != p.end || std::fabs(std::fabs(arc->sweep_rad()) - 2 * M_PI) > 1e-12) continue;
    const double r = arc->radius() * (1 + 4 * tangent_tolerance);
    BoundingBox box;
    box.add(arc->center() - Vec2{r, r});
    box.add(arc->center() + Vec2{r, r});
    circles.push_back({static_cast<int>(i), arc, box});
  }
  return circles;
}

// The pairs of circles whose boxes overlap, (first, second) in model order, sorted.
std::vector<std::pair<int, int>> overlapping_pairs(const std::vector<Circle>& circles) {
  std::vector<int> order(circles.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return circles[a].box.min.x != circles[b].box.min.x ? circles[a].box.min.x < circles[b].box.min.x : a < b;
  });
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const BoundingBox &a = circles[order[i]].box, &b = circles[order[j]].box;
      if (b.min.x > a.max.x) break;
      if (b.min.y > a.max.y || a.min.y > b.max.y) continue;
      pairs.emplace_back(std::min(order[i], order[j]), std::max(order[i], order[j]));
    }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// The point where circles a and b touch (externally, or internally on the larger one), if they do.
std::optional<Vec2> tangent_point(const ArcCurve& a, const ArcCurve& b) {
  const Vec2 d = b.center() - a.center();
  const double dist = norm(d), ra = a.radius(), rb = b.radius();
  if (!(dist > 0)) return std::nullopt;
  const Vec2 u = d / dist;
  if (std::fabs(dist - (ra + rb)) <= tangent_tolerance * (ra + rb)) return a.center() + u * ra;  // externally tangent
  if (std::fabs(dist - std::fabs(ra - rb)) <= tangent_tolerance * std::max(ra, rb))
    return ra > rb ? a.center() + u * ra : b.center() - u * rb;  // internally: on the larger one
  return std::nullopt;
}

// Vertices no piece uses any more (the second circles' old corners) go; indices are compacted.
void drop_unused_vertices(BoundaryModel& model) {
  std::vector<char> vertex_used(model.vertices.size(), 0);
  for (const Piece& p : model.pieces) vertex_used[p.start] = vertex_used[p.end] = 1;
  for (int v : model.fixed_vertices) vertex_used[v] = 1;
  std::vector<int> new_index(model.vertices.size(), -1);
  std::vector<Vec2> kept;
  for (std::size_t v = 0; v < model.vertices.size(); ++v)
    if (vertex_used[v]) {
      new_index[v] = static_cast<int>(kept.size());
      kept.push_back(model.vertices[v]);
    }
  if (kept.size() == model.vertices.size()) return;
  model.vertices.swap(kept);
  for (Piece& p : model.pieces) {
    p.start = new_index[p.start];
    p.end = new_index[p.end];
  }
  for (int& v : model.fixed_vertices) v = new_index[v];
}

}  // namespace

int align_tangent_circles(BoundaryModel& model) {
  const std::vector<Circle> circles = full_circles(model);
  if (circles.size() < 2) return 0;
  std::vector<char> aligned(circles.size(), 0);
  int count = 0;
  for (const auto& [i, j] : overlapping_pairs(circles)) {
    if (aligned[i] || aligned[j]) continue;
    const ArcCurve &a = *circles[i].arc, &b = *circles[j].arc;
    const std::optional<Vec2> tangent = tangent_point(a, b);
    if (!tangent) continue;
    const Vec2 touch = *tangent;
    Piece &pa = model.pieces[circles[i].piece], &pb = model.pieces[circles[j].piece];
    const auto realign = [&](Piece& p, const ArcCurve& arc) {
      const Vec2 r = touch - arc.center();
      p.curve = std::make_shared<ArcCurve>(arc.center(), arc.radius(), std::atan2(r.y, r.x), arc.sweep_rad());
    };
    realign(pa, a);
    realign(pb, b);
    model.vertices[pa.start] = touch;
    pb.start = pb.end = pa.start;
    aligned[i] = aligned[j] = 1;
    count += 2;
    log_verbose(model.source + ": " + model.entities[pa.entity] + " and " + model.entities[pb.entity] + " touch at " +
                point_text(touch) + "; both start there, so they meet at one node");
  }
  if (count > 0) drop_unused_vertices(model);
  return count;
}

}  // namespace offsetmesh::data_input
