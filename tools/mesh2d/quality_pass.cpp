#include "tools/mesh2d/quality_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>
#include <unordered_set>

namespace offsetmesh::mesh2d {

namespace {

using namespace region_cdt;


constexpr double degrees_per_radian = 180.0 / 3.14159265358979323846;

// sin^2 of the smallest angle of triangle (a, b, c): the smallest angle (<= 60 deg) lies between
// the two longest edges, sin = 2 area / (l_max l_mid). Monotone in the angle, no trigonometry: the
// pass compares angles through it. 0 for a degenerate triangle.
double smallest_angle_sin2(const Point& a, const Point& b, const Point& c) {
  const double ab = CGAL::squared_distance(a, b), bc = CGAL::squared_distance(b, c), ca = CGAL::squared_distance(c, a);
  const double twice_area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  const double shortest = std::min({ab, bc, ca});
  const double product = shortest == ab ? bc * ca : (shortest == bc ? ab * ca : ab * bc);
  return product > 0 ? twice_area * twice_area / product : 0.0;
}

// Radius ratio 2r/R of triangle (a, b, c): 1 for an equilateral triangle, 0 for a degenerate one;
// (b + c - a)(c + a - b)(a + b - c) / (a b c) with a, b, c the edge lengths.
double radius_ratio(const Point& a, const Point& b, const Point& c) {
  const double la = std::sqrt(CGAL::squared_distance(b, c)), lb = std::sqrt(CGAL::squared_distance(c, a)),
               lc = std::sqrt(CGAL::squared_distance(a, b));
  const double product = la * lb * lc;
  return product > 0 ? (lb + lc - la) * (lc + la - lb) * (la + lb - lc) / product : 0.0;
}

double sin2_of_deg(double deg) {
  const double s = std::sin(deg / (180.0 / 3.14159265358979323846));
  return s * s;
}

// Angle at a in triangle (a, b, c), degrees.
double angle_at_deg(const Point& a, const Point& b, const Point& c) {
  const double ux = b.x() - a.x(), uy = b.y() - a.y(), vx = c.x() - a.x(), vy = c.y() - a.y();
  return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * degrees_per_radian;
}

class QualityPass {
 public:
  // Inputs below first_movable are boundary and fixed nodes; nodes[i] gives input i's layer.
  QualityPass(Cdt& cdt, int first_movable, const std::vector<DeployedNode>& nodes, const QualityOptions& options,
              TriangulationStats& stats)
      : cdt_(cdt), first_movable_(first_movable), nodes_(nodes), options_(options), stats_(stats),
        target_sin2_(sin2_of_deg(options.target_angle_deg)) {}

  // Steiner vertices get inputs next_input, next_input + 1, ...; their layers are returned.
  std::vector<int> run(int next_input, std::size_t mesh_nodes) {
    next_input_ = next_input;
    max_inserted_ = static_cast<std::size_t>(std::max(64.0, options_.max_inserted_fraction * double(mesh_nodes)));
    // Four scans of all faces in all: before, after the insertions, after the smoothing, at the end.
    std::vector<Face_handle> bad = bad_faces_everywhere();
    stats_.quality_bad_before = bad.size();
    if (bad.empty() && options_.global_sweeps == 0 && options_.mean_sweeps == 0) return {};
    smooth_around(bad);
    refine(bad);  // flips keep faces alive: the handles are still faces (push() checks them again)
    // The faces still bad, and the interior nodes of every face below sweep_below_angle_deg.
    const double below = sin2_of_deg(options_.sweep_below_angle_deg);
    bad.clear();
    std::vector<Vertex_handle> poor;
    // The same scan marks the movable nodes of triangles below mean_below_radius_ratio for the
    // mean smoothing (by input index: the flags outlive flips and moves).
    const bool mean = options_.mean_sweeps > 0;
    if (mean) mean_visit_.assign(static_cast<std::size_t>(next_input_), 0);
    for (Face_handle f : cdt_.finite_face_handles()) {
      if (!f->info().in_region()) continue;
      if (improvable(f)) bad.push_back(f);
      if (options_.global_sweeps > 0 && smallest_angle(f).first < below)
        for (int k = 0; k < 3; ++k)
          if (movable(f->vertex(k))) poor.push_back(f->vertex(k));
      if (mean && radius_ratio(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()) < options_.mean_below_radius_ratio)
        for (int k = 0; k < 3; ++k)
          if (movable(f->vertex(k))) mean_visit_[static_cast<std::size_t>(f->vertex(k)->info().input)] = 1;
    }
    smooth_around(bad);
    // Global sweeps for the min angle, in input order (a good mesh has few such nodes).
    std::sort(poor.begin(), poor.end(), [](Vertex_handle x, Vertex_handle y) { return x->info().input < y->info().input; });
    poor.erase(std::unique(poor.begin(), poor.end()), poor.end());
    for (int sweep = 0; sweep < options_.global_sweeps; ++sweep)
      for (Vertex_handle v : poor) smooth_vertex(v, below);
    if (options_.fixed_sweeps > 0 && options_.fixed_rings > 0) relax_near_fixed();
    if (mean) smooth_for_mean();
    // A move raises its star's smallest angle but may lower another star triangle below the
    // target: off-centres once more for those.
    refine(bad_faces_everywhere());
    // What the off-centres could not fix (refused near a segment): the smallest-angle smoothing
    // once more around those faces.
    std::vector<Face_handle> left = bad_faces_everywhere();
    if (!left.empty()) {
      smooth_around(left);
      left = bad_faces_everywhere();
    }
    stats_.quality_bad_after = left.size();
    return inserted_layers_;
  }

