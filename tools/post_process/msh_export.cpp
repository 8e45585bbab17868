#include "tools/post_process/msh_export.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <ostream>

#include "tools/post_process/text_writer.hpp"

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"

namespace offsetmesh::post_process {
namespace {

// MSH names are double-quoted strings: quotes and newlines in a name would break the file.
std::string quoted(std::string name) {
  for (char& c : name)
    if (c == '"' || c == '\n' || c == '\r') c = '_';
  return "\"" + name + "\"";
}

struct Extent {
  BoundingBox box;
  void write(TextWriter& out) const {
    const Vec2 lo = box.empty() ? Vec2{0, 0} : box.min, hi = box.empty() ? Vec2{0, 0} : box.max;
    out << lo.x << ' ' << lo.y << " 0 " << hi.x << ' ' << hi.y << " 0";
  }
};

// Entities: surface s (1-based) per material id, curve c per boundary group id, with their extents.
struct MshEntities {
  std::map<int, int> surface_of_material, curve_of_group;
  std::map<int, Extent> surface_extent, curve_extent;
};

MshEntities msh_entities(const Grid& grid) {
  MshEntities ent;
  for (int m : grid.triangle_material) ent.surface_of_material.emplace(m, 0);
  for (const auto& e : grid.boundary_edges) ent.curve_of_group.emplace(e.group, 0);
  int tag = 0;
  for (auto& [m, s] : ent.surface_of_material) s = ++tag;
  tag = 0;
  for (auto& [g, c] : ent.curve_of_group) c = ++tag;
  {
    // One map lookup per run of triangles of one material (not per vertex).
    int last_material = 0;
    Extent* extent = nullptr;
    for (std::size_t t = 0; t < grid.triangles.size(); ++t) {
      if (!extent || grid.triangle_material[t] != last_material) {
        last_material = grid.triangle_material[t];
        extent = &ent.surface_extent[ent.surface_of_material[last_material]];
      }
      for (int v : grid.triangles[t]) extent->box.add(grid.nodes[std::size_t(v)]);
    }
  }
  for (const auto& e : grid.boundary_edges) {
    auto& ext = ent.curve_extent[ent.curve_of_group[e.group]];
    ext.box.add(grid.nodes[std::size_t(e.a)]);
    ext.box.add(grid.nodes[std::size_t(e.b)]);
  }
  return ent;
}

std::string material_name(const Grid& grid, int id) {
  for (const auto& m : grid.materials)
    if (m.id == id && !m.name.empty()) return m.name;
  return "material-" + std::to_string(id);
}

// Physical tags equal the entity tags: physical surface s is material s's, curve c is group c's.
void write_physical_names(TextWriter& out, const Grid& grid, const MshEntities& ent) {
  out << "$PhysicalNames\n" << ent.surface_of_material.size() + ent.curve_of_group.size() << "\n";
  for (const auto& [g, c] : ent.curve_of_group) out << "1 " << c << ' ' << quoted(boundary_group_label(grid, g)) << "\n";
  for (const auto& [m, s] : ent.surface_of_material) out << "2 " << s << ' ' << quoted(material_name(grid, m)) << "\n";
  out << "$EndPhysicalNames\n";
}

void write_entities(TextWriter& out, MshEntities& ent) {
  out << "$Entities\n0 " << ent.curve_of_group.size() << ' ' << ent.surface_of_material.size() << " 0\n";
  for (const auto& [g, c] : ent.curve_of_group) {
    out << c << ' ';
    ent.curve_extent[c].write(out);
    out << " 1 " << c << " 0\n";
  }
  for (const auto& [m, s] : ent.surface_of_material) {
    out << s << ' ';
    ent.surface_extent[s].write(out);
    out << " 1 " << s << " 0\n";
  }
  out << "$EndEntities\n";
}

void write_nodes(TextWriter& out, const Grid& grid, const MshEntities& ent, const NodeLines& node_lines) {
  const std::size_t n = grid.nodes.size();
  const int node_entity = ent.surface_of_material.empty() ? 1 : ent.surface_of_material.begin()->second;
  out << "$Nodes\n" << (n ? 1 : 0) << ' ' << n << ' ' << (n ? 1 : 0) << ' ' << n << "\n";
  if (n) {
    out << "2 " << node_entity << " 0 " << n << "\n";
    for (std::size_t i = 0; i < n; ++i) out << i + 1 << "\n";
    out << node_lines.text();
  }
  out << "$EndNodes\n";
}

// Elements, one block per entity.
void write_elements(TextWriter& out, const Grid& grid, MshEntities& ent) {
  std::map<int, std::vector<std::size_t>> edges_of_curve;
  for (std::size_t e = 0; e < grid.boundary_edges.size(); ++e)
    edges_of_curve[ent.curve_of_group[grid.boundary_edges[e].group]].push_back(e);
  // Each surface's triangles in grid order, 4-byte indices, each list reserved at its count (grown
  // by doubling, 8-byte lists took up to 24 bytes per triangle at the outputs' memory peak).
  std::map<int, std::vector<std::uint32_t>> triangles_of_surface;
  {
    std::map<int, std::size_t> count;
    for (std::size_t t = 0; t < grid.triangles.size();) {  // runs of one material
      std::size_t end = t + 1;
      while (end < grid.triangles.size() && grid.triangle_material[end] == grid.triangle_material[t]) ++end;
      count[ent.surface_of_material[grid.triangle_material[t]]] += end - t;
      t = end;
    }
    for (const auto& [surface, n] : count) triangles_of_surface[surface].reserve(n);
    int last_material = 0;
    std::vector<std::uint32_t>* list = nullptr;
    for (std::size_t t = 0; t < grid.triangles.size(); ++t) {
      if (!list || grid.triangle_material[t] != last_material) {
        last_material = grid.triangle_material[t];
        list = &triangles_of_surface[ent.surface_of_material[last_material]];
      }
      list->push_back(std::uint32_t(t));
    }
  }
  const std::size_t total = grid.boundary_edges.size() + grid.triangles.size();
  out << "$Elements\n" << edges_of_curve.size() + triangles_of_surface.size() << ' ' << total << ' ' << (total ? 1 : 0)
      << ' ' << total << "\n";
  std::size_t element = 0;
  for (const auto& [c, list] : edges_of_curve) {
    out << "1 " << c << " 1 " << list.size() << "\n";
    for (auto e : list) out << ++element << ' ' << grid.boundary_edges[e].a + 1 << ' ' << grid.boundary_edges[e].b + 1 << "\n";
  }
  for (const auto& [s, list] : triangles_of_surface) {
    out << "2 " << s << " 2 " << list.size() << "\n";
    for (auto t : list) {
      const auto& tri = grid.triangles[t];
      out << ++element << ' ' << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << "\n";
    }
  }
  out << "$EndElements\n";
}

}  // namespace

std::string boundary_group_label(const Grid& grid, int group_id) {
  for (const auto& g : grid.groups)
    if (g.id == group_id && !g.name.empty()) return g.name;
  if (group_id == 0) return "interface";
  if (group_id == -1) return "internal";
  return "group-" + std::to_string(group_id);
}

void write_msh(std::ostream& stream, const Grid& grid) { write_msh(stream, grid, NodeLines(grid)); }

void write_msh(std::ostream& stream, const Grid& grid, const NodeLines& node_lines) {
  if (grid.triangle_material.size() != grid.triangles.size())
    throw InputError("msh export: the grid has " + std::to_string(grid.triangle_material.size()) +
                     " material ids for " + std::to_string(grid.triangles.size()) + " triangles");
  TextWriter out(stream);
  MshEntities ent = msh_entities(grid);
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  write_physical_names(out, grid, ent);
  write_entities(out, ent);
  write_nodes(out, grid, ent, node_lines);
  write_elements(out, grid, ent);
}

void write_msh_file(const std::string& path, const Grid& grid) {
  write_file_atomic(path, [&](std::ostream& out) { write_msh(out, grid); });
}

void write_msh_file(const std::string& path, const Grid& grid, const NodeLines& node_lines) {
  write_file_atomic(path, [&](std::ostream& out) { write_msh(out, grid, node_lines); });
}

}  // namespace offsetmesh::post_process
