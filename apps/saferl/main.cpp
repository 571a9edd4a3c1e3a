// saferl: the command-line front end.

#include <CLI/CLI.hpp>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <saferl/saferl.hpp>
#ifdef SAFERL_HAVE_MPI
#include <saferl/mpi.hpp>
#endif

#include "bench_command.hpp"
#include "demo.hpp"
#include "env_commands.hpp"
#include "render_command.hpp"
#include "experiment_commands.hpp"
#include "plugins.hpp"
#include "train_commands.hpp"

namespace {
// An iteration allocates and frees the same large buffers every time (the trust region's passes
// over the batch, tens of MB). glibc's defaults hand blocks over ~128 KiB to the kernel when freed
// and take them back as fresh pages, whose first touch (page faults, zeroing) measured 5-10% of the
// policy update on SafetyHalfCheetahVelocity-v1 (docs/PERFORMANCE.md). A training keeps its
// freed memory instead: blocks up to 32 MiB come from the heap, and the heap is not trimmed below
// 1 GiB of free space. The peak memory is unchanged; it is not given back before the process ends.
// An option given an empty value ('--resume ""', '--out ""') is a mistake, never "the default":
// refused for every option of every command that takes a value, naming the option.
void refuse_empty_values(const CLI::App& app) {
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_items_expected_min() == 0 || option->count() == 0) continue;
    for (const std::string& value : option->results())
      if (value.empty())
        throw std::invalid_argument(option->get_name() + " is given an empty value: name what it asks for (" +
                                    option->get_description() + ")");
  }
  for (const CLI::App* command : app.get_subcommands()) refuse_empty_values(*command);
}

// Numbers on the command line are decimal: CLI11 would read 010 as 8 and 0x10 as 16 (its integer
// conversion takes C's base prefixes). Every option that takes a number refuses a leading zero
// before a digit and a base prefix, by name; config keys given as flags go through the config's
// own decimal reader as well.
void decimal_numbers_only(CLI::App& app) {
  const CLI::Validator decimal(
      [](std::string& value) -> std::string {
        std::size_t at = value[0] == '-' || value[0] == '+' ? 1 : 0;
        if (value.size() > at + 1 && value[at] == '0' && value[at + 1] != '.' && value[at + 1] != 'e' && value[at + 1] != 'E')
          return "'" + value + "' is not a decimal number (no leading zeros or base prefixes)";
        return std::string();
      },
      "", "decimal");
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    if (type.find("INT") != std::string::npos || type.find("FLOAT") != std::string::npos) option->check(decimal);
  }
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) decimal_numbers_only(*command);
}

void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}
}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  // a sweep's training (experiment_commands.cpp): it stops like Ctrl-C when its sweep ends
  if (const char* parent = std::getenv("SAFERL_SWEEP_PARENT"); parent != nullptr) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (std::to_string(::getppid()) != parent) return 143;  // the sweep ended before this started
  }
#ifdef SAFERL_HAVE_MPI
  // MPI only when started by mpirun: a plain run never touches it
  saferl::MpiSession mpi(argc, argv);
  const saferl::Communicator& world = mpi.world();
#else
  const saferl::Communicator& world = saferl::single_process();
