#include "cli/cut_arguments.h"

#include <string>
#include <string_view>

#include "cli/option_values.h"

namespace flatcut::cli {

const char* const cut_options_help =
    "  --epsilon-ratio R   cut through vertices with kappa > R * kappa_max (default 0.8; 0 < R <= 1)\n"
    "  --epsilon E         cut through vertices with kappa > E instead (an absolute threshold, 1/length^2)\n"
    "  --map M             boundary distance map: adaptive (default, the paper's), basic, or exact (Dijkstra)\n";

bool parse_cut_option(std::span<char*> args, std::size_t& i, CutOptions& out) {
  const std::string_view arg = args[i];
  if (arg == "--epsilon-ratio") {
    out.epsilon_ratio = number_value(args, i);
    if (!(out.epsilon_ratio > 0.0 && out.epsilon_ratio <= 1.0)) throw UsageError("--epsilon-ratio must be in (0, 1]");
  } else if (arg == "--epsilon") {
    out.epsilon = number_value(args, i);
  } else if (arg == "--map") {
    const std::string_view name = option_value(args, i);
    const auto method = parse_distance_map_method(name);
    if (!method) throw UsageError("--map takes adaptive, basic or exact, not '" + std::string(name) + "'");
    out.map = *method;
  } else {
    return false;
  }
  return true;
}

}  // namespace flatcut::cli