 private:
  bool movable(Vertex_handle v) const { return v->info().input >= first_movable_; }
  int layer_of(Vertex_handle v) const {
    const std::size_t i = static_cast<std::size_t>(v->info().input);
    return i < nodes_.size() ? nodes_[i].layer : inserted_layers_[i - nodes_.size()];
  }

  // Smallest angle of f (degrees) and the vertex index where it is.
  // Smallest angle of f as sin^2 (smallest_angle_sin2), and the vertex index where it is: the
  // vertex opposite the shortest edge.
  std::pair<double, int> smallest_angle(Face_handle f) const {
    const Point &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
    const double opposite[3] = {CGAL::squared_distance(b, c), CGAL::squared_distance(c, a), CGAL::squared_distance(a, b)};
    const int at = opposite[0] <= opposite[1] ? (opposite[0] <= opposite[2] ? 0 : 2) : (opposite[1] <= opposite[2] ? 1 : 2);
    return {smallest_angle_sin2(a, b, c), at};
  }

  // Region angle at a boundary vertex: the sum of its in-region face angles.
  double region_angle_deg(Vertex_handle v) const {
    double sum = 0;
    Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
    do {
      if (!cdt_.is_infinite(fc) && fc->info().in_region()) {
        const int k = fc->index(v);
        sum += angle_at_deg(v->point(), fc->vertex(Cdt::ccw(k))->point(), fc->vertex(Cdt::cw(k))->point());
      }
    } while (++fc != done);
    return sum;
  }

  // A region triangle below the target whose smallest angle is not an input corner's.
  bool improvable(Face_handle f) const {
    if (cdt_.is_infinite(f) || !f->info().in_region()) return false;
    const auto [sin2, k] = smallest_angle(f);
    if (sin2 >= target_sin2_) return false;
    const Vertex_handle v = f->vertex(k);
    return movable(v) || region_angle_deg(v) >= options_.corner_angle_deg;
  }

  std::vector<Face_handle> bad_faces_everywhere() const {
    std::vector<Face_handle> bad;
    for (Face_handle f : cdt_.finite_face_handles())
      if (improvable(f)) bad.push_back(f);
    return bad;
  }

  // Lawson flips from the star of v until every unconstrained edge there is Delaunay again.
  void restore_delaunay(Vertex_handle v) {
    std::vector<std::pair<Vertex_handle, Vertex_handle>> stack;
    Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
    do
      for (int i = 0; i < 3; ++i) stack.emplace_back(fc->vertex(Cdt::cw(i)), fc->vertex(Cdt::ccw(i)));
    while (++fc != done);
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      Face_handle f;
      int i;
      if (!cdt_.is_edge(a, b, f, i)) continue;
      const Face_handle g = f->neighbor(i);
      if (cdt_.is_infinite(f) || cdt_.is_infinite(g) || !cdt_.is_flipable(f, i)) continue;
      const Vertex_handle c = f->vertex(i), d = g->vertex(g->index(f));
      cdt_.flip(f, i);
      stack.emplace_back(a, c);
      stack.emplace_back(c, b);
      stack.emplace_back(b, d);
      stack.emplace_back(d, a);
    }
  }

