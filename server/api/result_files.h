// The outputs of a finished job: the result document (JSON and protobuf), made when it finishes, and
// the pattern files (SVG with strain shading, OBJ, DXF, AAMA DXF, PDF, the marker's SVG and DXF),
// made from its stored input and document when first asked for: most jobs' callers fetch one or two
// formats, and the files together cost more than a small job (docs/benchmarks.md, "Service").
#pragma once

#include <optional>
#include <string>

#include "core/io/read_limits.h"
#include "core/pipeline/flatten_pipeline.h"
#include "document/job_parameters.h"
#include "server/jobs/job_store.h"

namespace flatcut::api {

// "json" and "pb", with the pieces nested on the fabric when the job has nest_width. job: the name the
// pieces' labels carry (the job's id).
jobs::ResultFiles render_result_document(const FlattenJobResult& result, const document::JobSettings& settings,
                                         const std::string& job);
bool is_document_kind(const std::string& kind);  // "json" or "pb"

// The pattern file `kind` of the job whose input and JSON document these are (document::StoredPattern);
// nullopt for a kind the job has none of (a marker without nest_width). Throws std::runtime_error
// when the document does not fit the input.
std::optional<std::string> render_pattern_file(const std::string& kind, const jobs::JobInput& input, const std::string& document,
                                               const ReadLimits& limits, const std::string& job);

// Media type of each kind ("json" -> "application/json", ...), and the kind a media type or a
// ?format= name asks for.
const char* media_type_of_kind(const std::string& kind);
std::optional<std::string> kind_of_name(const std::string& name);
std::string result_format_names();  // "json, protobuf, svg, obj, dxf or dxf-aama"
std::optional<std::string> kind_of_media_type(const std::string& type);

}  // namespace flatcut::api
