#include "document/report_json.h"

namespace flatcut {
namespace {

void add_elements(nlohmann::json& out, const Elements& elements) {
  if (!elements.faces.empty()) out["faces"] = elements.faces;
  if (!elements.vertices.empty()) out["vertices"] = elements.vertices;
  if (!elements.edges.empty()) out["edges"] = elements.edges;
}

}  // namespace

nlohmann::json to_json(const Defect& defect) {
  nlohmann::json out = {{"code", to_string(defect.kind)},
                        {"count", defect.count},
                        {"repairable", is_repairable(defect.kind)},
                        {"detail", defect.detail}};
  add_elements(out, defect.elements);
  return out;
}

nlohmann::json to_json(const Repair& repair) {
  nlohmann::json out = {{"kind", to_string(repair.kind)}, {"count", repair.count}, {"detail", repair.detail}};
  add_elements(out, repair.elements);
  return out;
}

nlohmann::json to_json(const ComponentInfo& component) {
  return {{"vertices", component.vertices},
          {"edges", component.edges},
          {"faces", component.faces},
          {"boundary_loops", component.boundary_loops},
          {"euler_characteristic", component.euler_characteristic},
          {"genus", component.genus}};
}

nlohmann::json input_summary_json(const IntakeResult& intake) {
  const SurfaceMesh& mesh = intake.mesh;
  std::uint64_t loops = 0;
  nlohmann::json components = nlohmann::json::array();
  for (const ComponentInfo& c : mesh.components) {
    loops += c.boundary_loops;
    components.push_back(to_json(c));
  }
  nlohmann::json defects = nlohmann::json::array();
  for (const Defect& d : intake.report.defects) defects.push_back(to_json(d));
  nlohmann::json repairs = nlohmann::json::array();
  for (const Repair& r : intake.report.repairs) repairs.push_back(to_json(r));
  nlohmann::json skipped = nlohmann::json::array();
  for (const SkippedStatement& s : intake.report.skipped_statements) {
    skipped.push_back({{"keyword", s.keyword}, {"count", s.count}, {"first_line", s.first_line}});
  }
  return {{"file_vertices", intake.report.input_vertices},
          {"file_faces", intake.report.input_faces},
          {"vertices", mesh.topology.n_vertices()},
          {"edges", mesh.topology.n_edges()},
          {"faces", mesh.topology.n_faces()},
          {"components", mesh.components.size()},
          {"boundary_loops", loops},
          {"pieces", components},
          {"defects", defects},
          {"repairs", repairs},
          {"skipped_statements", skipped},
          {"coincident_vertices_kept", intake.report.coincident_vertices_kept}};
}

nlohmann::json error_json(const Error& error) {
  nlohmann::json out = {{"code", to_string(error.code())}, {"detail", error.what()}};
  const Location& where = error.where();
  if (where.line) out["line"] = *where.line;
  if (where.byte_offset) out["byte_offset"] = *where.byte_offset;
  if (where.face) out["face"] = *where.face;
  if (where.vertex) out["vertex"] = *where.vertex;
  if (!where.parameter.empty()) out["parameter"] = where.parameter;
  if (const auto* invalid = dynamic_cast<const InvalidMeshError*>(&error)) {
    nlohmann::json defects = nlohmann::json::array();
    for (const Defect& d : invalid->defects()) defects.push_back(to_json(d));
    out["defects"] = defects;
  }
  return out;
}

}  // namespace flatcut
