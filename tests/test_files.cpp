// Nothing lost, nothing misread: the run directory's files under failed writes, a second process,
// stops and resumes; configs and checkpoints that are valid in form but wrong in content.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include <saferl/io/csv.hpp>
#include <saferl/io/files.hpp>
#include <saferl/run/checkpoint.hpp>
#include <saferl/run/progress.hpp>
#include <saferl/train/trainer.hpp>

#include "error_message.hpp"
#include "temp_dir.hpp"
#include "tensorboard_check.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

using testing::temp_dir;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class F>
std::string message(F&& f) {
  return testing::error_message<std::exception>(std::forward<F>(f));
}

TrainConfig small_run(int iterations) {
  TrainConfig c = default_config("PointCircle");
  c.iterations = iterations;
  c.batch_size = 1500;
  c.threads = 1;
  c.seed = 3;
  c.checkpoint_every = 2;
  return c;
}

// progress rows without their timing columns (which differ from run to run)
std::string rows_without_timing(const std::string& dir) {
  std::stringstream in(slurp(fs::path(dir) / "progress.csv"));
  std::string header, line, out;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string f; std::getline(ls, f, ','); ++i)
      if (names.at(i).rfind("time_", 0) != 0 && names.at(i) != "steps_per_second") out += f + ",";
    out += "\n";
  }
  return out;
}

struct FaultGuard {
  ~FaultGuard() { testing::set_file_fault({}); }
};

// Tests that a failed write (a full disk at write, fsync or rename) leaves the file as it was and
// no temporary beside it, and that a failed append is cut back: no partial row stays.
TEST(Files, FailedWritesLeaveThePreviousFile) {
  FaultGuard guard;
  const std::string dir = temp_dir("writes");
  fs::create_directories(dir);
  const std::string path = (fs::path(dir) / "f.txt").string();
  write_file_atomically(path, "old\n");
  for (const char* op : {"write", "fsync", "rename"}) {
    testing::set_file_fault([op](const std::string&, const char* o) { return std::strcmp(o, op) == 0 ? ENOSPC : 0; });
    const std::string m = message([&] { write_file_atomically(path, "new\n"); });
    EXPECT_NE(m.find("No space left on device"), std::string::npos) << op << ": " << m;
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_EQ(slurp(path), "old\n") << op;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1) << "a temporary was left";
  }
  testing::set_file_fault([](const std::string&, const char* o) { return std::strcmp(o, "fsync") == 0 ? EIO : 0; });
  EXPECT_NE(message([&] { append_to_file(path, "row\n"); }).find("cannot append to"), std::string::npos);
  EXPECT_EQ(slurp(path), "old\n");
  testing::set_file_fault({});
  append_to_file(path, "row\n");
  EXPECT_EQ(slurp(path), "old\nrow\n");
  EXPECT_NE(message([&] { read_file(dir); }).find("is a directory"), std::string::npos);
  fs::remove_all(dir);
}

// Tests fault injection on every file the trainer writes: each write of a short run is failed
// once in turn; the run stops with an error naming the file, the directory stays consistent
// (config.yaml readable, the checkpoint valid, progress.csv with whole rows up to at least the
// checkpoint), and resuming it reaches the same result as a run that never failed.
TEST(Files, EveryFailedWriteLeavesAResumableRun) {
  FaultGuard guard;
  const std::string reference = temp_dir("reference");
  Trainer(small_run(4), reference).run(nullptr);
  const std::string expected = rows_without_timing(reference);
  // count the writes of an uninterrupted run
  int writes = 0;
  testing::set_file_fault([&](const std::string&, const char* op) {
    if (std::strcmp(op, "write") == 0 || std::strcmp(op, "append") == 0) ++writes;
    return 0;
  });
  {
    const std::string counted = temp_dir("counted");
    Trainer(small_run(4), counted).run(nullptr);
    fs::remove_all(counted);
  }
  ASSERT_GE(writes, 8);  // config, header, checkpoints, rows
  for (int fail_at = 0; fail_at < writes; ++fail_at) {
    SCOPED_TRACE("failing write " + std::to_string(fail_at));
    const std::string dir = temp_dir("fault");
    int seen = 0;
    testing::set_file_fault([&](const std::string&, const char* op) {
      if (std::strcmp(op, "write") != 0 && std::strcmp(op, "append") != 0) return 0;
      return seen++ == fail_at ? ENOSPC : 0;
    });
    const std::string m = message([&] { Trainer(small_run(4), dir).run(nullptr); });
    testing::set_file_fault({});
    EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
    if (!fs::exists(dir)) {
      // the failure came while the run was being created: nothing is left, not even half a run
      for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path()))
        EXPECT_EQ(e.path().filename().string().find(fs::path(dir).filename().string() + ".creating"), std::string::npos);
      Trainer(small_run(4), dir).run(nullptr);
    } else {
      EXPECT_NO_THROW(read_run_config(dir));
      EXPECT_NO_THROW(read_checkpoint((fs::path(dir) / "checkpoint.bin").string()));
      const std::string progress = slurp(fs::path(dir) / "progress.csv");
      EXPECT_EQ(progress.back(), '\n') << "a partial row was left";
      Trainer::resume(dir)->run(nullptr);
    }
    EXPECT_EQ(rows_without_timing(dir), expected);
    testing::expect_events_match_progress(dir);
    fs::remove_all(dir);
  }
  fs::remove_all(reference);
}

