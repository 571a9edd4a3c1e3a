#include "commands.hpp"

#include <stdexcept>

#include <saferl/saferl.hpp>

namespace saferl::cli {

namespace {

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

}  // namespace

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

void define_commands(CLI::App& app, Commands& c) {
  app.set_version_flag("--version", std::string(version_string) + " (MuJoCo " + mujoco_version() + ")");
  app.require_subcommand(1);
  app.add_option("--plugin", c.plugins,
                 "a shared library of environments to load first (saferl/plugin.hpp; repeatable; also "
                 "SAFERL_PLUGINS=a.so:b.so)");
  app.fallthrough();  // --plugin after the command's name too

  c.demo_cmd = app.add_subcommand(
        "demo", "run one CPO update (gradients, Fisher-vector products, CG, dual, line search) on a "
                "synthetic batch and report every quantity");
  c.demo_cmd->add_option("--samples", c.demo.samples, "batch size")->capture_default_str();
  c.demo_cmd->add_option("--c", c.demo.c, "constraint values c_i = J_Ci - d_i, one per constraint")
      ->capture_default_str();
  c.demo_cmd->add_option("--delta", c.demo.delta, "trust region size delta_KL")->capture_default_str();
  c.demo_cmd->add_option("--damping", c.demo.damping, "Fisher-vector product damping")
      ->capture_default_str();
  c.demo_cmd->add_option("--fvp-fraction", c.demo.fvp_fraction,
                         "fraction of the batch used by the Fisher-vector product")
      ->capture_default_str();
  c.demo_cmd->add_option("--cg-iterations", c.demo.cg_iterations, "conjugate gradient iterations")
      ->capture_default_str();
  c.demo_cmd->add_option("--seed", c.demo.seed, "random seed")->capture_default_str();

  c.envs_cmd = app.add_subcommand("envs", "list every environment (sizes, costs, episode length)");
  c.envs_cmd->add_option("--xml", c.xml_of, "print the MJCF model of this environment instead");

  c.rollout_cmd = app.add_subcommand("rollout", "record episodes of a policy to CSV, one row per step");
  c.rollout_cmd->add_option("--env", c.rollout.env, "environment name (see saferl envs); a run's own by default");
  c.rollout_cmd->add_option("--policy", c.rollout.policy,
                            "'random' (uniform in the action box) or a run directory (its policy's mean action)")
      ->capture_default_str();
  c.rollout_cmd->add_option("--episodes", c.rollout.episodes, "number of episodes")->capture_default_str();
  c.rollout_cmd->add_option("--seed", c.rollout.seed, "seed of the first reset and of the actions")
      ->capture_default_str();
  c.rollout_cmd->add_option("--out", c.rollout.out, "CSV file to write")->required();

  c.render_cmd = app.add_subcommand("render", "a video of a policy's episodes (MP4 or GIF, through ffmpeg)");
  c.render_cmd->add_option("--run", c.render.run, "a trained run directory: its policy on its environment");
  c.render_cmd->add_option("--policy", c.render.policy, "'random' (uniform in the action box, with --env) or a run directory")
      ->capture_default_str();
  c.render_cmd->add_option("--env", c.render.env, "environment name (see saferl envs); a run's own by default");
  c.render_cmd->add_option("--episodes", c.render.episodes, "number of episodes")->capture_default_str();
  c.render_cmd->add_option("--seed", c.render.seed, "seed of the first reset and of the actions")->capture_default_str();
  c.render_cmd->add_option("--out", c.render.out, "video file to write (.mp4 or .gif)")->required();
  c.render_cmd->add_option("--width", c.render.width, "frame width in pixels")->capture_default_str();
  c.render_cmd->add_option("--height", c.render.height, "frame height in pixels")->capture_default_str();
  c.render_cmd->add_option("--distance", c.render.distance, "camera distance from the robot (0: from its size)")
      ->capture_default_str();
  c.render_cmd->add_option("--elevation", c.render.elevation, "camera elevation in degrees (negative: looking down)")
      ->capture_default_str()
      ->check(CLI::Range(-90.0, 90.0));
  c.render_cmd->add_option("--azimuth", c.render.azimuth, "camera azimuth in degrees (90: +x runs left to right)")
      ->capture_default_str();
  c.render_cmd->add_option("--camera", c.render.camera,
                            "one of the model's cameras by name (the navigation tasks: fixednear, fixedfar, vision); "
                            "default: a camera that follows the robot");
  c.render_cmd->add_option("--fps", c.render.fps, "frames per second, one per step (0: real time, at most 30)")
      ->capture_default_str();
  c.render_cmd->add_flag("--deterministic", c.render.deterministic, "a run's policy acts with its mean action");

  // the algorithms as the registry has them: "cpo, trpo, ... or fpo"
  std::string algo_list;
  {
    const std::vector<std::string> names = algorithm_names();
    for (std::size_t i = 0; i < names.size(); ++i)
      algo_list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  c.algos_cmd = app.add_subcommand("algos", "list every algorithm: what it is, its paper, the config keys it reads");
  c.algos_cmd->add_flag("--markdown", c.algos_markdown, "as the Markdown table of docs/algorithms.md");

  c.train_cmd = app.add_subcommand(
        "train", "train a policy (defaults: CPO on PointCircle with the paper's settings)");
  for (const NamedFlag& f : kTrainFlags) {
    const std::string help =
        config_key_help(f.key) + f.note + (std::string(f.key) == "algo" ? ": " + algo_list : std::string());
    CLI::Option* option = c.train_cmd->add_option(f.flag, c.train.flags[f.key], help);
    if (!f.list) option->expected(1);
  }
  c.train_cmd->add_option("--out", c.train.out, "run directory (default runs/ENV-ALGO-seedS)");
  c.train_cmd->add_option("--config", c.train.config_file, "YAML file of config keys");
  c.train_cmd->add_option("--set", c.train.set, "key=value for any config key (repeatable)");
  c.train_cmd->add_option("--resume", c.train.resume, "continue the run in this directory from its checkpoint");
  c.train_cmd->add_flag("--quiet", c.train.quiet, "no progress line per iteration");

  c.eval_cmd = app.add_subcommand("eval", "evaluate a trained policy: mean return and costs");
  c.eval_cmd->add_option("--run", c.eval.run, "run directory")->required();
  c.eval_cmd->add_option("--episodes", c.eval.episodes, "episodes")->capture_default_str();
  c.eval_cmd->add_flag("--deterministic", c.eval.deterministic, "act with the policy mean");
  c.eval_cmd->add_option("--seed", c.eval.seed, "seed of the evaluation episodes")->capture_default_str();

  c.export_cmd = app.add_subcommand(
        "export", "write a trained policy's mean action (normaliser included) as an ONNX model (policy.onnx) or a C++ "
                  "header with no dependencies (policy.hpp)");
  c.export_cmd->add_option("--run", c.export_run, "run directory")->required();
  c.export_cmd->add_option("--out", c.export_out, "the file to write: NAME.onnx, or a header (policy.hpp)")->required();
  c.export_cmd->add_option("--namespace", c.export_namespace, "the header's namespace")->capture_default_str();

  c.sweep_cmd = app.add_subcommand("sweep", "run every algorithm x seed of an experiment file, as many at once "
                                                  "as there are cores; finished runs are skipped, interrupted ones resumed");
  c.sweep_cmd->add_option("file", c.sweep.file, "experiment YAML (experiments/*.yaml)")->required();
  c.sweep_cmd->add_option("--seeds", c.sweep.seeds, "seeds 0..N-1")->capture_default_str();
  c.sweep_cmd->add_option("--jobs", c.sweep.jobs, "runs at once (0: the machine's cores)")->capture_default_str();
  c.sweep_cmd->add_option("--out", c.sweep.out, "where run directories go")->capture_default_str();
  c.sweep_cmd->add_option("--set", c.sweep.set, "key=value for every run (repeatable)");
  c.sweep_cmd->add_option("--only", c.sweep.only, "run labels of the file to do (default: all)");
  c.sweep_cmd->add_option("--status-every", c.sweep.status_every,
                          "seconds between status lines (each run's iterations and pace, the time left) when the "
                          "output is not a terminal; 0: none (on a terminal the status is redrawn every second)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c.sweep_cmd->add_option("--launcher", c.sweep.launcher,
                          "local: processes on this machine; ray: tasks on a Ray cluster, each asking for its run's "
                          "threads in CPUs (pip install 'saferl[ray]'; docs/cluster.md)")
      ->capture_default_str();
  c.sweep_cmd->add_option("--address", c.sweep.address,
                          "the Ray cluster's HOST:PORT (default: RAY_ADDRESS, or the cluster started on this machine)");

  c.plot_cmd = app.add_subcommand("plot", "learning curves of runs (the mean over seeds with a bootstrap confidence "
                                                "interval, the limit dashed), or with --trajectory a rollout's path (Figure 5 layout)");
  c.plot_cmd->add_option("runs", c.plot.runs, "run directories (named LABEL-seedN to group seeds)");
  c.plot_cmd->add_option("--out", c.plot.out, "PNG or SVG file (by its extension)")->required();
  c.plot_cmd->add_option("--band", c.plot.band, "ci (percentile bootstrap CI of the mean over seeds), std or none")
      ->capture_default_str();
  c.plot_cmd->add_option("--confidence", c.plot.confidence, "the CI's level")->capture_default_str();
  c.plot_cmd->add_option("--smooth", c.plot.smooth, "moving average over this many iterations (1: none)")->capture_default_str();
  c.plot_cmd->add_option("--title", c.plot.title, "title");
  c.plot_cmd->add_option("--trajectory", c.plot.trajectory, "rollout CSV to draw instead");
  c.plot_cmd->add_option("--env", c.plot.env, "with --trajectory: the task whose circle and safe band are drawn");

  c.report_cmd = app.add_subcommand("report", "one HTML page of runs: learning curves, the final-20% table, "
                                                    "each run's config");
  c.report_cmd->add_option("runs", c.report.runs, "run directories (named LABEL-seedN to group seeds)")->required();
  c.report_cmd->add_option("--out", c.report.out, "HTML file")->required();
  c.report_cmd->add_option("--title", c.report.title, "title");

  c.bench_cmd = app.add_subcommand(
        "bench", "speed against the simulator's limit: (a) bare mj_step, (b) the environment, (c) the sampler, "
                 "(d) a training iteration split into its parts, per thread count (under mpirun: per rank group); "
                 "then the update's kernels against the machine's matrix multiply");
  c.bench_cmd->add_option("--env", c.bench.env, "environment")->capture_default_str();
  c.bench_cmd->add_option("--algo", c.bench.algo, "algorithm of the training iteration: " + algo_list)->capture_default_str();
  c.bench_cmd->add_option("--threads", c.bench.threads, "thread counts to measure (default 1..all)");
  c.bench_cmd->add_option("--seconds", c.bench.seconds, "seconds per speed measurement")->capture_default_str();
  c.bench_cmd->add_option("--iterations", c.bench.iterations, "training iterations measured per thread count, after a warm-up")
      ->capture_default_str();
  c.bench_cmd->add_option("--batch-size", c.bench.batch_size, "steps per iteration (default: the environment's)");
  c.bench_cmd->add_option("--set", c.bench.set, "key=value for any config key (repeatable)");
  c.bench_cmd->add_option("--out", c.bench.out, "also write the figures to this CSV file");

  decimal_numbers_only(app);
}

}  // namespace saferl::cli
