#pragma once
// A trained policy for deployment: its mean network with the observation normaliser, as an ONNX
// model or as a C++ header of its own (no saferl, no Eigen, no allocation: a struct of constant weights and one
// function), for a robot's controller.
#include <string>

#include "saferl/run/run_directory.hpp"

namespace saferl {

// The header's text: namespace `name` with kObservationSize, kActionSize and
//   void act(const double* observation, double* action)
// computing the policy's mean action exactly as the library does (the normaliser's
// (x - mean) / sqrt(var + eps) clipped, then each layer W x + b and its activation), up to the
// rounding of a different summation order. `source` is named in its comment (the run directory).
// Throws std::invalid_argument for a name that is not a C++ identifier.
std::string policy_header(const TrainedPolicy& policy, const std::string& name, const std::string& source);

// The same mean action as an ONNX model's bytes (opset 13, IR version 7, float32): input
// "observation" [batch, d], output "action" [batch, a]; the normaliser as its first nodes (Sub,
// Mul, Clip), then per layer Gemm and the activation (Tanh, Relu, Sigmoid). Any ONNX runtime runs
// it; float32 rounds what the library computes in double (relative error ~1e-6).
std::string policy_onnx(const TrainedPolicy& policy, const std::string& source);

// Writes `policy` (the run `source`'s) to `out` as the name's extension says, in any case: .onnx
// an ONNX model, .hpp/.h/.hh/.hxx a header with namespace `name`; written whole or not at all
// (write_file_atomically), never over one of a run directory's own files. Throws
// std::invalid_argument for another extension (or a bad path or name, saying which), and
// std::runtime_error when the write fails. Returns what was written, for a message: "an ONNX
// model (float32)" or "namespace NAME". The CLI's `export` and Python's Policy.export call it.
std::string export_policy(const TrainedPolicy& policy, const std::string& source, const std::string& out,
                          const std::string& name);

}  // namespace saferl
