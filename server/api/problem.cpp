#include "server/api/problem.h"

#include "document/job_parameters.h"
#include "document/report_json.h"

namespace flatcut::api {

http::HttpResponse problem_response(ErrorCode code, const std::string& detail, const nlohmann::json& extra) {
  const ErrorKind& kind = kind_of(code);
  nlohmann::json body = extra.is_object() ? extra : nlohmann::json::object();
  body["type"] = "https://flatcut.dev/problems/" + std::string(kind.name);
  body["title"] = kind.title;
  body["status"] = kind.http_status;
  body["code"] = kind.name;
  body["detail"] = detail;
  http::HttpResponse response;
  response.status = kind.http_status;
  response.headers["content-type"] = "application/problem+json";
  // A draining service is restarting or handing over: clients (ours among them) retry after this.
  if (code == ErrorCode::shutting_down) response.headers["retry-after"] = "5";
  // A full disk takes an operator: clients come back in half a minute.
  if (code == ErrorCode::store_unwritable) response.headers["retry-after"] = "30";
  // Invalid UTF-8 from a hostile file name or token is replaced, never thrown on.
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return response;
}

http::HttpResponse problem_response(const ApiError& error) {
  http::HttpResponse response = problem_response(error.code(), error.what(), error.extra());
  // RFC 9110: a 401 names the scheme it wants (15.5.2), a 405 the methods it allows (15.5.6).
  if (error.code() == ErrorCode::unauthorized) response.headers["www-authenticate"] = "Bearer realm=\"flatcut\"";
  if (error.code() == ErrorCode::method_not_allowed && error.extra().contains("allow")) {
    response.headers["allow"] = error.extra()["allow"].get<std::string>();
  }
  return response;
}

ApiError api_error(const Error& error) {
  nlohmann::json extra = error_json(error);
  extra.erase("code");
  extra.erase("detail");
  if (const auto* parameter = dynamic_cast<const document::ParameterError*>(&error)) extra["parameter"] = parameter->parameter();
  return ApiError(error.code(), error.what(), extra);
}

}  // namespace flatcut::api
