// libFuzzer entry point for the service's request parsing: the JSON envelope (strict JSON, the one-pass
// array reader, base64 or text embedded files), the protobuf JobRequest, raw mesh bodies with their
// query parameters, and format detection. Any input must end in a parsed job or an ApiError, the
// service's 4xx: another exception would be a 500.
//
// Input layout: byte 0 picks the content type; the bytes up to the first newline are the query
// ("name=value&..."); the rest is the body.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "server/api/job_request.h"
#include "server/api/problem.h"
#include "tests/fuzz/fuzz_limits.h"

namespace {

constexpr const char* content_types[] = {"application/json", "application/x-protobuf", "model/obj", "model/off", "model/ply",
                                         "model/stl", "application/octet-stream", "text/plain"};

std::map<std::string, std::string> parse_query(std::string_view text) {
  std::map<std::string, std::string> query;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('&'), text.size());
    const std::string_view pair = text.substr(0, end);
    const std::size_t equals = std::min(pair.find('='), pair.size());
    query[std::string(pair.substr(0, equals))] = equals < pair.size() ? std::string(pair.substr(equals + 1)) : std::string();
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return query;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::size_t query_end = std::min(bytes.find('\n'), bytes.size());
  flatcut::jobs::JobInput input;
  input.content_type = content_types[data[0] % std::size(content_types)];
  input.query = parse_query(bytes.substr(0, query_end));
  input.body = std::string(bytes.substr(std::min(query_end + 1, bytes.size())));
  const flatcut::ReadLimits limits = flatcut::fuzzing::fuzz_limits();
  try {
    flatcut::api::parse_job_request(input, limits);
  } catch (const flatcut::api::ApiError&) {
    // A 4xx with a problem document is the expected answer to bad input.
  }
  return 0;
}
