#pragma once
// Offscreen frames and videos of an environment (the target saferl::render, a library of its own
// so that the core library needs no OpenGL).
//
// Frames are drawn by MuJoCo's renderer into an offscreen buffer of a headless OpenGL context made
// with EGL (Mesa's surfaceless platform where there is no display: no X server, no GPU needed).
// The camera follows the robot (the centre of mass of the first free-moving body tree), or is one
// of the model's own cameras (RenderOptions::camera); the
// task's markers (Env::markers: the Circle tasks' safe band) are drawn into the scene, and an
// overlay names the step, the return and the costs so far, with a red frame around the picture
// while a step's cost is on. Videos go through the ffmpeg program (H.264 in MP4, or an animated
// GIF), which must be on PATH.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "saferl/envs/env.hpp"

namespace saferl {

struct RenderOptions {
  int width = 640, height = 480;
  double distance = 0.0;    // camera distance from the robot; 0: from the robot's size
  double elevation = -30.0;  // degrees (negative: looking down)
  double azimuth = 90.0;     // degrees; 90 looks along +y, so that +x runs left to right
  bool overlay = true;       // the text and the cost frame
  // one of the model's cameras by name (the navigation and Safety-Gymnasium Circle tasks have the
  // reference's "fixednear", "fixedfar" and the robot's "vision"); empty: the camera above that
  // follows the robot, placed by distance, elevation and azimuth
  std::string camera = {};
};

// what the overlay says about the step just taken
struct FrameNote {
  std::string title;  // the overlay's first line; empty: the environment's name
  int episode = 0, step = 0;
  double episode_return = 0.0;
  Eigen::VectorXd step_costs, episode_costs;  // per cost; empty: none shown
};

class Renderer {
 public:
  // A context and scene for `env`'s model. Throws std::invalid_argument when the environment has
  // no MuJoCo simulation or no camera of the name asked for (the message lists the model's), and
  // std::runtime_error when no OpenGL context can be made (the message says what EGL answered).
  explicit Renderer(const Env& env, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The environment's current state as RGB pixels, rows top to bottom (width * height * 3 bytes).
  // `env` must be the one the renderer was made for (or one of the same model).
  const std::vector<std::uint8_t>& render(const Env& env, const FrameNote* note = nullptr);
  int width() const;
  int height() const;
  // the point the camera looked at in the last frame (the robot's centre of mass)
  std::array<double, 3> lookat() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Frames to a video file through ffmpeg: H.264 (yuv420p) in an MP4 for a name ending .mp4, an
// animated GIF for .gif. Written to a temporary beside `path` and renamed at close, so a failed or
// interrupted run leaves no half file. Throws std::invalid_argument for another extension and
// std::runtime_error when ffmpeg is not found or fails.
class ProgramPipe;  // saferl/io/external.hpp

class VideoWriter {
 public:
  VideoWriter(std::string path, int width, int height, double fps);
  ~VideoWriter();  // without close(): the temporary is removed
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void write(const std::vector<std::uint8_t>& rgb);
  // finishes the file and renames it into place; returns the frames written
  long close();

 private:
  std::string path_, temporary_;
  int width_, height_;
  long frames_ = 0;
  std::unique_ptr<ProgramPipe> pipe_;  // ffmpeg
};

// the frames per second and the stride (a frame every `stride` steps) that play an environment of
// control period `dt` seconds in real time at no more than `max_fps`
struct FrameRate {
  double fps;
  int stride;
};
FrameRate frame_rate(double dt, double max_fps = 30.0);

}  // namespace saferl
