// The region index as pre_process writes it: the shared reader and writer of
// formats/region_index_file.hpp (spec formats/region_index.md), under pre_process's names.
#pragma once

#include <string>

#include "formats/region_index_file.hpp"

namespace offsetmesh::pre_process {

using RegionIndexEntry = offsetmesh::RegionIndexEntry;
using LocatedSource = offsetmesh::LocatedSource;
using RegionIndex = offsetmesh::RegionIndex;

void write_region_index(const std::string& path, const RegionIndex& index);
RegionIndex read_region_index(const std::string& path);

}  // namespace offsetmesh::pre_process
