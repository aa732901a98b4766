// The service's own view of an HTTP exchange, so that handlers know nothing of the HTTP library: they
// take an HttpRequest and return an HttpResponse, and tests call them without a socket.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flatcut::http {

// Header names compare without case (RFC 9110); they are stored lower-cased.
using Headers = std::map<std::string, std::string>;

struct HttpRequest {
  std::string method;                         // "GET", "POST", ...
  std::string path;                           // decoded, without the query: "/v1/jobs/abc"
  std::map<std::string, std::string> query;   // decoded; a repeated name keeps its last value
  Headers headers;                            // lower-cased names
  std::string body;
  std::string peer;                           // the client's address, for the logs

  std::optional<std::string> header(const std::string& lower_case_name) const {
    const auto it = headers.find(lower_case_name);
    if (it == headers.end()) return std::nullopt;
    return it->second;
  }
};

struct HttpResponse {
  int status = 200;
  Headers headers;  // lower-cased names
  std::string body;
};

std::string lower_case(std::string text);

// Strict percent-decoding (RFC 3986): every '%' is followed by two hex digits, or nullopt. '+' stays '+'.
std::optional<std::string> percent_decode(std::string_view text);

// Splits an origin-form request target ("/v1/jobs?limit=5&state=queued") into `request`'s decoded path
// and query; a query item without '=' has an empty value. False if either is not valid percent-encoding.
bool read_target(std::string_view target, HttpRequest& request);

}  // namespace flatcut::http