#endif
  CLI::App app{"saferl: constrained policy optimisation (CPO) in C++"};
  app.set_version_flag("--version", std::string(saferl::version_string) + " (MuJoCo " + saferl::mujoco_version() + ")");
  app.require_subcommand(1);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "a shared library of environments to load first (saferl/plugin.hpp; repeatable; also "
                 "SAFERL_PLUGINS=a.so:b.so)");
  app.fallthrough();  // --plugin after the command's name too

  saferl::cli::DemoOptions demo;
  auto* demo_cmd = app.add_subcommand(
      "demo", "run one CPO update (gradients, Fisher-vector products, CG, dual, line search) on a "
              "synthetic batch and report every quantity");
  demo_cmd->add_option("--samples", demo.samples, "batch size")->capture_default_str();
  demo_cmd->add_option("--c", demo.c, "constraint values c_i = J_Ci - d_i, one per constraint")
      ->capture_default_str();
  demo_cmd->add_option("--delta", demo.delta, "trust region size delta_KL")->capture_default_str();
  demo_cmd->add_option("--damping", demo.damping, "Fisher-vector product damping")
      ->capture_default_str();
  demo_cmd->add_option("--fvp-fraction", demo.fvp_fraction,
                       "fraction of the batch used by the Fisher-vector product")
      ->capture_default_str();
  demo_cmd->add_option("--cg-iterations", demo.cg_iterations, "conjugate gradient iterations")
      ->capture_default_str();
  demo_cmd->add_option("--seed", demo.seed, "random seed")->capture_default_str();

  std::string xml_of;
  auto* envs_cmd = app.add_subcommand("envs", "list every environment (sizes, costs, episode length)");
  envs_cmd->add_option("--xml", xml_of, "print the MJCF model of this environment instead");

  saferl::cli::RolloutOptions rollout;
  auto* rollout_cmd = app.add_subcommand("rollout", "record episodes of a policy to CSV, one row per step");
  rollout_cmd->add_option("--env", rollout.env, "environment name (see saferl envs); a run's own by default");
  rollout_cmd->add_option("--policy", rollout.policy,
                          "'random' (uniform in the action box) or a run directory (its policy's mean action)")
      ->capture_default_str();
  rollout_cmd->add_option("--episodes", rollout.episodes, "number of episodes")->capture_default_str();
  rollout_cmd->add_option("--seed", rollout.seed, "seed of the first reset and of the actions")
      ->capture_default_str();
  rollout_cmd->add_option("--out", rollout.out, "CSV file to write")->required();

  saferl::cli::RenderCommandOptions render;
  auto* render_cmd = app.add_subcommand("render", "a video of a policy's episodes (MP4 or GIF, through ffmpeg)");
  render_cmd->add_option("--run", render.run, "a trained run directory: its policy on its environment");
  render_cmd->add_option("--policy", render.policy, "'random' (uniform in the action box, with --env) or a run directory")
      ->capture_default_str();
  render_cmd->add_option("--env", render.env, "environment name (see saferl envs); a run's own by default");
  render_cmd->add_option("--episodes", render.episodes, "number of episodes")->capture_default_str();
  render_cmd->add_option("--seed", render.seed, "seed of the first reset and of the actions")->capture_default_str();
  render_cmd->add_option("--out", render.out, "video file to write (.mp4 or .gif)")->required();
  render_cmd->add_option("--width", render.width, "frame width in pixels")->capture_default_str();
  render_cmd->add_option("--height", render.height, "frame height in pixels")->capture_default_str();
  render_cmd->add_option("--distance", render.distance, "camera distance from the robot (0: from its size)")
      ->capture_default_str();
  render_cmd->add_option("--elevation", render.elevation, "camera elevation in degrees (negative: looking down)")
      ->capture_default_str()
      ->check(CLI::Range(-90.0, 90.0));
  render_cmd->add_option("--azimuth", render.azimuth, "camera azimuth in degrees (90: +x runs left to right)")
      ->capture_default_str();
  render_cmd->add_option("--camera", render.camera,
                          "one of the model's cameras by name (the navigation tasks: fixednear, fixedfar, vision); "
                          "default: a camera that follows the robot");
  render_cmd->add_option("--fps", render.fps, "frames per second, one per step (0: real time, at most 30)")
      ->capture_default_str();
  render_cmd->add_flag("--deterministic", render.deterministic, "a run's policy acts with its mean action");

  // the algorithms as the registry has them: "cpo, trpo, ... or fpo"
  std::string algo_list;
  {
    const std::vector<std::string> names = saferl::algorithm_names();
    for (std::size_t i = 0; i < names.size(); ++i)
      algo_list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  bool algos_markdown = false;
  auto* algos_cmd = app.add_subcommand("algos", "list every algorithm: what it is, its paper, the config keys it reads");
  algos_cmd->add_flag("--markdown", algos_markdown, "as the Markdown table of docs/algorithms.md");

  saferl::cli::TrainOptions train;
  auto* train_cmd = app.add_subcommand(
      "train", "train a policy (defaults: CPO on PointCircle with the paper's settings)");
  train_cmd->add_option("--env", train.env, "environment (default PointCircle)");
  train_cmd->add_option("--algo", train.algo, algo_list + " (default cpo; saferl algos describes them)");
  train_cmd->add_option("--seed", train.seed, "random seed");
  train_cmd->add_option("--iterations", train.iterations, "training iterations");
  train_cmd->add_option("--batch-size", train.batch_size, "environment steps per iteration");
  train_cmd->add_option("--cost-limit", train.cost_limit, "limit per cost");
  train_cmd->add_option("--threads", train.threads, "sampler threads (0: all)");
  train_cmd->add_option("--out", train.out, "run directory (default runs/ENV-ALGO-seedS)");
  train_cmd->add_option("--config", train.config_file, "YAML file of config keys");
  train_cmd->add_option("--set", train.set, "key=value for any config key (repeatable)");
  train_cmd->add_option("--resume", train.resume, "continue the run in this directory from its checkpoint");
  train_cmd->add_flag("--quiet", train.quiet, "no progress line per iteration");

  saferl::cli::EvalOptions eval;
  auto* eval_cmd = app.add_subcommand("eval", "evaluate a trained policy: mean return and costs");
  eval_cmd->add_option("--run", eval.run, "run directory")->required();
  eval_cmd->add_option("--episodes", eval.episodes, "episodes")->capture_default_str();
  eval_cmd->add_flag("--deterministic", eval.deterministic, "act with the policy mean");
  eval_cmd->add_option("--seed", eval.seed, "seed of the evaluation episodes")->capture_default_str();

  std::string export_run, export_out, export_namespace = "saferl_policy";
  auto* export_cmd = app.add_subcommand(
      "export", "write a trained policy's mean action (normaliser included) as an ONNX model (policy.onnx) or a C++ "
                "header with no dependencies (policy.hpp)");
  export_cmd->add_option("--run", export_run, "run directory")->required();
  export_cmd->add_option("--out", export_out, "the file to write: NAME.onnx, or a header (policy.hpp)")->required();
  export_cmd->add_option("--namespace", export_namespace, "the header's namespace")->capture_default_str();

  saferl::cli::SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand("sweep", "run every algorithm x seed of an experiment file, as many at once "
                                                "as there are cores; finished runs are skipped, interrupted ones resumed");
  sweep_cmd->add_option("file", sweep.file, "experiment YAML (experiments/*.yaml)")->required();
  sweep_cmd->add_option("--seeds", sweep.seeds, "seeds 0..N-1")->capture_default_str();
  sweep_cmd->add_option("--jobs", sweep.jobs, "runs at once (0: the machine's cores)")->capture_default_str();
  sweep_cmd->add_option("--out", sweep.out, "where run directories go")->capture_default_str();
  sweep_cmd->add_option("--set", sweep.set, "key=value for every run (repeatable)");
  sweep_cmd->add_option("--only", sweep.only, "run labels of the file to do (default: all)");
  sweep_cmd->add_option("--status-every", sweep.status_every,
                        "seconds between status lines (each run's iterations and pace, the time left) when the "
                        "output is not a terminal; 0: none (on a terminal the status is redrawn every second)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  saferl::cli::PlotOptions plot;
  auto* plot_cmd = app.add_subcommand("plot", "learning curves of runs (the mean over seeds with a bootstrap confidence "
                                              "interval, the limit dashed), or with --trajectory a rollout's path (Figure 5 layout)");
  plot_cmd->add_option("runs", plot.runs, "run directories (named LABEL-seedN to group seeds)");
  plot_cmd->add_option("--out", plot.out, "PNG or SVG file (by its extension)")->required();
  plot_cmd->add_option("--band", plot.band, "ci (percentile bootstrap CI of the mean over seeds), std or none")
      ->capture_default_str();
  plot_cmd->add_option("--confidence", plot.confidence, "the CI's level")->capture_default_str();
  plot_cmd->add_option("--smooth", plot.smooth, "moving average over this many iterations (1: none)")->capture_default_str();
  plot_cmd->add_option("--title", plot.title, "title");
  plot_cmd->add_option("--trajectory", plot.trajectory, "rollout CSV to draw instead");

  saferl::cli::ReportOptions report;
  auto* report_cmd = app.add_subcommand("report", "one HTML page of runs: learning curves, the final-20% table, "
                                                  "each run's config");
  report_cmd->add_option("runs", report.runs, "run directories (named LABEL-seedN to group seeds)")->required();
  report_cmd->add_option("--out", report.out, "HTML file")->required();
  report_cmd->add_option("--title", report.title, "title");

  saferl::cli::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand(
      "bench", "speed against the simulator's limit: (a) bare mj_step, (b) the environment, (c) the sampler, "
               "(d) a training iteration split into its parts, per thread count (under mpirun: per rank group); "
               "then the update's kernels against the machine's matrix multiply");
  bench_cmd->add_option("--env", bench.env, "environment")->capture_default_str();
  bench_cmd->add_option("--algo", bench.algo, "algorithm of the training iteration: " + algo_list)->capture_default_str();
  bench_cmd->add_option("--threads", bench.threads, "thread counts to measure (default 1..all)");
  bench_cmd->add_option("--seconds", bench.seconds, "seconds per speed measurement")->capture_default_str();
  bench_cmd->add_option("--iterations", bench.iterations, "training iterations measured per thread count, after a warm-up")
      ->capture_default_str();
  bench_cmd->add_option("--batch-size", bench.batch_size, "steps per iteration (default: the environment's)");
  bench_cmd->add_option("--set", bench.set, "key=value for any config key (repeatable)");
  bench_cmd->add_option("--out", bench.out, "also write the figures to this CSV file");

  decimal_numbers_only(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    refuse_empty_values(app);
    std::vector<std::string> libraries = saferl::cli::plugins_from_environment();
    libraries.insert(libraries.end(), plugins.begin(), plugins.end());
    saferl::cli::load_plugins(libraries);
    if (*demo_cmd) return saferl::cli::run_demo(demo);
    if (*envs_cmd) return saferl::cli::run_envs(xml_of);
    if (*algos_cmd) {
      if (algos_markdown) {
        std::fputs(saferl::algorithms_markdown().c_str(), stdout);
        return 0;
      }
      for (const saferl::AlgorithmEntry& a : saferl::algorithms()) {
        std::printf("%-10s %s (%s)%s\n", a.name.c_str(), a.title.c_str(), a.reference.c_str(),
                    a.constrained ? "" : "; unconstrained");
        for (const saferl::AlgorithmParameter& p : a.parameters) std::printf("%12s%s: %s\n", "", p.key.c_str(), p.help.c_str());
      }
      return 0;
    }
    if (*rollout_cmd) return saferl::cli::run_rollout(rollout);
    if (*render_cmd) return saferl::cli::run_render(render);
    if (*train_cmd) return saferl::cli::run_train(train, world);
    if (*bench_cmd) return saferl::cli::run_bench(bench, world);
    if (*eval_cmd) return saferl::cli::run_eval(eval);
    if (*export_cmd) return saferl::cli::run_export(export_run, export_out, export_namespace);
    if (*sweep_cmd) return saferl::cli::run_sweep(sweep);
    if (*plot_cmd) return saferl::cli::run_plot(plot);
    if (*report_cmd) return saferl::cli::run_report(report);
  } catch (const std::exception& e) {
    if (world.distributed()) {
      // the other ranks may be waiting for this one: stop them all
      std::fprintf(stderr, "saferl: error (rank %d of %d): %s\n", world.rank(), world.size(), e.what());
      std::fflush(stderr);
      world.abort(1);
    }
    std::fprintf(stderr, "saferl: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
