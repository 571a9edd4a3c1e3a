#pragma once
// A multilayer perceptron on a flat parameter vector, with reverse- and forward-mode derivatives.
//
// Batches are matrices with one sample per column (features x batch): Eigen is column-major, so
// a layer over the whole batch is one matrix product W * X.
// The model (Mlp: shape and parameters) is kept apart from the data of a pass (MlpWorkspace:
// activations, tangents), so that `const Mlp&` says a call cannot change the network.
// Mlp computes in double; MlpFloat is the same network in single precision (twice the SIMD lanes:
// the value and predictor fits' passes with fit_precision: float).

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "saferl/nn/activation.hpp"

namespace saferl {

// the arithmetic of a network's passes where a caller may choose (the value and predictor fits)
enum class Precision { float64, float32 };
// how a network's first parameters are drawn: Glorot-uniform weights and zero biases, or weights
// and biases U(-1/sqrt(fan_in), 1/sqrt(fan_in)) (PyTorch's Linear default; the most-used peer's
// kaiming_uniform with a = sqrt(5) gives those weights)
enum class NetworkInit { glorot, fan_in };

struct MlpSpec {
  std::vector<int> layer_sizes;  // input, hidden..., output; at least two entries, all >= 1
  Activation hidden_activation = Activation::tanh;
  Activation output_activation = Activation::identity;
};

// Intermediate values of one pass over a batch; reusable across passes of the same batch size
// without allocating.
template <class Scalar>
struct BasicMlpWorkspace {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::vector<Matrix> pre;      // z_l = W_l a_{l-1} + b_l, l = 1..L (index l-1)
  std::vector<Matrix> post;     // a_l = f(z_l)
  std::vector<Matrix> tangent;  // forward-mode derivatives of a_l (jvp)
  std::vector<Matrix> adjoint;  // reverse-mode derivatives (backward)
  Eigen::Index batch_size = 0;
};

template <class Scalar>
class BasicMlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Workspace = BasicMlpWorkspace<Scalar>;

  // parameters start at zero; call initialize_glorot for a trainable network
  explicit BasicMlp(MlpSpec spec);

  // Glorot-uniform weights, U(-a, a) with a = sqrt(6 / (fan_in + fan_out)); zero biases
  void initialize_glorot(std::mt19937_64& rng);
  void initialize(std::mt19937_64& rng, NetworkInit init);

  const MlpSpec& spec() const { return spec_; }
  int input_size() const { return spec_.layer_sizes.front(); }
  int output_size() const { return spec_.layer_sizes.back(); }
  int layer_count() const { return static_cast<int>(spec_.layer_sizes.size()) - 1; }
  Eigen::Index parameter_count() const { return parameters_.size(); }

  // the flat view used by conjugate gradient and line search: per layer, W (column-major) then b
  const Vector& parameters() const { return parameters_; }
  void set_parameters(const Eigen::Ref<const Vector>& parameters);

  Eigen::Map<const Matrix> weight(int layer) const;
  Eigen::Map<const Vector> bias(int layer) const;

  // sizes the workspace for a batch (allocates only when the size changes)
  void prepare(Workspace& workspace, Eigen::Index batch_size) const;

  // outputs (output_size x batch), held in the workspace; no heap allocation once prepared. The
  // pass goes over blocks of `column_block` columns, each computed on its own: a forward over
  // columns [a, b) of a batch, a a multiple of column_block and b one too or the batch's end, gives
  // those columns bit for bit as the forward over the whole batch does (its blocks are the same;
  // the products of a narrower block may round differently).
  static constexpr Eigen::Index column_block = 128;
  const Matrix& forward(const Eigen::Ref<const Matrix>& inputs, Workspace& workspace) const;

  // The outputs alone (output_size x batch, into `outputs`), for predictions: the forward pass over
  // chunks of 8 column blocks with a workspace of one chunk, so each output is the whole-batch
  // forward's bit for bit while no batch-wide activations are held (82 MB for a [64, 64] network
  // on 20,000 samples, re-allocated whenever batches of different sizes alternated).
  void predict(const Eigen::Ref<const Matrix>& inputs, Workspace& workspace, Eigen::Ref<Matrix> outputs) const;

  // after forward on the same inputs: given dL/d(outputs), writes dL/d(parameters) into
  // parameter_gradient (overwritten) and, when input_gradient is non-null, dL/d(inputs)
  void backward(const Eigen::Ref<const Matrix>& inputs, Workspace& workspace,
                const Eigen::Ref<const Matrix>& output_gradient, Eigen::Ref<Vector> parameter_gradient,
                Matrix* input_gradient = nullptr) const;

  // after forward on the same inputs: the directional derivative of the outputs with respect to
  // the parameters along `direction` (Jacobian-vector product), output_size x batch
  const Matrix& jvp(const Eigen::Ref<const Matrix>& inputs, Workspace& workspace,
                    const Eigen::Ref<const Vector>& direction) const;

 private:
  Eigen::Index weight_offset(int layer) const { return offsets_[static_cast<std::size_t>(layer)]; }
  Eigen::Index bias_offset(int layer) const;

  MlpSpec spec_;
  Vector parameters_;
  std::vector<Eigen::Index> offsets_;  // start of each layer's weights
};

// defined in mlp.cpp for these two
extern template class BasicMlp<double>;
extern template class BasicMlp<float>;
using Mlp = BasicMlp<double>;
using MlpWorkspace = BasicMlpWorkspace<double>;
using MlpFloat = BasicMlp<float>;
using MlpFloatWorkspace = BasicMlpWorkspace<float>;

}  // namespace saferl