  // Smallest angle (as sin^2) of the star of v with v at p; -1 when a star triangle would not be
  // positive.
  double star_quality(Vertex_handle v, const Point& p, const std::vector<Face_handle>& star) const {
    double worst = 1;
    for (Face_handle f : star) {
      const int k = f->index(v);
      const Point& a = f->vertex(Cdt::ccw(k))->point();
      const Point& b = f->vertex(Cdt::cw(k))->point();
      if (CGAL::orientation(p, a, b) != CGAL::LEFT_TURN) return -1;
      worst = std::min(worst, smallest_angle_sin2(p, a, b));
    }
    return worst;
  }

  // Fills star_ with the faces around v, in circulator order, when v is movable and every one of
  // them is a finite region face; false otherwise (v is then left alone).
  bool gather_interior_star(Vertex_handle v) {
    if (!movable(v)) return false;
    star_.clear();
    Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
    do {
      if (cdt_.is_infinite(fc) || !fc->info().in_region()) return false;
      star_.push_back(fc);
    } while (++fc != done);
    return true;
  }

  // Adds to (ex, ey) the apex of the equilateral triangle on the link edge (a, b), on the star's
  // side (left of a->b).
  static void add_equilateral_apex(const Point& a, const Point& b, double& ex, double& ey) {
    constexpr double half_sqrt3 = 0.86602540378443865;
    const double mx = 0.5 * (a.x() + b.x()), my = 0.5 * (a.y() + b.y());
    const double dx = b.x() - a.x(), dy = b.y() - a.y();
    ex += mx - half_sqrt3 * dy;
    ey += my + half_sqrt3 * dx;
  }

  // The two positions the mean and fixed-node smoothings try for interior node v over star_ (as
  // gather_interior_star left it): its ODT point (the area-weighted mean of the star's
  // circumcentres) and the mean apex of equilateral triangles on its link edges. False when the
  // star has no positive area.
  bool odt_and_apex(Vertex_handle v, Point candidates[2]) const {
    const Point& here = v->point();
    double ox = 0, oy = 0, weight = 0, ex = 0, ey = 0;
    for (Face_handle f : star_) {
      const int k = f->index(v);
      const Point& a = f->vertex(Cdt::ccw(k))->point();
      const Point& b = f->vertex(Cdt::cw(k))->point();
      const double area = (a.x() - here.x()) * (b.y() - here.y()) - (a.y() - here.y()) * (b.x() - here.x());
      const Point centre = CGAL::circumcenter(here, a, b);
      ox += area * centre.x();
      oy += area * centre.y();
      weight += area;
      add_equilateral_apex(a, b, ex, ey);
    }
    if (!(weight > 0)) return false;
    const double n = double(star_.size());
    candidates[0] = Point(ox / weight, oy / weight);
    candidates[1] = Point(ex / n, ey / n);
    return true;
  }

  // Of the candidates for v, the one whose star (star_) has the largest sum of 2r/R above
  // sum_before, with every star triangle positive and its smallest angle's sin^2 at or above
  // floor_sin2[j] (one per star triangle); -1 when none gains.
  int best_by_radius_ratio_sum(Vertex_handle v, const Point candidates[2], double sum_before,
                               const std::vector<double>& floor_sin2) const {
    constexpr double min_gain = 1e-6;  // per star: no churning on round-off
    double best = sum_before + min_gain;
    int chosen = -1;
    for (int c = 0; c < 2; ++c) {
      const Point& p = candidates[c];
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      double sum = 0;
      bool ok = true;
      for (std::size_t j = 0; j < star_.size(); ++j) {
        const Face_handle f = star_[j];
        const int k = f->index(v);
        const Point& a = f->vertex(Cdt::ccw(k))->point();
        const Point& b = f->vertex(Cdt::cw(k))->point();
        if (CGAL::orientation(p, a, b) != CGAL::LEFT_TURN || smallest_angle_sin2(p, a, b) < floor_sin2[j]) { ok = false; break; }
        sum += radius_ratio(p, a, b);
      }
      if (ok && sum > best) { best = sum; chosen = c; }
    }
    return chosen;
  }

