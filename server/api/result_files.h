// Every output of a finished job, made once when it finishes: the result document (JSON and
// protobuf) and the pattern files (SVG with strain shading, OBJ, DXF, AAMA DXF).
#pragma once

#include <string>

#include "core/pipeline/flatten_pipeline.h"
#include "document/job_parameters.h"
#include "server/jobs/job_store.h"

namespace flatcut::api {

// job: the name the pieces' labels carry (the job's id).
jobs::ResultFiles render_result_files(const FlattenJobResult& result, const document::JobSettings& settings,
                                      const std::string& job);

// Media type of each kind ("json" -> "application/json", ...), and the kind a media type or a
// ?format= name asks for.
const char* media_type_of_kind(const std::string& kind);
std::optional<std::string> kind_of_name(const std::string& name);
std::string result_format_names();  // "json, protobuf, svg, obj, dxf or dxf-aama"
std::optional<std::string> kind_of_media_type(const std::string& type);

}  // namespace flatcut::api
