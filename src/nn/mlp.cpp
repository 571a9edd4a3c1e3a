#include "saferl/nn/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace saferl {
namespace {
// Layers are evaluated over blocks of this many samples, and each product W * A over tiles of at
// most kTile rows and kTile inner terms. Besides keeping a block's activations in cache, this
// bounds the packing buffers of Eigen's matrix product (inner x rows and inner x columns) to
// 64 KiB, under the 128 KiB it places on the stack: the forward pass then performs no heap
// allocation at any batch size or layer width.
constexpr Eigen::Index kColumnBlock = BasicMlp<double>::column_block;
constexpr Eigen::Index kTile = 64;

template <class Weights, class In, class Out>
void tiled_product(const Weights& W, const In& in, Out&& out) {
  for (Eigen::Index r0 = 0; r0 < W.rows(); r0 += kTile) {
    const Eigen::Index rows = std::min(kTile, W.rows() - r0);
    for (Eigen::Index k0 = 0; k0 < W.cols(); k0 += kTile) {
      const Eigen::Index inner = std::min(kTile, W.cols() - k0);
      if (k0 == 0) {
        out.middleRows(r0, rows).noalias() = W.block(r0, k0, rows, inner) * in.middleRows(k0, inner);
      } else {
        out.middleRows(r0, rows).noalias() += W.block(r0, k0, rows, inner) * in.middleRows(k0, inner);
      }
    }
  }
}
}  // namespace

template <class Scalar>
BasicMlp<Scalar>::BasicMlp(MlpSpec spec) : spec_(std::move(spec)) {
  if (spec_.layer_sizes.size() < 2)
    throw std::invalid_argument("Mlp: layer_sizes needs at least an input and an output size");
  Eigen::Index total = 0;
  for (std::size_t l = 0; l < spec_.layer_sizes.size(); ++l) {
    if (spec_.layer_sizes[l] < 1)
      throw std::invalid_argument("Mlp: layer size " + std::to_string(l) + " is " +
                                  std::to_string(spec_.layer_sizes[l]) + ", must be >= 1");
  }
  for (int l = 0; l + 1 < static_cast<int>(spec_.layer_sizes.size()); ++l) {
    offsets_.push_back(total);
    const Eigen::Index in = spec_.layer_sizes[static_cast<std::size_t>(l)];
    const Eigen::Index out = spec_.layer_sizes[static_cast<std::size_t>(l) + 1];
    total += out * in + out;
  }
  parameters_ = Vector::Zero(total);
}

template <class Scalar>
Eigen::Index BasicMlp<Scalar>::bias_offset(int layer) const {
  const auto l = static_cast<std::size_t>(layer);
  return offsets_[l] + Eigen::Index{spec_.layer_sizes[l]} * spec_.layer_sizes[l + 1];
}

template <class Scalar>
void BasicMlp<Scalar>::initialize_glorot(std::mt19937_64& rng) {
  for (int l = 0; l < layer_count(); ++l) {
    const auto i = static_cast<std::size_t>(l);
    const double fan_in = spec_.layer_sizes[i], fan_out = spec_.layer_sizes[i + 1];
    const double limit = std::sqrt(6.0 / (fan_in + fan_out));
    std::uniform_real_distribution<double> uniform(-limit, limit);
    const Eigen::Index n = Eigen::Index{spec_.layer_sizes[i]} * spec_.layer_sizes[i + 1];
    for (Eigen::Index k = 0; k < n; ++k) parameters_(weight_offset(l) + k) = static_cast<Scalar>(uniform(rng));
    parameters_.segment(bias_offset(l), spec_.layer_sizes[i + 1]).setZero();
  }
}