// Tests the lock: while one trainer holds a run directory, a second (resume or new run) is
// refused with the holder's pid; after the first is gone the run resumes.
TEST(Files, ASecondProcessOnARunIsRefusedByName) {
  const std::string dir = temp_dir("locked");
  {
    Trainer first(small_run(2), dir);
    const std::string m = message([&] { Trainer::resume(dir); });
    EXPECT_NE(m.find("is in use by process " + std::to_string(::getpid())), std::string::npos) << m;
    EXPECT_NE(message([&] { Trainer(small_run(2), dir); }).find("already holds a run"), std::string::npos);
  }
  EXPECT_NO_THROW(Trainer::resume(dir)->run(nullptr));
  fs::remove_all(dir);
  // a trailing slash names the same directory (the run is not made inside it)
  { Trainer slash(small_run(1), dir + "/"); }
  EXPECT_TRUE(fs::exists(fs::path(dir) / "checkpoint.bin"));
  EXPECT_NE(message([&] { Trainer(small_run(1), "."); }).find("name a new directory"), std::string::npos);
  fs::remove_all(dir);
}

// Tests that a run is resumable from its first moment (a checkpoint of iteration 0 is written
// with the run), that a stop request finishes the iteration under way (a stop already asked for
// when run() starts: no further iteration), writes a checkpoint off the checkpoint_every
// schedule, and that the resumed run equals the uninterrupted one.
TEST(Files, StoppedRunsResumeExactly) {
  const std::string reference = temp_dir("stop-ref"), dir = temp_dir("stop");
  Trainer(small_run(5), reference).run(nullptr);
  { Trainer created(small_run(5), dir); }  // stopped before its first iteration
  auto resumed = Trainer::resume(dir);
  EXPECT_EQ(resumed->iteration(), 0);
  std::atomic<bool> stop{false};
  resumed->iterate(nullptr);
  stop = true;
  EXPECT_FALSE(resumed->run(nullptr, &stop));  // asked before: no further iteration
  EXPECT_EQ(resumed->iteration(), 1);
  resumed.reset();
  resumed = Trainer::resume(dir);
  EXPECT_EQ(resumed->iteration(), 1);  // off the schedule of 2: its checkpoint was the stop's
  resumed->iterate(nullptr);
  resumed->iterate(nullptr);
  std::atomic<bool> later{false};
  EXPECT_FALSE(resumed->run(nullptr, &later, [&] { later = true; }));  // one iteration, then the stop
  EXPECT_EQ(resumed->iteration(), 4);
  resumed.reset();
  EXPECT_EQ(Trainer::resume(dir)->iteration(), 4);
  EXPECT_TRUE(Trainer::resume(dir)->run(nullptr));
  EXPECT_EQ(rows_without_timing(dir), rows_without_timing(reference));
  fs::remove_all(reference);
  fs::remove_all(dir);
}

