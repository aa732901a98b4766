// The job parameters as command-line flags: every parameter of document/job_parameters.h that a
// subcommand's job reads is its flag ("max_flip_cuts" is --max-flip-cuts N; a boolean is --strict to set
// it and --no-strict to clear it), checked and described by the table.
#pragma once

#include <span>
#include <string>

#include "document/job_parameters.h"

namespace flatcut::cli {

// Consumes argument i (and its value) if it is the flag of a parameter within `scope` (intake < cut <
// flatten), storing it in `settings`; returns whether it did. Throws UsageError for a bad value.
bool parse_parameter_flag(std::span<char*> args, std::size_t& i, document::ParameterScope scope,
                          document::JobSettings& settings);

// --help lines for the flags of `scope`, with each default and range from the table.
std::string parameter_flags_help(document::ParameterScope scope);

}  // namespace flatcut::cli