template <class Scalar>
void BasicMlp<Scalar>::initialize(std::mt19937_64& rng, NetworkInit init) {
  if (init == NetworkInit::glorot) {
    initialize_glorot(rng);
    return;
  }
  for (int l = 0; l < layer_count(); ++l) {
    const auto i = static_cast<std::size_t>(l);
    const double limit = 1.0 / std::sqrt(static_cast<double>(spec_.layer_sizes[i]));
    std::uniform_real_distribution<double> uniform(-limit, limit);
    const Eigen::Index n = Eigen::Index{spec_.layer_sizes[i]} * spec_.layer_sizes[i + 1];
    for (Eigen::Index k = 0; k < n; ++k) parameters_(weight_offset(l) + k) = static_cast<Scalar>(uniform(rng));
    for (Eigen::Index k = 0; k < spec_.layer_sizes[i + 1]; ++k)
      parameters_(bias_offset(l) + k) = static_cast<Scalar>(uniform(rng));
  }
}

template <class Scalar>
void BasicMlp<Scalar>::set_parameters(const Eigen::Ref<const Vector>& parameters) {
  if (parameters.size() != parameters_.size())
    throw std::invalid_argument("Mlp::set_parameters: got " + std::to_string(parameters.size()) +
                                " values, the network has " +
                                std::to_string(parameters_.size()));
  parameters_ = parameters;
}

template <class Scalar>
Eigen::Map<const typename BasicMlp<Scalar>::Matrix> BasicMlp<Scalar>::weight(int layer) const {
  const auto l = static_cast<std::size_t>(layer);
  return {parameters_.data() + weight_offset(layer), spec_.layer_sizes[l + 1],
          spec_.layer_sizes[l]};
}

template <class Scalar>
Eigen::Map<const typename BasicMlp<Scalar>::Vector> BasicMlp<Scalar>::bias(int layer) const {
  return {parameters_.data() + bias_offset(layer),
          spec_.layer_sizes[static_cast<std::size_t>(layer) + 1]};
}

template <class Scalar>
void BasicMlp<Scalar>::prepare(Workspace& workspace, Eigen::Index batch_size) const {
  const auto layers = static_cast<std::size_t>(layer_count());
  if (workspace.batch_size == batch_size && workspace.pre.size() == layers &&
      workspace.pre.front().rows() == spec_.layer_sizes[1] &&
      workspace.pre.back().rows() == output_size())
    return;
  workspace.pre.resize(layers);
  workspace.post.resize(layers);
  workspace.tangent.resize(layers);
  workspace.adjoint.resize(layers);
  for (std::size_t l = 0; l < layers; ++l) {
    const Eigen::Index rows = spec_.layer_sizes[l + 1];
    workspace.pre[l].resize(rows, batch_size);
    workspace.post[l].resize(rows, batch_size);
    workspace.tangent[l].resize(rows, batch_size);
    workspace.adjoint[l].resize(rows, batch_size);
  }
  workspace.batch_size = batch_size;
}

template <class Scalar>
const typename BasicMlp<Scalar>::Matrix& BasicMlp<Scalar>::forward(const Eigen::Ref<const Matrix>& inputs,
                                                                   Workspace& workspace) const {
  if (inputs.rows() != input_size())
    throw std::invalid_argument("Mlp::forward: inputs have " + std::to_string(inputs.rows()) +
                                " rows, the network takes " + std::to_string(input_size()));
  const Eigen::Index n = inputs.cols();
  prepare(workspace, n);
  const int layers = layer_count();
  for (Eigen::Index start = 0; start < n; start += kColumnBlock) {
    const Eigen::Index width = std::min(kColumnBlock, n - start);
    for (int l = 0; l < layers; ++l) {
      const auto i = static_cast<std::size_t>(l);
      auto z = workspace.pre[i].middleCols(start, width);
      if (l == 0) {
        tiled_product(weight(l), inputs.middleCols(start, width), z);
      } else {
        tiled_product(weight(l), workspace.post[i - 1].middleCols(start, width), z);
      }
      z.colwise() += bias(l);
      auto a = workspace.post[i].middleCols(start, width);
      a = z;
      apply_activation(l + 1 == layers ? spec_.output_activation : spec_.hidden_activation, a);
    }
  }
  return workspace.post.back();
}

