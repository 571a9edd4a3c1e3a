// TensorBoard event files: the record framing's CRC against the standard check value, events
// read back as written, a resumed run's file cut back to its checkpoint, broken files named.
// (tests/python/test_tensorboard.py reads a run's file with TensorBoard's own reader.)

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <utility>

#include <saferl/io/files.hpp>
#include <saferl/run/tensorboard.hpp>
#include <saferl/train/trainer.hpp>

#include "error_message.hpp"
#include "temp_dir.hpp"
#include "tensorboard_check.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

template <class F>
std::string runtime_message(F&& f) {
  return testing::error_message<std::runtime_error>(std::forward<F>(f));
}

// Tests the tags' groups: each column under the section TensorBoard shows it in.
TEST(TensorBoard, ColumnsAreGroupedIntoSections) {
  EXPECT_EQ(tensorboard_tag("episode_return"), "episode/episode_return");
  EXPECT_EQ(tensorboard_tag("episode_cost_hazards"), "episode/episode_cost_hazards");
  EXPECT_EQ(tensorboard_tag("env_steps"), "progress/env_steps");
  EXPECT_EQ(tensorboard_tag("cost_value_loss"), "critic/cost_value_loss");
  EXPECT_EQ(tensorboard_tag("time_update_s"), "time/time_update_s");
  EXPECT_EQ(tensorboard_tag("steps_per_second"), "time/steps_per_second");
  EXPECT_EQ(tensorboard_tag("kl"), "update/kl");
  EXPECT_EQ(tensorboard_tag("nu_speed"), "update/nu_speed");
}

// Tests CRC-32C against its published check value (the CRC of "123456789") and the empty string,
// and a record's framing byte by byte: length, masked CRC of the length, payload, masked CRC.
TEST(TensorBoard, RecordFramingAndCrc) {
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c(""), 0u);
  const std::uint32_t c = crc32c("abc");
  EXPECT_EQ(masked_crc32c("abc"), ((c >> 15) | (c << 17)) + 0xa282ead8u);
  const std::string r = tensorboard_record("abc");
  ASSERT_EQ(r.size(), 8u + 4u + 3u + 4u);
  EXPECT_EQ(r.substr(0, 8), std::string("\x03\0\0\0\0\0\0\0", 8));
  EXPECT_EQ(r.substr(12, 3), "abc");
  const std::uint32_t m = masked_crc32c("abc");
  EXPECT_EQ(r.substr(15), std::string({static_cast<char>(m & 0xff), static_cast<char>((m >> 8) & 0xff),
                                       static_cast<char>((m >> 16) & 0xff), static_cast<char>(m >> 24)}));
}

// Tests that events come back as written: the file version, the config text, scalars (a zero
// too: the value is a oneof, so it is on the wire), and that keep_until drops later steps only.
TEST(TensorBoard, EventsReadBackAndAreCutAtAStep) {
  std::string file = tensorboard_start(1700000000.5, "env: X\nalgo: cpo\n");
  for (int step = 1; step <= 4; ++step)
    file += tensorboard_scalars(1700000001.0 + step, step, {{"a", 0.25 * step}, {"zero", 0.0}});
  const std::vector<TensorBoardEvent> events = read_tensorboard_events(file, "f");
  ASSERT_EQ(events.size(), 6u);
  EXPECT_EQ(events[0].file_version, "brain.Event:2");
  EXPECT_DOUBLE_EQ(events[0].wall_time, 1700000000.5);
  ASSERT_EQ(events[1].texts.size(), 1u);
  EXPECT_EQ(events[1].texts[0].second, "    env: X\n    algo: cpo\n");
  EXPECT_EQ(events[3].step, 2);
  ASSERT_EQ(events[3].scalars.size(), 2u);
  EXPECT_EQ(events[3].scalars[0].tag, "a");
  EXPECT_EQ(events[3].scalars[0].value, 0.5);
  EXPECT_EQ(events[3].scalars[1].tag, "zero");
  EXPECT_EQ(events[3].scalars[1].value, 0.0);

  const std::string cut = tensorboard_keep_until(file, 2, "f");
  const std::vector<TensorBoardEvent> kept = read_tensorboard_events(cut, "f");
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_EQ(kept.back().step, 2);
  EXPECT_EQ(cut, file.substr(0, cut.size()));  // the records kept are the same bytes
}

