#include "tools/pre_process/region_split.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>
#include <memory>
#include <regex>
#include <filesystem>
#include <map>
#include <set>
#include <unordered_map>

#include "formats/name_check.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/pre_process/face_extraction.hpp"
#include "tools/pre_process/segment_graph.hpp"

namespace offsetmesh::pre_process {

namespace {

// An all-hole domain's message lists at most this many hole points.
constexpr std::size_t max_holes_in_message = 5;

// Offset of the probe point used to tell on which side of a loop entity a face lies, as a fraction
// of the probing segment's length: far below any feature data_input keeps (>= 2 spacings), far
// above rounding.
constexpr double loop_side_probe_fraction = 1e-6;

// A face bounded by an entity's loop whose own segments do not close (a shared edge belongs to
// the neighbouring loop) must run along the entity for more than this fraction of its outer loop.
constexpr double open_loop_majority = 0.5;

// The faces inside the loop formed by the segments of `entity`. Candidates are faces whose outer
// cycle runs along the entity. When the entity's segments close (every vertex of even degree), a
// probe point just inside the face next to such a segment is tested against them by the even-odd
// rule; otherwise a candidate must run along the entity for most of its outer loop.
std::vector<int> faces_inside_entity_loop(const PlanarFaces& faces, int entity) {
  const SegmentGraph& g = faces.graph();
  std::vector<int> entity_edges;
  std::map<int, int> degree;
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e)
    if (g.edges[e].entity == entity) {
      entity_edges.push_back(e);
      ++degree[g.edges[e].a];
      ++degree[g.edges[e].b];
    }
  bool closed = !entity_edges.empty();
  for (const auto& [v, d] : degree) closed = closed && d % 2 == 0;
  std::set<int> tested, inside;
  for (int e : entity_edges)
    for (int h : {2 * e, 2 * e + 1}) {
      const int f = faces.face_of_half_edge(h);
      if (f < 0 || faces.cycle_of(h) != faces.face_outer_cycle(f) || !tested.insert(f).second) continue;
      if (!closed) {
        double along = 0, total = 0;
        for (int k : faces.cycle(faces.face_outer_cycle(f))) {
          const double len = distance(g.points[faces.tail(k)], g.points[faces.head(k)]);
          total += len;
          if (g.edges[k >> 1].entity == entity) along += len;
        }
        if (along > open_loop_majority * total) inside.insert(f);
        continue;
      }
      const Vec2 a = g.points[faces.tail(h)], b = g.points[faces.head(h)];
      const Vec2 probe = (a + b) * 0.5 + perp_left(b - a) * loop_side_probe_fraction;
      bool odd = false;
      for (int k : entity_edges) {
        const Vec2 p = g.points[g.edges[k].a], q = g.points[g.edges[k].b];
        if ((p.y > probe.y) != (q.y > probe.y)) {
          const double x = p.x + (probe.y - p.y) * (q.x - p.x) / (q.y - p.y);
          if (x < probe.x) odd = !odd;
        }
      }
      if (odd) inside.insert(f);
    }
  return {inside.begin(), inside.end()};
}

// Splits a closed walk of half-edges at repeated vertices into simple closed walks.
std::vector<std::vector<int>> split_at_pinches(const PlanarFaces& faces, const std::vector<int>& walk) {
  std::vector<std::vector<int>> loops;
  std::vector<int> stack;
  std::unordered_map<int, int> position;  // vertex -> index in stack of the half-edge leaving it
  for (int h : walk) {
    const int t = faces.tail(h);
    if (auto it = position.find(t); it != position.end()) {
      const int from = it->second;
      loops.emplace_back(stack.begin() + from, stack.end());
      for (int k = from; k < static_cast<int>(stack.size()); ++k) position.erase(faces.tail(stack[k]));
      stack.resize(from);
    }
    position[t] = static_cast<int>(stack.size());
    stack.push_back(h);
  }
  if (!stack.empty()) loops.push_back(stack);
  return loops;
}

struct FaceBoundary {
  std::vector<std::vector<int>> outer;  // half-edge walks with positive area (exactly one expected)
  std::vector<std::vector<int>> holes;  // negative area
  std::vector<int> slit_edges;
};

FaceBoundary trace_face(const PlanarFaces& faces, int f) {
  auto is_slit = [&](int h) { return faces.face_of_half_edge(h) == faces.face_of_half_edge(h ^ 1); };
  std::vector<int> cycles{faces.face_outer_cycle(f)};
  for (int c : faces.face_hole_cycles(f)) cycles.push_back(c);
  FaceBoundary result;
  std::set<int> visited;
  for (int c : cycles)
    for (int h : faces.cycle(c)) {
      if (is_slit(h)) {
        if ((h & 1) == 0) result.slit_edges.push_back(h >> 1);
        continue;
      }
      if (visited.count(h)) continue;
      std::vector<int> walk;
      for (int g = h; !visited.count(g); g = faces.next_skipping(g, is_slit)) {
        visited.insert(g);
        walk.push_back(g);
      }
      for (auto& loop : split_at_pinches(faces, walk)) {
        AreaSum area;
        for (int g : loop) area.add_edge(faces.graph().points[faces.tail(g)], faces.graph().points[faces.head(g)]);
        (area.value() > 0 ? result.outer : result.holes).push_back(std::move(loop));
      }
    }
  std::sort(result.slit_edges.begin(), result.slit_edges.end());
  result.slit_edges.erase(std::unique(result.slit_edges.begin(), result.slit_edges.end()), result.slit_edges.end());
  return result;
}

// Maximal open chains of slit edges (broken at vertices where the slit graph does not have degree 2).
std::vector<std::vector<int>> slit_chains(const SegmentGraph& g, const std::vector<int>& edges,
                                          std::vector<std::vector<int>>& chain_edges) {
  std::unordered_map<int, std::vector<int>> incident;
  for (int e : edges) {
    incident[g.edges[e].a].push_back(e);
    incident[g.edges[e].b].push_back(e);
  }
  std::set<int> used;
  std::vector<std::vector<int>> chains;
  auto walk_from = [&](int start, int first_edge) {
    std::vector<int> vertices{start}, chain;
    int v = start, e = first_edge;
    while (e >= 0 && used.insert(e).second) {
      chain.push_back(e);
      v = g.edges[e].a == v ? g.edges[e].b : g.edges[e].a;
      vertices.push_back(v);
      e = -1;
      const auto& around = incident[v];
      if (around.size() == 2) e = around[0] == chain.back() ? around[1] : around[0];
    }
    chains.push_back(vertices);
    chain_edges.push_back(chain);
  };
  std::vector<int> ends;
  for (const auto& [v, around] : incident)
    if (around.size() != 2) ends.push_back(v);
  std::sort(ends.begin(), ends.end());
  for (int v : ends)
    for (int e : incident[v])
      if (!used.count(e)) walk_from(v, e);
  for (int e : edges)  // closed chains (cannot occur in a valid graph, kept for safety)
    if (!used.count(e)) walk_from(g.edges[e].a, e);
  return chains;
}

// A domain face traced into loops, with its signed area and smallest vertex id (the sort keys).
struct Candidate {
  int face;
  FaceBoundary boundary;
  double area;
  int min_id;
};

// Splits the faces of one segment graph into regions; run() lists the steps. The members carry
// what later steps refer to: which faces are in the domain, which region definition names each
// face, the material ids.
class RegionSplitter {
 public:
  RegionSplitter(const GeometryFile& geometry, const std::string& path, const SystemFile* system,
                 const std::string& system_path, const SegmentGraph& graph, const PlanarFaces& faces)
      : geometry_(geometry), path_(path), system_(system), system_path_(system_path), graph_(graph), faces_(faces),
        n_faces_(faces.face_count()), in_domain_(n_faces_, 1), face_def_(n_faces_, -1), resolved_(n_faces_, -2),
        region_of_face_(n_faces_, 0) {}

