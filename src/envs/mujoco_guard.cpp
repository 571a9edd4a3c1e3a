#include "saferl/envs/mujoco_guard.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <stdexcept>

namespace saferl {

namespace {

thread_local MujocoErrorFrame* innermost = nullptr;
void (*host_hook)(const char*) = nullptr;

void on_mujoco_error(const char* message) {
  MujocoErrorFrame* frame = innermost;
  if (frame == nullptr) {
    if (host_hook != nullptr) host_hook(message);
    throw std::runtime_error(std::string("MuJoCo: ") + message);
  }
  std::strncpy(frame->message, message, sizeof(frame->message) - 1);
  frame->message[sizeof(frame->message) - 1] = '\0';
  std::longjmp(frame->jump, 1);
}

}  // namespace

MujocoErrorFrame*& mujoco_error_frame() {
  static const bool installed = [] {
    if (mju_user_error != &on_mujoco_error) {
      host_hook = mju_user_error;
      mju_user_error = &on_mujoco_error;
    }
    return true;
  }();
  (void)installed;
  return innermost;
}

void throw_mujoco_error(const std::string& what, const char* message) {
  throw std::runtime_error(what + ": MuJoCo: " + message);
}

}  // namespace saferl