  // Moves v to the best of its candidate positions (centroid of the link; the mean of the apexes
  // of equilateral triangles on the link edges; halfway to each) when that raises the star's
  // smallest angle. Returns true when it moved.
  // only_below_sin2: leave v alone when its star's smallest angle is already above this.
  bool smooth_vertex(Vertex_handle v, double only_below_sin2 = 2.0) {
    if (!gather_interior_star(v)) return false;
    const std::vector<Face_handle>& star = star_;
    double cx = 0, cy = 0, ex = 0, ey = 0;
    for (Face_handle f : star) {
      const int k = f->index(v);
      const Point& a = f->vertex(Cdt::ccw(k))->point();
      const Point& b = f->vertex(Cdt::cw(k))->point();
      cx += a.x();
      cy += a.y();
      add_equilateral_apex(a, b, ex, ey);
    }
    const double n = double(star.size());
    const Point& here = v->point();
    const Point candidates[4] = {Point(cx / n, cy / n), Point(ex / n, ey / n),
                                 Point(0.5 * (here.x() + cx / n), 0.5 * (here.y() + cy / n)),
                                 Point(0.5 * (here.x() + ex / n), 0.5 * (here.y() + ey / n))};
    double best = star_quality(v, here, star);
    if (best >= only_below_sin2) return false;
    int chosen = -1;
    constexpr double min_gain = 1e-6;  // a move must gain this much sin^2: no churning on round-off
    for (int c = 0; c < 4; ++c) {
      const double q = star_quality(v, candidates[c], star);
      if (q > best + min_gain) { best = q; chosen = c; }
    }
    if (chosen < 0) return false;
    v->set_point(candidates[chosen]);
    if (!star_is_delaunay(v)) restore_delaunay(v);  // the check is the flips' first step, without edge look-ups
    ++stats_.quality_moved;
    return true;
  }

  // The mean smoothing (QualityOptions::mean_sweeps): sweeps over the marked nodes (mean_visit_),
  // each moved by mean_move; a node whose star changed is marked for the next sweep. Nodes are
  // visited in the vertex container's order, which depends only on the sequence of insertions and
  // removals: deterministic, and spatially coherent (the insertion was spatially sorted).
  void smooth_for_mean() {
    const double guard_sin2 = sin2_of_deg(options_.mean_guard_angle_deg);
    std::vector<char> next(mean_visit_.size(), 0);
    for (int sweep = 0; sweep < options_.mean_sweeps; ++sweep) {
      bool any = false;
      for (Vertex_handle v : cdt_.finite_vertex_handles()) {
        const std::size_t i = static_cast<std::size_t>(v->info().input);
        if (i >= mean_visit_.size() || !mean_visit_[i]) continue;
        mean_visit_[i] = 0;
        if (!mean_move(v, guard_sin2)) continue;
        any = true;
        Cdt::Vertex_circulator vc = cdt_.incident_vertices(v), done = vc;
        do
          if (!cdt_.is_infinite(vc) && movable(vc) && static_cast<std::size_t>(vc->info().input) < next.size())
            next[static_cast<std::size_t>(vc->info().input)] = 1;
        while (++vc != done);
        next[i] = 1;
      }
      if (!any) break;
      mean_visit_.swap(next);
    }
  }

