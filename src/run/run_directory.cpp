#include "saferl/run/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "saferl/io/files.hpp"
#include "saferl/run/checkpoint.hpp"

namespace saferl {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int error) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(error));
}

}  // namespace

DirectoryLock::DirectoryLock(const std::string& directory) {
  const std::string path = (fs::path(directory) / kLockFile).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw std::runtime_error("cannot lock the run directory: " + path +
                             " is a symbolic link (a run's lock is its own file; remove the link)");
  if (fd_ < 0) fail("cannot lock the run directory: cannot open", path, errno);
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot lock the run directory: " + path + " is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof(pid) - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK) {
      std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string("?");
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw std::runtime_error("run directory " + directory + " is in use by process " + holder +
                               " (another saferl trains in it); wait for it or stop it");
    }
    fail("cannot lock the run directory", directory, e);
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // the lock holds without the pid in it; a second process is told "?"
  }
}

void DirectoryLock::verify(const std::string& directory) const {
  const std::string path = (fs::path(directory) / kLockFile).string();
  struct stat held {}, now {};
  const bool same = ::fstat(fd_, &held) == 0 && ::lstat(path.c_str(), &now) == 0 && held.st_dev == now.st_dev &&
                    held.st_ino == now.st_ino;
  if (!same)
    throw std::runtime_error(path + " was removed or replaced while this process trained in " + directory +
                             ": stopping, so that no second process trains the same run (the last checkpoint is "
                             "intact; resume with --resume " + directory + ")");
}

bool is_run_file_name(const std::string& name) {
  for (const char* n : {kRunConfigFile, kProgressFile, kCheckpointFile, kLockFile, kTensorBoardFile})
    if (name == n) return true;
  return false;
}

bool is_run_directory(const std::string& directory) {
  std::error_code ec;
  for (const char* n : {kRunConfigFile, kProgressFile, kCheckpointFile})
    if (fs::exists(fs::path(directory) / n, ec)) return true;
  return false;
}

void check_output_path(const std::string& path, const std::string& option) {
  if (path.empty()) throw std::invalid_argument(option + " is empty: name the file to write");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::invalid_argument(option + " " + path + " is a directory: name the file to write");
  const fs::path target = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::path parent = (ec ? fs::path(path) : target).parent_path();
  const std::string name = (ec ? fs::path(path) : target).filename().string();
  if (is_run_file_name(name) && is_run_directory(parent.empty() ? "." : parent.string()))
    throw std::invalid_argument(option + " " + path + " is the run directory's own " + name +
                                ": writing it would destroy the run; choose another file name");
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock; the file stays (removing it would race)
}

TrainConfig parse_run_config(const std::string& text, const std::string& path) {
  // the env decides the defaults the file's keys override
  TrainConfig probe;
  apply_yaml(probe, text, path);
  TrainConfig config = default_config(probe.env);
  apply_yaml(config, text, path);
  // a run's own file holds every key saferl wrote: a missing one is damage, never a default
  const std::vector<std::string> missing = missing_run_keys(text, config);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 8; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 8) list += ", ... (" + std::to_string(missing.size()) + " in all)";
    throw std::invalid_argument(path + " lacks keys saferl writes (" + list + "): the run's config is damaged "
                                "(emptied or cut short); restore it from a copy before resuming or evaluating");
  }
  validate(config);
  return config;
}

TrainConfig read_run_config(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / kRunConfigFile).string();
  return parse_run_config(read_file(path), path);
}

void check_checkpoint_counters(int iteration, std::int64_t env_steps, const TrainConfig& config, const std::string& path,
                               bool within_iterations) {
  if (within_iterations && iteration > config.iterations)
    throw std::runtime_error(path + " is at iteration " + std::to_string(iteration) + ", past the run's " +
                             std::to_string(config.iterations) + " (config.yaml): the two do not belong together");
  if (env_steps != static_cast<std::int64_t>(iteration) * config.batch_size)
    throw std::runtime_error(path + " counts " + std::to_string(env_steps) + " environment steps at iteration " +
                             std::to_string(iteration) + " of batch_size " + std::to_string(config.batch_size) +
                             ": it is damaged, or not this run's");
}

TrainedPolicy load_trained_policy(const std::string& run_dir) {
  TrainedPolicy out;
  out.config = read_run_config(run_dir);
  const EnvSpec spec = run_env_spec(out.config);
  const CheckpointData data = read_checkpoint((fs::path(run_dir) / kCheckpointFile).string());
  out.policy = std::make_unique<GaussianPolicy>(GaussianPolicySpec{spec.observation_size, spec.action_size,
                                                                   out.config.policy_hidden,
                                                                   out.config.activation,
                                                                   out.config.initial_std});
  out.policy->set_parameters(checkpoint_finite(data, "policy", out.policy->parameter_count()));
  out.normalizer = ObservationNormalizer(spec.observation_size, ObservationNormalizer::kDefaultClip, out.config.observation_std_floor);
  out.normalizer.set_state(checkpoint_finite(data, "normalizer.mean", spec.observation_size),
                           checkpoint_finite(data, "normalizer.variance", spec.observation_size, true),
                           checkpoint_finite(data, "normalizer.count", 1, true)(0));
  out.iteration = static_cast<int>(checkpoint_integer(data, "iteration", 0, 1000000000));
  check_checkpoint_counters(out.iteration, checkpoint_integer(data, "env_steps", 0, kCheckpointMaxCounter), out.config,
                            (fs::path(run_dir) / kCheckpointFile).string(), true);
  return out;
}

}  // namespace saferl