  RegionSplit run() {
    apply_holes();              // 1. hole seeds remove their face
    name_faces();               // 2. region definitions name faces
    number_materials();         // 3. material ids
    trace_domain_faces();       // 4. trace every domain face
    write_boundaries();         // 5. boundary files
    place_fixed_points();       // 6. free vertices become fixed nodes of the region holding them
    place_sources();            // 7. disc and point sources in the region holding their centre
    log_verbose(path_ + ": " + std::to_string(split_.regions.size()) + " region(s), " +
                std::to_string(graph_.edges.size()) + " segments, " + std::to_string(n_faces_) + " faces");
    return std::move(split_);
  }

 private:
  std::string face_label(int f) const;
  std::string hole_label(std::size_t i) const;
  std::string def_place(int d) const;
  void apply_holes();
  void name_faces();
  std::vector<int> faces_named_by(const RegionDef& def) const;
  int resolve(int f);
  void number_materials();
  int id_of_material(const std::string& name);
  void trace_domain_faces();
  [[noreturn]] void fail_no_region() const;
  int group_of_half_edge(int h) const;
  BoundaryFile boundary_file(const Candidate& cand, int K);
  BoundaryLoop make_loop(const std::vector<int>& walk, bool outer, std::set<int>& groups_used) const;
  void add_slits(const Candidate& cand, BoundaryFile& bf, std::set<int>& groups_used) const;
  void write_boundaries();
  void place_fixed_points();
  void place_sources();

