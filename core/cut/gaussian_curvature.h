// Discrete Gaussian curvature by angle deficit (paper eq. 2, after Kobbelt et al.):
//   kappa(v) = (2*pi - sum of the corner angles at v) / (one third of the area of the faces around v)
// for interior vertices; boundary vertices count 0, as the paper says ("its adjacent triangles are not
// closed").
#pragma once

#include <vector>

#include "core/mesh/mesh_graph.h"

namespace flatcut {

struct CurvatureOptions {
  // An angle deficit smaller than this (radians) is rounding noise: a flat patch must give exactly 0, so
  // that it yields no cut candidates.
  double flat_deficit_tolerance = 1e-9;
};

// Per vertex of `graph`: kappa by eq. 2, 0 on the boundary and where the deficit is noise. Never NaN:
// a vertex whose faces have no area (impossible after the intake) counts 0.
std::vector<double> gaussian_curvature(const MeshGraph& graph, const CurvatureOptions& options = {});

}  // namespace flatcut
