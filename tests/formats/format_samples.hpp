// Small but complete instances of every stage file, with awkward doubles (1/3, 0.1, denormals,
// -0.0, the largest double) so that a round trip proves exactness, and every optional field set.
#pragma once

#include <string>

#include "formats/boundary_file.hpp"
#include "formats/density_file.hpp"
#include "formats/geometry_file.hpp"
#include "formats/grid_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "formats/solution_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::test {

GeometryFile sample_geometry();
BoundaryFile sample_boundary();
RegionMesh sample_region_mesh();
Grid sample_grid();
DensityField sample_density();
// The tensor form: one metric per node (isotropic, stretched 100:1 along x, rotated, awkward doubles).
DensityField sample_metric_density();
Solution sample_solution();
SystemFile sample_system();

// An n x n node grid of the unit square, two CCW triangles per cell, the coordinates perturbed
// (irrational) so that every double has 17 significant digits. Nodes and triangles only.
Grid perturbed_square_grid(int n);

// The kinds, as in "offsetmesh-<kind>" and formats/schemas/<kind>.schema.json.
inline const char* const all_kinds[] = {"geometry", "boundary", "region-mesh", "grid", "density", "solution", "system"};

// Writes the sample of `kind` to `path` with the kind's writer; besides all_kinds, "density-metric"
// is the tensor form of the density file (sample_metric_density, read by the density reader).
void write_sample(const std::string& kind, const std::string& path);
// Reads `path` with the kind's reader (the result is discarded; errors propagate).
void read_with(const std::string& kind, const std::string& path);
// Writes a JSON document as text (to build broken files).
void write_json_text(const std::string& path, const Json& doc);

}  // namespace offsetmesh::test
