// The cutting options `flatcut cut` (and later `flatcut flatten`) accept.
#pragma once

#include <span>

#include "core/algorithms/cut_graph.h"

namespace flatcut::cli {

extern const char* const cut_options_help;

// Consumes argument i (and its value) if it is a cutting option; returns whether it did. Throws
// UsageError for a bad value.
bool parse_cut_option(std::span<char*> args, std::size_t& i, CutOptions& out);

}  // namespace flatcut::cli
