// `saferl sweep`: the plan (which runs x seeds to train, start or resume, and the settings check)
// and the loop that shows them, with one launcher that runs the trainings: processes on this
// machine, or tasks on a Ray cluster (python -m saferl.ray_sweep, python/saferl/ray_sweep.py).
#include "experiment_commands.hpp"

#include "progress_bar.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <saferl/config/experiment.hpp>
#include <saferl/io/files.hpp>
#include <saferl/run/checkpoint.hpp>
#include <saferl/train/trainer.hpp>

extern char** environ;

namespace saferl::cli {
namespace fs = std::filesystem;

namespace {

// one training of a sweep: a run of the file at one seed
struct Job {
  std::string dir;
  std::vector<std::string> fresh;   // saferl's arguments that start it
  std::vector<std::string> resume;  // and those that resume it from its checkpoint
  int start = 0, target = 0;        // iterations done before the sweep, and to do
  int cpus = 1;                     // its threads: the CPUs it asks of a Ray cluster
};

// the arguments that carry a job on from where its directory is now
const std::vector<std::string>& job_arguments(const Job& job) {
  return fs::exists(fs::path(job.dir) / "checkpoint.bin") ? job.resume : job.fresh;
}

// iterations already done by a run directory (0 when it has no checkpoint)
int done_iterations(const std::string& dir) {
  const fs::path ck = fs::path(dir) / "checkpoint.bin";
  if (!fs::exists(ck)) return 0;
  return static_cast<int>(checkpoint_entry(read_checkpoint(ck.string()), "iteration", 1)(0));
}

// the keys whose values differ between two configs' YAML (iterations and threads aside: a longer
// budget resumes a run, and threads change no result)
std::vector<std::string> changed_settings(TrainConfig a, TrainConfig b) {
  a.iterations = b.iterations;
  a.threads = b.threads;
  a.preset = b.preset;  // a source of values, not a setting: the values it gave are compared
  std::stringstream ya(to_yaml(a)), yb(to_yaml(b));
  std::vector<std::string> changed;
  for (std::string la, lb; std::getline(ya, la) && std::getline(yb, lb);)
    if (la != lb) changed.push_back(la.substr(0, la.find(':')));
  return changed;
}

struct Plan {
  std::string name;
  std::vector<Job> jobs;
  int skipped = 0;  // runs already finished
};

// Every run x seed of the file that is not finished, each configuration validated and each
// existing run directory checked against it, before any training starts.
Plan plan_sweep(const SweepOptions& o) {
  for (const std::string& a : o.set)
    if (parse_set(a).key == "seed")
      throw std::invalid_argument("--set " + a + ": a sweep trains each run once per seed of --seeds N (0..N-1); "
                                  "seed is not one of its --set keys");
  const Experiment experiment = parse_experiment(read_file(o.file), o.file);
  Plan plan{experiment.name, {}, 0};
  std::vector<std::string> labels;
  for (const ExperimentRun& run : experiment.runs) labels.push_back(run.label);
  for (const std::string& wanted : o.only)
    if (std::find(labels.begin(), labels.end(), wanted) == labels.end()) {
      std::string known;
      for (const std::string& l : labels) known += (known.empty() ? "" : ", ") + l;
      throw std::invalid_argument("--only " + wanted + ": " + o.file + " has no run of that name (its runs: " + known + ")");
    }
  const std::vector<std::string> common{"saferl", "train", "--quiet", "--threads", "1"};
  for (const ExperimentRun& run : experiment.runs) {
    const std::string& label = run.label;
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), label) == o.only.end()) continue;
    // the file's keys, the run's own, then --set last: the precedence of train
    ConfigSources sources;
    sources.flags = run.keys;
    for (const std::string& a : o.set) sources.sets.push_back(parse_set(a));
    std::vector<std::string> keys;
    for (const auto* list : {&sources.flags, &sources.sets})
      for (const ConfigAssignment& a : *list) keys.push_back(a.key + "=" + a.value);
    for (int seed = 0; seed < o.seeds; ++seed) {
      const std::string dir = (fs::path(o.out) / plan.name / (label + "-seed" + std::to_string(seed))).string();
      // the whole configuration, as the training will resolve it (its --threads 1 first)
      ConfigSources seeded = sources;
      seeded.flags.push_back({"--seeds", "seed", std::to_string(seed)});
      seeded.flags.insert(seeded.flags.begin(), {"--threads", "threads", "1"});
      const TrainConfig config = resolve_config(seeded);
      Job job{dir, common, common, 0, config.iterations, std::max(1, config.threads)};
      job.fresh.insert(job.fresh.end(), {"--out", dir, "--seed", std::to_string(seed)});
      for (const std::string& k : keys) job.fresh.insert(job.fresh.end(), {"--set", k});
      job.resume.insert(job.resume.end(), {"--resume", dir, "--iterations", std::to_string(config.iterations)});
      if (fs::exists(dir)) {
        if (!fs::exists(fs::path(dir) / "checkpoint.bin"))
          throw std::invalid_argument(dir + " exists but holds no checkpoint: it is not a saferl run (or one an older "
                                      "version left before its first checkpoint); remove it to start that run again");
        const std::vector<std::string> changed = changed_settings(read_run_config(dir), config);
        if (!changed.empty()) {
          std::string list;
          for (const std::string& k : changed) list += (list.empty() ? "" : ", ") + k;
          throw std::invalid_argument(dir + " was trained with other settings than " + o.file + " now gives (" + list +
                                      "): restore the file, or remove the run directory to train it anew");
        }
        job.start = done_iterations(dir);
        if (job.start >= config.iterations) {
          ++plan.skipped;
          continue;
        }
      }
      plan.jobs.push_back(job);
    }
  }
  return plan;
}

