// Flat arrays of a SurfaceMesh for the hot loops (curvature, distance maps, paths, cutting): positions,
// triangles, and the vertex adjacency in CSR form with edge ids and lengths. Built once per job;
// indices are the SurfaceMesh's (OpenMesh's) vertex, edge and face indices.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/polygon_soup.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

inline constexpr std::uint32_t no_face = UINT32_MAX;
inline constexpr std::uint32_t no_edge = UINT32_MAX;

struct MeshGraph {
  std::vector<Vec3> positions;                       // per vertex
  std::vector<std::array<std::uint32_t, 3>> faces;   // per face: corners, counter-clockwise
  std::vector<std::array<std::uint32_t, 2>> edges;   // per edge: its two vertices
  std::vector<std::array<std::uint32_t, 2>> edge_faces;  // per edge: its faces, no_face on a boundary side
  std::vector<double> edge_length;                   // per edge, 3D length
  std::vector<bool> boundary_vertex;                 // per vertex: on a boundary loop of the mesh
  std::vector<bool> boundary_edge;                   // per edge: has one face only
  std::vector<std::uint32_t> vertex_component;       // per vertex: its connected piece
  std::vector<std::int64_t> component_genus;         // per piece, as the intake found it
  // Vertex v's neighbours are neighbour[offset[v] .. offset[v+1]), joined to v by neighbour_edge[...].
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> neighbour;
  std::vector<std::uint32_t> neighbour_edge;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t edge_count() const { return edges.size(); }
  std::size_t face_count() const { return faces.size(); }
  std::size_t component_count() const { return component_genus.size(); }
  std::span<const std::uint32_t> neighbours(std::uint32_t v) const {
    return {neighbour.data() + offset[v], offset[v + 1] - offset[v]};
  }
  std::span<const std::uint32_t> neighbour_edges(std::uint32_t v) const {
    return {neighbour_edge.data() + offset[v], offset[v + 1] - offset[v]};
  }
  // The edge joining a and b, or no_edge.
  std::uint32_t edge_between(std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t k = offset[a]; k < offset[a + 1]; ++k) {
      if (neighbour[k] == b) return neighbour_edge[k];
    }
    return no_edge;
  }
};

MeshGraph build_mesh_graph(const SurfaceMesh& mesh);

}  // namespace flatcut
