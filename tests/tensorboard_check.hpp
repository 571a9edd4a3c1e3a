#pragma once
// Checks a run directory's TensorBoard events against its progress.csv: one scalar event per row
// (steps 1..N, each once, in order), holding every numeric column of the row under its tag, as a
// float.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <saferl/io/files.hpp>
#include <saferl/run/run_directory.hpp>
#include <saferl/run/tensorboard.hpp>

namespace saferl::testing {

inline void expect_events_match_progress(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kTensorBoardFile).string();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::vector<TensorBoardEvent> events = read_tensorboard_events(read_file(path), path);
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[0].file_version, "brain.Event:2");
  ASSERT_EQ(events[1].texts.size(), 1u);
  EXPECT_EQ(events[1].texts[0].first, "config");
  EXPECT_NE(events[1].texts[0].second.find("    algo: "), std::string::npos);

  std::stringstream in(read_file((std::filesystem::path(dir) / "progress.csv").string()));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> columns;
  std::stringstream header(line);
  for (std::string f; std::getline(header, f, ',');) columns.push_back(f);
  std::size_t e = 2;
  for (std::int64_t row = 1; std::getline(in, line); ++row, ++e) {
    SCOPED_TRACE("progress row " + std::to_string(row));
    ASSERT_LT(e, events.size()) << "no event for the row";
    EXPECT_EQ(events[e].step, row);
    std::map<std::string, double> scalars;
    for (const TensorBoardScalar& s : events[e].scalars) scalars[s.tag] = s.value;
    std::stringstream fields(line);
    std::size_t j = 0, numbers = 0;
    for (std::string f; std::getline(fields, f, ','); ++j) {
      if (columns.at(j) == "iteration" || columns.at(j) == "policy_hash" || f.empty()) continue;
      const double v = std::strtod(f.c_str(), nullptr);
      if (!std::isfinite(v)) continue;
      ++numbers;
      const std::string tag = tensorboard_tag(columns[j]);
      ASSERT_EQ(scalars.count(tag), 1u) << tag;
      EXPECT_EQ(scalars[tag], static_cast<double>(static_cast<float>(v))) << tag;
    }
    EXPECT_EQ(scalars.size(), numbers);
  }
  EXPECT_EQ(e, events.size()) << "events after the last progress row";
}

}  // namespace saferl::testing
