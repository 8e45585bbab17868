// The region CDT's CGAL types, shared by the triangulation (triangulate.cpp) and the quality pass
// (quality_pass.cpp): vertex info holds the input index, face info the loop nesting level.
// Include only where CGAL's triangulation is needed (it is heavy to compile).
#pragma once

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace offsetmesh::mesh2d::region_cdt {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
struct VertexInfo {
  int input = -1;  // smallest input index at this vertex; -1 would be a Steiner vertex
  int output = -1; // index in the region mesh, set when the output is built
};
struct FaceInfo {
  int nesting = -1;  // number of loop segments crossed from the infinite face; odd = in region
  bool in_region() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag lets CGAL resolve crossing constraints with a Steiner vertex; we detect
// that vertex (info().input == -1) and report the region's boundary as invalid instead.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Vertex_handle = Cdt::Vertex_handle;
using Face_handle = Cdt::Face_handle;

}  // namespace offsetmesh::mesh2d::region_cdt
