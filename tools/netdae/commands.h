// tools/netdae/commands.h: the netdae command line (CLI11): subcommand registration and dispatch.
#pragma once

namespace netdae::cli {

/// Exit statuses: 0 success, 1 simulation or initialization failure, 2 bad input or bad usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitSimFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Parses the command line and runs the chosen subcommand; returns the exit status.
int Main(int argc, char** argv);

}  // namespace netdae::cli