  // Moves interior node v to raise the sum of its star's radius ratios: to the better of its ODT
  // point (Chen & Xu: the area-weighted mean of the star's circumcentres, where the star's
  // interpolation error of |x|^2 is least) and the mean apex of equilateral triangles on its link
  // edges (which follows the local edge lengths on a graded mesh), when each star triangle's
  // smallest angle stays >= min(its own smallest angle before, guard): a triangle of the star that
  // is poor and cannot improve (at a sharp input corner) must not license worse ones beside it.
  // Skips stars whose triangles are all at or above mean_below_radius_ratio and stars with a
  // triangle below the target angle. A move that would need flips is not made. True when it moved.
  bool mean_move(Vertex_handle v, double guard_sin2) {
    if (!gather_interior_star(v)) return false;
    const std::vector<Face_handle>& star = star_;
    const Point& here = v->point();
    double sum_before = 0, lowest_ratio = 1;
    std::vector<double>& floor_sin2 = star_floor_sin2_;  // per star triangle: what a move must keep
    floor_sin2.clear();
    for (Face_handle f : star) {
      const int k = f->index(v);
      const Point& a = f->vertex(Cdt::ccw(k))->point();
      const Point& b = f->vertex(Cdt::cw(k))->point();
      const double ratio = radius_ratio(here, a, b);
      sum_before += ratio;
      lowest_ratio = std::min(lowest_ratio, ratio);
      floor_sin2.push_back(std::min(smallest_angle_sin2(here, a, b), guard_sin2));
      // A star with a triangle below the target angle is the min-angle steps' (off-centres,
      // smoothing), not the mean's: moving it for the sum can trade its worst triangle away.
      if (floor_sin2.back() < target_sin2_) return false;
    }
    if (lowest_ratio >= options_.mean_below_radius_ratio) return false;
    Point candidates[2];
    if (!odt_and_apex(v, candidates)) return false;
    const int chosen = best_by_radius_ratio_sum(v, candidates, sum_before, floor_sin2);
    if (chosen < 0) return false;
    // A move that leaves the star non-Delaunay is undone rather than repaired by flips: a flip
    // with a face outside the star (a poor one at a sharp input corner) can make a triangle worse
    // than the guard allows (la.poly r85: 13 deg beside a 4 deg corner).
    const Point before = here;
    v->set_point(candidates[chosen]);
    if (!star_is_delaunay(v)) {
      v->set_point(before);
      return false;
    }
    ++stats_.quality_moved;
    ++stats_.quality_mean_moved;
    return true;
  }

  bool is_fixed(Vertex_handle v) const {
    const std::size_t i = static_cast<std::size_t>(v->info().input);
    return v->info().input < first_movable_ && i < nodes_.size() && nodes_[i].origin == NodeOrigin::fixed;
  }

  // The movable nodes at most fixed_rings edges from a fixed node, in input order (breadth-first
  // from the fixed nodes; none when the region has none, without a scan of the CDT).
  std::vector<Vertex_handle> nodes_near_fixed() const {
    std::vector<Vertex_handle> frontier, found;
    const std::size_t boundary_nodes = std::min(nodes_.size(), static_cast<std::size_t>(first_movable_));
    if (std::none_of(nodes_.begin(), nodes_.begin() + static_cast<std::ptrdiff_t>(boundary_nodes),
                     [](const DeployedNode& n) { return n.origin == NodeOrigin::fixed; }))
      return found;
    std::vector<char> seen(static_cast<std::size_t>(next_input_), 0);
    for (Vertex_handle v : cdt_.finite_vertex_handles())
      if (is_fixed(v)) {
        frontier.push_back(v);
        seen[static_cast<std::size_t>(v->info().input)] = 1;
      }
    for (int ring = 0; ring < options_.fixed_rings && !frontier.empty(); ++ring) {
      std::vector<Vertex_handle> next;
      for (Vertex_handle v : frontier) {
        Cdt::Vertex_circulator vc = cdt_.incident_vertices(v), done = vc;
        do {
          if (cdt_.is_infinite(vc)) continue;
          const std::size_t i = static_cast<std::size_t>(vc->info().input);
          if (i >= seen.size() || seen[i]) continue;
          seen[i] = 1;
          next.push_back(vc);
          if (movable(vc)) found.push_back(vc);
        } while (++vc != done);
      }
      frontier.swap(next);
    }
    std::sort(found.begin(), found.end(), [](Vertex_handle x, Vertex_handle y) { return x->info().input < y->info().input; });
    return found;
  }

