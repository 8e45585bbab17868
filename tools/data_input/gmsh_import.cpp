#include "tools/data_input/gmsh_import.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

#include "libcommon/error.hpp"

namespace offsetmesh::data_input {

namespace {

class Tokens {
 public:
  Tokens(const std::string& path, const std::string& text) : path_(path), in_(text) {}
  std::string word(const char* what) {
    std::string w;
    if (!(in_ >> w)) throw InputError(path_ + ": the file ends while reading " + std::string(what));
    return w;
  }
  long long integer(const char* what) {
    const std::string w = word(what);
    try {
      std::size_t used = 0;
      const long long v = std::stoll(w, &used);
      if (used == w.size()) return v;
    } catch (const std::exception&) {
    }
    throw InputError(path_ + ": expected an integer for " + std::string(what) + ", found '" + w + "'");
  }
  double real(const char* what) {
    const std::string w = word(what);
    try {
      std::size_t used = 0;
      const double v = std::stod(w, &used);
      if (used == w.size()) return v;
    } catch (const std::exception&) {
    }
    throw InputError(path_ + ": expected a number for " + std::string(what) + ", found '" + w + "'");
  }
  std::string rest_of_line() {
    std::string line;
    std::getline(in_, line);
    return line;
  }
  bool next(std::string& w) { return bool(in_ >> w); }

