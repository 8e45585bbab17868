// pre_process proper: the geometry file's segment graph -> one BoundaryFile per material region
// (each bounded face of the graph that `triangle -p` would mesh is one region, as in the paper's
// Fig. 4) plus the region index.
//
// Domain: all bounded faces minus those holding a hole seed point. Faces named by a RegionDef seed
// or loop_entity take its name, material and max_size; the others take the material of the nearest
// enclosing named face, else the default material. Region ids K = 1..n rank the faces by decreasing
// area (ties: smallest point id of the outer loop), so they are stable for a given geometry.
// Loops: outer clockwise, holes counter-clockwise (region on the right, right-hand normal into
// it); segments with the same face on both sides become slits; free vertices become fixed nodes.
// Interface loops use the geometry's point ids and coordinates, so neighbouring regions share
// identical nodes.
#pragma once

#include <string>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/geometry_file.hpp"
#include "formats/system_file.hpp"
#include "formats/region_index_file.hpp"

namespace offsetmesh::pre_process {

struct RegionSplit {
  std::vector<BoundaryFile> regions;  // regions[K-1] has region_id K
  RegionIndex index;
};

// `geometry_path` names the file in messages; `system` (optional, named `system_path` in
// messages) gives the sources to locate, and its materials and groups must agree with the
// geometry's by id and name. Material ids come from the geometry's material table (the system
// file's numbering); a geometry without one takes the system's ids, else the order of first
// mention.
RegionSplit split_regions(const GeometryFile& geometry, const std::string& geometry_path,
                          const SystemFile* system = nullptr, const std::string& system_path = "the system file");

// Writes region-K.boundary.json for every region and index.json into `folder` (created if needed).
void write_region_split(const RegionSplit& split, const std::string& folder);

}  // namespace offsetmesh::pre_process
