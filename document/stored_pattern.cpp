#include "document/stored_pattern.h"

#include <stdexcept>
#include <unordered_map>

#include "core/cut/open_along_seams.h"
#include "core/mesh/intake.h"
#include "core/pattern/pattern_metrics.h"

namespace flatcut::document {

namespace {

[[noreturn]] void mismatch(const std::string& what) {
  throw std::runtime_error("the stored result document does not fit the job's input: " + what);
}

// The seam edges of the opened mesh the document holds: the edges of the cleaned mesh whose two faces
// hold different copies of them (face k is cleaned face k, its corners in the same order).
std::vector<bool> seam_edges_of(const std::vector<std::array<std::uint32_t, 3>>& faces, const MeshGraph& graph) {
  if (faces.size() != graph.face_count()) mismatch("the opened mesh has another face count");
  // The copy of vertex v that face f holds.
  const auto copy = [&](std::uint32_t f, std::uint32_t v) {
    const auto& corners = graph.faces[f];
    return faces[f][corners[0] == v ? 0 : corners[1] == v ? 1 : 2];
  };
  std::vector<bool> seam_edge(graph.edge_count(), false);
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    const auto [f, g] = graph.edge_faces[e];
    if (f == no_face || g == no_face) continue;
    const auto [a, b] = graph.edges[e];
    seam_edge[e] = copy(f, a) != copy(g, a) || copy(f, b) != copy(g, b);
  }
  return seam_edge;
}

// The document's seam paths, from the user's vertex ids back to the cleaned mesh's. A user's vertex
// may stand for several (a non-manifold vertex split apart): each path takes the ones its seam edges
// join.
CutGraph seams_of(const nlohmann::json& seams, const MeshGraph& graph, const std::vector<std::uint32_t>& source_vertex,
                  std::vector<bool> seam_edge) {
  std::unordered_multimap<std::uint32_t, std::uint32_t> cleaned;
  cleaned.reserve(source_vertex.size());
  for (std::uint32_t v = 0; v < source_vertex.size(); ++v) cleaned.emplace(source_vertex[v], v);
  const auto candidates = [&](const nlohmann::json& id) {
    std::vector<std::uint32_t> out;
    const auto [first, last] = cleaned.equal_range(id.get<std::uint32_t>());
    for (auto it = first; it != last; ++it) out.push_back(it->second);
    if (out.empty()) mismatch("seam vertex " + id.dump() + " is not a vertex of the cleaned mesh");
    return out;
  };
  CutGraph cut;
  for (const nlohmann::json& path : seams.at("paths")) {
    Seam seam;
    const auto reason = parse_seam_reason(path.at("reason").get<std::string>());
    if (!reason) mismatch("a seam's reason is " + path.at("reason").dump());
    seam.reason = *reason;
    // A user seam may run along the boundary, whose edges are no seam edges.
    const auto along_seam = [&](std::uint32_t e) {
      return e != no_edge && (seam_edge[e] || (seam.reason == SeamReason::user && graph.boundary_edge[e]));
    };
    const nlohmann::json& ids = path.at("vertices");
    // Forward: the candidates of each step that a seam edge reaches from one of the step before.
    std::vector<std::vector<std::uint32_t>> reachable = {candidates(ids.at(0))};
    for (std::size_t k = 1; k < ids.size(); ++k) {
      std::vector<std::uint32_t> next;
      for (std::uint32_t b : candidates(ids[k])) {
        for (std::uint32_t a : reachable.back()) {
          const std::uint32_t e = graph.edge_between(a, b);
          if (along_seam(e)) {
            next.push_back(b);
            break;
          }
        }
      }
      if (next.empty()) {
        mismatch("seam " + std::to_string(cut.seams.size()) + " steps from vertex " + ids[k - 1].dump() + " to " + ids[k].dump() +
                 " along no seam edge");
      }
      reachable.push_back(std::move(next));
    }
    // Back from the end, each step's vertex joined to the one after it.
    seam.vertices.assign(ids.size(), reachable.back()[0]);
    for (std::size_t k = ids.size() - 1; k-- > 0;) {
      for (std::uint32_t a : reachable[k]) {
        if (along_seam(graph.edge_between(a, seam.vertices[k + 1]))) {
          seam.vertices[k] = a;
          break;
        }
      }
    }
    if (path.contains("vertex")) {
      seam.vertex = candidates(path["vertex"])[0];
      seam.kappa = path.value("kappa", 0.0);
    }
    cut.seams.push_back(std::move(seam));
  }
  cut.seam_edge = std::move(seam_edge);
  return cut;
}

Marker marker_of(const nlohmann::json& marker) {
  Marker out;
  out.nested = marker.at("nested").get<bool>();
  out.why = marker.at("why").get<std::string>();
  out.width = marker.at("width").get<double>();
  out.length = marker.at("length").get<double>();
  out.utilisation = marker.at("utilisation").get<double>();
  for (const nlohmann::json& piece : marker.at("pieces")) {
    out.pieces.push_back({piece.at("rotation").get<double>(), piece.at("offset").get<std::array<double, 2>>()});
  }
  return out;
}

}  // namespace

PatternView StoredPattern::view(const JobSettings& settings, const std::string& job) const {
  return pattern_view(settings, graph, cut, opened, positions, uv, metrics, job);
}

StoredPattern stored_pattern(const PolygonSoup& soup, const JobSettings& settings, const nlohmann::json& result) {
  StoredPattern stored;
  const IntakeResult intake = build_mesh(soup, intake_options(settings.options.cut));
  stored.graph = build_mesh_graph(intake.mesh);
  const std::vector<std::uint32_t>& source = intake.mesh.source_vertex;
  try {
    const nlohmann::json& pattern = result.at("pattern");
    const auto faces = pattern.at("faces").get<std::vector<std::array<std::uint32_t, 3>>>();
    stored.cut = seams_of(result.at("seams"), stored.graph, source, seam_edges_of(faces, stored.graph));
    stored.opened = open_along_seams(stored.graph, stored.cut.seam_edge);
    const nlohmann::json& source_vertex = pattern.at("source_vertex");
    if (source_vertex.size() != stored.opened.source_vertex.size()) mismatch("the opened mesh has another vertex count");
    for (std::size_t v = 0; v < source_vertex.size(); ++v) {
      if (source_vertex[v].get<std::uint32_t>() != source[stored.opened.source_vertex[v]]) {
        mismatch("opened vertex " + std::to_string(v) + " copies another vertex");
      }
    }
    if (faces != stored.opened.faces) mismatch("the opened faces differ");
    stored.uv = pattern.at("vertices").get<std::vector<Vec2>>();
    if (stored.uv.size() != stored.opened.source_vertex.size()) mismatch("pattern.vertices has another vertex count");
    if (pattern.contains("marker")) stored.marker = marker_of(pattern["marker"]);
    stored.metrics.overlap_share = result.at("metrics").at("overlap_share").get<double>();
  } catch (const nlohmann::json::exception& error) {
    mismatch(error.what());
  }
  stored.positions.reserve(stored.opened.source_vertex.size());
  for (std::uint32_t v : stored.opened.source_vertex) stored.positions.push_back(stored.graph.positions[v]);
  const double overlap_share = stored.metrics.overlap_share;
  stored.metrics = measure_pattern(stored.graph, stored.cut, stored.opened, stored.positions, stored.uv, false);
  stored.metrics.overlap_share = overlap_share;
  return stored;
}

}  // namespace flatcut::document
