#include "document/result_json.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/cut/seam_smoothness.h"
#include "core/pattern/darts.h"
#include "core/pattern/seam_notches.h"
#include "document/job_parameters.h"
#include "document/report_json.h"

namespace flatcut {

namespace {

// Every parameter of the table that the job reads, as the job ran with it, then the fixed settings
// that no parameter sets.
nlohmann::json params_json(const document::JobSettings& settings, bool flatten) {
  nlohmann::json params = nlohmann::json::object();
  for (const document::Parameter& parameter : document::job_parameters()) {
    if (parameter.scope != document::ParameterScope::flatten || flatten) params[parameter.name] = parameter.read(settings);
  }
  const CutJobOptions& cut = settings.options.cut;
  params["mode"] = cut.intake.mode == IntakeMode::strict ? "strict" : "repair";
  params["zero_area_tolerance"] = cut.intake.zero_area_tolerance;
  params["flat_deficit_tolerance"] = cut.curvature.flat_deficit_tolerance;
  params["max_bytes"] = cut.intake.limits.max_bytes;
  params["max_vertices"] = cut.intake.limits.max_vertices;
  params["max_faces"] = cut.intake.limits.max_faces;
  params["max_face_vertices"] = cut.intake.limits.max_face_vertices;
  if (flatten) {
    params["hinge_springs"] = settings.options.flattening.hinge_springs;
    params["relative_tolerance"] = settings.options.flattening.relative_tolerance;
  }
  return params;
}

nlohmann::json cut_document(const CutJobResult& result, const document::JobSettings& settings, bool flatten) {
  const std::vector<std::uint32_t>& source = result.intake.mesh.source_vertex;
  const MeshGraph& graph = result.graph;

  nlohmann::json input = input_summary_json(result.intake);
  nlohmann::json params = params_json(settings, flatten);

  nlohmann::json candidates = nlohmann::json::array();
  for (std::uint32_t v : result.cut.candidates) candidates.push_back(source[v]);
  nlohmann::json curvature = {
      {"kappa_max", result.cut.kappa_max}, {"epsilon", result.cut.epsilon}, {"candidates", candidates},
      {"spread", result.cut.curvature_spread}};

  std::set<std::array<std::uint32_t, 2>> edges;
  double length = 0.0;
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (!result.cut.seam_edge[e]) continue;
    length += graph.edge_length[e];
    const std::uint32_t a = source[graph.edges[e][0]], b = source[graph.edges[e][1]];
    edges.insert({std::min(a, b), std::max(a, b)});
  }
  nlohmann::json paths = nlohmann::json::array();
  std::size_t given = 0;  // the user's seams come first, in their order
  const std::vector<double> smoothness = seam_smoothness(graph, result.cut);
  for (std::size_t k = 0; k < result.cut.seams.size(); ++k) {
    const Seam& seam = result.cut.seams[k];
    nlohmann::json vertices = nlohmann::json::array();
    for (std::uint32_t v : seam.vertices) vertices.push_back(source[v]);
    nlohmann::json path = {{"vertices", vertices}, {"reason", to_string(seam.reason)}, {"smoothness", smoothness[k]}};
    if (seam.reason == SeamReason::curvature || seam.reason == SeamReason::closed_seed) {
      path["vertex"] = source[seam.vertex];
      path["kappa"] = seam.kappa;
    }
    if ((seam.reason == SeamReason::user || seam.reason == SeamReason::file) && given < result.given.size()) {
      const PlacedSeam& placed = result.given[given++];
      if (!placed.from_file) path["joined_gaps"] = placed.joined_gaps;
    }
    paths.push_back(path);
  }
  nlohmann::json seams = {{"edges", edges},
                          {"paths", paths},
                          {"length", length},
                          {"smoothness", mean_smoothness(graph, result.cut, smoothness)},
                          {"descent_fallbacks", result.cut.descent_fallbacks},
                          {"forbidden_vertices", std::count(result.cut.forbidden.begin(), result.cut.forbidden.end(), true)},
                          {"forbidden_crossings", result.cut.forbidden_crossings},
                          {"mirror_images", result.cut.mirror_images}};

