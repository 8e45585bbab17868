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

}  // namespace

RegionSplit split_regions(const GeometryFile& geometry, const std::string& path, const SystemFile* system,
                          const std::string& system_path) {
  std::unique_ptr<SegmentGraph> graph_ptr;
  {
    PhaseTimer timer("segment graph");
    graph_ptr = std::make_unique<SegmentGraph>(build_segment_graph(geometry, path));
  }
  const SegmentGraph& graph = *graph_ptr;
  std::unique_ptr<PlanarFaces> faces_ptr;
  {
    PhaseTimer timer("faces");
    faces_ptr = std::make_unique<PlanarFaces>(graph);
  }
  const PlanarFaces& faces = *faces_ptr;
  PhaseTimer timer("regions");
  const int n_faces = faces.face_count();

  // 1. Hole seeds remove their face. A hole point outside every loop removes nothing: Triangle
  // ignores it silently, and so does a .poly here (with a warning, for Triangle's files); in a
  // native problem it is refused as the likely typo it is (docs/imports.md, the .poly section).
  std::vector<char> in_domain(n_faces, 1);
  const bool triangle_conventions = rules_for_source(geometry.source).allow_dangling;
  // "the face inside entity outer" for messages: the entity of the face's outer loop.
  auto face_label = [&](int f) {
    const std::vector<int>& cycle = faces.cycle(faces.face_outer_cycle(f));
    return cycle.empty() ? std::string("a face") : "the face inside " + graph.entity_label(graph.edges[cycle[0] >> 1].entity);
  };
  auto hole_label = [&](std::size_t i) {
    return "hole point " + std::to_string(i + 1) + " of " + std::to_string(geometry.holes.size()) + " at " +
           format_point(geometry.holes[i]);
  };
  std::vector<std::string> removed_by_holes;  // for the all-hole message
  for (std::size_t i = 0; i < geometry.holes.size(); ++i) {
    const Vec2 hole = geometry.holes[i];
    const int f = faces.locate(hole);
    if (f >= 0) {
      if (in_domain[f]) removed_by_holes.push_back(hole_label(i) + " removes " + face_label(f));
      in_domain[f] = 0;
    } else if (f == on_segment) {
      log_warning(path + ": " + hole_label(i) + " lies on a segment and removes nothing");
    } else if (triangle_conventions) {
      log_warning(path + ": " + hole_label(i) + " lies outside every loop and removes nothing (ignored, as Triangle does)");
    } else {
      throw InputError(path + ": " + hole_label(i) + " lies outside every loop, so it cuts nothing out of the domain" +
                       (geometry.source.empty() ? std::string() : " (from " + geometry.source + ")") +
                       "; move it inside the loop it should make a hole of, or remove it");
    }
  }

  // 2. Region definitions name faces.
  auto def_place = [&](int d) {  // " (seed point (x, y))" or " (entity ...)", for messages
    const RegionDef& def = geometry.regions[d];
    if (def.seed) return " (seed point " + format_point(*def.seed) + ")";
    if (def.loop_entity) return " (" + graph.entity_label(*def.loop_entity) + ")";
    return std::string();
  };
  std::vector<int> face_def(n_faces, -1);
  for (int d = 0; d < static_cast<int>(geometry.regions.size()); ++d) {
    const RegionDef& def = geometry.regions[d];
    std::vector<int> named;
    if (def.seed) {
      const int f = faces.locate(*def.seed);
      if (f >= 0 && !in_domain[f])
        log_warning(path + ": region '" + def.name + "': seed point " + format_point(*def.seed) + " lies in a hole (" +
                    face_label(f) + ", removed by a hole point); region ignored");
      else if (f >= 0)
        named.push_back(f);
      else
        log_warning(path + ": region '" + def.name + "': seed point " + format_point(*def.seed) +
                    (f == on_segment ? " lies on a segment" : " lies outside every loop") + "; region ignored");
    } else if (def.loop_entity) {
      named = faces_inside_entity_loop(faces, *def.loop_entity);
      if (named.empty())
        log_warning(path + ": region '" + def.name + "': " + graph.entity_label(*def.loop_entity) +
                    " bounds no face; region ignored");
    } else {
      log_warning(path + ": region '" + def.name + "' has neither a seed point nor a loop; ignored");
    }
    for (int f : named) {
      if (face_def[f] >= 0 && face_def[f] != d)
        log_warning(path + ": regions '" + geometry.regions[face_def[f]].name + "'" + def_place(face_def[f]) + " and '" +
                    def.name + "'" + def_place(d) + " name the same face (" + face_label(f) + "); '" + def.name +
                    "' wins");
      face_def[f] = d;
    }
  }
  // Unnamed faces: the nearest enclosing named face (holes skipped), else the default material.
  std::vector<int> resolved(n_faces, -2);
  std::function<int(int)> resolve = [&](int f) -> int {
    if (f < 0) return -1;
    if (resolved[f] != -2) return resolved[f];
    return resolved[f] = face_def[f] >= 0 && in_domain[f] ? face_def[f] : resolve(faces.face_parent(f));
  };

  // 3. Material ids: the geometry's material table (the system file's numbering, written beside
  // it by data_input), so the ids are the same with or without --system; a system file given
  // must agree with it. A geometry without the table: the system file's, else the order of
  // first mention (which need not be the system file's: fem2d then refuses the grid).
  std::map<std::string, int> material_id;
  if (system) {
    const std::string remedy = "pass the system file data_input wrote beside " + path + ", or rerun data_input";
    std::vector<NamedId> system_materials;
    for (const MaterialProps& m : system->materials) system_materials.push_back({m.id, m.name});
    check_names_agree("material", path, named_ids(geometry.materials), system_path, system_materials, remedy);
    check_names_agree("boundary group", path, named_ids(geometry.groups), system_path, named_ids(system->groups), remedy);
  }
  if (!geometry.materials.empty())
    for (const MaterialRef& m : geometry.materials) material_id.emplace(m.name, m.id);
  else if (system)
    for (const MaterialProps& m : system->materials) material_id.emplace(m.name, m.id);
  else
    log_warning(path + ": no \"materials\" table (an older data_input wrote it): material ids follow the order of "
                       "first mention; pass --system W/system.json to number them as the system file does");
  auto id_of_material = [&](const std::string& name) {
    if (auto it = material_id.find(name); it != material_id.end()) return it->second;
    if (!geometry.materials.empty() || (system && !system->materials.empty()))
      log_warning(path + ": material '" + name + "' is not in the material table; given a new id");
    int next = 1;
    for (const auto& [n, id] : material_id) next = std::max(next, id + 1);
    material_id.emplace(name, next);
    return next;
  };
  if (geometry.materials.empty() && (!system || system->materials.empty())) {
    for (const RegionDef& def : geometry.regions) id_of_material(def.material);
    id_of_material(geometry.default_material);
  }

  // 4. Trace every domain face.
  struct Candidate {
    int face;
    FaceBoundary boundary;
    double area;
    int min_id;
  };
  std::vector<Candidate> candidates;
  int dropped_slits = 0;
  for (int f = 0; f < n_faces; ++f) {
    if (!in_domain[f]) {
      dropped_slits += static_cast<int>(trace_face(faces, f).slit_edges.size());
      continue;
    }
    FaceBoundary b = trace_face(faces, f);
    if (b.outer.size() != 1)
      throw InputError(path + ": a face near " + format_point(graph.points[faces.tail(faces.cycle(faces.face_outer_cycle(f))[0])]) +
                       " has " + std::to_string(b.outer.size()) + " outer loops; the segment graph is inconsistent");
    AreaSum area;
    for (const auto* loops : {&b.outer, &b.holes})
      for (const auto& loop : *loops)
        for (int h : loop) area.add_edge(graph.points[faces.tail(h)], graph.points[faces.head(h)]);
    int min_id = INT32_MAX;
    for (int h : b.outer[0]) min_id = std::min(min_id, faces.tail(h));
    candidates.push_back({f, std::move(b), area.value(), min_id});
  }
  if (dropped_slits > 0)
    log_verbose(path + ": " + std::to_string(dropped_slits) + " segment(s) outside the domain dropped");
  if (candidates.empty()) {
    std::string holes_text;
    for (std::size_t i = 0; i < removed_by_holes.size() && i < max_holes_in_message; ++i)
      holes_text += (i ? "; " : "") + removed_by_holes[i];
    if (removed_by_holes.size() > max_holes_in_message)
      holes_text += "; and " + std::to_string(removed_by_holes.size() - max_holes_in_message) + " more";
    if (removed_by_holes.empty())
      throw InputError(path + ": the segments enclose no region (no closed loop); check that the loops are closed");
    throw InputError(path + ": the segments enclose no region: every face is a hole (" + holes_text + ")" +
                     (geometry.source.empty() ? std::string() : ", from " + geometry.source) +
                     "; remove the hole point of the face that should be meshed, or check that the loops are closed");
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.area != b.area ? a.area > b.area : a.min_id < b.min_id;
  });

  // 5. Boundary files.
  auto spacing_of = [&](int id) { return geometry.spacing.empty() ? geometry.h0 : geometry.spacing[id]; };
  std::map<int, std::string> group_name;
  for (const BoundaryGroup& g : graph.groups) group_name[g.id] = g.name;
  std::vector<int> region_of_face(n_faces, 0);
  // A segment with a meshed region on both sides is an interface: group 0, whatever group the
  // entity had (the paper's interfaces carry continuity, not boundary conditions).
  auto group_of_half_edge = [&](int h) {
    const int other = faces.face_of_half_edge(h ^ 1);
    const int here = faces.face_of_half_edge(h);
    if (other >= 0 && other != here && in_domain[other]) return 0;
    return graph.edges[h >> 1].group;
  };
  std::set<std::string> used_names;
  RegionSplit split;
  split.index.geometry = path;
  split.index.groups = graph.groups;
  double domain_area = 0, compensation = 0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Candidate& cand = candidates[k];
    const int K = static_cast<int>(k) + 1;
    region_of_face[cand.face] = K;
    const int d = resolve(cand.face);
    const RegionDef* def = d >= 0 ? &geometry.regions[d] : nullptr;
    BoundaryFile bf;
    bf.region_id = K;
    bf.material.name = def ? def->material : geometry.default_material;
    bf.material.id = id_of_material(bf.material.name);
    const bool own_def = def && face_def[cand.face] == d;
    if (own_def && !def->name.empty() && used_names.insert(def->name).second) bf.region_name = def->name;
    else bf.region_name = bf.material.name + "-" + std::to_string(K);
    used_names.insert(bf.region_name);
    bf.h0 = geometry.h0;
    if (def && own_def) bf.max_size = def->max_size;
    std::set<int> groups_used;
    // Loops, reversed from the face-on-the-left walks: outer clockwise, holes counter-clockwise.
    auto make_loop = [&](const std::vector<int>& walk, bool outer) {
      BoundaryLoop loop;
      loop.outer = outer;
      for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
        const int id = faces.head(*it);
        loop.points.push_back(graph.points[id]);
        loop.point_ids.push_back(id);
        loop.spacing.push_back(spacing_of(id));
        loop.groups.push_back(group_of_half_edge(*it));
        groups_used.insert(loop.groups.back());
      }
      return loop;
    };
    bf.loops.push_back(make_loop(cand.boundary.outer[0], true));
    std::vector<std::vector<int>> holes = cand.boundary.holes;
    std::sort(holes.begin(), holes.end(), [&](const auto& a, const auto& b) {  // deterministic order
      int ma = INT32_MAX, mb = INT32_MAX;
      for (int h : a) ma = std::min(ma, faces.tail(h));
      for (int h : b) mb = std::min(mb, faces.tail(h));
      return ma < mb;
    });
    for (const auto& walk : holes) bf.loops.push_back(make_loop(walk, false));
    std::vector<std::vector<int>> chain_edges;
    const auto chains = slit_chains(graph, cand.boundary.slit_edges, chain_edges);
    for (std::size_t c = 0; c < chains.size(); ++c) {
      BoundarySlit slit;
      for (int id : chains[c]) {
        slit.points.push_back(graph.points[id]);
        slit.point_ids.push_back(id);
      }
      for (int e : chain_edges[c]) {
        slit.groups.push_back(graph.edges[e].group);
        groups_used.insert(slit.groups.back());
      }
      bf.slits.push_back(std::move(slit));
    }
    for (int g : groups_used) {
      auto it = group_name.find(g);
      bf.groups.push_back({g, it != group_name.end() ? it->second : g == 0 ? "interface" : "group " + std::to_string(g)});
    }
    bf.area = cand.area;
    const double t = domain_area + cand.area;  // Neumaier
    compensation += std::fabs(domain_area) >= std::fabs(cand.area) ? (domain_area - t) + cand.area
                                                                   : (cand.area - t) + domain_area;
    domain_area = t;
    split.index.regions.push_back({K, bf.region_name, bf.material.name, bf.material.id,
                                   "region-" + std::to_string(K) + ".boundary.json",
                                   "region-" + std::to_string(K) + ".mesh.json", bf.area, bf.max_size});
    split.regions.push_back(std::move(bf));
  }
  split.index.domain_area = domain_area + compensation;

  // 6. Free vertices become fixed nodes of the region holding them.
  for (int v : graph.fixed_points) {
    const int f = faces.locate(graph.points[v]);
    if (f >= 0 && region_of_face[f] > 0) {
      BoundaryFile& bf = split.regions[region_of_face[f] - 1];
      bf.fixed_nodes.push_back(graph.points[v]);
      bf.fixed_ids.push_back(v);
    } else {
      log_verbose(path + ": free vertex " + format_point(graph.points[v]) + " lies outside the domain; dropped");
    }
  }

  // 7. Sources: each disc or point source in the region holding its centre.
  if (system)
    for (const Source& s : system->sources) {
      if (s.type == SourceType::area) continue;
      const int f = faces.locate(s.center);
      const int K = f >= 0 ? region_of_face[f] : 0;
      if (K == 0)
        log_warning(path + ": source '" + s.name + "' at " + format_point(s.center) +
                    (f == on_segment ? " lies on a boundary segment" : " lies outside the domain"));
      split.index.sources.push_back({s.name, s.type, s.center, s.radius, K});
    }
  log_verbose(path + ": " + std::to_string(split.regions.size()) + " region(s), " +
              std::to_string(graph.edges.size()) + " segments, " + std::to_string(n_faces) + " faces");
  return split;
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
