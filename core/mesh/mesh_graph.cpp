#include "core/mesh/mesh_graph.h"

#include "core/mesh/vector_math.h"

namespace flatcut {

MeshGraph build_mesh_graph(const SurfaceMesh& mesh) {
  const TriMesh& topology = mesh.topology;
  MeshGraph graph;
  graph.positions.reserve(topology.n_vertices());
  for (auto v : topology.vertices()) {
    const auto& p = topology.point(v);
    graph.positions.push_back({p[0], p[1], p[2]});
  }
  graph.faces.reserve(topology.n_faces());
  for (auto f : topology.faces()) {
    auto h = f.halfedge();
    graph.faces.push_back({static_cast<std::uint32_t>(h.from().idx()), static_cast<std::uint32_t>(h.to().idx()),
                           static_cast<std::uint32_t>(h.next().to().idx())});
  }
  graph.edges.reserve(topology.n_edges());
  graph.edge_length.reserve(topology.n_edges());
  graph.boundary_edge.reserve(topology.n_edges());
  graph.offset.assign(topology.n_vertices() + 1, 0);
  for (auto e : topology.edges()) {
    const auto a = static_cast<std::uint32_t>(e.v0().idx()), b = static_cast<std::uint32_t>(e.v1().idx());
    graph.edges.push_back({a, b});
    graph.edge_length.push_back(distance(graph.positions[a], graph.positions[b]));
    graph.boundary_edge.push_back(e.is_boundary());
    auto face_of = [](OpenMesh::SmartHalfedgeHandle h) {
      return h.face().is_valid() ? static_cast<std::uint32_t>(h.face().idx()) : no_face;
    };
    graph.edge_faces.push_back({face_of(e.h0()), face_of(e.h1())});
    ++graph.offset[a + 1];
    ++graph.offset[b + 1];
  }
  for (std::size_t v = 0; v < topology.n_vertices(); ++v) graph.offset[v + 1] += graph.offset[v];
  graph.neighbour.resize(2 * graph.edges.size());
  graph.neighbour_edge.resize(2 * graph.edges.size());
  std::vector<std::uint32_t> fill(graph.offset.begin(), graph.offset.end() - 1);
  for (std::uint32_t e = 0; e < graph.edges.size(); ++e) {
    const auto [a, b] = graph.edges[e];
    graph.neighbour[fill[a]] = b;
    graph.neighbour_edge[fill[a]++] = e;
    graph.neighbour[fill[b]] = a;
    graph.neighbour_edge[fill[b]++] = e;
  }
  graph.boundary_vertex.reserve(topology.n_vertices());
  graph.vertex_component.reserve(topology.n_vertices());
  for (auto v : topology.vertices()) {
    graph.boundary_vertex.push_back(v.is_boundary());
    auto h = v.halfedge();
    auto face = h.face().is_valid() ? h.face() : h.opp().face();
    graph.vertex_component.push_back(mesh.face_component[static_cast<std::size_t>(face.idx())]);
  }
  for (const ComponentInfo& component : mesh.components) {
    graph.component_genus.push_back(component.genus);
  }
  return graph;
}

}  // namespace flatcut