  const GeometryFile& geometry_;
  const std::string& path_;
  const SystemFile* system_;
  const std::string& system_path_;
  const SegmentGraph& graph_;
  const PlanarFaces& faces_;
  const int n_faces_;
  std::vector<char> in_domain_;
  std::vector<std::string> removed_by_holes_;  // for the all-hole message
  std::vector<int> face_def_;
  std::vector<int> resolved_;
  std::map<std::string, int> material_id_;
  std::vector<Candidate> candidates_;
  std::vector<int> region_of_face_;
  std::set<std::string> used_names_;
  RegionSplit split_;
};

// "the face inside entity outer" for messages: the entity of the face's outer loop.
std::string RegionSplitter::face_label(int f) const {
  const std::vector<int>& cycle = faces_.cycle(faces_.face_outer_cycle(f));
  return cycle.empty() ? std::string("a face") : "the face inside " + graph_.entity_label(graph_.edges[cycle[0] >> 1].entity);
}

std::string RegionSplitter::hole_label(std::size_t i) const {
  return "hole point " + std::to_string(i + 1) + " of " + std::to_string(geometry_.holes.size()) + " at " +
         format_point(geometry_.holes[i]);
}

// " (seed point (x, y))" or " (entity ...)", for messages.
std::string RegionSplitter::def_place(int d) const {
  const RegionDef& def = geometry_.regions[d];
  if (def.seed) return " (seed point " + format_point(*def.seed) + ")";
  if (def.loop_entity) return " (" + graph_.entity_label(*def.loop_entity) + ")";
  return std::string();
}

// A hole point outside every loop removes nothing: Triangle ignores it silently, and so does a
// .poly here (with a warning, for Triangle's files); in a native problem it is refused as the
// likely typo it is (docs/imports.md, the .poly section).
void RegionSplitter::apply_holes() {
  const bool triangle_conventions = rules_for_source(geometry_.source).allow_dangling;
  for (std::size_t i = 0; i < geometry_.holes.size(); ++i) {
    const Vec2 hole = geometry_.holes[i];
    const int f = faces_.locate(hole);
    if (f >= 0) {
      if (in_domain_[f]) removed_by_holes_.push_back(hole_label(i) + " removes " + face_label(f));
      in_domain_[f] = 0;
    } else if (f == on_segment) {
      log_warning(path_ + ": " + hole_label(i) + " lies on a segment and removes nothing");
    } else if (triangle_conventions) {
      log_warning(path_ + ": " + hole_label(i) + " lies outside every loop and removes nothing (ignored, as Triangle does)");
    } else {
      throw InputError(path_ + ": " + hole_label(i) + " lies outside every loop, so it cuts nothing out of the domain" +
                       (geometry_.source.empty() ? std::string() : " (from " + geometry_.source + ")") +
                       "; move it inside the loop it should make a hole of, or remove it");
    }
  }
}

// The faces one region definition names (none, with a warning, when it names nothing meshable).
std::vector<int> RegionSplitter::faces_named_by(const RegionDef& def) const {
  std::vector<int> named;
  if (def.seed) {
    const int f = faces_.locate(*def.seed);
    if (f >= 0 && !in_domain_[f])
      log_warning(path_ + ": region '" + def.name + "': seed point " + format_point(*def.seed) + " lies in a hole (" +
                  face_label(f) + ", removed by a hole point); region ignored");
    else if (f >= 0)
      named.push_back(f);
    else
      log_warning(path_ + ": region '" + def.name + "': seed point " + format_point(*def.seed) +
                  (f == on_segment ? " lies on a segment" : " lies outside every loop") + "; region ignored");
  } else if (def.loop_entity) {
    named = faces_inside_entity_loop(faces_, *def.loop_entity);
    if (named.empty())
      log_warning(path_ + ": region '" + def.name + "': " + graph_.entity_label(*def.loop_entity) +
                  " bounds no face; region ignored");
  } else {
    log_warning(path_ + ": region '" + def.name + "' has neither a seed point nor a loop; ignored");
  }
  return named;
}

void RegionSplitter::name_faces() {
  for (int d = 0; d < static_cast<int>(geometry_.regions.size()); ++d) {
    const RegionDef& def = geometry_.regions[d];
    for (int f : faces_named_by(def)) {
      if (face_def_[f] >= 0 && face_def_[f] != d)
        log_warning(path_ + ": regions '" + geometry_.regions[face_def_[f]].name + "'" + def_place(face_def_[f]) +
                    " and '" + def.name + "'" + def_place(d) + " name the same face (" + face_label(f) + "); '" +
                    def.name + "' wins");
      face_def_[f] = d;
    }
  }
}

// Unnamed faces: the nearest enclosing named face (holes skipped), else the default material (-1).
int RegionSplitter::resolve(int f) {
  if (f < 0) return -1;
  if (resolved_[f] != -2) return resolved_[f];
  return resolved_[f] = face_def_[f] >= 0 && in_domain_[f] ? face_def_[f] : resolve(faces_.face_parent(f));
}

// Material ids: the geometry's material table (the system file's numbering, written beside it by
// data_input), so the ids are the same with or without --system; a system file given must agree
// with it. A geometry without the table: the system file's, else the order of first mention
// (which need not be the system file's: fem2d then refuses the grid).
void RegionSplitter::number_materials() {
  if (system_) {
    const std::string remedy = "pass the system file data_input wrote beside " + path_ + ", or rerun data_input";
    std::vector<NamedId> system_materials;
    for (const MaterialProps& m : system_->materials) system_materials.push_back({m.id, m.name});
    check_names_agree("material", path_, named_ids(geometry_.materials), system_path_, system_materials, remedy);
    check_names_agree("boundary group", path_, named_ids(geometry_.groups), system_path_, named_ids(system_->groups), remedy);
  }
  if (!geometry_.materials.empty())
    for (const MaterialRef& m : geometry_.materials) material_id_.emplace(m.name, m.id);
  else if (system_)
    for (const MaterialProps& m : system_->materials) material_id_.emplace(m.name, m.id);
  else
    log_warning(path_ + ": no \"materials\" table (an older data_input wrote it): material ids follow the order of "
                        "first mention; pass --system W/system.json to number them as the system file does");
  if (geometry_.materials.empty() && (!system_ || system_->materials.empty())) {
    for (const RegionDef& def : geometry_.regions) id_of_material(def.material);
    id_of_material(geometry_.default_material);
  }
}

int RegionSplitter::id_of_material(const std::string& name) {
  if (auto it = material_id_.find(name); it != material_id_.end()) return it->second;
  if (!geometry_.materials.empty() || (system_ && !system_->materials.empty()))
    log_warning(path_ + ": material '" + name + "' is not in the material table; given a new id");
  int next = 1;
  for (const auto& [n, id] : material_id_) next = std::max(next, id + 1);
  material_id_.emplace(name, next);
  return next;
}

void RegionSplitter::trace_domain_faces() {
  int dropped_slits = 0;
  for (int f = 0; f < n_faces_; ++f) {
    if (!in_domain_[f]) {
      dropped_slits += static_cast<int>(trace_face(faces_, f).slit_edges.size());
      continue;
    }
    FaceBoundary b = trace_face(faces_, f);
    if (b.outer.size() != 1)
      throw InputError(path_ + ": a face near " +
                       format_point(graph_.points[faces_.tail(faces_.cycle(faces_.face_outer_cycle(f))[0])]) + " has " +
                       std::to_string(b.outer.size()) + " outer loops; the segment graph is inconsistent");
    AreaSum area;
    for (const auto* loops : {&b.outer, &b.holes})
      for (const auto& loop : *loops)
        for (int h : loop) area.add_edge(graph_.points[faces_.tail(h)], graph_.points[faces_.head(h)]);
    int min_id = INT32_MAX;
    for (int h : b.outer[0]) min_id = std::min(min_id, faces_.tail(h));
    candidates_.push_back({f, std::move(b), area.value(), min_id});
  }
  if (dropped_slits > 0)
    log_verbose(path_ + ": " + std::to_string(dropped_slits) + " segment(s) outside the domain dropped");
  if (candidates_.empty()) fail_no_region();
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.area != b.area ? a.area > b.area : a.min_id < b.min_id;
  });
}

