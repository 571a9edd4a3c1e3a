#pragma once
// `saferl sweep` (every run x seed of an experiment file; sweep_command.cpp) and `saferl plot` (learning curves and
// trajectories with gnuplot).

#include <string>
#include <vector>

namespace saferl::cli {

struct SweepOptions {
  std::string file;
  int seeds = 5;
  int jobs = 0;  // 0: the machine's cores
  std::string out = "experiments/runs";
  std::vector<std::string> set;  // extra key=value for every run (e.g. iterations=3 for a smoke test)
  std::vector<std::string> only;  // run labels to do (empty: all of the file's runs)
  double status_every = 600;      // seconds between status blocks when output is not a terminal (0: none)
  std::string launcher = "local";  // local (processes here) or ray (tasks on a Ray cluster)
  std::string address;             // the Ray cluster's (empty: RAY_ADDRESS, or the one started on this machine)
};
int run_sweep(const SweepOptions& options);

struct PlotOptions {
  std::vector<std::string> runs;
  std::string out;
  std::string title;
  std::string trajectory;  // a rollout CSV: draw the Figure 5 layout instead
  std::string env;         // with trajectory: the task whose circle and safe band are drawn
  std::string band = "ci";  // ci (bootstrap interval of the mean), std, none
  int smooth = 1;           // moving average window in iterations
  double confidence = 0.95;
  bool quiet = false;       // no "wrote" line
};
int run_plot(const PlotOptions& options);

struct ReportOptions {
  std::vector<std::string> runs;  // run directories (LABEL-seedN groups seeds)
  std::string out;                // the HTML file
  std::string title;
};
// One self-contained HTML page: the learning curves (the plot, as inline SVG), the final-20% table
// (scripts/summarize.py's numbers) and each run's config.yaml.
int run_report(const ReportOptions& options);

}  // namespace saferl::cli