// the last non-empty line of a log, or why there is none
std::string log_tail(const std::string& log) {
  std::error_code ec;
  if (!fs::exists(log, ec)) return "its log " + log + " was not written";
  if (!fs::is_regular_file(log, ec)) return "its log " + log + " is not a file";
  if (fs::file_size(log, ec) == 0) return "its log " + log + " is empty (is the disk full?)";
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last + " (" + log + ")";
}

// What happened to a job, as a launcher tells it.
struct LaunchEvent {
  enum class Kind { started, note, finished, failed, stopped } kind;
  std::size_t job = 0;
  std::string detail;  // started: where ("" on this machine); note: what to know; failed: how
};

// What runs a sweep's trainings. The loop starts jobs while `can_start()`, and learns of them
// only from events; `stop()` asks every training started to stop with a checkpoint, and events
// follow until `idle()`.
class Launcher {
 public:
  virtual ~Launcher() = default;
  virtual std::string where() const = 0;  // for the first line: "2 at a time", "on the Ray cluster at ..."
  virtual int parallel() const = 0;       // runs at once, for the time estimate
  virtual bool can_start() const = 0;
  virtual void start(std::size_t i, const Job& job) = 0;
  virtual std::vector<LaunchEvent> events(int wait_ms) = 0;
  virtual void stop() = 0;
  virtual bool idle() const = 0;
};

// A sweep's trainings belong to it: each runs in a process group of its own (a terminal's Ctrl-C
// reaches the sweep alone, which forwards one SIGTERM to each, so that each finishes its
// iteration and writes a checkpoint), and is told, by SAFERL_SWEEP_PARENT, to stop the same way
// should the sweep itself end without forwarding (killed).
class LocalLauncher final : public Launcher {
 public:
  explicit LocalLauncher(int parallel) : parallel_(parallel) {}
  std::string where() const override { return std::to_string(parallel_) + " at a time"; }
  int parallel() const override { return parallel_; }
  bool can_start() const override { return static_cast<int>(running_.size()) < parallel_; }
  bool idle() const override { return running_.empty(); }

  void start(std::size_t i, const Job& job) override {
    running_[spawn(job_arguments(job), job.dir + ".log", job.dir)] = i;
    pending_.push_back({LaunchEvent::Kind::started, i, ""});
  }