// Tests what resume accepts: iterations and threads, each checked by the key table (a bad value
// changes nothing on disk); every other key is refused by its source's name. An edited
// config.yaml that changes progress.csv's columns is refused instead of mixing row shapes.
TEST(Files, ResumeValidatesWhatItIsGiven) {
  const std::string dir = temp_dir("resume-flags");
  Trainer(small_run(2), dir).run(nullptr);
  const std::string config_before = slurp(fs::path(dir) / "config.yaml");
  EXPECT_NE(message([&] { Trainer::resume(dir, {{"--threads", "threads", "10000"}}); }).find("--threads: threads: must be in"),
            std::string::npos);
  EXPECT_NE(message([&] { Trainer::resume(dir, {{"--iterations", "iterations", "-5"}}); })
                .find("--iterations: iterations: must be in"),
            std::string::npos);
  EXPECT_NE(message([&] { Trainer::resume(dir, {{"--iterations", "iterations", "1"}}); }).find("has done 2 iterations"),
            std::string::npos);
  EXPECT_NE(message([&] { Trainer::resume(dir, {{"--seed", "seed", "4"}}); }).find("--seed: a resumed run keeps its settings"),
            std::string::npos);
  EXPECT_EQ(slurp(fs::path(dir) / "config.yaml"), config_before);
  // threads change nothing on disk; iterations become the new target
  Trainer::resume(dir, {{"--threads", "threads", "2"}, {"--iterations", "iterations", "3"}})->run(nullptr);
  EXPECT_EQ(read_run_config(dir).iterations, 3);
  EXPECT_EQ(read_run_config(dir).threads, 1);
  // shaping turned off by hand: its columns would vanish from the header
  std::string edited = slurp(fs::path(dir) / "config.yaml");
  edited.replace(edited.find("shaping: true"), 13, "shaping: false");
  std::ofstream(fs::path(dir) / "config.yaml") << edited;
  const std::string progress_before = slurp(fs::path(dir) / "progress.csv");
  EXPECT_NE(message([&] { Trainer::resume(dir, {{"--iterations", "iterations", "4"}}); })
                .find("has the column episode_cost_shaped"),
            std::string::npos);
  EXPECT_EQ(slurp(fs::path(dir) / "progress.csv"), progress_before);
  fs::remove_all(dir);
}

CheckpointData checkpoint_of(const std::string& dir) {
  return read_checkpoint((fs::path(dir) / "checkpoint.bin").string());
}

// Tests checkpoints whose checksum is valid but whose contents are impossible: each refused by
// the entry's name, and the run directory's files unchanged.
TEST(Files, CheckpointContentsAreValidated) {
  const std::string dir = temp_dir("contents");
  Trainer(small_run(2), dir).run(nullptr);
  const std::string path = (fs::path(dir) / "checkpoint.bin").string();
  const CheckpointData good = checkpoint_of(dir);
  const auto refusal = [&](const std::string& entry, double value) {
    CheckpointData bad = good;
    bad[entry](0) = value;
    write_checkpoint(path, bad);
    return message([&] { Trainer::resume(dir, {{"test", "iterations", "3"}}); });
  };
  EXPECT_NE(refusal("iteration", std::nan("")).find("'iteration' must be a whole number"), std::string::npos);
  EXPECT_NE(refusal("iteration", 1e30).find("'iteration' must be a whole number"), std::string::npos);
  EXPECT_NE(refusal("iteration", -1).find("'iteration' must be a whole number"), std::string::npos);
  EXPECT_NE(refusal("iteration", 1.5).find("'iteration' must be a whole number"), std::string::npos);
  EXPECT_NE(refusal("env_steps", -3).find("'env_steps'"), std::string::npos);
  EXPECT_NE(refusal("policy", std::nan("")).find("'policy' holds a non-finite value"), std::string::npos);
  EXPECT_NE(message([&] { load_trained_policy(dir); }).find("'policy' holds a non-finite value"), std::string::npos);
  EXPECT_NE(refusal("normalizer.variance", -1).find("'normalizer.variance' holds a negative value"), std::string::npos);
  EXPECT_NE(refusal("value.reward.adam_t", -1).find("'value.reward.adam_t'"), std::string::npos);
  // entry counts and sizes that overflow, under a valid checksum: refused by the reader, never
  // allocated or looped over
  const auto file_with_payload = [](const std::string& payload) {
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a, as the format specifies
    for (unsigned char ch : payload) h = (h ^ ch) * 1099511628211ULL;
    std::string file = "SAFERLCK";
    const std::uint32_t version = 1;
    const std::uint64_t length = payload.size();
    file.append(reinterpret_cast<const char*>(&version), 4).append(reinterpret_cast<const char*>(&length), 8);
    return file.append(payload).append(reinterpret_cast<const char*>(&h), 8);
  };
  const auto u64 = [](std::uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); };
  EXPECT_NE(message([&] { parse_checkpoint(file_with_payload(u64(~std::uint64_t{0} / 4)), "x"); }).find("entry count"),
            std::string::npos);
  EXPECT_NE(message([&] { parse_checkpoint(file_with_payload(u64(1) + u64(1) + "a" + u64(~std::uint64_t{0} / 4)), "x"); })
                .find("claims"),
            std::string::npos);
  EXPECT_NE(message([&] { parse_checkpoint(file_with_payload(u64(1) + u64(~std::uint64_t{0} - 3)), "x"); })
                .find("name runs past the end"),
            std::string::npos);
  // an empty entry (the algorithm state of CPO) reads back without touching a null pointer
  CheckpointData with_empty;
  with_empty["empty"] = Eigen::VectorXd();
  write_checkpoint(path, with_empty);
  EXPECT_EQ(checkpoint_of(dir).at("empty").size(), 0);
  fs::remove_all(dir);
}