void RegionSplitter::fail_no_region() const {
  std::string holes_text;
  for (std::size_t i = 0; i < removed_by_holes_.size() && i < max_holes_in_message; ++i)
    holes_text += (i ? "; " : "") + removed_by_holes_[i];
  if (removed_by_holes_.size() > max_holes_in_message)
    holes_text += "; and " + std::to_string(removed_by_holes_.size() - max_holes_in_message) + " more";
  if (removed_by_holes_.empty())
    throw InputError(path_ + ": the segments enclose no region (no closed loop); check that the loops are closed");
  throw InputError(path_ + ": the segments enclose no region: every face is a hole (" + holes_text + ")" +
                   (geometry_.source.empty() ? std::string() : ", from " + geometry_.source) +
                   "; remove the hole point of the face that should be meshed, or check that the loops are closed");
}

// A segment with a meshed region on both sides is an interface: group 0, whatever group the
// entity had (the paper's interfaces carry continuity, not boundary conditions).
int RegionSplitter::group_of_half_edge(int h) const {
  const int other = faces_.face_of_half_edge(h ^ 1);
  const int here = faces_.face_of_half_edge(h);
  if (other >= 0 && other != here && in_domain_[other]) return 0;
  return graph_.edges[h >> 1].group;
}

// A loop, reversed from the face-on-the-left walk: outer clockwise, holes counter-clockwise.
BoundaryLoop RegionSplitter::make_loop(const std::vector<int>& walk, bool outer, std::set<int>& groups_used) const {
  BoundaryLoop loop;
  loop.outer = outer;
  for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
    const int id = faces_.head(*it);
    loop.points.push_back(graph_.points[id]);
    loop.point_ids.push_back(id);
    loop.spacing.push_back(geometry_.spacing.empty() ? geometry_.h0 : geometry_.spacing[id]);
    loop.groups.push_back(group_of_half_edge(*it));
    groups_used.insert(loop.groups.back());
  }
  return loop;
}

