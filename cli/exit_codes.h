// The command-line tool's exit codes, the same for every subcommand.
#pragma once

namespace flatcut::cli {

constexpr int exit_ok = 0;
constexpr int exit_usage = 2;      // unknown command or option, missing argument
constexpr int exit_bad_input = 3;  // unreadable, malformed, over a limit or refused mesh

}  // namespace flatcut::cli
