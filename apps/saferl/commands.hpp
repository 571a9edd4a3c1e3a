#pragma once
// The command line: every command's options, defined once, for main() and for the fuzzer that
// reads a command line through to the resolved config (fuzz/fuzz_argv.cpp).

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "bench_command.hpp"
#include "demo.hpp"
#include "env_commands.hpp"
#include "experiment_commands.hpp"
#include "render_command.hpp"
#include "train_commands.hpp"

namespace saferl::cli {

struct Commands {
  std::vector<std::string> plugins;
  DemoOptions demo;
  std::string xml_of;
  RolloutOptions rollout;
  RenderCommandOptions render;
  bool algos_markdown = false;
  TrainOptions train;
  EvalOptions eval;
  std::string export_run, export_out, export_namespace = "saferl_policy";
  SweepOptions sweep;
  PlotOptions plot;
  ReportOptions report;
  BenchOptions bench;
  CLI::App* demo_cmd = nullptr;
  CLI::App* envs_cmd = nullptr;
  CLI::App* rollout_cmd = nullptr;
  CLI::App* render_cmd = nullptr;
  CLI::App* algos_cmd = nullptr;
  CLI::App* train_cmd = nullptr;
  CLI::App* eval_cmd = nullptr;
  CLI::App* export_cmd = nullptr;
  CLI::App* sweep_cmd = nullptr;
  CLI::App* plot_cmd = nullptr;
  CLI::App* report_cmd = nullptr;
  CLI::App* bench_cmd = nullptr;
};

// every command and its options on `app`, writing into `commands` when parsed; numbers decimal only
void define_commands(CLI::App& app, Commands& commands);
// after parsing: an option given an empty value is refused by name (std::invalid_argument)
void refuse_empty_values(const CLI::App& app);

}  // namespace saferl::cli
