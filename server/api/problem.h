// Errors as the service answers them: application/problem+json (RFC 9457) with a stable `code`, a
// `detail` for people that names what is wrong and where, and extra members (line, face, parameter,
// limit, defects) where they help.
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "server/http/http_message.h"

namespace flatcut::api {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& detail, nlohmann::json extra = nlohmann::json::object())
      : std::runtime_error(detail), status_(status), code_(std::move(code)), extra_(std::move(extra)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const nlohmann::json& extra() const { return extra_; }

 private:
  int status_;
  std::string code_;
  nlohmann::json extra_;
};

http::HttpResponse problem_response(int status, const std::string& code, const std::string& detail,
                                    const nlohmann::json& extra = nlohmann::json::object());
http::HttpResponse problem_response(const ApiError& error);

// A core error as the API reports it: limits 413, unreadable or invalid meshes 422, the location and
// defects carried over.
ApiError api_error(const Error& error);

}  // namespace flatcut::api
