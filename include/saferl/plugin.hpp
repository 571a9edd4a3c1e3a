#pragma once
// Environments from a shared library: a plugin defines
//
//   SAFERL_PLUGIN { saferl::register_env("MyTask", [] { return std::make_unique<MyTask>(); }); }
//
// and `saferl --plugin libmytask.so train --env MyTask` (or the environment variable
// SAFERL_PLUGINS=lib1.so:lib2.so, which `saferl sweep` passes on to the runs it starts) loads it
// and calls that function before the command runs. The plugin is built against the headers only
// (the CMake target saferl::plugin) and uses the saferl the `saferl` executable carries, so that
// its environments join that executable's registry; examples/custom_task shows one.
#include "saferl/envs/env.hpp"

#define SAFERL_PLUGIN_FUNCTION saferl_plugin_register
#define SAFERL_PLUGIN extern "C" __attribute__((visibility("default"))) void saferl_plugin_register()
