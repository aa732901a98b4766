// Mirror symmetry (the `symmetry` parameter): a mesh that is its own mirror image across a plane gets
// seams that are too, and a pattern whose pieces come in mirrored pairs laid out congruent (a left and
// a right sleeve identical up to mirroring), a piece across the plane laid out symmetric itself. The
// mesh must be symmetric vertex for vertex: each vertex's reflection lies on another vertex (or on
// itself, on the plane) and the faces map to faces.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/flatten/spring_flattening.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

// The points x with normal . x = offset, normal taken at unit length (any length over 0 may be given;
// the offset is then scaled with it).
struct SymmetryPlane {
  Vec3 normal{1.0, 0.0, 0.0};
  double offset = 0.0;
};

struct MeshMirror {
  Vec3 normal{};        // of unit length
  double offset = 0.0;  // along the unit normal
  std::vector<std::uint32_t> vertex;  // per mesh vertex: its mirror image (itself on the plane)
  std::vector<std::uint32_t> edge;    // per mesh edge
  std::vector<std::uint32_t> face;    // per mesh face
  double signed_distance(const Vec3& x) const { return dot(normal, x) - offset; }
};

// A vertex's reflection must lie within this share of its shortest edge of another vertex: as a
// modeller's mirror writes it, to rounding, not a shape that is only nearly symmetric.
inline constexpr double mirror_tolerance = 0.01;

// Pairs every vertex, edge and face of `graph` (the intake's `mesh`) with its mirror image. Throws
// Error(invalid_parameter) for a plane of no normal, or a mesh that is not its own mirror image,
// naming the first input vertex whose reflection lies on no vertex (and how far the nearest is), or
// the first input face whose image is no face, and how many are like it.
MeshMirror mirror_mesh(const SurfaceMesh& mesh, const MeshGraph& graph, const SymmetryPlane& plane);

// Adds the mirror image of every seam of `cut` from `first` on, as seams of the same reason (the
// image's runs of edges not cut yet, each one seam). Returns how many seams it added.
std::size_t add_mirror_images(const MeshGraph& graph, const MeshMirror& mirror, CutGraph& cut, std::size_t first = 0);

// Whether the edge set of `cut` is its own mirror image.
bool cut_is_symmetric(const MeshGraph& graph, const MeshMirror& mirror, const CutGraph& cut);

// The pieces of a mesh opened along a symmetric cut, paired.
struct PieceMirrors {
  std::vector<std::uint32_t> piece;   // per piece: its mirror image (itself for a piece across the plane)
  std::vector<std::uint32_t> vertex;  // per opened vertex: its mirror image
  // Per piece: its layout and cuts are the pair's to follow: the lower-numbered of a pair, or a piece
  // that is its own mirror image.
  bool leads(std::uint32_t p) const { return piece[p] >= p; }
};

// Throws std::logic_error for an opening whose cut is not symmetric (a bug of the cut's maker).
PieceMirrors mirror_pieces(const MeshMirror& mirror, const OpenedMesh& opened);

// Per mesh vertex: whether a cut chosen from it is the pair's to make. Not on a piece that follows
// another, nor on the far side of the plane (normal . x < offset) of a piece that is its own image.
std::vector<bool> leading_vertices(const MeshGraph& graph, const MeshMirror& mirror, const OpenedMesh& opened,
                                   const PieceMirrors& mirrors);

// Makes `flattening` symmetric: a piece that follows another is laid out as its leader's reflection
// (x -> -x) with its report; a piece that is its own image moves to the mean of its layout and that
// layout's reflection across the line that fits it best, unless that would turn a triangle over.
// Returns, per piece, how far its layout stays from symmetric: the largest distance between a
// vertex and the reflected position of its image, over the piece's 3D diameter (0 once made so).
std::vector<double> make_layout_symmetric(const OpenedMesh& opened, const PieceMirrors& mirrors, std::span<const Vec3> positions,
                                          Flattening& flattening);

}  // namespace flatcut
