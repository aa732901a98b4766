// Errors as the service answers them: application/problem+json (RFC 9457) with the catalog's stable
// `code`, status and title, a `detail` for people that names what is wrong and where, and extra members
// (line, face, parameter, limit, defects) where they help.
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "server/http/http_message.h"

namespace flatcut::api {

// An error the API answers; its status and title are the catalog's (core/errors.h).
class ApiError : public std::runtime_error {
 public:
  ApiError(ErrorCode code, const std::string& detail, nlohmann::json extra = nlohmann::json::object())
      : std::runtime_error(detail), code_(code), extra_(std::move(extra)) {}
  ErrorCode code() const { return code_; }
  int status() const { return kind_of(code_).http_status; }
  const nlohmann::json& extra() const { return extra_; }

 private:
  ErrorCode code_;
  nlohmann::json extra_;
};

http::HttpResponse problem_response(ErrorCode code, const std::string& detail,
                                    const nlohmann::json& extra = nlohmann::json::object());
http::HttpResponse problem_response(const ApiError& error);

// A core or document error as the API reports it, the location, defects and parameter carried over.
ApiError api_error(const Error& error);

}  // namespace flatcut::api
