#pragma once
// What a run leaves on disk and reading it back: the run directory (its files, its lock), its
// resolved config.yaml and the trained policy in its checkpoint. The trainer writes them; eval,
// rollout, render, export and Python's load read them here, without a trainer.

#include <memory>
#include <string>

#include "saferl/config/config.hpp"
#include "saferl/nn/gaussian_policy.hpp"
#include "saferl/rl/normalizer.hpp"

namespace saferl {

// a run directory's files, by name
inline constexpr const char* kRunConfigFile = "config.yaml";
inline constexpr const char* kProgressFile = "progress.csv";
inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kLockFile = "lock";
// TensorBoard finds event files by the "tfevents" in their name
inline constexpr const char* kTensorBoardFile = "events.out.tfevents.saferl";

// An advisory lock (flock) on DIR/lock, which holds the holder's pid, for as long as the object
// lives. A second process gets std::runtime_error naming the directory and the holder's pid.
// The lock is the directory's own file: a symbolic link there is refused, never followed.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& directory);
  ~DirectoryLock();
  // throws std::runtime_error when DIR/lock is no longer the file this object locked (removed,
  // or replaced): another process may then lock the directory and train in it too
  void verify(const std::string& directory) const;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// The files of a run directory that saferl writes and reads back (kRunFiles); a run directory is
// one holding config.yaml, progress.csv or checkpoint.bin.
bool is_run_file_name(const std::string& name);
bool is_run_directory(const std::string& directory);

// Checks a file a command is about to write (`option` names where it came from, e.g. "--out"):
// a name, not a directory, and not one of a run directory's own files (an export, a rollout or a
// plot written over a run's checkpoint or progress.csv would destroy the run). Throws
// std::invalid_argument saying which.
void check_output_path(const std::string& path, const std::string& option);

// reads and validates a run directory's config.yaml
TrainConfig read_run_config(const std::string& run_dir);
// the same from the file's text; `path` names it in error messages
TrainConfig parse_run_config(const std::string& text, const std::string& path);

// a checkpoint's counters as saferl writes them: env_steps the iterations' batches and, when
// within_iterations, at most the run's iterations; throws std::runtime_error naming `path`
void check_checkpoint_counters(int iteration, std::int64_t env_steps, const TrainConfig& config, const std::string& path,
                               bool within_iterations);

// a trained policy and its observation normaliser, read from a run directory's checkpoint
struct TrainedPolicy {
  TrainConfig config;
  std::unique_ptr<GaussianPolicy> policy;
  ObservationNormalizer normalizer;
  int iteration = 0;
};
TrainedPolicy load_trained_policy(const std::string& run_dir);

}  // namespace saferl
