// The seams (paper sections 4.1, 4.2 and the closed-surface and loop parts of 4.4, plus handles, which
// the paper leaves out): cuts along mesh edges that pass through every vertex of high Gaussian curvature
// and leave every piece of the mesh a topological disk once it is opened along them.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/cut/distance_map.h"
#include "core/cut/given_seams.h"
#include "core/cut/seam_path.h"
#include "core/mesh/mesh_graph.h"

namespace flatcut {

enum class SeamReason {
  curvature,    // from a candidate vertex (kappa > epsilon) to the boundary (section 4.2)
  closed_seed,  // the initial cut edge of a closed piece, at its vertex of largest kappa (section 4.4);
                // extended by one more edge when nothing else is cut there, since a cut of one edge
                // opens nothing
  loop_join,    // the shortest cut joining two boundary loops, by the map B' of one loop (section 4.4)
  handle,       // a shortest non-contractible loop through the cuts, one per handle generator
  flip,         // from a region of flipped triangles after a flattening, through it to the cut (section 4.4)
  overlap,      // across a piece whose pattern overlaps itself, rim to rim, splitting it (overlap_split.h)
  strain,       // from where a flattening stretched the surface past the strain bound, to the cut (strain_cuts.h)
  user,         // given by the user (given_seams.h), cut before any other
  file,         // a panel boundary of the input file (file_seams.h), cut with the user's
};

const char* to_string(SeamReason reason);
std::optional<SeamReason> parse_seam_reason(std::string_view name);  // to_string's names

struct Seam {
  std::vector<std::uint32_t> vertices;  // mesh vertices along the seam, consecutive ones joined by an edge
  SeamReason reason = SeamReason::curvature;
  std::uint32_t vertex = 0;             // curvature and closed_seed: the vertex it was cut for
  double kappa = 0.0;                   // that vertex's curvature
};

struct CutOptions {
  // Candidates are the vertices with kappa > epsilon, epsilon = epsilon_ratio * kappa_max (the paper's
  // 0.8). A larger ratio gives fewer, shorter cuts.
  double epsilon_ratio = 0.8;
  // An absolute epsilon, when set, replaces the ratio.
  std::optional<double> epsilon;
  // The boundary distance map that orders the candidates and guides the paths.
  DistanceMapMethod map = DistanceMapMethod::adaptive;
  // Cut through the candidates (section 4.2). Off, only the cuts that make disks are made (the `flips`
  // strategy, where flattening then decides the rest); candidates are still reported.
  bool curvature_cuts = true;
  // Curvature cuts are made only where curvature peaks. With more candidates than this share of the
  // interior vertices (and more than 32, so that a coarse polyhedron's few corners are still cut) it
  // is spread evenly (a regular spherical cap, an icosphere), and a cut through each would slit the
  // surface at nearly every vertex; then none is made, CutGraph::curvature_spread says so, and the
  // flattening's flip cuts decide: section 4.4's case. Unset: always cut (`flatcut cut`, the
  // `curvature` strategy). The `auto` strategy sets 0.1 (docs/decisions.md, "max_candidate_share").
  std::optional<double> max_candidate_share;
};

struct CutGraph {
  std::vector<Seam> seams;          // in the order they were cut
  std::vector<bool> seam_edge;      // per mesh edge: cut (boundary edges are not seams)
  double kappa_max = 0.0;           // largest kappa over interior vertices
  double epsilon = 0.0;             // the threshold used
  std::vector<std::uint32_t> candidates;  // vertices with kappa > epsilon, by vertex id
  bool curvature_spread = false;          // too many candidates to cut (CutOptions::max_candidate_share)
  std::size_t descent_fallbacks = 0;      // paths the exact shortest path had to finish
  double map_ms = 0.0;                    // computing the candidates' first boundary distance map
  // Per vertex: no cut flatcut chooses passes through it (the `forbidden` parameter,
  // forbidden_region.h); empty: none. Curvature, strain, flip and overlap cuts keep out of it or are
  // not made; a cut that makes a disk (closed seed, loop join, handle) goes round it where it can.
  std::vector<bool> forbidden;
  std::size_t forbidden_crossings = 0;  // cuts that make disks and could not go round it
  // With a mirror plane (mirror_symmetry.h): seams added as the mirror images of others, so that the
  // cut is its own mirror image.
  std::size_t mirror_images = 0;
};

struct MeshMirror;  // mirror_symmetry.h

// kappa: per vertex of `graph` (gaussian_curvature()). Deterministic: ties go to the lowest vertex id.
// `given`: the user's seams (place_given_seams()) and the file's (file_seams()), cut first, reason
// `user` or `file`; the cuts that make disks
// then treat them as part of the cut (a closed piece with a given seam gets no seed cut, and a given
// seam apart from the boundary is joined to it as a boundary loop is). Their edges on the boundary are
// outline already and not marked. `forbidden`: per vertex, or empty (CutGraph::forbidden); the given
// seams may pass through it. `mirror`: the mesh's mirror symmetry (mirror_symmetry.h), or none; with
// one, the cut is its own mirror image: every seam's image is cut too, curvature cuts start on one
// side of the plane, a closed piece is seeded on the plane where it can be, and the parts of the cut
// the images leave apart are joined as loops are.
CutGraph find_cut_graph(const MeshGraph& graph, std::span<const double> kappa, const CutOptions& options = {},
                        std::span<const PlacedSeam> given = {}, std::vector<bool> forbidden = {},
                        const MeshMirror* mirror = nullptr);

// A distance map from `seeds` that keeps out of the cut's forbidden region.
DistanceMap map_outside_forbidden(const MeshGraph& graph, const CutGraph& cut, DistanceMapMethod method,
                                  std::span<const std::uint32_t> seeds);

// The vertices on the cut: on the mesh's boundary or on a seam of `cut`, by id. The seeds of the
// distance map that later cuts descend to.
std::vector<std::uint32_t> cut_vertices(const MeshGraph& graph, const CutGraph& cut);

// Adds a path that descend_to_seeds() found from `source` as a seam of `cut`: its edges cut, its
// fallback to the exact path counted. A step that is not an edge is a bug of the path's maker (throws
// std::logic_error).
void add_descended_seam(const MeshGraph& graph, CutGraph& cut, SeamPath path, SeamReason reason, std::uint32_t source);

// Section 4.4's extra cut: of `vertices` (those of a region of flipped triangles), the one farthest
// from the cut by the map from the boundary and all seams so far, cut to the cut by PathGeneration;
// reason `flip`. Returns false, adding nothing, when every one of them already lies on the cut, or in
// the forbidden region, or reaches the cut only through it.
bool add_cut_from_farthest(const MeshGraph& graph, CutGraph& cut, std::span<const std::uint32_t> vertices,
                          DistanceMapMethod method);

}  // namespace flatcut