  std::vector<LaunchEvent> events(int wait_ms) override {
    std::vector<LaunchEvent> out;
    out.swap(pending_);
    int status = 0;
    const pid_t pid = running_.empty() ? 0 : ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const auto it = running_.find(pid);
      if (it == running_.end()) return out;
      const std::size_t i = it->second;
      running_.erase(it);
      if (stopping_) {
        out.push_back({LaunchEvent::Kind::stopped, i, ""});
      } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        out.push_back({LaunchEvent::Kind::finished, i, ""});
      } else {
        out.push_back({LaunchEvent::Kind::failed, i,
                       WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                         : std::string("signal ") + strsignal(WTERMSIG(status))});
      }
    } else if (out.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
    }
    return out;
  }

  void stop() override {
    stopping_ = true;
    for (const auto& [pid, i] : running_) ::kill(pid, SIGTERM);
  }

 private:
  static pid_t spawn(const std::vector<std::string>& args, const std::string& log, const std::string& label) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e)
      if (std::strncmp(*e, "SAFERL_SWEEP_PARENT=", 20) != 0) environment.emplace_back(*e);
    environment.push_back("SAFERL_SWEEP_PARENT=" + std::to_string(::getpid()));
    std::vector<char*> envp;
    for (std::string& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    pid_t pid;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attributes, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (rc != 0)
      throw std::runtime_error("cannot start the training of " + label + ": " + std::strerror(rc) +
                               " (the runs already started are stopped with a checkpoint)");
    return pid;
  }

  int parallel_;
  bool stopping_ = false;
  std::map<pid_t, std::size_t> running_;  // a process's job
  std::vector<LaunchEvent> pending_;
};

// a string as a JSON string literal (bytes that are not UTF-8 pass as they are: the driver reads
// its input with Python's surrogateescape, and so gets back the same bytes for a path)
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof(escape), "\\u%04x", u);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_strings(const std::vector<std::string>& list) {
  std::string out = "[";
  for (std::size_t i = 0; i < list.size(); ++i) out += (i ? "," : "") + json_string(list[i]);
  return out + "]";
}

