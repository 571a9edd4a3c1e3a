#pragma once
// A multilayer perceptron on a flat parameter vector, with reverse- and forward-mode derivatives.
//
// Batches are matrices with one sample per column (features x batch): Eigen is column-major, so
// a layer over the whole batch is one matrix product W * X.
// The model (Mlp: shape and parameters) is kept apart from the data of a pass (MlpWorkspace:
// activations, tangents), so that `const Mlp&` says a call cannot change the network.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "saferl/nn/activation.hpp"

namespace saferl {

struct MlpSpec {
  std::vector<int> layer_sizes;  // input, hidden..., output; at least two entries, all >= 1
  Activation hidden_activation = Activation::tanh;
  Activation output_activation = Activation::identity;
};

// Intermediate values of one pass over a batch; reusable across passes of the same batch size
// without allocating.
struct MlpWorkspace {
  std::vector<Eigen::MatrixXd> pre;      // z_l = W_l a_{l-1} + b_l, l = 1..L (index l-1)
  std::vector<Eigen::MatrixXd> post;     // a_l = f(z_l)
  std::vector<Eigen::MatrixXd> tangent;  // forward-mode derivatives of a_l (jvp)
  std::vector<Eigen::MatrixXd> adjoint;  // reverse-mode derivatives (backward)
  Eigen::Index batch_size = 0;
};

class Mlp {
 public:
  // parameters start at zero; call initialize_glorot for a trainable network
  explicit Mlp(MlpSpec spec);

  // Glorot-uniform weights, U(-a, a) with a = sqrt(6 / (fan_in + fan_out)); zero biases
  void initialize_glorot(std::mt19937_64& rng);

  const MlpSpec& spec() const { return spec_; }
  int input_size() const { return spec_.layer_sizes.front(); }
  int output_size() const { return spec_.layer_sizes.back(); }
  int layer_count() const { return static_cast<int>(spec_.layer_sizes.size()) - 1; }
  Eigen::Index parameter_count() const { return parameters_.size(); }

  // the flat view used by conjugate gradient and line search: per layer, W (column-major) then b
  const Eigen::VectorXd& parameters() const { return parameters_; }
  void set_parameters(const Eigen::Ref<const Eigen::VectorXd>& parameters);

  Eigen::Map<const Eigen::MatrixXd> weight(int layer) const;
  Eigen::Map<const Eigen::VectorXd> bias(int layer) const;

  // sizes the workspace for a batch (allocates only when the size changes)
  void prepare(MlpWorkspace& workspace, Eigen::Index batch_size) const;

  // outputs (output_size x batch), held in the workspace; no heap allocation once prepared
  const Eigen::MatrixXd& forward(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                 MlpWorkspace& workspace) const;

  // after forward on the same inputs: given dL/d(outputs), writes dL/d(parameters) into
  // parameter_gradient (overwritten) and, when input_gradient is non-null, dL/d(inputs)
  void backward(const Eigen::Ref<const Eigen::MatrixXd>& inputs, MlpWorkspace& workspace,
                const Eigen::Ref<const Eigen::MatrixXd>& output_gradient,
                Eigen::Ref<Eigen::VectorXd> parameter_gradient,
                Eigen::MatrixXd* input_gradient = nullptr) const;

  // after forward on the same inputs: the directional derivative of the outputs with respect to
  // the parameters along `direction` (Jacobian-vector product), output_size x batch
  const Eigen::MatrixXd& jvp(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                             MlpWorkspace& workspace,
                             const Eigen::Ref<const Eigen::VectorXd>& direction) const;

 private:
  Eigen::Index weight_offset(int layer) const { return offsets_[static_cast<std::size_t>(layer)]; }
  Eigen::Index bias_offset(int layer) const;

  MlpSpec spec_;
  Eigen::VectorXd parameters_;
  std::vector<Eigen::Index> offsets_;  // start of each layer's weights
};

}  // namespace saferl
