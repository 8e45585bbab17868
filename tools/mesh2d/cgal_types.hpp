// The CGAL types of mesh2d, in one place (include this header only where CGAL is needed: each
// including translation unit pays CGAL's compile time).
//
// Exact predicates and exact constructions for the Boolean operations on loops (2.6.2): the
// intersection points they create must be exact for the result to be a valid polygon set.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

namespace offsetmesh::mesh2d::cgal {

using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;      // Booleans
using InexactKernel = CGAL::Exact_predicates_inexact_constructions_kernel;  // triangulation
using ExactPoint = ExactKernel::Point_2;
using ExactPolygon = CGAL::Polygon_2<ExactKernel>;
using ExactPolygonWithHoles = CGAL::Polygon_with_holes_2<ExactKernel>;
using ExactPolygonSet = CGAL::Polygon_set_2<ExactKernel>;

}  // namespace offsetmesh::mesh2d::cgal
