// Reloading a mesh file with gmsh and counting what it read: gmsh parses the file and saves it
// again as MSH 2.2 (`gmsh FILE -0 -format msh22 -o OUT`), whose $Nodes / $Elements
// sections are one line per entity and easy to count. Without -save_all gmsh keeps only elements
// in physical groups, so every element of ours must be in one for the counts to match. Used by the export and pipeline tests.
#pragma once

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "libcommon/atomic_file.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {

struct GmshCounts {
  bool ok = false;
  std::size_t nodes = 0, triangles = 0, lines = 0;
  std::size_t physical_curves = 0, physical_surfaces = 0;  // distinct physical tags used by elements
  std::string log;                                         // gmsh's output when it failed
};

inline GmshCounts gmsh_reload(const std::string& msh_path, const std::string& scratch) {
  GmshCounts c;
  const std::string out = scratch + "/gmsh-reload.msh", log = scratch + "/gmsh-reload.log";
  const int status = run_command("gmsh '" + msh_path + "' -0 -format msh22 -o '" + out + "'", log);
  std::ifstream logf(log);
  std::stringstream ls;
  ls << logf.rdbuf();
  c.log = ls.str();
  if (status != 0 || c.log.find("Error") != std::string::npos) return c;
  std::ifstream in(out);
  std::string line;
  std::set<int> curve_tags, surface_tags;
  while (std::getline(in, line)) {
    if (line == "$Nodes") {
      std::getline(in, line);
      c.nodes = std::stoul(line);
    } else if (line == "$Elements") {
      std::getline(in, line);
      const std::size_t count = std::stoul(line);
      for (std::size_t k = 0; k < count && std::getline(in, line); ++k) {
        std::istringstream e(line);
        int tag, type, ntags, physical = 0;
        e >> tag >> type >> ntags;
        if (ntags > 0) e >> physical;
        if (type == 1) ++c.lines, curve_tags.insert(physical);
        if (type == 2) ++c.triangles, surface_tags.insert(physical);
      }
    }
  }
  c.physical_curves = curve_tags.size();
  c.physical_surfaces = surface_tags.size();
  c.ok = c.nodes > 0;
  if (!c.ok) c.log += "\n(no nodes in gmsh's re-saved file " + out + ")";
  return c;
}

}  // namespace offsetmesh::test
