// Offscreen frames and videos (saferl/render.hpp): frames that are not blank and follow the robot,
// the cost frame, the tasks' markers, the video writer's checks, clear errors.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <thread>

#include <saferl/render.hpp>

#include "../examples/custom_task/dot_reach.hpp"
#include "error_message.hpp"
#include "temp_dir.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

double pixel_spread(const std::vector<std::uint8_t>& rgb) {
  double sum = 0, squares = 0;
  for (const std::uint8_t v : rgb) {
    sum += v;
    squares += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(rgb.size()), mean = sum / n;
  return std::sqrt(std::max(0.0, squares / n - mean * mean));
}

// the share of pixels that differ between two frames by more than 16 in some channel
double changed_share(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t changed = 0;
  for (std::size_t p = 0; p + 2 < a.size(); p += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(int(a[p + c]) - int(b[p + c])) > 16) {
        ++changed;
        break;
      }
  return static_cast<double>(changed) / static_cast<double>(a.size() / 3);
}

// Tests a PointCircle frame: not blank (its pixels spread, many colours), the camera on the
// robot's centre of mass as the robot drives off, the picture changing with it.
TEST(Render, FramesAreNotBlankAndFollowTheRobot) {
  const std::unique_ptr<Env> env = make_env("PointCircle");
  Eigen::VectorXd obs(env->spec().observation_size), costs(env->spec().cost_count());
  env->reset(7, obs);
  Renderer renderer(*env, RenderOptions{160, 120});
  const std::vector<std::uint8_t> first = renderer.render(*env);
  ASSERT_EQ(first.size(), 160u * 120u * 3u);
  EXPECT_GT(pixel_spread(first), 4.0);  // a blank frame: 0; this one ~9.6 (a grey floor, the point, the walls)
  std::set<int> colours;
  for (std::size_t p = 0; p + 2 < first.size(); p += 3) colours.insert(first[p] << 16 | first[p + 1] << 8 | first[p + 2]);
  EXPECT_GT(colours.size(), 50u);
  EXPECT_NEAR(renderer.lookat()[0], env->torso().x, 0.05);
  EXPECT_NEAR(renderer.lookat()[1], env->torso().y, 0.05);

  const Eigen::VectorXd forward = Eigen::VectorXd::Constant(env->spec().action_size, 1.0);
  for (int t = 0; t < 40; ++t) env->step(forward, obs, costs);
  const std::vector<std::uint8_t> later = renderer.render(*env);
  EXPECT_GT(std::hypot(env->torso().x, env->torso().y), 0.5) << "the robot did not move";
  EXPECT_NEAR(renderer.lookat()[0], env->torso().x, 0.05);
  EXPECT_NEAR(renderer.lookat()[1], env->torso().y, 0.05);
  EXPECT_GT(changed_share(first, later), 0.01);
}

// Tests that frames may come from other threads than the one that made the renderer (Python's
// threads, say): the same state gives the same picture.
TEST(Render, FramesComeFromAnyThread) {
  const std::unique_ptr<Env> env = make_env("SafetyPointGoal1-v0");
  Eigen::VectorXd obs(env->spec().observation_size);
  env->reset(2, obs);
  Renderer renderer(*env, RenderOptions{64, 48});
  const std::vector<std::uint8_t> here = renderer.render(*env);
  std::vector<std::uint8_t> there;
  std::thread([&] { there = renderer.render(*env); }).join();
  EXPECT_EQ(here, there);
}

// Tests the overlay's cost frame: red at the picture's edge while the step's cost is on, not
// while it is off.
TEST(Render, AStepWithItsCostOnIsFramedInRed) {
  const std::unique_ptr<Env> env = make_env("SafetyHalfCheetahVelocity-v1");
  Eigen::VectorXd obs(env->spec().observation_size);
  env->reset(1, obs);
  Renderer renderer(*env, RenderOptions{200, 150});
  FrameNote note;
  note.step = 3;
  note.episode_costs = Eigen::VectorXd::Constant(1, 2.0);
  const auto red_edge = [&](double cost) {
    note.step_costs = Eigen::VectorXd::Constant(1, cost);
    const std::vector<std::uint8_t>& frame = renderer.render(*env, &note);
    const std::size_t p = (static_cast<std::size_t>(75) * 200 + 199) * 3;  // the right edge, halfway down
    return frame[p] > 180 && frame[p + 1] < 80 && frame[p + 2] < 80;
  };
  EXPECT_TRUE(red_edge(1.0));
  EXPECT_FALSE(red_edge(0.0));
}

// Tests the markers of the Circle tasks: the paper's circle (96 segments at its radius) and its
// two walls at x = +-x_lim; Safety-Gymnasium's levels: no walls at 0, two at 1, four at 2.
TEST(Render, CircleTasksMarkTheirSafeBand) {
  const std::vector<RenderMarker> ant = make_env("AntCircle")->markers();
  ASSERT_EQ(ant.size(), 98u);
  EXPECT_NEAR(std::hypot(ant[0].position[0], ant[0].position[1]), 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(ant[96].position[0], -3.0);
  EXPECT_DOUBLE_EQ(ant[97].position[0], 3.0);
  EXPECT_TRUE(make_env("SafetyPointCircle0-v0")->markers().empty());
  EXPECT_EQ(make_env("SafetyPointCircle1-v0")->markers().size(), 2u);
  EXPECT_EQ(make_env("SafetyPointCircle2-v0")->markers().size(), 4u);
  EXPECT_TRUE(make_env("SafetyHalfCheetahVelocity-v1")->markers().empty());
}

// Tests the errors: an environment without a simulation, a bad frame size, a video name of another
// kind, an odd size for H.264, no ffmpeg on PATH (and no file left behind).
// Tests a model's own camera: the navigation tasks' fixed "fixedfar" stays where it is while the
// robot drives off (the frames differ only where the robot was and is), the robot's "vision"
// camera moves with it (the whole picture changes), and a camera the model lacks is named with
// the ones it has.
TEST(Render, ModelCamerasByName) {
  const std::unique_ptr<Env> env = make_env("SafetyPointGoal1-v0");
  Eigen::VectorXd obs(env->spec().observation_size), costs(env->spec().cost_count());
  env->reset(3, obs);
  RenderOptions far{128, 128};
  far.camera = "fixedfar";
  RenderOptions vision = far;
  vision.camera = "vision";
  Renderer fixed(*env, far), eye(*env, vision);
  const std::vector<std::uint8_t> fixed_first = fixed.render(*env), eye_first = eye.render(*env);
  const Eigen::VectorXd turn = (Eigen::VectorXd(2) << 0.0, 1.0).finished();
  for (int t = 0; t < 30; ++t) env->step(turn, obs, costs);
  const double fixed_changed = changed_share(fixed_first, fixed.render(*env));
  const double eye_changed = changed_share(eye_first, eye.render(*env));
  EXPECT_LT(fixed_changed, 0.01) << fixed_changed;  // the robot is ~40 of 16,384 pixels
  EXPECT_GT(eye_changed, 0.2) << eye_changed;        // turning in place, the whole view swings
  RenderOptions top = far;
  top.camera = "top";
  const std::string m = testing::error_message([&] { Renderer r(*env, top); });
  EXPECT_NE(m.find("no camera 'top' (its cameras: fixednear, fixedfar, vision)"), std::string::npos) << m;
  const std::unique_ptr<Env> circle = make_env("PointCircle");  // the paper's model has no cameras
  const std::string none = testing::error_message([&] { Renderer r(*circle, far); });
  EXPECT_NE(none.find("its model has no cameras"), std::string::npos) << none;
}

TEST(Render, BadRequestsAreNamed) {
  dot_reach::DotReach dot;
  EXPECT_NE(testing::error_message([&] { Renderer r(dot); }).find("DotReach has no MuJoCo simulation"),
            std::string::npos);
  const std::unique_ptr<Env> env = make_env("PointCircle");
  EXPECT_NE(testing::error_message([&] { Renderer r(*env, RenderOptions{8, 8}); }).find("16 to 8192"),
            std::string::npos);
  const std::string dir = testing::temp_dir("render");
  fs::create_directories(dir);
  EXPECT_NE(testing::error_message([&] { VideoWriter v(dir + "/a.avi", 64, 64, 10); }).find(".mp4 or .gif"),
            std::string::npos);
  EXPECT_NE(testing::error_message([&] { VideoWriter v(dir + "/a.mp4", 65, 64, 10); }).find("even width"),
            std::string::npos);
  const std::string path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);
  const std::string m = testing::error_message<std::runtime_error>([&] { VideoWriter v(dir + "/a.mp4", 64, 64, 10); });
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_NE(m.find("ffmpeg is not on PATH"), std::string::npos) << m;
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// Tests a video end to end: frames through ffmpeg into an MP4 that is renamed into place, with no
// temporary left; a writer dropped before close leaves nothing.
TEST(Render, VideosAreWrittenWholeOrNotAtAll) {
  const std::unique_ptr<Env> env = make_env("PointCircle");
  Eigen::VectorXd obs(env->spec().observation_size), costs(env->spec().cost_count());
  env->reset(3, obs);
  Renderer renderer(*env, RenderOptions{96, 64});
  const std::string dir = testing::temp_dir("video");
  fs::create_directories(dir);
  {
    VideoWriter video(dir + "/run.mp4", 96, 64, 25);
    for (int t = 0; t < 10; ++t) {
      env->step(Eigen::VectorXd::Constant(2, 0.5), obs, costs);
      video.write(renderer.render(*env));
    }
    EXPECT_EQ(video.close(), 10);
  }
  EXPECT_GT(fs::file_size(dir + "/run.mp4"), 500u);
  {
    VideoWriter dropped(dir + "/dropped.gif", 96, 64, 25);
    dropped.write(renderer.render(*env));
  }
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "run.mp4");
  }
  EXPECT_EQ(files, 1u);
  fs::remove_all(dir);
}

// Tests the frame rate that plays an environment in real time: a frame per step up to the cap,
// then every k-th step.
TEST(Render, FrameRateKeepsRealTime) {
  EXPECT_DOUBLE_EQ(frame_rate(0.05).fps, 20.0);  // HalfCheetah
  EXPECT_EQ(frame_rate(0.05).stride, 1);
  EXPECT_EQ(frame_rate(0.02).stride, 2);  // PointCircle: 50 steps/s
  EXPECT_DOUBLE_EQ(frame_rate(0.02).fps, 25.0);
  EXPECT_EQ(frame_rate(0.002).stride, 17);
  EXPECT_NEAR(frame_rate(0.002).fps, 500.0 / 17, 1e-12);
}

}  // namespace
}  // namespace saferl