// The trainings as tasks of a Ray cluster, through a driver in Python (saferl.ray_sweep) that
// connects to it. The protocol, a line each way: this side writes each job as a JSON object, and
// "stop"; the driver answers "ready<TAB>CPUs<TAB>nodes<TAB>address" once, then "started<TAB>job<TAB>
// node", "note<TAB>job<TAB>text", "finished<TAB>job<TAB>exit status", "failed<TAB>job<TAB>why",
// "stopped<TAB>job", and "error<TAB>why" when it cannot go on. Every run directory, log and the saferl executable are
// named as this process sees them, with its working directory: the nodes see the same paths (a
// shared file system, docs/cluster.md).
class RayLauncher final : public Launcher {
 public:
  RayLauncher(const std::string& address, const std::string& driver_log) : driver_log_(driver_log) {
    const char* python_env = std::getenv("SAFERL_PYTHON");
    const std::string python = python_env != nullptr && *python_env != '\0' ? python_env : "python3";
    int to_driver[2], from_driver[2];
    if (::pipe2(to_driver, O_CLOEXEC) != 0 || ::pipe2(from_driver, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("cannot start the Ray driver: pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_driver[0], 0);
    posix_spawn_file_actions_adddup2(&actions, from_driver[1], 1);
    posix_spawn_file_actions_addopen(&actions, 2, driver_log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    // its own process group: a terminal's Ctrl-C reaches the sweep, which sends "stop"
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    std::vector<std::string> args{python, "-m", "saferl.ray_sweep"};
    if (!address.empty()) args.insert(args.end(), {"--address", address});
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, python.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    ::close(to_driver[0]);
    ::close(from_driver[1]);
    to_ = to_driver[1];
    from_ = from_driver[0];
    if (rc != 0) {
      ::close(to_);
      ::close(from_);
      throw std::runtime_error("cannot start the Ray driver " + python + " -m saferl.ray_sweep: " + std::strerror(rc) +
                               " (SAFERL_PYTHON names the Python with saferl and Ray: pip install 'saferl[ray]')");
    }
    std::string line;
    const std::vector<std::string> f = read_line(line, -1) ? fields(line) : std::vector<std::string>{};
    if (f.size() < 4 || f[0] != "ready") {
      const std::string why = f.size() >= 2 && f[0] == "error" ? f[1] : ended();
      finish();
      throw std::runtime_error("--launcher ray: " + why);
    }
    cpus_ = std::atoi(f[1].c_str());
    nodes_ = std::atoi(f[2].c_str());
    address_ = f[3];
    char here[4096];
    if (::getcwd(here, sizeof(here)) == nullptr) throw std::runtime_error("--launcher ray: cannot read the working directory");
    cwd_ = here;
    exe_ = fs::read_symlink("/proc/self/exe").string();
  }
  ~RayLauncher() override { finish(); }

  std::string where() const override {
    return "on the Ray cluster at " + address_ + " (" + std::to_string(cpus_) + " CPUs on " + std::to_string(nodes_) +
           (nodes_ == 1 ? " node)" : " nodes)");
  }
  int parallel() const override { return std::max(1, cpus_ / std::max(1, cpus_per_run_)); }
  bool can_start() const override { return !stopping_; }  // the cluster queues them
  bool idle() const override { return submitted_.empty(); }

  void start(std::size_t i, const Job& job) override {
    cpus_per_run_ = std::max(cpus_per_run_, job.cpus);
    const std::string line = "{\"job\":" + std::to_string(i) + ",\"dir\":" + json_string(job.dir) +
                             ",\"log\":" + json_string(job.dir + ".log") + ",\"cwd\":" + json_string(cwd_) +
                             ",\"exe\":" + json_string(exe_) + ",\"cpus\":" + std::to_string(job.cpus) +
                             ",\"fresh\":" + json_strings(job.fresh) + ",\"resume\":" + json_strings(job.resume) + "}\n";
    send(line);
    submitted_.insert(i);
  }

  std::vector<LaunchEvent> events(int wait_ms) override {
    std::vector<LaunchEvent> out;
    std::string line;
    int wait = wait_ms;
    while (read_line(line, wait)) {
      wait = 0;
      const std::vector<std::string> f = fields(line);
      if (f.empty()) continue;
      if (f[0] == "error") throw std::runtime_error(lost(f.size() > 1 ? f[1] : line));
      const std::set<std::string> kinds{"started", "note", "finished", "failed", "stopped"};
      if (f.size() < 2 || kinds.count(f[0]) == 0 || f[1].empty() || f[1].find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error("the Ray driver said what it should not: '" + line + "'");
      const auto i = static_cast<std::size_t>(std::stoul(f[1]));
      if (submitted_.count(i) == 0) throw std::runtime_error("the Ray driver named a job it was not given: '" + line + "'");
      const std::string detail = f.size() > 2 ? f[2] : "";
      if (f[0] == "started" || f[0] == "note") {
        out.push_back({f[0] == "started" ? LaunchEvent::Kind::started : LaunchEvent::Kind::note, i, detail});
        continue;
      }
      submitted_.erase(i);
      if (f[0] == "stopped")
        out.push_back({LaunchEvent::Kind::stopped, i, ""});
      else if (f[0] == "finished" && detail == "0")
        out.push_back({stopping_ ? LaunchEvent::Kind::stopped : LaunchEvent::Kind::finished, i, ""});
      else if (f[0] == "finished")
        out.push_back({stopping_ ? LaunchEvent::Kind::stopped : LaunchEvent::Kind::failed, i, "exit status " + detail});
      else
        out.push_back({LaunchEvent::Kind::failed, i, detail});
    }
    if (eof_ && !submitted_.empty()) throw std::runtime_error(lost(ended()));
    return out;
  }

  void stop() override {
    stopping_ = true;
    if (!eof_) send("stop\n");
  }

 private:
  // the driver's fields, its last one free text
  static std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, '\t');) f.push_back(field);
    return f;
  }

  // a whole line from the driver within wait_ms (-1: until one comes or it ends)
  bool read_line(std::string& line, int wait_ms) {
    for (;;) {
      if (const std::size_t end = buffer_.find('\n'); end != std::string::npos) {
        line = buffer_.substr(0, end);
        buffer_.erase(0, end + 1);
        return true;
      }
      if (eof_) return false;
      pollfd p{from_, POLLIN, 0};
      const int ready = ::poll(&p, 1, wait_ms);
      if (ready < 0 && errno == EINTR) {
        if (wait_ms >= 0) return false;
        continue;
      }
      if (ready <= 0) return false;
      char chunk[4096];
      const ssize_t n = ::read(from_, chunk, sizeof(chunk));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        eof_ = true;
        continue;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  void send(const std::string& text) {
    std::size_t sent = 0;
    while (sent < text.size()) {
      const ssize_t n = ::write(to_, text.data() + sent, text.size() - sent);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(lost(ended()));
      sent += static_cast<std::size_t>(n);
    }
  }

  std::string ended() {
    finish();
    std::string how = "the Ray driver ended";
    if (WIFEXITED(status_)) how += " with exit status " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) how += std::string(" by signal ") + strsignal(WTERMSIG(status_));
    return how + ": " + log_tail(driver_log_);
  }

  std::string lost(const std::string& why) const {
    return "the sweep lost its Ray cluster: " + why +
           "; the runs keep their checkpoints: run the same sweep again (on a cluster that is up) to resume them";
  }

  // closes the pipes and waits for the driver (its stdin at end: it stops what it started)
  void finish() {
    if (to_ >= 0) ::close(to_);
    to_ = -1;
    if (pid_ > 0) {
      while (::waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {}
      pid_ = -1;
    }
    if (from_ >= 0) ::close(from_);
    from_ = -1;
    eof_ = true;
  }

  std::string driver_log_, address_, cwd_, exe_, buffer_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1, status_ = 0, cpus_ = 0, nodes_ = 0, cpus_per_run_ = 1;
  bool eof_ = false, stopping_ = false;
  std::set<std::size_t> submitted_;  // jobs the driver has not yet said the end of
};

// the sweep's stop request (SIGINT, SIGTERM, SIGHUP), forwarded to its trainings
std::atomic<int> sweep_signal{0};
extern "C" void on_sweep_signal(int signal) { sweep_signal.store(signal); }

}  // namespace

int run_sweep(const SweepOptions& o) {
  if (o.seeds < 1) throw std::invalid_argument("--seeds must be >= 1");
  if (o.jobs < 0) throw std::invalid_argument("--jobs must be >= 1 (0: one per core)");
  if (o.launcher != "local" && o.launcher != "ray")
    throw std::invalid_argument("--launcher " + o.launcher + ": local (processes on this machine) or ray (a Ray cluster)");
  if (o.launcher == "local" && !o.address.empty())
    throw std::invalid_argument("--address " + o.address + " is a Ray cluster's: add --launcher ray");
  if (o.launcher == "ray" && o.jobs != 0)
    throw std::invalid_argument("--jobs is the local launcher's: a Ray cluster runs as many at once as its CPUs hold");
  const Plan plan = plan_sweep(o);
  const std::string& name = plan.name;
  const std::vector<Job>& jobs = plan.jobs;
  std::unique_ptr<Launcher> launcher;
  if (o.launcher == "ray") {
    if (jobs.empty()) {
      std::printf("%s: 0 run(s) to do, %d already finished\n", name.c_str(), plan.skipped);
      return 0;
    }
    fs::create_directories(fs::path(o.out) / name);
    launcher = std::make_unique<RayLauncher>(o.address, (fs::path(o.out) / name / "ray-driver.log").string());
  } else {
    launcher = std::make_unique<LocalLauncher>(o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  }
  std::printf("%s: %zu run(s) to do, %d already finished, %s\n", name.c_str(), jobs.size(), plan.skipped,
              launcher->where().c_str());
  // each run's state for the status block: redrawn every second on a terminal, printed every
  // --status-every seconds elsewhere
  std::vector<SweepRun> runs(jobs.size());
  std::vector<std::chrono::steady_clock::time_point> started(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i)
    runs[i] = SweepRun{fs::path(jobs[i].dir).filename().string(), SweepRun::State::queued, jobs[i].start,
                       jobs[i].start, jobs[i].target, 0.0};
  const bool live = stdout_is_terminal();
  const double every = live ? 1.0 : o.status_every;
  int drawn = 0;  // lines of the live block on the screen
  const auto clear = [&] {
    if (drawn > 0) std::printf("\x1b[%dA\x1b[J", drawn);
    drawn = 0;
  };
  const auto show = [&] {
    const auto now = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (runs[i].state == SweepRun::State::running) {
        runs[i].done = std::max(runs[i].start, progress_rows(jobs[i].dir));
        runs[i].elapsed_s = std::chrono::duration<double>(now - started[i]).count();
      }
    const std::vector<std::string> lines = sweep_status(runs, launcher->parallel(), live ? terminal_columns() : 0);
    for (const std::string& line : lines) std::printf("%s\n", line.c_str());
    if (live) drawn = static_cast<int>(lines.size());
    std::fflush(stdout);
  };
  // a launcher's event, told on its line
  int failures = 0;
  const auto handle = [&](const LaunchEvent& e) {
    const std::size_t i = e.job;
    clear();
    switch (e.kind) {
      case LaunchEvent::Kind::started:
        if (runs[i].state == SweepRun::State::running)
          std::printf("  restarted %s%s (its node was lost; from its checkpoint at iteration %d)\n", jobs[i].dir.c_str(),
                      e.detail.empty() ? "" : (" on " + e.detail).c_str(), done_iterations(jobs[i].dir));
        else
          std::printf("  started %s%s\n", jobs[i].dir.c_str(), e.detail.empty() ? "" : (" on " + e.detail).c_str());
        started[i] = std::chrono::steady_clock::now();
        runs[i].state = SweepRun::State::running;
        break;
      case LaunchEvent::Kind::note:
        std::printf("  %s: %s\n", jobs[i].dir.c_str(), e.detail.c_str());
        break;
      case LaunchEvent::Kind::finished:
        runs[i].state = SweepRun::State::finished;
        runs[i].done = progress_rows(jobs[i].dir);
        std::printf("  finished %s\n", jobs[i].dir.c_str());
        break;
      case LaunchEvent::Kind::failed:
        runs[i].state = SweepRun::State::failed;
        runs[i].done = progress_rows(jobs[i].dir);
        std::printf("  FAILED %s (%s): %s\n", jobs[i].dir.c_str(), e.detail.c_str(), log_tail(jobs[i].dir + ".log").c_str());
        ++failures;
        break;
      case LaunchEvent::Kind::stopped:
        if (runs[i].state == SweepRun::State::running)
          std::printf("  stopped %s at iteration %d\n", jobs[i].dir.c_str(), done_iterations(jobs[i].dir));
        runs[i].state = SweepRun::State::queued;
        break;
    }
    std::fflush(stdout);
  };
  struct sigaction action {};
  action.sa_handler = on_sweep_signal;
  sigemptyset(&action.sa_mask);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &action, nullptr);
  // stops every training started (each with a checkpoint at the end of its iteration) and waits
  const auto stop_all = [&](const std::string& why) {
    clear();
    const auto running = std::count_if(runs.begin(), runs.end(), [](const SweepRun& r) { return r.state == SweepRun::State::running; });
    std::printf("  %s: stopping %td running training(s), each with a checkpoint\n", why.c_str(), running);
    std::fflush(stdout);
    launcher->stop();
    while (!launcher->idle())
      for (const LaunchEvent& e : launcher->events(200)) handle(e);
    std::printf("%s: run the same sweep again to resume them\n", name.c_str());
    std::fflush(stdout);
  };
  std::size_t next = 0;
  auto last_status = std::chrono::steady_clock::now();
  while (next < jobs.size() || !launcher->idle()) {
    if (const int s = sweep_signal.load(); s != 0) {
      stop_all(std::string("signal ") + strsignal(s));
      return 128 + s;
    }
    while (next < jobs.size() && launcher->can_start()) {
      const std::size_t i = next++;
      fs::create_directories(fs::path(jobs[i].dir).parent_path());
      try {
        launcher->start(i, jobs[i]);
      } catch (const std::runtime_error&) {
        stop_all("a training could not start");
        throw;
      }
    }
    for (const LaunchEvent& e : launcher->events(200)) handle(e);
    const auto now = std::chrono::steady_clock::now();
    if (every > 0 && std::chrono::duration<double>(now - last_status).count() >= every) {
      clear();
      show();
      last_status = now;
    }
  }
  clear();
  return failures == 0 ? 0 : 1;
}

}  // namespace saferl::cli
