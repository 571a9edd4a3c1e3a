#pragma once
// MuJoCo's fatal errors as C++ exceptions. MuJoCo reports one (an allocation that fails, a stack
// overflow in mj_step, a corrupt model) through the hook mju_user_error and, with no hook set,
// prints it and exits the process; a hook that returns leaves MuJoCo running on after the error.
// saferl's hook jumps back (longjmp) to the innermost mujoco_guarded() call of its thread, which
// throws std::runtime_error naming what was being done and MuJoCo's message: a training, a
// Python interpreter or a user's program sees an exception, never an exit. Outside a guarded call
// the hook hands the error to the hook that was set before saferl's (a host application's), else
// throws from where MuJoCo raised it. A plugin environment on MuJoCo guards its calls the same way.

#include <csetjmp>
#include <string>

namespace saferl {

struct MujocoErrorFrame {
  std::jmp_buf jump;
  char message[512];
  MujocoErrorFrame* outer;
};

// this thread's innermost guarded call (nullptr outside any); installs saferl's hook on first use
MujocoErrorFrame*& mujoco_error_frame();
[[noreturn]] void throw_mujoco_error(const std::string& what, const char* message);

// Runs `call`, a call of MuJoCo's C functions only: an error jumps over its frames, so no C++
// object with a destructor may live in it. Throws std::runtime_error("<what>: MuJoCo: <message>").
// Guarded calls nest; an exception out of `call` (an inner guard's) leaves the outer frame too.
template <class Call>
void mujoco_guarded(const std::string& what, Call&& call) {
  struct Frame {
    MujocoErrorFrame data;
    MujocoErrorFrame*& current;
    explicit Frame(MujocoErrorFrame*& c) : current(c) {
      data.outer = current;
      current = &data;
    }
    ~Frame() { current = data.outer; }
    Frame(const Frame&) = delete;
    Frame& operator=(const Frame&) = delete;
  } frame(mujoco_error_frame());
  if (setjmp(frame.data.jump) != 0) throw_mujoco_error(what, frame.data.message);
  call();
}

}  // namespace saferl
