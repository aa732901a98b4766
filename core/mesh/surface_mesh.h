// The cleaned, manifold, consistently oriented triangle mesh every later stage works on, with the maps
// back to the user's numbering. OpenMesh holds the topology; per-element data lives in flat arrays
// indexed by OpenMesh's handle indices.
#pragma once

#include <cstdint>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace flatcut {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::None);
  FaceAttributes(OpenMesh::Attributes::None);
  EdgeAttributes(OpenMesh::Attributes::None);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

// Topological summary of one connected piece.
struct ComponentInfo {
  std::uint32_t vertices = 0;
  std::uint32_t edges = 0;
  std::uint32_t faces = 0;
  std::uint32_t boundary_loops = 0;
  std::int64_t euler_characteristic = 0;  // V - E + F
  std::int64_t genus = 0;                 // (2 - chi - loops) / 2
};

struct SurfaceMesh {
  TriMesh topology;
  // source_vertex[v]: the user's vertex number of mesh vertex v. Split vertices share a source; a welded
  // vertex names the first user vertex at its position.
  std::vector<std::uint32_t> source_vertex;
  // source_face[f]: the user's face number of mesh triangle f (one polygon may give several triangles).
  std::vector<std::uint32_t> source_face;
  // face_component[f]: index into components. Components are numbered by their first face.
  std::vector<std::uint32_t> face_component;
  std::vector<ComponentInfo> components;
};

}  // namespace flatcut
