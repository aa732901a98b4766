#include "cli/job_arguments.h"

#include <cctype>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cli/option_values.h"

namespace flatcut::cli {
namespace {

using document::Parameter;
using document::ParameterType;

bool in_scope(const Parameter& parameter, document::ParameterScope scope) { return parameter.scope <= scope; }

const char* placeholder(const Parameter& parameter) {
  switch (parameter.type) {
    case ParameterType::integer:
      return " N";
    case ParameterType::number:
      return " X";
    case ParameterType::string:
      return parameter.choices.empty() ? " TEXT" : " NAME";
    case ParameterType::boolean:
      return "";
  }
  return "";
}

// Appends `text` to a line already `column` characters long, wrapped at 100 columns under itself.
void append_wrapped(std::string& out, std::string_view text, std::size_t column) {
  constexpr std::size_t width = 100;
  std::size_t line = column;
  while (!text.empty()) {
    const std::size_t end = text.find(' ');
    const std::string_view word = text.substr(0, end);
    if (line + word.size() + 1 > width && line > column) {
      out += '\n' + std::string(column, ' ');
      line = column;
    }
    if (line > column) {
      out += ' ';
      ++line;
    }
    out += word;
    line += word.size();
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
  }
  out += '\n';
}

}  // namespace

namespace {

// A value of a parameter with a form of its own (seams, forbidden, grain, seam_allowances) given as
// @FILE, or as a FILE.json, is that file's text; a JSON array of paths in it is the seams' array form
// (document::given_seams_text()). Anything else is the value itself.
std::string value_from_file(const std::string& flag, const std::string& value) {
  const bool at = value.rfind('@', 0) == 0;
  const bool json_file = value.size() > 5 && value.compare(value.size() - 5, 5, ".json") == 0;
  if (!at && !json_file) return value;
  const std::string path = at ? value.substr(1) : value;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(flag + ": cannot read " + path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  if (text.empty() || text.front() != '[') return text;
  const nlohmann::json paths = nlohmann::json::parse(text, nullptr, false);
  const std::optional<std::string> seams = paths.is_discarded() ? std::nullopt : document::given_seams_text(paths);
  if (!seams) throw UsageError(flag + ": " + path + " is not a JSON array of paths, each of vertex ids or [x, y, z] points");
  return *seams;
}

}  // namespace

bool parse_parameter_flag(std::span<char*> args, std::size_t& i, document::ParameterScope scope,
                          document::JobSettings& settings) {
  const std::string_view arg = args[i];
  for (const Parameter& parameter : document::job_parameters()) {
    if (!in_scope(parameter, scope)) continue;
    const std::string flag = document::flag_of(parameter);
    if (parameter.type == ParameterType::boolean) {
      if (arg != flag && arg != "--no-" + flag.substr(2)) continue;
      document::apply_parameter(settings, parameter, arg == flag);
      return true;
    }
    if (arg != flag) continue;
    const std::string allowed = document::allowed_values(parameter);
    std::string text(option_value(args, i, allowed.c_str()));
    if (parameter.has_form) text = value_from_file(flag, text);  // seams, forbidden, grain, seam_allowances
    try {
      document::apply_parameter(settings, parameter, document::parse_parameter_text(parameter, text));
    } catch (const document::ParameterError&) {
      throw UsageError(flag + " needs " + allowed + ", not '" + std::string(text) + "'");
    }
    return true;
  }
  return false;
}

std::string parameter_flags_help(document::ParameterScope scope) {
  constexpr std::size_t column = 24;
  std::string out;
  for (const Parameter& parameter : document::job_parameters()) {
    if (!in_scope(parameter, scope)) continue;
    std::string flag = document::flag_of(parameter);
    if (parameter.type == ParameterType::boolean) flag = "--[no-]" + flag.substr(2);
    std::string entry = "  " + flag + placeholder(parameter);
    // A flag too long for the column has its text on the next line.
    entry += entry.size() + 2 > column ? "\n" + std::string(column, ' ') : std::string(column - entry.size(), ' ');
    const nlohmann::json fallback = document::default_value(parameter);
    std::string text(parameter.help);
    text += fallback.is_null() ? " Unset by default"
                               : " Default " + (fallback.is_string() ? fallback.get<std::string>() : fallback.dump());
    if (parameter.type != ParameterType::boolean) text += "; " + document::allowed_values(parameter);
    out += entry;
    append_wrapped(out, text + ".", column);
  }
  return out;
}

}  // namespace flatcut::cli