// Tests config files read as YAML once: the env is found however the key is written; duplicated
// keys, several documents, a directory, infinite values and absurd sizes are refused by name;
// numbers are written exactly; the precedence defaults < file < flags < --set.
TEST(Files, ConfigIsParsedOnceAndExactly) {
  for (const std::string text : {"env : AntCircle\n", "\"env\": AntCircle\n", "{env: AntCircle}\n"}) {
    ConfigSources s{"c.yaml", text, {}, {}};
    const TrainConfig c = resolve_config(s);
    EXPECT_EQ(c.env, "AntCircle") << text;
    EXPECT_EQ(c.batch_size, 100000) << "the env's defaults: " << text;
  }
  const auto refused = [](const std::string& text) { return message([&] { resolve_config({"c.yaml", text, {}, {}}); }); };
  EXPECT_NE(refused("gamma: 0.9\ngamma: 0.8\n").find("c.yaml: key 'gamma' appears twice"), std::string::npos);
  EXPECT_NE(refused("gamma: 0.9\n---\ngamma: 0.8\n").find("2 YAML documents"), std::string::npos);
  EXPECT_NE(refused("gamma: 0.9\n...\ngamma: 0.8\n").find("2 YAML documents"), std::string::npos);
  EXPECT_EQ(resolve_config({"c.yaml", "# a comment\n---\ngamma: 0.9\n...\n", {}, {}}).gamma, 0.9);
  // found by the fuzzer: a text yaml-cpp's LoadAll never returned from
  EXPECT_NE(refused(", a\n").find("c.yaml"), std::string::npos);
  for (const std::string key : {"cost_limit", "shaping_alpha", "pdo_nu0", "pdo_lr", "fpo_penalty", "value_l2"})
    for (const std::string inf : {".inf", ".nan", "-.inf"})
      EXPECT_NE(refused(key + ": " + inf + "\n").find("c.yaml: " + key + ":"), std::string::npos) << key << inf;
  EXPECT_NE(refused("policy_hidden: [100000000]\n").find("policy_hidden: every entry must be in [1, 65536]"),
            std::string::npos);
  EXPECT_NE(refused("batch_size: 1000000000000\n").find("GiB"), std::string::npos);
  EXPECT_NE(refused("fit_precision: half\n").find("fit_precision: 'half' is not one of double, float"),
            std::string::npos) << refused("fit_precision: half\n");
  EXPECT_EQ(resolve_config({"c.yaml", "fit_precision: float\n", {}, {}}).fit_precision, Precision::float32);
  EXPECT_EQ(default_config("PointCircle").fit_precision, Precision::float64);
  EXPECT_NE(refused("fvp_precision: half\n").find("fvp_precision: 'half' is not one of double, float"),
            std::string::npos) << refused("fvp_precision: half\n");
  EXPECT_EQ(resolve_config({"c.yaml", "fvp_precision: float\n", {}, {}}).fvp_precision, Precision::float32);
  EXPECT_EQ(default_config("PointCircle").fvp_precision, Precision::float64);
  const std::string dir = temp_dir("config-dir");
  fs::create_directories(dir);
  EXPECT_NE(message([&] { config_file_text(dir); }).find("is not a file"), std::string::npos);
  fs::remove_all(dir);
  // flags and --set alike: a negative seed is refused by the flag's name, a tiny limit kept exactly
  EXPECT_NE(message([&] { resolve_config({"", "", {{"--seed", "seed", "-1"}}, {}}); }).find("--seed: seed:"),
            std::string::npos);
  const TrainConfig tiny = resolve_config({"", "", {{"--cost-limit", "cost_limit", "[1e-7]"}}, {}});
  EXPECT_EQ(tiny.cost_limit.at(0), 1e-7);
  TrainConfig back = default_config("PointCircle");
  apply_yaml(back, to_yaml(tiny), "round trip");
  EXPECT_EQ(back.cost_limit.at(0), 1e-7);
  EXPECT_NE(to_yaml(tiny).find("cost_limit: [1e-07]"), std::string::npos) << to_yaml(tiny);
  // precedence: the file's value over the default, the flag's over the file's, --set's over both
  ConfigSources layered{"c.yaml", "gamma: 0.9\nseed: 5\nlambda: 0.5\n", {{"--seed", "seed", "6"}},
                        {{"--set", "seed", "7"}}};
  const TrainConfig c = resolve_config(layered);
  EXPECT_EQ(c.gamma, 0.9);
  EXPECT_EQ(c.gae_lambda, 0.5);  // read under its older name
  EXPECT_EQ(c.seed, 7u);
  layered.sets.clear();
  EXPECT_EQ(resolve_config(layered).seed, 6u);
  EXPECT_EQ(resolve_config({"", "", {{"--env", "env", "AntCircle"}}, {{"--set", "env", "PointGather"}}}).cost_limit.at(0),
            0.1);
}

