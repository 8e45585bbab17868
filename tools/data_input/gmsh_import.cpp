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

// Gmsh's number of nodes of an element type (line, quadratic line, point, triangle, quad), -1 for
// the others.
int element_node_count(long long type) {
  return type == 1 ? 2 : type == 8 ? 3 : type == 15 ? 1 : type == 2 ? 3 : type == 3 ? 4 : -1;
}

// The sections of an ASCII MSH 2.2 or 4.x file that the boundary needs: physical names, curve
// entities (4.x), nodes and line elements.
class MshReader {
 public:
  MshReader(const std::string& path, const std::string& text) : path_(path), text_size_(text.size()), t_(path, text) {}

  void read() {
    std::string w;
    while (t_.next(w)) {
      if (w == "$MeshFormat") read_format();
      else if (w == "$PhysicalNames") read_physical_names();
      else if (w == "$Entities" && version_ >= 4) read_entities();
      else if (w == "$Nodes") read_nodes();
      else if (w == "$Elements" && version_ < 4) read_elements_v2();
      else if (w == "$Elements") read_elements_v4();
    }
    require(version_ > 0, path_ + ": no $MeshFormat section: not a Gmsh MSH file");
    require(!lines_.empty(), path_ + ": no line elements: give a 1D mesh of the boundary (gmsh -1 shape.geo)");
  }

  // The line elements as pieces, their group the physical name (or "group-N"); sets `box`.
  std::vector<ImportedPiece> pieces(BoundingBox& box) const {
    std::vector<ImportedPiece> pieces;
    pieces.reserve(lines_.size());
    for (const Line& line : lines_) {
      const auto a = nodes_.find(line.a), b = nodes_.find(line.b);
      require(a != nodes_.end() && b != nodes_.end(),
              path_ + ": line element " + std::to_string(line.id) + " names a node missing from $Nodes");
      std::string group;
      if (line.physical > 0) {
        const auto name = names_.find(line.physical);
        group = name != names_.end() ? name->second : "group-" + std::to_string(line.physical);
      }
      box.add(a->second);
      box.add(b->second);
      pieces.push_back({std::make_shared<LineCurve>(a->second, b->second), "line element " + std::to_string(line.id), group});
    }
    return pieces;
  }

 private:
  void read_format() {
    version_ = t_.real("the MSH version");
    const long long binary = t_.integer("the file type");
    t_.integer("the data size");
    require(binary == 0, path_ + ": binary MSH files are not read; write ASCII (gmsh -1 -format msh41 or -format msh22)");
    require(version_ == 2.2 || (version_ >= 4.0 && version_ < 5), path_ + ": MSH version " + std::to_string(version_) +
                                                                      " is not read; use 4.1 or 2.2 ASCII");
  }

  void read_physical_names() {
    const long long n = t_.integer("the physical name count");
    for (long long i = 0; i < n; ++i) {
      const long long dim = t_.integer("a physical group dimension");
      const long long tag = t_.integer("a physical group tag");
      std::string name = t_.rest_of_line();
      const auto q0 = name.find('"'), q1 = name.rfind('"');
      if (q0 != std::string::npos && q1 > q0) name = name.substr(q0 + 1, q1 - q0 - 1);
      if (dim == 1) names_[int(tag)] = name;
    }
  }

  void read_entities() {
    const long long np = t_.integer("the point entity count"), nc = t_.integer("the curve entity count");
    t_.integer("the surface entity count");
    t_.integer("the volume entity count");
    for (long long i = 0; i < np; ++i) {
      t_.integer("a point tag");
      for (int k = 0; k < 3; ++k) t_.real("a point coordinate");
      const long long n = t_.integer("a point's physical tag count");
      for (long long k = 0; k < n; ++k) t_.integer("a physical tag");
    }
    for (long long i = 0; i < nc; ++i) {
      const long long tag = t_.integer("a curve tag");
      for (int k = 0; k < 6; ++k) t_.real("a curve bounding box");
      const long long n = t_.integer("a curve's physical tag count");
      for (long long k = 0; k < n; ++k) {
        const long long physical = t_.integer("a physical tag");
        if (k == 0) curve_physical_[tag] = int(std::llabs(physical));
      }
      const long long nb = t_.integer("a curve's bounding point count");
      for (long long k = 0; k < nb; ++k) t_.integer("a bounding point tag");
    }
  }

