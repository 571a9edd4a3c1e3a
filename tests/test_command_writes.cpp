// Every command that writes a file, walked through the injected write faults and through file
// names a user may give. For each command the k-th file operation (write, fsync, rename, append)
// fails with a full disk, for k = 1, 2, ... until the command gets through: each failure is an
// exception naming the file and the reason, the file the command replaces is as it was, nothing
// half written or temporary is left beside it, and a training cut off by a fault resumes to the
// same run as one that never failed. Names with spaces, quotes, unicode and control characters
// are written under exactly that name (never read as syntax: no shell and no gnuplot sees them
// as such), or refused by a clear error.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <saferl/io/external.hpp>
#include <saferl/io/files.hpp>
#include <saferl/train/trainer.hpp>

#include "bench_command.hpp"
#include "env_commands.hpp"
#include "experiment_commands.hpp"
#include "render_command.hpp"
#include "temp_dir.hpp"
#include "train_commands.hpp"

namespace saferl {
namespace {

namespace fs = std::filesystem;

struct FaultGuard {
  ~FaultGuard() { testing::set_file_fault({}); }
};

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) names.insert(fs::relative(entry.path(), dir).string());
  return names;
}

std::string contents(const fs::path& p) { return fs::exists(p) ? read_file(p.string()) : std::string("(absent)"); }

// `saferl train --env PointCircle --iterations N --batch-size B --threads 1 --quiet --out OUT`
cli::TrainOptions point_circle(const char* iterations, const char* batch_size, const std::string& out) {
  cli::TrainOptions o;
  o.flags = {{"env", {"PointCircle"}}, {"iterations", {iterations}}, {"batch_size", {batch_size}}, {"threads", {"1"}}};
  o.quiet = true;
  o.out = out;
  return o;
}

// a trained run of two iterations to export, roll out, plot and render
const std::string& trained_run() {
  static const std::string dir = [] {
    const std::string d = testing::temp_dir("command-writes-run");
    if (cli::run_train(point_circle("2", "1000", d), single_process()) != 0) throw std::runtime_error("the run to write from did not train");
    return d;
  }();
  return dir;
}

// Runs `command`, which writes `out` in `dir`, with the k-th file operation failing, for every k
// until it succeeds; `out` holds "previous" before each try.
void walk_faults(const std::string& what, const fs::path& dir, const fs::path& out, const std::function<void()>& command) {
  FaultGuard guard;
  int failures = 0;
  for (int k = 1;; ++k) {
    ASSERT_LT(k, 400) << what << ": still failing after 400 faults";
    write_file_atomically(out.string(), "previous");
    const std::set<std::string> before = listing(dir);
    int seen = 0;
    std::string failed_on;
    testing::set_file_fault([&](const std::string& path, const char* operation) {
      if (++seen != k) return 0;
      failed_on = std::string(operation) + " of " + path;
      return ENOSPC;
    });
    try {
      command();
    } catch (const std::runtime_error& e) {
      testing::set_file_fault({});
      ++failures;
      ASSERT_FALSE(failed_on.empty()) << what << ": failed with no fault injected: " << e.what();
      EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << what << ", " << failed_on << ": " << e.what();
      EXPECT_EQ(contents(out), "previous") << what << ": " << failed_on << " replaced the file";
      EXPECT_EQ(listing(dir), before) << what << ": " << failed_on << " left files behind";
      continue;
    }
    testing::set_file_fault({});
    ASSERT_TRUE(failed_on.empty()) << what << ": " << failed_on << " failed and the command said nothing";
    EXPECT_NE(contents(out), "previous") << what << ": the file was not written";
    EXPECT_GT(failures, 0) << what << ": no file operation went through the checked writers";
    return;
  }
}

TEST(CommandWrites, ExportRolloutBenchKeepThePreviousFileOnEveryFault) {
  const std::string run = trained_run();
  const fs::path dir = testing::temp_dir("command-writes-out");
  fs::create_directories(dir);
  walk_faults("export onnx", dir, dir / "policy.onnx", [&] { cli::run_export(run, (dir / "policy.onnx").string(), "p"); });
  walk_faults("export header", dir, dir / "policy.hpp", [&] { cli::run_export(run, (dir / "policy.hpp").string(), "p"); });
  walk_faults("rollout", dir, dir / "steps.csv", [&] {
    cli::RolloutOptions o;
    o.policy = run;
    o.episodes = 2;
    o.out = (dir / "steps.csv").string();
    cli::run_rollout(o);
  });
  walk_faults("bench", dir, dir / "bench.csv", [&] {
    cli::BenchOptions o;
    o.threads = {1};
    o.seconds = 0.02;
    o.iterations = 1;
    o.batch_size = 200;
    o.out = (dir / "bench.csv").string();
    cli::run_bench(o, single_process());
  });
}

