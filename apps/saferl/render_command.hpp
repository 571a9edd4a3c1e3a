#pragma once
// `saferl render`: a video of a policy's episodes.

#include <cstdint>
#include <string>

namespace saferl::cli {

struct RenderCommandOptions {
  std::string run;                 // a trained run directory (its policy and environment)
  std::string policy = "random";   // or 'random' (uniform in the action box) with --env
  std::string env;
  int episodes = 1;
  std::uint64_t seed = 0;
  std::string out;                 // .mp4 or .gif
  int width = 640, height = 480;
  double distance = 0.0;           // 0: from the robot's size
  double elevation = -30.0, azimuth = 90.0;  // degrees
  std::string camera;              // one of the model's cameras by name; empty: following the robot
  double fps = 0.0;                // 0: real time, at most 30 frames per second
  bool deterministic = false;      // a run's policy acts with its mean action
};
int run_render(const RenderCommandOptions& options);

}  // namespace saferl::cli