 private:
  std::string path_;
  std::istringstream in_;
};

struct Line {
  long long a, b;
  int physical;
  long long id;
};

}  // namespace

LoopImport import_gmsh(const std::string& path, const std::string& text) {
  Tokens t(path, text);
  std::map<int, std::string> names;                  // physical tag (dimension 1) -> name
  std::map<long long, int> curve_physical;           // MSH 4: curve entity tag -> physical tag
  std::unordered_map<long long, Vec2> nodes;
  std::vector<Line> lines;
  double version = 0;
  std::string w;
  while (t.next(w)) {
    if (w == "$MeshFormat") {
      version = t.real("the MSH version");
      const long long binary = t.integer("the file type");
      t.integer("the data size");
      require(binary == 0, path + ": binary MSH files are not read; write ASCII (gmsh -1 -format msh41 or -format msh22)");
      require(version == 2.2 || (version >= 4.0 && version < 5), path + ": MSH version " + std::to_string(version) +
                                                                   " is not read; use 4.1 or 2.2 ASCII");
    } else if (w == "$PhysicalNames") {
      const long long n = t.integer("the physical name count");
      for (long long i = 0; i < n; ++i) {
        const long long dim = t.integer("a physical group dimension");
        const long long tag = t.integer("a physical group tag");
        std::string name = t.rest_of_line();
        const auto q0 = name.find('"'), q1 = name.rfind('"');
        if (q0 != std::string::npos && q1 > q0) name = name.substr(q0 + 1, q1 - q0 - 1);
        if (dim == 1) names[int(tag)] = name;
      }
    } else if (w == "$Entities" && version >= 4) {
      const long long np = t.integer("the point entity count"), nc = t.integer("the curve entity count");
      t.integer("the surface entity count");
      t.integer("the volume entity count");
      for (long long i = 0; i < np; ++i) {
        t.integer("a point tag");
        for (int k = 0; k < 3; ++k) t.real("a point coordinate");
        const long long n = t.integer("a point's physical tag count");
        for (long long k = 0; k < n; ++k) t.integer("a physical tag");
      }
      for (long long i = 0; i < nc; ++i) {
        const long long tag = t.integer("a curve tag");
        for (int k = 0; k < 6; ++k) t.real("a curve bounding box");
        const long long n = t.integer("a curve's physical tag count");
        for (long long k = 0; k < n; ++k) {
          const long long physical = t.integer("a physical tag");
          if (k == 0) curve_physical[tag] = int(std::llabs(physical));
        }
        const long long nb = t.integer("a curve's bounding point count");
        for (long long k = 0; k < nb; ++k) t.integer("a bounding point tag");
      }
    } else if (w == "$Nodes") {
      require(version > 0, path + ": $Nodes before $MeshFormat: not a Gmsh MSH file");
      if (version < 4) {
        const long long n = t.integer("the node count");
        for (long long i = 0; i < n; ++i) {
          const long long id = t.integer("a node id");
          const double x = t.real("a node x"), y = t.real("a node y");
          t.real("a node z");
          nodes[id] = {x, y};
        }
      } else {
        const long long blocks = t.integer("the node block count");
        t.integer("the node count");
        t.integer("the smallest node tag");
        t.integer("the largest node tag");
        for (long long b = 0; b < blocks; ++b) {
          t.integer("a node block dimension");
          t.integer("a node block entity");
          const long long parametric = t.integer("a node block's parametric flag");
          const long long dim_hint = 0;
          (void)dim_hint;
          const long long n = t.integer("a node block size");
          // Each node takes at least one token, so a block cannot hold more nodes than the file has bytes.
          require(n >= 0 && n <= static_cast<long long>(text.size()),
                  path + ": node block size " + std::to_string(n) + " is negative or larger than the file");
          std::vector<long long> ids(n);
          for (long long i = 0; i < n; ++i) ids[i] = t.integer("a node tag");
          for (long long i = 0; i < n; ++i) {
            const double x = t.real("a node x"), y = t.real("a node y");
            t.real("a node z");
            // parametric nodes carry u (curves) or u v; not needed here. Curves only in a 1D mesh.
            if (parametric) t.real("a node parameter");
            nodes[ids[i]] = {x, y};
          }
        }
      }
    } else if (w == "$Elements") {
      if (version < 4) {
        const long long n = t.integer("the element count");
        for (long long i = 0; i < n; ++i) {
          const long long id = t.integer("an element id"), type = t.integer("an element type");
          const long long ntags = t.integer("an element tag count");
          int physical = 0;
          for (long long k = 0; k < ntags; ++k) {
            const long long tag = t.integer("an element tag");
            if (k == 0) physical = int(tag);
          }
          const int nn = type == 1 ? 2 : type == 8 ? 3 : type == 15 ? 1 : type == 2 ? 3 : type == 3 ? 4 : -1;
          require(nn > 0, path + ": element " + std::to_string(id) + " has type " + std::to_string(type) +
                              ", not read; give a 1D mesh (gmsh -1)");
          std::vector<long long> v(nn);
          for (int k = 0; k < nn; ++k) v[k] = t.integer("an element node");
          if (type == 1 || type == 8) lines.push_back({v[0], v[1], physical, id});
        }
      } else {
        const long long blocks = t.integer("the element block count");
        t.integer("the element count");
        t.integer("the smallest element tag");
        t.integer("the largest element tag");
        for (long long b = 0; b < blocks; ++b) {
          const long long dim = t.integer("an element block dimension"), entity = t.integer("an element block entity");
          const long long type = t.integer("an element block type"), n = t.integer("an element block size");
          const int nn = type == 1 ? 2 : type == 8 ? 3 : type == 15 ? 1 : type == 2 ? 3 : type == 3 ? 4 : -1;
          require(nn > 0, path + ": element type " + std::to_string(type) + " in the block of entity " +
                              std::to_string(entity) + " is not read; give a 1D mesh (gmsh -1)");
          const auto phys = curve_physical.find(entity);
          const int physical = dim == 1 && phys != curve_physical.end() ? phys->second : 0;
          for (long long i = 0; i < n; ++i) {
            const long long id = t.integer("an element tag");
            std::vector<long long> v(nn);
            for (int k = 0; k < nn; ++k) v[k] = t.integer("an element node");
            if (dim == 1) lines.push_back({v[0], v[1], physical, id});
          }
        }
      }
    }
  }
  require(version > 0, path + ": no $MeshFormat section: not a Gmsh MSH file");
  require(!lines.empty(), path + ": no line elements: give a 1D mesh of the boundary (gmsh -1 shape.geo)");
  BoundingBox box;
  std::vector<ImportedPiece> pieces;
  pieces.reserve(lines.size());
  for (const Line& line : lines) {
    const auto a = nodes.find(line.a), b = nodes.find(line.b);
    require(a != nodes.end() && b != nodes.end(),
            path + ": line element " + std::to_string(line.id) + " names a node missing from $Nodes");
    std::string group;
    if (line.physical > 0) {
      const auto name = names.find(line.physical);
      group = name != names.end() ? name->second : "group-" + std::to_string(line.physical);
    }
    box.add(a->second);
    box.add(b->second);
    pieces.push_back({std::make_shared<LineCurve>(a->second, b->second), "line element " + std::to_string(line.id), group});
  }
  const double tolerance = gmsh_relative_tolerance * std::hypot(box.max.x - box.min.x, box.max.y - box.min.y);
  return loop_import(build_loop_model(path, chain_loops(path, std::move(pieces), tolerance), FillRule::evenodd));
}

}  // namespace offsetmesh::data_input
