#pragma once
// The whole public API of saferl.

#include "saferl/version.hpp"

#include "saferl/core/communicator.hpp"
#include "saferl/core/conjugate_gradient.hpp"
#include "saferl/core/cpo_dual.hpp"
#include "saferl/core/line_search.hpp"
#include "saferl/core/parallel.hpp"

#include "saferl/envs/env.hpp"

#include "saferl/rl/advantages.hpp"
#include "saferl/rl/failure_predictor.hpp"
#include "saferl/rl/normalizer.hpp"
#include "saferl/rl/sampler.hpp"
#include "saferl/rl/value_function.hpp"

#include "saferl/algos/algorithm.hpp"

#include "saferl/config/config.hpp"
#include "saferl/run/checkpoint.hpp"
#include "saferl/tools/export.hpp"
#include "saferl/train/trainer.hpp"

#include "saferl/nn/activation.hpp"
#include "saferl/nn/adam.hpp"
#include "saferl/nn/gaussian_policy.hpp"
#include "saferl/nn/mlp.hpp"
