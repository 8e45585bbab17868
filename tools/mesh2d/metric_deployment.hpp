// Node deployment by normal offsetting in a metric (--metric anisotropic): the paper's method with
// every length a metric length and every angle measured after mapping by M^(1/2).
//   - offset (2.3): the next row at metric distance 1 along the node normal (d = 1 / sqrt(n^T M n),
//     M re-evaluated at the new point until d settles, as the paper re-evaluates h); with staggered
//     placement one point per edge above its midpoint at metric height sqrt(3)/2 along the
//     direction M-orthogonal to the edge (M^-1 n): the apex of the unit equilateral triangle of
//     the metric; reflex vertices fanned at metric distance 1;
//   - distance tolerance (2.4): neighbours closer than the snap fraction in metric length merged,
//     gaps longer than the insert fraction in metric length bisected;
//   - angle tolerance (2.5): vertex angles after mapping by M^(1/2) at the vertex;
//   - self-crossings, Booleans, termination (2.6, 2.7): the isotropic units, which are geometric;
//     collapsed centre lines are sampled at the metric's shortest spacing and thinned by the
//     placement below;
//   - placement: a new point is kept when it is inside the region, clear of the boundary by the
//     boundary clearance times the shortest spacing, and at metric distance (M at the point) at
//     least the snap fraction from every node.
// Rows so come close together where the metric asks for short edges across a front and their
// points far apart along it. The fill between fixed nodes (--fixed-fill) is not applied.
#pragma once

#include <vector>

#include "formats/boundary_file.hpp"
#include "tools/mesh2d/metric_field.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

// Deploys nodes for one region in the metric. The returned nodes start with the boundary nodes
// (loops in file order, then slits, then fixed nodes) followed by deployed nodes, as deploy_nodes.
std::vector<DeployedNode> deploy_nodes_in_metric(const BoundaryFile& boundary, const MetricField& metric,
                                                 const DeploymentOptions& options, DeploymentStats* stats = nullptr);

}  // namespace offsetmesh::mesh2d
