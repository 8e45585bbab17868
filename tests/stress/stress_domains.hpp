// Random multiply connected domains for the stress suite, reproducible from a seed: a star-shaped
// or random-walk outer polygon, random non-overlapping holes, nested material regions (some with a
// hole of their own), at a random boundary resolution in 20..80. Written as a native problem JSON
// (formats/problem.md); the exact areas are kept so that a mesh can be checked against them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::stress {

struct StressPolygon {
  std::string name;           // entity (and loop) name in the problem file
  std::vector<Vec2> points;   // counter-clockwise, not closed
};

struct StressDomain {
  std::uint64_t seed = 0;
  std::string kind;                     // "star" or "walk"
  int boundary_resolution = 50;
  double clearance = 0;                 // smallest gap between two loops, as generated
  StressPolygon outer;
  std::vector<StressPolygon> holes;     // holes in the matrix
  std::vector<StressPolygon> inclusions;  // nested material regions
  std::vector<StressPolygon> inclusion_holes;  // holes inside an inclusion (name "inchole-J")
  std::vector<int> inclusion_hole_owner;       // index into inclusions
  double domain_area() const;           // meshed area: outer - holes - inclusion holes
  double matrix_area() const;           // region "matrix": outer - holes - inclusions
  double inclusion_area(std::size_t j) const;  // region inclusions[j].name: minus its hole
  std::string problem_json() const;     // formats/problem.md, regions by loop, holes by loop
  std::size_t vertex_count() const;
};

// The domain for one seed; the same seed gives the same domain on every machine (own PRNG).
StressDomain make_domain(std::uint64_t seed);

}  // namespace offsetmesh::stress