  // The smoothing around fixed nodes (QualityOptions::fixed_sweeps): fixed nodes never move, so
  // the deployed nodes beside them are the only freedom there; every one of them (not only those
  // of poor triangles) goes, sweep after sweep, to its ODT point or the mean equilateral apex of
  // its link, with Lawson flips after each move.
  void relax_near_fixed() {
    const std::vector<Vertex_handle> near = nodes_near_fixed();
    const double guard_sin2 = sin2_of_deg(options_.mean_guard_angle_deg);
    for (int sweep = 0; sweep < options_.fixed_sweeps; ++sweep) {
      bool any = false;
      for (Vertex_handle v : near) any = odt_move(v, guard_sin2) || any;
      if (!any) break;
    }
  }

  // Moves interior node v to the better (by the star's sum of 2r/R) of its ODT point (the
  // area-weighted mean of its star's circumcentres) and the mean apex of equilateral triangles on
  // its link edges, when the star's sum rises and its smallest angle stays at or above the smaller
  // of what it was and the guard; then flips restore the Delaunay property (a Lawson flip never
  // lowers the smaller angle of the two triangles it replaces). True when it moved.
  bool odt_move(Vertex_handle v, double guard_sin2) {
    if (!gather_interior_star(v)) return false;
    const Point& here = v->point();
    double sum_before = 0, worst_before = 1;
    for (Face_handle f : star_) {
      const int k = f->index(v);
      const Point& a = f->vertex(Cdt::ccw(k))->point();
      const Point& b = f->vertex(Cdt::cw(k))->point();
      sum_before += radius_ratio(here, a, b);
      worst_before = std::min(worst_before, smallest_angle_sin2(here, a, b));
    }
    Point candidates[2];
    if (!odt_and_apex(v, candidates)) return false;
    // One floor for the whole star: its smallest angle before, or the guard if that is less.
    star_floor_sin2_.assign(star_.size(), std::min(worst_before, guard_sin2));
    const int chosen = best_by_radius_ratio_sum(v, candidates, sum_before, star_floor_sin2_);
    if (chosen < 0) return false;
    v->set_point(candidates[chosen]);
    restore_delaunay(v);
    ++stats_.quality_moved;
    ++stats_.quality_fixed_moved;
    return true;
  }

  // Whether every unconstrained edge of v's star (spokes and link edges) is locally Delaunay: the
  // common case after a small move, checked without restore_delaunay's edge look-ups.
  bool star_is_delaunay(Vertex_handle v) const {
    Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
    do {
      const int k = fc->index(v);
      if (cdt_.is_flipable(fc, k) || cdt_.is_flipable(fc, Cdt::ccw(k))) return false;
    } while (++fc != done);
    return true;
  }

  // Smoothing sweeps over the movable vertices of the given (bad) faces and their neighbours.
  void smooth_around(const std::vector<Face_handle>& faces) {
    std::vector<Vertex_handle> vertices;
    for (Face_handle f : faces)
      for (int k = 0; k < 3; ++k) {
        const Vertex_handle v = f->vertex(k);
        if (movable(v)) vertices.push_back(v);
        // The neighbours too: a bad triangle's vertex is often boundary-held.
        Cdt::Vertex_circulator vc = cdt_.incident_vertices(v), done = vc;
        do
          if (!cdt_.is_infinite(vc) && movable(vc)) vertices.push_back(vc);
        while (++vc != done);
      }
    // Deterministic order: by input index (handles are addresses).
    std::sort(vertices.begin(), vertices.end(), [](Vertex_handle a, Vertex_handle b) { return a->info().input < b->info().input; });
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    for (int sweep = 0; sweep < options_.smoothing_sweeps; ++sweep) {
      bool any = false;
      for (Vertex_handle v : vertices) any = smooth_vertex(v) || any;
      if (!any) break;
    }
  }

