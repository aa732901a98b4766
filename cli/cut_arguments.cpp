#include "cli/cut_arguments.h"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "cli/mesh_arguments.h"

namespace flatcut::cli {

const char* const cut_options_help =
    "  --epsilon-ratio R   cut through vertices with kappa > R * kappa_max (default 0.8; 0 < R <= 1)\n"
    "  --epsilon E         cut through vertices with kappa > E instead (an absolute threshold, 1/length^2)\n"
    "  --map M             boundary distance map: adaptive (default, the paper's), basic, or exact (Dijkstra)\n";

namespace {

double number_of(std::span<char*> args, std::size_t& i) {
  const std::string option = args[i];
  if (i + 1 >= args.size()) throw UsageError(option + " needs a value");
  const std::string_view text = args[++i];
  double value = 0.0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw UsageError(option + " needs a number, not '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace

bool parse_cut_option(std::span<char*> args, std::size_t& i, CutOptions& out) {
  const std::string_view arg = args[i];
  if (arg == "--epsilon-ratio") {
    out.epsilon_ratio = number_of(args, i);
    if (!(out.epsilon_ratio > 0.0 && out.epsilon_ratio <= 1.0)) throw UsageError("--epsilon-ratio must be in (0, 1]");
  } else if (arg == "--epsilon") {
    out.epsilon = number_of(args, i);
  } else if (arg == "--map") {
    if (i + 1 >= args.size()) throw UsageError("--map needs a value");
    const std::string_view name = args[++i];
    const auto method = parse_distance_map_method(name);
    if (!method) throw UsageError("--map takes adaptive, basic or exact, not '" + std::string(name) + "'");
    out.map = *method;
  } else {
    return false;
  }
  return true;
}

}  // namespace flatcut::cli
