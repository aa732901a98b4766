#include "server/api/strict_json.h"

#include <set>
#include <string>
#include <vector>

#include "server/api/problem.h"

namespace flatcut::api {

namespace {

// nlohmann_json's message without its "[json.exception.parse_error.101] " tag, which names the
// library's exception class, not anything in the client's body.
std::string library_message(const nlohmann::json::exception& error) {
  std::string_view text = error.what();
  if (text.starts_with("[json.exception.")) {
    const auto end = text.find("] ");
    if (end != std::string_view::npos) text.remove_prefix(end + 2);
  }
  return std::string(text);
}

}  // namespace

nlohmann::json parse_strict_json(std::string_view text) {
  // One set of keys per open object; arrays push an empty set so that the stack follows the depth.
  std::vector<std::set<std::string>> keys;
  const auto check = [&keys](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using event_t = nlohmann::json::parse_event_t;
    if (depth > max_json_depth) {
      throw ApiError(ErrorCode::max_depth, "the JSON nests deeper than " + std::to_string(max_json_depth) + " levels");
    }
    if (event == event_t::object_start || event == event_t::array_start) keys.emplace_back();
    if (event == event_t::object_end || event == event_t::array_end) keys.pop_back();
    if (event == event_t::key && !keys.back().insert(parsed.get<std::string>()).second) {
      throw ApiError(ErrorCode::duplicate_key, "the JSON object has the key '" + parsed.get<std::string>() + "' twice",
                     {{"key", parsed.get<std::string>()}});
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), check);
  } catch (const nlohmann::json::parse_error& error) {
    throw ApiError(ErrorCode::malformed_json, "the body is not valid JSON: " + library_message(error),
                   {{"byte_offset", error.byte}});
  } catch (const nlohmann::json::out_of_range& error) {
    // A number past double's range, such as 1e400: valid JSON text, but no value flatcut can hold.
    throw ApiError(ErrorCode::malformed_json, "the body has a number out of range: " + library_message(error));
  }
}

}  // namespace flatcut::api
