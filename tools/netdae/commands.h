// tools/netdae/commands.h: the netdae command line (CLI11): each subcommand's arguments, how it is
// registered, and how it runs. One file per subcommand.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

namespace netdae::cli {

/// Exit statuses: 0 success, 1 simulation or initialization failure, 2 bad input or bad usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitSimFailure = 1;
inline constexpr int kExitBadInput = 2;

struct CheckArgs {
  std::string model;
  bool blt = false;
  std::vector<std::string> sets;
};
CLI::App* AddCheck(CLI::App& app, CheckArgs& args);
int RunCheck(const CheckArgs& args);

struct RunArgs {
  std::string model;
  std::string output;
  double stop = -1.0;
  double rtol = -1.0, atol = -1.0;  // < 0: the experiment's
  std::vector<std::string> sets;
  bool stats = false;
  bool quiet = false;
  bool full_matrix = false;
  std::string step_log;  // CSV of every integrator step; empty: none
};
CLI::App* AddRun(CLI::App& app, RunArgs& args);
int RunRun(const RunArgs& args);

struct InitArgs {
  std::string model;
  bool trace = false;
  std::vector<std::string> sets;
};
CLI::App* AddInit(CLI::App& app, InitArgs& args);
int RunInit(const InitArgs& args);

struct ComponentsArgs {
  std::string type;
  bool json = false;
  bool markdown = false;
};
CLI::App* AddComponents(CLI::App& app, ComponentsArgs& args);
int RunComponents(const ComponentsArgs& args);

struct GraphArgs {
  std::string model;
  std::string output;
};
CLI::App* AddGraph(CLI::App& app, GraphArgs& args);
int RunGraph(const GraphArgs& args);

struct BatchArgs {
  std::vector<std::string> inputs;  // the study file, or with --merge the run directories
  std::string output;
  int jobs = 0;
  bool resume = false;
  std::string shard;  // "K/N"
  bool merge = false;
  bool strict = false;
  bool rebuild_each = false;
  bool quiet = false;
};
CLI::App* AddBatch(CLI::App& app, BatchArgs& args);
int RunBatch(const BatchArgs& args);

/// Splits "--set" arguments into (path, value) pairs; throws netdae::Error on a malformed one.
std::vector<std::pair<std::string, std::string>> ParseSets(const std::vector<std::string>& sets);

/// Parses the command line and runs the chosen subcommand; returns the exit status.
int Main(int argc, char** argv);

}  // namespace netdae::cli