  nlohmann::json source_vertex = nlohmann::json::array();
  for (std::uint32_t v : result.opened.source_vertex) source_vertex.push_back(source[v]);
  nlohmann::json pieces = nlohmann::json::array();
  for (const ComponentInfo& piece : result.opened.pieces) pieces.push_back(to_json(piece));
  nlohmann::json pattern = {{"faces", result.opened.faces},
                            {"source_face", result.intake.mesh.source_face},
                            {"source_vertex", source_vertex},
                            {"piece", result.opened.piece},
                            {"pieces", pieces}};

  const StageTimings& t = result.timings;
  nlohmann::json timings = {{"load", t.load}, {"curvature", t.curvature}, {"map", t.map}, {"cut", t.cut}, {"total", t.total}};

  return {{"format", "flatcut.result/1"}, {"input", input},     {"params", params},   {"curvature", curvature},
          {"seams", seams},               {"pattern", pattern}, {"timings_ms", timings}};
}

}  // namespace

nlohmann::json cut_result_json(const CutJobResult& result, const document::JobSettings& settings) {
  return cut_document(result, settings, false);
}

nlohmann::json flatten_result_json(const FlattenJobResult& result, const document::JobSettings& settings) {
  nlohmann::json out = cut_document(result.cut, settings, true);
  out["pattern"]["vertices"] = result.flattening.uv;
  out["pattern"]["units"] = settings.units;
  const std::map<std::size_t, double> own_allowances = document::seam_allowance_overrides(settings);
  for (std::size_t k = 0; k < out["seams"]["paths"].size(); ++k) {
    const auto own = own_allowances.find(k);
    out["seams"]["paths"][k]["allowance"] = own != own_allowances.end() ? own->second : document::seam_allowance(settings);
  }
  nlohmann::json notches = nlohmann::json::array();
  for (const SeamNotches& seam : seam_notches(result.cut.graph, result.cut.cut, result.cut.opened, result.flattening.uv,
                                              document::notch_spacing(settings))) {
    auto side = [](const SideNotches& s) { return nlohmann::json{{"arc_lengths", s.arc_lengths}, {"points", s.points}}; };
    notches.push_back({{"left", side(seam.left)}, {"right", side(seam.right)}});
  }
  out["pattern"]["notches"] = std::move(notches);
  nlohmann::json darts = nlohmann::json::array();
  const auto& source = result.cut.intake.mesh.source_vertex;
  for (const Dart& dart : find_darts(result.cut.graph, result.cut.cut, result.cut.opened, result.flattening.uv)) {
    darts.push_back({{"seam", dart.seam}, {"apex", source[dart.apex]}, {"mouth", source[dart.mouth]}, {"left", dart.left},
                     {"right", dart.right}, {"opening_degrees", dart.opening_degrees}, {"depth", dart.depth}});
  }
  out["pattern"]["darts"] = std::move(darts);
  const PatternMetrics& m = result.metrics;
  nlohmann::json seam_sides = nlohmann::json::array();
  for (const SeamSides& sides : m.seam_sides) {
    seam_sides.push_back({{"left", sides.left}, {"right", sides.right}, {"difference", sides.difference},
                          {"largest_edge_difference", sides.largest_edge_difference}});
    if (!sides.why.empty()) seam_sides.back()["why"] = sides.why;
  }
  out["metrics"] = {{"area_distortion", m.area_distortion},
                         {"edge_length_distortion", m.edge_length_distortion},
                         {"max_edge_strain", m.max_edge_strain},
                         {"flipped_triangles", m.flipped_triangles},
                         {"stretch_l2", m.stretch_l2},
                         {"stretch_linf", std::isfinite(m.stretch_linf) ? nlohmann::json(m.stretch_linf) : nlohmann::json(nullptr)},
                         {"outline_crossings", m.outline_crossings},
                         {"overlap_share", m.overlap_share},
                         {"face_area_ratio", m.face_area_ratio},
                         {"face_max_strain", m.face_max_strain},
                         {"seam_sides", seam_sides}};
  nlohmann::json pieces = nlohmann::json::array();
  for (std::size_t p = 0; p < result.flattening.pieces.size(); ++p) {
    const PieceFlattening& piece = result.flattening.pieces[p];
    const PieceReport& report = result.piece_reports[p];
    nlohmann::json grain = {{"from", report.grain.given ? "given" : "principal-axis"}};
    if (report.grain.given) {
      const Vec3& d = report.grain.direction;
      grain["direction"] = {d[0], d[1], d[2]};
      if (report.grain.face) grain["face"] = *report.grain.face;
      grain["spread_degrees"] = report.grain.spread_degrees;
    }
    if (report.grain.normal_to_piece) grain["why"] = "the grain direction is normal to the piece: laid by its principal axis";
    const auto fibre = [](const PieceStrain& strain) {
      return nlohmann::json{{"at_quantile", strain.at_quantile}, {"largest", strain.largest}, {"share_over_bound", strain.share_over_bound}};
    };
    pieces.push_back({{"initial_energy", piece.initial_energy}, {"final_energy", piece.final_energy},
                      {"iterations", piece.iterations}, {"converged", piece.converged},
                      {"status", to_string(piece.status)}, {"solver_failures", piece.solver_failures},
                      {"area", report.strain.area},
                      {"strain", {{"at_quantile", report.strain.at_quantile},
                                  {"largest", report.strain.largest},
                                  {"share_over_bound", report.strain.share_over_bound},
                                  {"status", to_string(report.status)},
                                  {"why", report.why},
                                  {"rounds", report.rounds}}},
                      {"grain", grain}});
    if (report.fabric) pieces.back()["fabric"] = {{"warp", fibre(report.fabric->first)}, {"weft", fibre(report.fabric->second)}};
    if (report.mirror) pieces.back()["mirror"] = {{"piece", *report.mirror}, {"deviation", report.mirror_deviation}};
  }
  out["flattening"] = {{"pieces", pieces},
                            {"flip_cuts", result.flip_cuts},
                            {"injective_pass", result.injective_pass},
                            {"overlap_cuts", result.overlap_cuts},
                            {"strain_cuts", result.strain_cuts},
                            {"strain_rounds", result.strain_rounds}};
  out["verdict"] = {{"good", result.verdict.good}, {"problems", result.verdict.problems}};
  out["timings_ms"]["flatten"] = result.flatten_ms;
  const FlattenTimings& parts = result.flatten_timings;
  out["timings_ms"]["flatten_rounds"] = parts.rounds;
  out["timings_ms"]["final_pass"] = parts.final_pass;
  out["timings_ms"]["overlap_splits"] = parts.overlap_splits;
  out["timings_ms"]["seam_sides"] = parts.seam_sides;
  out["timings_ms"]["layout"] = parts.layout;
  out["timings_ms"]["total"] = result.cut.timings.total;
  return out;
}

nlohmann::json flatten_result_json(const FlattenJobResult& result, const document::JobSettings& settings, const Marker& marker) {
  nlohmann::json out = flatten_result_json(result, settings);
  nlohmann::json pieces = nlohmann::json::array();
  for (const NestedPiece& piece : marker.pieces) pieces.push_back({{"rotation", piece.rotation}, {"offset", piece.offset}});
  out["pattern"]["marker"] = {{"nested", marker.nested}, {"why", marker.why},
                              {"width", marker.width},   {"length", marker.length},
                              {"utilisation", marker.utilisation}, {"pieces", pieces}};
  return out;
}

}  // namespace flatcut
