// Outlines that share an edge: two closed outlines given separately (adjacent squares) each carry
// a copy of the edge between them. Meshed twice, the copies are discretised apart (each graded
// by its own neighbours) and meet in T-junctions at points the user never wrote; the edge is one
// interface between two regions.
#pragma once

#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

// Keeps one piece of every set of straight pieces joining the same two vertices (the first one
// in the model's order; vertices are merged by position on import), points every loop that used
// another copy at it (traversed the other way where the copy ran the other way), and says so
// (verbose). Returns how many copies were dropped. Linear in the number of pieces.
int merge_shared_edges(BoundaryModel& model);

// Circles that touch (internally or externally tangent, to 1e-12 of their radii): each circle's
// one corner (its start_deg) is moved to the touching point and the two share that vertex, so
// their discretisations meet there at a common node whatever start_deg the user gave (a corner
// elsewhere gave chords that cross near the touching point). A circle touching several others is
// aligned with the first (in the model's order) only. Pairs are found by a sweep over their boxes.
// Returns how many circles were aligned.
int align_tangent_circles(BoundaryModel& model);

}  // namespace offsetmesh::data_input