// Tests the one reader of saferl's CSV files: fields by column name, empty fields and absent
// columns as NaN, a trailing empty field kept, a field that is not a number named with its row
// and column, Windows line ends refused, and the trainer's whole-row check on progress rows, and the latest row past empty ones.
TEST(Csv, TablesAreReadByColumnName) {
  EXPECT_EQ(split_csv_line("a,,b,"), (std::vector<std::string>{"a", "", "b", ""}));
  EXPECT_TRUE(split_csv_line("").empty());
  const CsvTable t("iteration,kl,policy_hash\n1,0.5,00ff\n2,,ab\n3,x,zz\n\n", "p.csv");
  EXPECT_EQ(t.rows(), 4u);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"iteration", "kl", "policy_hash"}));
  EXPECT_EQ(t.number(0, "kl"), 0.5);
  EXPECT_TRUE(std::isnan(t.number(1, "kl")));
  EXPECT_TRUE(std::isnan(t.number(0, "absent")));
  EXPECT_EQ(t.text(1, "policy_hash"), "ab");
  EXPECT_EQ(t.column("absent"), CsvTable::npos);
  EXPECT_NE(testing::error_message<std::runtime_error>([&] { t.number(2, "kl"); }).find("p.csv: row 3, column kl: 'x'"),
            std::string::npos);
  EXPECT_EQ(progress_row_defect(t, 0), "");
  EXPECT_EQ(progress_row_defect(t, 1), "");
  EXPECT_EQ(progress_row_defect(t, 2), "has 'x' in its kl column");
  EXPECT_EQ(progress_row_defect(t, 3), "has 0 fields for its header's 3 (cut short)");
  EXPECT_EQ(progress_rows(t), 3u);
  EXPECT_EQ(last_progress_row(t), std::optional<std::size_t>(2));
  EXPECT_EQ(last_progress_row(CsvTable("iteration\n\n\n", "e.csv")), std::nullopt);
  EXPECT_EQ(last_progress_row(CsvTable("iteration\n1\n\n2\n\n", "g.csv")), std::optional<std::size_t>(2));
  const CsvTable hash("policy_hash\nzz\n", "h.csv");
  EXPECT_EQ(progress_row_defect(hash, 0), "has 'zz' in its policy_hash column");
  EXPECT_NE(testing::error_message<std::invalid_argument>([] { CsvTable("a,b\r\n1,2\r\n", "w.csv"); })
                .find("w.csv has Windows line ends"),
            std::string::npos);
}

// Tests that every environment's default copies split its batch into whole episodes, up to 1% of
// a copy's share: a copy restarts every iteration, so the steps of an episode it never finishes
// are only ever beginnings, and they would weigh early time steps more than late ones in g and b.
TEST(Defaults, CopiesSplitTheBatchIntoWholeEpisodes) {
  for (const std::string& name : env_names()) {
    const TrainConfig c = default_config(name);
    const std::int64_t share = c.batch_size / c.envs, episode = env_spec(name).max_episode_steps;
    EXPECT_LE(static_cast<double>(share % episode), 0.01 * static_cast<double>(share))
        << name << ": " << c.envs << " copies of " << share << " steps, episodes of " << episode;
  }
}

}  // namespace
}  // namespace saferl
