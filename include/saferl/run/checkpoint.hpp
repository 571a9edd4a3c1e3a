#pragma once
// Checkpoint files: named arrays of doubles, with a magic number, a version, the payload length
// and a 64-bit FNV-1a checksum. Written atomically (a temporary file, flushed to disk, then
// renamed over the old one); read whole and verified before anything is used, so a truncated or
// corrupt file is an error and never half-loaded.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>

namespace saferl {

using CheckpointData = std::map<std::string, Eigen::VectorXd>;

// the largest counter a checkpoint holds (steps, Adam's t): whole numbers a double holds exactly
inline constexpr std::int64_t kCheckpointMaxCounter = std::int64_t{1} << 53;

void write_checkpoint(const std::string& path, const CheckpointData& data);
// throws std::runtime_error naming the file and what is wrong with it
CheckpointData read_checkpoint(const std::string& path);
// the same from a checkpoint file's bytes; `source` names it in error messages
CheckpointData parse_checkpoint(const std::string& bytes, const std::string& source);

// the entry `name`, with `size` values (size < 0: any); throws naming the entry when missing or wrong
const Eigen::VectorXd& checkpoint_entry(const CheckpointData& data, const std::string& name, Eigen::Index size = -1);

// the same, and every value finite (and >= 0 when non_negative); throws naming the entry
const Eigen::VectorXd& checkpoint_finite(const CheckpointData& data, const std::string& name, Eigen::Index size,
                                         bool non_negative = false);
// a one-value entry holding a whole number in [low, high]; throws naming the entry otherwise
std::int64_t checkpoint_integer(const CheckpointData& data, const std::string& name, std::int64_t low, std::int64_t high);

// FNV-1a of a parameter vector's bytes, for logs: equal runs print equal hashes
std::uint64_t parameter_hash(const Eigen::VectorXd& parameters);

}  // namespace saferl
