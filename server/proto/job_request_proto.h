// The protobuf form of a job request (proto/flatcut.proto, JobRequest), read with a byte limit and
// checked for what protobuf leaves to us: array lengths, index ranges, finiteness.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut::proto {

struct DecodedJobRequest {
  PolygonSoup soup;                        // when the request carries arrays
  std::optional<std::string> file_format;  // when it carries a file: its format name and bytes
  std::string file_data;
  nlohmann::json params = nlohmann::json::object();  // the set parameters, named as in the JSON form
};

// Throws flatcut::Error: malformed_protobuf, LimitError over the limits (as read_limits.h words
// them), invalid_mesh or non_finite_coordinate for inconsistent arrays.
DecodedJobRequest decode_job_request(std::string_view bytes, const ReadLimits& limits);

}  // namespace flatcut::proto
