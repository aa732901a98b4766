// The result document "flatcut.result/1" of a cut job, shared by the command-line tool, the service and
// the clients. Every vertex and face number in it is the user's own (as in the uploaded file).
#pragma once

#include <nlohmann/json.hpp>

#include "core/pipeline/cut_pipeline.h"
#include "core/export/marker_nesting.h"
#include "core/pipeline/flatten_pipeline.h"
#include "document/job_parameters.h"

namespace flatcut {

// `params` holds every job parameter the job reads (document/job_parameters.h) as it ran.
nlohmann::json cut_result_json(const CutJobResult& result, const document::JobSettings& settings);

// The cut document plus pattern.vertices ([u, v] per opened vertex, in settings.units), metrics and
// the flattening's own report.
nlohmann::json flatten_result_json(const FlattenJobResult& result, const document::JobSettings& settings);
// With a marker (nest_width set): the flatten document with pattern.marker.
nlohmann::json flatten_result_json(const FlattenJobResult& result, const document::JobSettings& settings, const Marker& marker);

}  // namespace flatcut