  // Off-centre refinement of the improvable faces, worst first.
  void refine(const std::vector<Face_handle>& initial) {
    // (angle, smallest vertex inputs) orders the queue deterministically.
    using Entry = std::tuple<double, int, int, int, Vertex_handle, Vertex_handle, Vertex_handle>;
    auto later = [](const Entry& x, const Entry& y) {
      return std::tie(std::get<0>(x), std::get<1>(x), std::get<2>(x), std::get<3>(x)) >
             std::tie(std::get<0>(y), std::get<1>(y), std::get<2>(y), std::get<3>(y));
    };
    std::priority_queue<Entry, std::vector<Entry>, decltype(later)> queue(later);
    auto push = [&](Face_handle f) {
      if (!improvable(f)) return;
      int in[3] = {f->vertex(0)->info().input, f->vertex(1)->info().input, f->vertex(2)->info().input};
      std::sort(in, in + 3);
      queue.emplace(smallest_angle(f).first, in[0], in[1], in[2], f->vertex(0), f->vertex(1), f->vertex(2));
    };
    for (Face_handle f : initial) push(f);
    while (!queue.empty() && stats_.quality_inserted < max_inserted_) {
      const Entry e = queue.top();
      queue.pop();
      // A removed vertex's handle dangles (until CGAL reuses its slot): skip entries naming one.
      if (removed_.count(&*std::get<4>(e)) || removed_.count(&*std::get<5>(e)) || removed_.count(&*std::get<6>(e))) continue;
      Face_handle f;
      if (!cdt_.is_face(std::get<4>(e), std::get<5>(e), std::get<6>(e), f) || !improvable(f)) continue;
      const Vertex_handle v = insert_offcentre(f);
      if (v != Vertex_handle()) {
        Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
        do push(fc);
        while (++fc != done);
        continue;
      }
      ++stats_.quality_rejected;
      // The off-centre would encroach a segment, which must not be split: the bad triangle is
      // pressed against the boundary. Removing one of its interior nodes may do instead.
      for (const std::vector<Face_handle>& hole : {remove_if_better(f)})
        for (Face_handle g : hole) push(g);
    }
  }

  // Removes the interior vertex of f whose removal raises the smallest angle around it the most
  // (the star's faces against the faces that fill its hole); the new faces, or none.
  std::vector<Face_handle> remove_if_better(Face_handle f) {
    Vertex_handle candidates[3];
    int n = 0;
    for (int k = 0; k < 3; ++k)
      if (movable(f->vertex(k))) candidates[n++] = f->vertex(k);
    for (int i = 1; i < n; ++i)  // by input index: deterministic (n <= 3)
      for (int j = i; j > 0 && candidates[j]->info().input < candidates[j - 1]->info().input; --j) std::swap(candidates[j], candidates[j - 1]);
    for (int c = 0; c < n; ++c) {
      const Vertex_handle v = candidates[c];
      std::vector<Vertex_handle> link;
      double before = 1;
      int level = -1;
      Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
      bool interior = true;
      do {
        if (cdt_.is_infinite(fc) || !fc->info().in_region()) interior = false;
        else before = std::min(before, smallest_angle(fc).first), level = fc->info().nesting;
      } while (++fc != done && interior);
      if (!interior) continue;
      Cdt::Vertex_circulator vc = cdt_.incident_vertices(v), vdone = vc;
      do link.push_back(vc);
      while (++vc != vdone);
      const Point where = v->point();
      const int input = v->info().input;
      removed_.insert(&*v);
      cdt_.remove(v);
      std::vector<Face_handle> hole;
      for (Vertex_handle w : link) {
        Cdt::Face_circulator gc = cdt_.incident_faces(w), gdone = gc;
        do
          if (!cdt_.is_infinite(gc) && gc->info().nesting < 0) {
            gc->info().nesting = level;
            hole.push_back(gc);
          }
        while (++gc != gdone);
      }
      double after = 1;
      for (Face_handle g : hole) after = std::min(after, smallest_angle(g).first);
      if (after > before) {
        ++stats_.quality_removed;
        return hole;
      }
      // Worse: put it back where it was (the same CDT up to ties among cocircular points).
      Cdt::Locate_type lt;
      int li;
      const Face_handle located = cdt_.locate(where, lt, li, hole.empty() ? Face_handle() : hole.front());
      const Vertex_handle back = cdt_.insert(where, lt, located, li);
      removed_.erase(&*back);
      back->info().input = input;
      Cdt::Face_circulator bc = cdt_.incident_faces(back), bdone = bc;
      do bc->info().nesting = level;
      while (++bc != bdone);
      return {};
    }
    return {};
  }