void RegionSplitter::add_slits(const Candidate& cand, BoundaryFile& bf, std::set<int>& groups_used) const {
  std::vector<std::vector<int>> chain_edges;
  const auto chains = slit_chains(graph_, cand.boundary.slit_edges, chain_edges);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    BoundarySlit slit;
    for (int id : chains[c]) {
      slit.points.push_back(graph_.points[id]);
      slit.point_ids.push_back(id);
    }
    for (int e : chain_edges[c]) {
      slit.groups.push_back(graph_.edges[e].group);
      groups_used.insert(slit.groups.back());
    }
    bf.slits.push_back(std::move(slit));
  }
}

// The boundary file of region K, the candidate face.
BoundaryFile RegionSplitter::boundary_file(const Candidate& cand, int K) {
  const int d = resolve(cand.face);
  const RegionDef* def = d >= 0 ? &geometry_.regions[d] : nullptr;
  BoundaryFile bf;
  bf.region_id = K;
  bf.material.name = def ? def->material : geometry_.default_material;
  bf.material.id = id_of_material(bf.material.name);
  const bool own_def = def && face_def_[cand.face] == d;
  if (own_def && !def->name.empty() && used_names_.insert(def->name).second) bf.region_name = def->name;
  else bf.region_name = bf.material.name + "-" + std::to_string(K);
  used_names_.insert(bf.region_name);
  bf.h0 = geometry_.h0;
  if (def && own_def) bf.max_size = def->max_size;
  std::set<int> groups_used;
  bf.loops.push_back(make_loop(cand.boundary.outer[0], true, groups_used));
  std::vector<std::vector<int>> holes = cand.boundary.holes;
  std::sort(holes.begin(), holes.end(), [&](const auto& a, const auto& b) {  // deterministic order
    int ma = INT32_MAX, mb = INT32_MAX;
    for (int h : a) ma = std::min(ma, faces_.tail(h));
    for (int h : b) mb = std::min(mb, faces_.tail(h));
    return ma < mb;
  });
  for (const auto& walk : holes) bf.loops.push_back(make_loop(walk, false, groups_used));
  add_slits(cand, bf, groups_used);
  std::map<int, std::string> group_name;
  for (const BoundaryGroup& g : graph_.groups) group_name[g.id] = g.name;
  for (int g : groups_used) {
    auto it = group_name.find(g);
    bf.groups.push_back({g, it != group_name.end() ? it->second : g == 0 ? "interface" : "group " + std::to_string(g)});
  }
  bf.area = cand.area;
  return bf;
}

