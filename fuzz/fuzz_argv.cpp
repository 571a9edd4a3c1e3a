// libFuzzer target: a command line through to the resolved config, by the CLI's own definitions
// (apps/saferl/commands.cpp: CLI11's parsing, the decimal check, empty values refused) and the
// config's resolution of the train flags and --set. The input is the arguments after `saferl`,
// one per line. A command line that names a file (--config, --resume) or is not `train` stops at
// the parse. Accepted means round-trips: the config written back resolves to itself. Anything but
// CLI11's ParseError or a clear std::invalid_argument is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <saferl/config/config.hpp>

#include "commands.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  std::vector<std::string> args;
  std::string arg;
  for (std::size_t i = 0; i < size; ++i) {
    const char ch = static_cast<char>(data[i]);
    if (ch == '\n') {
      args.push_back(arg);
      arg.clear();
    } else {
      arg += ch;
    }
  }
  args.push_back(arg);
  if (args.size() > 64) return 0;
  std::vector<char*> argv;
  std::string program = "saferl";
  argv.push_back(program.data());
  for (std::string& a : args) argv.push_back(a.data());
  CLI::App app{"saferl"};
  saferl::cli::Commands commands;
  saferl::cli::define_commands(app, commands);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 0;
  }
  const saferl::cli::TrainOptions& train = commands.train;
  try {
    saferl::cli::refuse_empty_values(app);
    if (!*commands.train_cmd || !train.config_file.empty() || !train.resume.empty()) return 0;
    const saferl::TrainConfig config = saferl::resolve_config(saferl::cli::train_config_sources(train));
    const saferl::TrainConfig again = saferl::resolve_config({"round trip", saferl::to_yaml(config), {}, {}});
    if (saferl::to_yaml(again) != saferl::to_yaml(config)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
