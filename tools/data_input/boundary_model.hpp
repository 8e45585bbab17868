// What every input kind is turned into before discretisation: corner vertices joined by pieces
// (a straight segment, an arc or a B-spline, each parametrised by arc length), with the boundary
// groups, regions, holes and free vertices of the problem. Discretisation (curve_discretisation.hpp)
// turns it into a GeometryFile.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "formats/geometry_file.hpp"
#include "tools/data_input/curves.hpp"

namespace offsetmesh::data_input {

struct Piece {
  std::shared_ptr<const Curve> curve;
  int start = 0, end = 0;  // vertex indices; equal for a closed piece (circle, closed B-spline)
  int entity = 0;          // index into BoundaryModel::entities
  int group = 0;           // boundary group id
};

// A closed loop of pieces, each traversed forwards or backwards, for seed points and orientation.
struct LoopRef {
  std::string name;
  std::vector<int> pieces;
  std::vector<bool> reversed;
};

// A region or hole whose seed point data_input must compute: the face directly inside `loop`
// (inside it, outside every other loop nested in it).
struct LoopSeedRequest {
  int loop = 0;           // index into BoundaryModel::loops
  int region = -1;        // index into BoundaryModel::regions, or -1 for a hole
};

struct BoundaryModel {
  std::string source;
  std::string units = "1";
  int boundary_resolution = 50;
  int physics_resolution = 0;
  std::vector<Vec2> vertices;
  std::vector<Piece> pieces;
  std::vector<std::string> entities;
  std::vector<BoundaryGroup> groups;
  std::vector<RegionDef> regions;
  std::string default_material = "default";
  std::vector<Vec2> holes;
  std::vector<int> fixed_vertices;  // vertices on no piece that must become mesh nodes
  bool convex_hull = false;
  std::vector<LoopRef> loops;
  std::vector<LoopSeedRequest> seed_requests;
};

// Bounding box of all vertices and pieces (curve extremes included).
BoundingBox model_bounding_box(const BoundaryModel& model);

}  // namespace offsetmesh::data_input
