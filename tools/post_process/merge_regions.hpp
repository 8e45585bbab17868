// Merging region meshes into one grid: interface nodes coalesced, boundary edges attached by group.
//
// Two regions that share an interface carry the same geometry point ids on it (pre_process writes
// identical nodes on both sides), so nodes are coalesced exactly by RegionMesh::boundary_ids, with
// a coordinate check that the two copies really are one point. Deployed nodes (id -1) are never
// shared. An edge listed by two regions (an interface) is written once and keeps the first
// region's group (0, "interface", for the interfaces pre_process writes).
#pragma once

#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "formats/region_mesh_file.hpp"

namespace offsetmesh::post_process {

struct MergeOptions {
  // Two copies of a shared point farther apart than this fraction of the domain's largest extent
  // are an error (the region files do not belong to one geometry).
  double coincidence_tolerance = 1e-9;
};

struct MergeStats {
  std::size_t input_nodes = 0;        // sum over regions
  std::size_t coalesced_nodes = 0;    // copies removed by coalescing
  std::size_t dropped_nodes = 0;      // nodes that no triangle uses
  std::size_t interface_edges = 0;    // edges listed by two regions, written once
};

// Merges `meshes` (one per region; `sources[i]` names the file of meshes[i] for messages, may be
// empty). Nodes are numbered region by region, in the regions' order; triangles keep their order.
// Throws InputError naming the file and the entity for indices out of range, triangles that are
// not counter-clockwise, shared points whose copies disagree.
Grid merge_region_meshes(const std::vector<RegionMesh>& meshes, const std::vector<std::string>& sources,
                         const MergeOptions& options = {}, MergeStats* stats = nullptr);
// The same grid from meshes the caller gives up: a lone region's node and triangle arrays become
// the grid's (no copy); `meshes` is left valid but unspecified.
Grid merge_region_meshes(std::vector<RegionMesh>&& meshes, const std::vector<std::string>& sources,
                         const MergeOptions& options = {}, MergeStats* stats = nullptr);

}  // namespace offsetmesh::post_process