  void read_nodes() {
    require(version_ > 0, path_ + ": $Nodes before $MeshFormat: not a Gmsh MSH file");
    if (version_ < 4) {
      const long long n = t_.integer("the node count");
      for (long long i = 0; i < n; ++i) {
        const long long id = t_.integer("a node id");
        const double x = t_.real("a node x"), y = t_.real("a node y");
        t_.real("a node z");
        nodes_[id] = {x, y};
      }
      return;
    }
    const long long blocks = t_.integer("the node block count");
    t_.integer("the node count");
    t_.integer("the smallest node tag");
    t_.integer("the largest node tag");
    for (long long b = 0; b < blocks; ++b) read_node_block_v4();
  }

  void read_node_block_v4() {
    t_.integer("a node block dimension");
    t_.integer("a node block entity");
    const long long parametric = t_.integer("a node block's parametric flag");
    const long long n = t_.integer("a node block size");
    // Each node takes at least one token, so a block cannot hold more nodes than the file has bytes.
    require(n >= 0 && n <= static_cast<long long>(text_size_),
            path_ + ": node block size " + std::to_string(n) + " is negative or larger than the file");
    std::vector<long long> ids(n);
    for (long long i = 0; i < n; ++i) ids[i] = t_.integer("a node tag");
    for (long long i = 0; i < n; ++i) {
      const double x = t_.real("a node x"), y = t_.real("a node y");
      t_.real("a node z");
      // parametric nodes carry u (curves) or u v; not needed here. Curves only in a 1D mesh.
      if (parametric) t_.real("a node parameter");
      nodes_[ids[i]] = {x, y};
    }
  }

  void read_elements_v2() {
    const long long n = t_.integer("the element count");
    for (long long i = 0; i < n; ++i) {
      const long long id = t_.integer("an element id"), type = t_.integer("an element type");
      const long long ntags = t_.integer("an element tag count");
      int physical = 0;
      for (long long k = 0; k < ntags; ++k) {
        const long long tag = t_.integer("an element tag");
        if (k == 0) physical = int(tag);
      }
      const int nn = element_node_count(type);
      require(nn > 0, path_ + ": element " + std::to_string(id) + " has type " + std::to_string(type) +
                          ", not read; give a 1D mesh (gmsh -1)");
      std::vector<long long> v(nn);
      for (int k = 0; k < nn; ++k) v[k] = t_.integer("an element node");
      if (type == 1 || type == 8) lines_.push_back({v[0], v[1], physical, id});
    }
  }

  void read_elements_v4() {
    const long long blocks = t_.integer("the element block count");
    t_.integer("the element count");
    t_.integer("the smallest element tag");
    t_.integer("the largest element tag");
    for (long long b = 0; b < blocks; ++b) {
      const long long dim = t_.integer("an element block dimension"), entity = t_.integer("an element block entity");
      const long long type = t_.integer("an element block type"), n = t_.integer("an element block size");
      const int nn = element_node_count(type);
      require(nn > 0, path_ + ": element type " + std::to_string(type) + " in the block of entity " +
                          std::to_string(entity) + " is not read; give a 1D mesh (gmsh -1)");
      const auto phys = curve_physical_.find(entity);
      const int physical = dim == 1 && phys != curve_physical_.end() ? phys->second : 0;
      for (long long i = 0; i < n; ++i) {
        const long long id = t_.integer("an element tag");
        std::vector<long long> v(nn);
        for (int k = 0; k < nn; ++k) v[k] = t_.integer("an element node");
        if (dim == 1) lines_.push_back({v[0], v[1], physical, id});
      }
    }
  }

  const std::string& path_;
  const std::size_t text_size_;
  Tokens t_;
  std::map<int, std::string> names_;          // physical tag (dimension 1) -> name
  std::map<long long, int> curve_physical_;   // MSH 4: curve entity tag -> physical tag
  std::unordered_map<long long, Vec2> nodes_;
  std::vector<Line> lines_;
  double version_ = 0;
};

}  // namespace

LoopImport import_gmsh(const std::string& path, const std::string& text) {
  MshReader msh(path, text);
  msh.read();
  BoundingBox box;
  std::vector<ImportedPiece> pieces = msh.pieces(box);
  const double tolerance = gmsh_relative_tolerance * std::hypot(box.max.x - box.min.x, box.max.y - box.min.y);
  return loop_import(build_loop_model(path, chain_loops(path, std::move(pieces), tolerance), FillRule::evenodd));
}

}  // namespace offsetmesh::data_input
