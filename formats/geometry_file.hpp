// The geometry file (data_input -> pre_process): the problem's boundary as a planar straight-line
// graph, already discretised at the boundary resolution. Spec: formats/geometry.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"

namespace offsetmesh {

struct GeometrySegment {
  int a = 0, b = 0;  // point indices
  int group = 0;     // boundary group id (see BoundaryGroup); 0 when the segment only separates regions
  int entity = 0;    // index into GeometryFile::entities, for messages
};

// A material region named by a seed point (any point strictly inside the face) or by the entity of
// its outer loop. Faces of the segment graph that no region names take the material of the
// innermost named face enclosing them, or `default_material`.
struct RegionDef {
  std::string name;         // region name, e.g. "bladder"
  std::string material;     // material name, key into the system file's materials
  std::optional<Vec2> seed;
  std::optional<int> loop_entity;
  std::optional<double> max_size;  // upper bound on the target edge length in this region
};

struct GeometryFile {
  std::string source;                 // the input file data_input read
  std::string units = "1";            // length unit label, informative
  int boundary_resolution = 50;
  int physics_resolution = 0;         // 0: no physics
  double h0 = 0;                      // largest bounding-box extent / boundary_resolution
  std::vector<Vec2> points;
  std::vector<double> spacing;        // per point: local boundary spacing (<= h0, reduced in gaps)
  std::vector<GeometrySegment> segments;
  std::vector<std::string> entities;  // entity names ("circle 'hole1'", "poly segment 12")
  std::vector<BoundaryGroup> groups;
  std::vector<RegionDef> regions;
  std::string default_material = "default";
  // The material table: every material name the regions and default_material use, with the id
  // the system file gives it (data_input writes both from one list). pre_process numbers the
  // regions' materials by it, so the grid's ids are the system file's with or without --system.
  // Empty in files written before the table existed.
  std::vector<MaterialRef> materials;
  std::vector<Vec2> holes;            // hole seed points: the face containing one is not meshed
  std::vector<int> fixed_points;      // indices of points that must become mesh nodes (free vertices)
  bool convex_hull = false;           // Triangle's -c: the convex hull closes the domain
};

GeometryFile read_geometry_file(const std::string& path);
// Encoding: text, binary (raw-le blocks) or automatic by size; the default follows
// OFFSETMESH_ENCODING (formats/encoding.hpp). Readers accept either.
void write_geometry_file(const std::string& path, const GeometryFile& geometry, Encoding encoding = Encoding::from_environment);

}  // namespace offsetmesh