void RegionSplitter::write_boundaries() {
  split_.index.geometry = path_;
  split_.index.groups = graph_.groups;
  double domain_area = 0, compensation = 0;
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    const Candidate& cand = candidates_[k];
    const int K = static_cast<int>(k) + 1;
    region_of_face_[cand.face] = K;
    BoundaryFile bf = boundary_file(cand, K);
    const double t = domain_area + cand.area;  // Neumaier
    compensation += std::fabs(domain_area) >= std::fabs(cand.area) ? (domain_area - t) + cand.area
                                                                   : (cand.area - t) + domain_area;
    domain_area = t;
    split_.index.regions.push_back({K, bf.region_name, bf.material.name, bf.material.id,
                                    "region-" + std::to_string(K) + ".boundary.json",
                                    "region-" + std::to_string(K) + ".mesh.json", bf.area, bf.max_size});
    split_.regions.push_back(std::move(bf));
  }
  split_.index.domain_area = domain_area + compensation;
}

void RegionSplitter::place_fixed_points() {
  for (int v : graph_.fixed_points) {
    const int f = faces_.locate(graph_.points[v]);
    if (f >= 0 && region_of_face_[f] > 0) {
      BoundaryFile& bf = split_.regions[region_of_face_[f] - 1];
      bf.fixed_nodes.push_back(graph_.points[v]);
      bf.fixed_ids.push_back(v);
    } else {
      log_verbose(path_ + ": free vertex " + format_point(graph_.points[v]) + " lies outside the domain; dropped");
    }
  }
}

void RegionSplitter::place_sources() {
  if (!system_) return;
  for (const Source& s : system_->sources) {
    if (s.type == SourceType::area) continue;
    const int f = faces_.locate(s.center);
    const int K = f >= 0 ? region_of_face_[f] : 0;
    if (K == 0)
      log_warning(path_ + ": source '" + s.name + "' at " + format_point(s.center) +
                  (f == on_segment ? " lies on a boundary segment" : " lies outside the domain"));
    split_.index.sources.push_back({s.name, s.type, s.center, s.radius, K});
  }
}

}  // namespace

RegionSplit split_regions(const GeometryFile& geometry, const std::string& path, const SystemFile* system,
                          const std::string& system_path) {
  std::unique_ptr<SegmentGraph> graph_ptr;
  {
    PhaseTimer timer("segment graph");
    graph_ptr = std::make_unique<SegmentGraph>(build_segment_graph(geometry, path));
  }
  std::unique_ptr<PlanarFaces> faces_ptr;
  {
    PhaseTimer timer("faces");
    faces_ptr = std::make_unique<PlanarFaces>(*graph_ptr);
  }
  PhaseTimer timer("regions");
  return RegionSplitter(geometry, path, system, system_path, *graph_ptr, *faces_ptr).run();
}

void write_region_split(const RegionSplit& split, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(folder + ": cannot create the output folder: " + ec.message());
  // Failure safety: the index goes first and comes back last, so that no index ever lists a mix
  // of this run's and an earlier run's boundary files; a failed write removes what this run wrote.
  const std::string index_path = folder + "/index.json";
  std::filesystem::remove(index_path, ec);
  std::vector<std::string> written;
  try {
    for (const BoundaryFile& bf : split.regions) {
      written.push_back(folder + "/region-" + std::to_string(bf.region_id) + ".boundary.json");
      write_boundary_file(written.back(), bf);
    }
    write_region_index_file(index_path, split.index);
  } catch (...) {
    for (const std::string& p : written) std::filesystem::remove(p, ec);
    throw;
  }
  // Boundary files of a previous, larger split would be mistaken for regions: remove them.
  const std::regex region_file(R"(region-([0-9]+)\.boundary\.json)");
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, region_file) && std::stoul(m[1].str()) > split.regions.size())
      std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace offsetmesh::pre_process
