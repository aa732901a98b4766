// A job request in any of its forms, parsed and checked: the JSON envelope {"mesh", "params"} (mesh as
// arrays or as an embedded file), a raw mesh file (parameters in the query), or a protobuf JobRequest.
#pragma once

#include <cstdint>
#include <string>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"
#include "document/job_parameters.h"
#include "server/jobs/job.h"

namespace flatcut::api {

struct ParsedJob {
  PolygonSoup soup;
  document::JobSettings settings;
};

// The media types accepted for a job, as listed in 415 answers.
extern const char* const accepted_media_types;

// Throws ApiError: 400 malformed envelope or parameter types, 413 over `limits`, 415 unknown media
// type, 422 unreadable mesh or parameter out of range (naming the parameter).
ParsedJob parse_job_request(const jobs::JobInput& input, const ReadLimits& limits);

}  // namespace flatcut::api
