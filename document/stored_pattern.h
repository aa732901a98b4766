// A finished job's pattern made again from what the service keeps of it, its input and its result
// document, so that its pattern files can be rendered when first asked for rather than after every
// job. The mesh is read and cleaned as the job did it and opened along the document's seams, which
// gives the opened mesh the job laid out, numbered alike (checked against the document's
// source_vertex); the layout, and the marker, are the document's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/export/marker_nesting.h"
#include "core/export/pattern_drawing.h"
#include "core/pipeline/cut_pipeline.h"
#include "document/job_parameters.h"

namespace flatcut::document {

struct StoredPattern {
  MeshGraph graph;               // of the mesh as the intake cleaned it
  CutGraph cut;                  // the document's seam paths, in its order
  OpenedMesh opened;
  std::vector<Vec3> positions;   // 3D per opened vertex
  std::vector<Vec2> uv;          // the document's pattern.vertices
  PatternMetrics metrics;        // measured again; overlap_share the document's
  std::optional<Marker> marker;  // the document's pattern.marker, with nest_width

  // The pattern as the writers take it, with the job's units, allowance and notch spacing.
  PatternView view(const JobSettings& settings, const std::string& job) const;
};

// soup and settings: the job's input as parse_job_request reads it; result: its flatten document.
// Throws std::runtime_error when the document is not the flatten result of that input.
StoredPattern stored_pattern(const PolygonSoup& soup, const JobSettings& settings, const nlohmann::json& result);

}  // namespace flatcut::document
