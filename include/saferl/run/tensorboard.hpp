#pragma once
// TensorBoard event files: a run directory's progress, one event per iteration, readable by
// TensorBoard (`tensorboard --logdir runs`) and by its Python reader. The messages are protocol
// buffers (Debian's protobuf; src/proto/tensorboard_event.proto holds the fields used,
// numbered as TensorBoard's schema numbers them); each is framed as a TFRecord: its length (8
// bytes, little-endian), the masked CRC-32C of those 8 bytes, the message, its masked CRC-32C
// (Boost.CRC computes the CRC).

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace saferl {

struct TensorBoardScalar {
  std::string tag;
  double value = 0.0;  // written as a 32-bit float (TensorBoard's simple_value)
};

// the TensorBoard tag of a progress.csv column: the column under a group, so that TensorBoard
// shows the groups as sections: episode/ (episode_*), progress/ (env_steps), critic/ (the value
// losses), time/ (time_*, steps_per_second), update/ (the rest: kl, entropy, cpo_case, nu, ...)
std::string tensorboard_tag(const std::string& column);

// CRC-32C (Castagnoli) of the bytes, and TensorBoard's masked form of it
std::uint32_t crc32c(std::string_view bytes);
std::uint32_t masked_crc32c(std::string_view bytes);

// one record: the framing above around `payload`
std::string tensorboard_record(std::string_view payload);

// the records a run's file starts with: the file version, then the configuration as a text
// summary (tag "config", step 0, shown by TensorBoard's text tab)
std::string tensorboard_start(double wall_time, const std::string& config_yaml);
// one event holding scalars at a step
std::string tensorboard_scalars(double wall_time, std::int64_t step, const std::vector<TensorBoardScalar>& values);

// an event read back
struct TensorBoardEvent {
  double wall_time = 0.0;
  std::int64_t step = 0;
  std::string file_version;  // set on the file's first event only
  std::vector<TensorBoardScalar> scalars;
  std::vector<std::pair<std::string, std::string>> texts;  // tag, text
};

// the events in a file's bytes, in order. A record cut short, with a wrong CRC or a message that
// does not parse throws std::runtime_error naming `name` and the record's number.
std::vector<TensorBoardEvent> read_tensorboard_events(std::string_view bytes, const std::string& name);

// the file's records without the events of steps after `last_step` (what a resumed run keeps; the
// records themselves are copied byte for byte); throws as read_tensorboard_events, and when the
// file is not as saferl writes it: empty, without its version record first, or without exactly
// one event for each step 1..last_step in order
std::string tensorboard_keep_until(std::string_view bytes, std::int64_t last_step, const std::string& name);

// the seconds since the epoch, as TensorBoard's wall_time
double tensorboard_wall_time();

}  // namespace saferl