TEST(CommandWrites, PlotReportRenderKeepThePreviousFileOnEveryFault) {
  const std::string run = trained_run();
  const fs::path dir = testing::temp_dir("command-writes-figures");
  fs::create_directories(dir);
  if (find_program("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  walk_faults("plot", dir, dir / "curves.png", [&] {
    cli::PlotOptions o;
    o.runs = {run};
    o.out = (dir / "curves.png").string();
    cli::run_plot(o);
  });
  walk_faults("report", dir, dir / "report.html", [&] {
    cli::ReportOptions o;
    o.runs = {run};
    o.out = (dir / "report.html").string();
    cli::run_report(o);
  });
  if (find_program("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed";
  walk_faults("render", dir, dir / "episode.mp4", [&] {
    cli::RenderCommandOptions o;
    o.run = run;
    o.width = 64;
    o.height = 48;
    o.out = (dir / "episode.mp4").string();
    cli::run_render(o);
  });
}

// the run's rows without their timings: what must not change when a fault cut the run short
std::string rows_without_times(const std::string& run) {
  std::stringstream in(read_file((fs::path(run) / "progress.csv").string()));
  std::string header, line, out;
  std::getline(in, header);
  std::vector<bool> keep;
  {
    std::stringstream h(header);
    for (std::string f; std::getline(h, f, ',');) keep.push_back(f.rfind("time_", 0) != 0 && f != "steps_per_second");
  }
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::size_t i = 0;
    for (std::string f; std::getline(l, f, ','); ++i)
      if (i < keep.size() && keep[i]) out += f + ",";
    out += "\n";
  }
  return out;
}

TEST(CommandWrites, TrainingCutOffByAnyFaultResumesToTheSameRun) {
  FaultGuard guard;
  const fs::path root = testing::temp_dir("command-writes-train");
  fs::create_directories(root);
  cli::TrainOptions o = point_circle("3", "200", (root / "clean").string());
  ASSERT_EQ(cli::run_train(o, single_process()), 0);
  const std::string expected = rows_without_times(o.out);
  for (int k = 1;; ++k) {
    ASSERT_LT(k, 400);
    o.out = (root / ("cut-" + std::to_string(k))).string();
    int seen = 0;
    bool hit = false;
    testing::set_file_fault([&](const std::string&, const char*) { return ++seen == k ? (hit = true, ENOSPC) : 0; });
    try {
      cli::run_train(o, single_process());
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
    }
    testing::set_file_fault({});
    if (!hit) break;
    if (!fs::exists(o.out)) {
      // cut off while the run was being made: nothing of it is left, not even its staging
      EXPECT_EQ(listing(root).count("cut-" + std::to_string(k)), 0u);
      for (const std::string& name : listing(root)) EXPECT_EQ(name.find(".creating"), std::string::npos) << name;
      continue;
    }
    cli::TrainOptions resume;
    resume.resume = o.out;
    resume.quiet = true;
    ASSERT_EQ(cli::run_train(resume, single_process()), 0) << "fault " << k;
    EXPECT_EQ(rows_without_times(o.out), expected) << "fault " << k;
  }
}

// Names with spaces, quotes, a dollar, a backtick, unicode: written under exactly that name. Control
// characters: refused by a clear error or written under exactly that name, never run.
TEST(CommandWrites, NamesAreOnlyNames) {
  const std::string run = trained_run();
  const fs::path dir = testing::temp_dir("command-writes-names");
  fs::create_directories(dir);
  const std::vector<std::string> names = {"with space", "quote's \"double\"", "dollar $(touch pwned) `x`",
                                          "unicode ü€ 日本", "new\nline", "tab\tand\x01"};
  const bool gnuplot = !find_program("gnuplot").empty();
  for (const std::string& name : names) {
    std::vector<std::pair<std::string, std::function<void(const std::string&)>>> commands = {
        {".csv", [&](const std::string& out) {
           cli::RolloutOptions o;
           o.policy = run;
           o.episodes = 1;
           o.out = out;
           cli::run_rollout(o);
         }},
        {".onnx", [&](const std::string& out) { cli::run_export(run, out, "p"); }},
    };
    if (gnuplot) {
      commands.push_back({".svg", [&](const std::string& out) {
                            cli::PlotOptions o;
                            o.runs = {run};
                            o.out = out;
                            o.title = name;
                            cli::run_plot(o);
                          }});
      commands.push_back({".html", [&](const std::string& out) {
                            cli::ReportOptions o;
                            o.runs = {run};
                            o.out = out;
                            o.title = name;
                            cli::run_report(o);
                          }});
    }
    for (const auto& [extension, command] : commands) {
      const fs::path out = dir / (name + extension);
      const std::set<std::string> before = listing(dir);
      try {
        command(out.string());
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(name.find_first_of("\n\t\x01"), std::string::npos) << "refused " << name << ": " << e.what();
        EXPECT_EQ(listing(dir), before);
        continue;
      }
      std::set<std::string> expected = before;
      expected.insert(out.filename().string());
      EXPECT_EQ(listing(dir), expected) << name << extension;
    }
  }
  if (gnuplot) {
    // a run directory whose name ends a gnuplot string and runs a shell line, were it quoted naively
    const fs::path runs = dir / "runs";
    fs::create_directories(runs);
    const fs::path evil = runs / "x'\"\n!touch pwned\n-seed0";
    fs::copy(run, evil);
    fs::remove(evil / "lock");
    cli::PlotOptions o;
    o.runs = {evil.string()};
    o.out = (dir / "evil.png").string();
    try {
      cli::run_plot(o);
      EXPECT_TRUE(fs::exists(o.out));
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("control character"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists("pwned"));
  EXPECT_FALSE(fs::exists(dir / "pwned"));
}

}  // namespace
}  // namespace saferl