// Tests that a broken file is named with the record: a flipped data byte, a flipped length byte,
// a record cut short.
TEST(TensorBoard, BrokenFilesAreNamedByRecord) {
  const std::string file = tensorboard_start(1.0, "a: 1\n") + tensorboard_scalars(2.0, 1, {{"x", 1.0}});
  std::string flipped = file;
  flipped[file.size() - 6] ^= 0x01;  // inside the last record's payload
  EXPECT_NE(runtime_message([&] { read_tensorboard_events(flipped, "events"); })
                .find("events: TensorBoard record 3 (byte"),
            std::string::npos);
  EXPECT_NE(runtime_message([&] { read_tensorboard_events(flipped, "events"); }).find("data whose CRC does not match"),
            std::string::npos);
  std::string length = file;
  length[0] ^= 0x10;
  EXPECT_NE(runtime_message([&] { read_tensorboard_events(length, "events"); })
                .find("record 1 (byte 0) has a length whose CRC does not match"),
            std::string::npos);
  EXPECT_NE(runtime_message([&] { read_tensorboard_events(file.substr(0, file.size() - 2), "events"); })
                .find("record 3"),
            std::string::npos);
  EXPECT_NE(runtime_message([&] { tensorboard_keep_until(file.substr(0, file.size() - 2), 0, "events"); })
                .find("cut short in its data"),
            std::string::npos);
}

TrainConfig small_run(int iterations) {
  TrainConfig c = default_config("PointCircle");
  c.iterations = iterations;
  c.batch_size = 1500;
  c.threads = 1;
  c.checkpoint_every = 2;
  return c;
}

// Tests a run's file against its progress.csv, after a run that stopped between checkpoints was
// resumed (the events after the checkpoint are written again, not twice); that a broken file stops
// the resume with its name and a way out; that a run whose file is gone gets it rebuilt from
// progress.csv; and that tensorboard: false writes none.
TEST(TensorBoard, RunsWriteTheirProgressAndResumeWithoutDuplicates) {
  const std::string dir = testing::temp_dir("tensorboard");
  {
    Trainer t(small_run(5), dir);
    for (int i = 0; i < 3; ++i) t.iterate(nullptr);  // rows 1-3; the checkpoint is iteration 2's
  }
  const std::string path = (fs::path(dir) / kTensorBoardFile).string();
  EXPECT_EQ(read_tensorboard_events(read_file(path), path).back().step, 3);
  Trainer::resume(dir)->run(nullptr);
  testing::expect_events_match_progress(dir);

  // a byte flipped in the file: the resume is refused by the file's name, nothing changes
  std::string bytes = read_file(path);
  bytes[bytes.size() - 6] ^= 0x01;
  write_file_atomically(path, bytes);
  const std::string m = runtime_message([&] { Trainer::resume(dir); });
  EXPECT_NE(m.find(path + ": TensorBoard record"), std::string::npos) << m;
  EXPECT_NE(m.find("move the file away to resume"), std::string::npos) << m;
  EXPECT_EQ(read_file(path), bytes);

  // moved away: rebuilt from progress.csv on resume
  fs::remove(path);
  {
    auto resumed = Trainer::resume(dir, {{"--iterations", "iterations", "6"}});
    resumed->run(nullptr);
  }
  testing::expect_events_match_progress(dir);
  fs::remove_all(dir);

  TrainConfig off = small_run(1);
  off.tensorboard = false;
  Trainer(off, dir).run(nullptr);
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace saferl