template <class Scalar>
void BasicMlp<Scalar>::predict(const Eigen::Ref<const Matrix>& inputs, Workspace& workspace,
                               Eigen::Ref<Matrix> outputs) const {
  const Eigen::Index n = inputs.cols();
  if (outputs.rows() != output_size() || outputs.cols() != n)
    throw std::invalid_argument("Mlp::predict: outputs must be output_size x batch");
  constexpr Eigen::Index kChunk = 8 * kColumnBlock;
  for (Eigen::Index start = 0; start < n; start += kChunk) {
    const Eigen::Index width = std::min(kChunk, n - start);
    outputs.middleCols(start, width) = forward(inputs.middleCols(start, width), workspace);
  }
}

template <class Scalar>
void BasicMlp<Scalar>::backward(const Eigen::Ref<const Matrix>& inputs, Workspace& workspace,
                                const Eigen::Ref<const Matrix>& output_gradient, Eigen::Ref<Vector> parameter_gradient,
                                Matrix* input_gradient) const {
  const Eigen::Index n = inputs.cols();
  if (workspace.batch_size != n || output_gradient.cols() != n ||
      output_gradient.rows() != output_size())
    throw std::invalid_argument("Mlp::backward: call forward on the same batch first, with a "
                                "gradient of size output_size x batch");
  if (parameter_gradient.size() != parameter_count())
    throw std::invalid_argument("Mlp::backward: parameter_gradient has the wrong size");
  const int layers = layer_count();
  for (int l = layers - 1; l >= 0; --l) {
    const auto i = static_cast<std::size_t>(l);
    Matrix& dz = workspace.adjoint[i];  // holds dL/da_l, turned into dL/dz_l
    if (l == layers - 1) dz = output_gradient;
    multiply_by_derivative(l + 1 == layers ? spec_.output_activation : spec_.hidden_activation,
                           workspace.pre[i], workspace.post[i], dz);
    const Eigen::Index rows = spec_.layer_sizes[i + 1], cols = spec_.layer_sizes[i];
    Eigen::Map<Matrix> grad_w(parameter_gradient.data() + weight_offset(l), rows, cols);
    if (l == 0) {
      grad_w.noalias() = dz * inputs.transpose();
    } else {
      grad_w.noalias() = dz * workspace.post[i - 1].transpose();
    }
    parameter_gradient.segment(bias_offset(l), rows) = dz.rowwise().sum();
    if (l > 0) {
      workspace.adjoint[i - 1].noalias() = weight(l).transpose() * dz;
    } else if (input_gradient != nullptr) {
      input_gradient->noalias() = weight(0).transpose() * dz;
    }
  }
}

template <class Scalar>
const typename BasicMlp<Scalar>::Matrix& BasicMlp<Scalar>::jvp(const Eigen::Ref<const Matrix>& inputs,
                                                               Workspace& workspace,
                                                               const Eigen::Ref<const Vector>& direction) const {
  const Eigen::Index n = inputs.cols();
  if (workspace.batch_size != n)
    throw std::invalid_argument("Mlp::jvp: call forward on the same batch first");
  if (direction.size() != parameter_count())
    throw std::invalid_argument("Mlp::jvp: direction has the wrong size");
  const int layers = layer_count();
  for (int l = 0; l < layers; ++l) {
    const auto i = static_cast<std::size_t>(l);
    const Eigen::Index rows = spec_.layer_sizes[i + 1], cols = spec_.layer_sizes[i];
    Eigen::Map<const Matrix> dw(direction.data() + weight_offset(l), rows, cols);
    Eigen::Map<const Vector> db(direction.data() + bias_offset(l), rows);
    Matrix& t = workspace.tangent[i];
    // d z_l = W_l d a_{l-1} + dW_l a_{l-1} + db_l, then d a_l = f'(z_l) d z_l
    if (l == 0) {
      t.noalias() = dw * inputs;
    } else {
      t.noalias() = dw * workspace.post[i - 1];
      t.noalias() += weight(l) * workspace.tangent[i - 1];
    }
    t.colwise() += db;
    multiply_by_derivative(l + 1 == layers ? spec_.output_activation : spec_.hidden_activation,
                           workspace.pre[i], workspace.post[i], t);
  }
  return workspace.tangent.back();
}

template class BasicMlp<double>;
template class BasicMlp<float>;

}  // namespace saferl