  // The off-centre of f, inserted when allowed; the new vertex, or a null handle.
  Vertex_handle insert_offcentre(Face_handle f) {
    int shortest = 0;  // index of the vertex opposite the shortest edge
    double shortest_len2 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double l2 = CGAL::squared_distance(f->vertex(Cdt::ccw(k))->point(), f->vertex(Cdt::cw(k))->point());
      if (l2 < shortest_len2) { shortest_len2 = l2; shortest = k; }
    }
    const Point& p = f->vertex(Cdt::ccw(shortest))->point();
    const Point& q = f->vertex(Cdt::cw(shortest))->point();
    const Point& r = f->vertex(shortest)->point();
    const Point centre = CGAL::circumcenter(p, q, r);
    const double mx = 0.5 * (p.x() + q.x()), my = 0.5 * (p.y() + q.y());
    const double to_centre = std::hypot(centre.x() - mx, centre.y() - my);
    const double half_edge = 0.5 * std::sqrt(shortest_len2);
    const double to_offcentre = half_edge / std::tan(0.5 * options_.offcentre_angle_deg / degrees_per_radian);
    if (!std::isfinite(to_centre) || to_centre <= 0) return {};
    const double t = std::min(1.0, to_offcentre / to_centre);
    const Point o(mx + t * (centre.x() - mx), my + t * (centre.y() - my));
    if (!std::isfinite(o.x()) || !std::isfinite(o.y())) return {};

    Cdt::Locate_type lt;
    int li;
    const Face_handle located = cdt_.locate(o, lt, li, f);
    if (lt != Cdt::FACE && lt != Cdt::EDGE) return {};
    if (!located->info().in_region() || (lt == Cdt::EDGE && located->is_constrained(li))) return {};
    // Encroachment: o inside the diametral circle of a segment on its cavity's boundary.
    std::vector<Cdt::Edge> boundary_edges;
    cdt_.get_conflicts_and_boundary(o, CGAL::Emptyset_iterator(), std::back_inserter(boundary_edges), located);
    for (const Cdt::Edge& e : boundary_edges) {
      if (!e.first->is_constrained(e.second)) continue;
      const Point& a = e.first->vertex(Cdt::cw(e.second))->point();
      const Point& b = e.first->vertex(Cdt::ccw(e.second))->point();
      if ((a.x() - o.x()) * (b.x() - o.x()) + (a.y() - o.y()) * (b.y() - o.y()) <= 0) return {};
    }
    const int level = located->info().nesting;
    const int layer = std::max({layer_of(f->vertex(0)), layer_of(f->vertex(1)), layer_of(f->vertex(2)), 1});
    const Vertex_handle v = cdt_.insert(o, lt, located, li);
    removed_.erase(&*v);
    v->info().input = next_input_++;
    Cdt::Face_circulator fc = cdt_.incident_faces(v), done = fc;
    do {
      fc->info().nesting = level;
    } while (++fc != done);
    inserted_layers_.push_back(layer);
    ++stats_.quality_inserted;
    return v;
  }

  Cdt& cdt_;
  int first_movable_;
  const std::vector<DeployedNode>& nodes_;
  const QualityOptions& options_;
  TriangulationStats& stats_;
  int next_input_ = 0;
  std::size_t max_inserted_ = 0;
  std::vector<int> inserted_layers_;
  std::unordered_set<const void*> removed_;  // slots of removed vertices not reused since
  std::vector<Face_handle> star_;             // smooth_vertex's and mean_move's buffer
  std::vector<double> star_floor_sin2_;       // mean_move's and odt_move's per-triangle guard
  std::vector<char> mean_visit_;              // by input: nodes the next mean sweep visits
  double target_sin2_;
};

}  // namespace

std::vector<int> run_quality_pass(Cdt& cdt, int first_movable, const std::vector<DeployedNode>& nodes,
                                  const QualityOptions& options, TriangulationStats& stats, int next_input,
                                  std::size_t mesh_nodes) {
  QualityPass pass(cdt, first_movable, nodes, options, stats);
  return pass.run(next_input, mesh_nodes);
}

}  // namespace offsetmesh::mesh2d
