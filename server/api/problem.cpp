#include "server/api/problem.h"

#include "server/codec/report_json.h"

namespace flatcut::api {

namespace {

const char* reason_phrase(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 406: return "Not Acceptable";
    case 409: return "Conflict";
    case 410: return "Gone";
    case 411: return "Length Required";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return "Error";
  }
}

}  // namespace

http::HttpResponse problem_response(int status, const std::string& code, const std::string& detail, const nlohmann::json& extra) {
  nlohmann::json body = extra.is_object() ? extra : nlohmann::json::object();
  body["type"] = "https://flatcut.dev/problems/" + code;
  body["title"] = reason_phrase(status);
  body["status"] = status;
  body["code"] = code;
  body["detail"] = detail;
  http::HttpResponse response;
  response.status = status;
  response.headers["content-type"] = "application/problem+json";
  // Invalid UTF-8 from a hostile file name or token is replaced, never thrown on.
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return response;
}

http::HttpResponse problem_response(const ApiError& error) {
  return problem_response(error.status(), error.code(), error.what(), error.extra());
}

ApiError api_error(const Error& error) {
  nlohmann::json extra = error_json(error);
  extra.erase("code");
  extra.erase("detail");
  const int status = dynamic_cast<const LimitError*>(&error) != nullptr ? 413 : 422;
  return ApiError(status, error.code(), error.what(), extra);
}

}  // namespace flatcut::api
