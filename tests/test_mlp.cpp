#include <gtest/gtest.h>

#include <random>

#include <saferl/nn/mlp.hpp>

#include "finite_difference.hpp"

namespace saferl {
namespace {

using testing::numerical_gradient;
using testing::relative_error;

struct MlpCase {
  std::vector<int> sizes;
  Activation hidden;
  Activation output;
};

class MlpDerivatives : public ::testing::TestWithParam<MlpCase> {};

Eigen::MatrixXd random_matrix(std::mt19937_64& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = normal(rng);
  return m;
}

// loss = sum(weights .* outputs) + 0.5 * sum(outputs^2): a scalar with a nonlinear dependence
double loss_of(const Eigen::MatrixXd& y, const Eigen::MatrixXd& weights) {
  return (weights.array() * y.array()).sum() + 0.5 * y.squaredNorm();
}

// Tests that reverse-mode gradients with respect to parameters and inputs, and the forward-mode
// Jacobian-vector product, match central finite differences to 1e-6 relative.
TEST_P(MlpDerivatives, MatchFiniteDifferences) {
  const MlpCase& param = GetParam();
  std::mt19937_64 rng(42);
  Mlp net(MlpSpec{param.sizes, param.hidden, param.output});
  net.initialize_glorot(rng);
  // non-zero biases, so that their gradients are exercised away from a special point
  Eigen::VectorXd theta = net.parameters() + 0.1 * random_matrix(rng, net.parameter_count(), 1);
  net.set_parameters(theta);
  // 300 samples: more than one column block of the forward pass
  const Eigen::MatrixXd x = random_matrix(rng, net.input_size(), 300);
  const Eigen::MatrixXd w = random_matrix(rng, net.output_size(), 300);
  MlpWorkspace ws;

  const Eigen::MatrixXd y = net.forward(x, ws);
  const Eigen::MatrixXd dy = w + y;  // d loss / d y
  Eigen::VectorXd grad(net.parameter_count());
  Eigen::MatrixXd input_grad;
  net.backward(x, ws, dy, grad, &input_grad);

  const auto loss_theta = [&](const Eigen::VectorXd& t) {
    Mlp copy = net;
    copy.set_parameters(t);
    MlpWorkspace local;
    return loss_of(copy.forward(x, local), w);
  };
  EXPECT_LE(relative_error(grad, numerical_gradient(loss_theta, theta)), 1e-6);

  const auto loss_x = [&](const Eigen::VectorXd& flat) {
    MlpWorkspace local;
    const Eigen::Map<const Eigen::MatrixXd> xm(flat.data(), x.rows(), x.cols());
    return loss_of(net.forward(xm, local), w);
  };
  const Eigen::VectorXd x_flat = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  const Eigen::VectorXd fd_input = numerical_gradient(loss_x, x_flat);
  EXPECT_LE(relative_error(Eigen::Map<const Eigen::VectorXd>(input_grad.data(), input_grad.size()),
                           fd_input), 1e-6);

  const Eigen::VectorXd v = random_matrix(rng, net.parameter_count(), 1);
  net.forward(x, ws);
  const Eigen::MatrixXd jv = net.jvp(x, ws, v);
  const double h = 1e-5;
  Mlp plus = net, minus = net;
  plus.set_parameters(theta + h * v);
  minus.set_parameters(theta - h * v);
  MlpWorkspace wp, wm;
  const Eigen::MatrixXd fd_jv = (plus.forward(x, wp) - minus.forward(x, wm)) / (2 * h);
  EXPECT_LE(relative_error(jv, fd_jv), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Architectures, MlpDerivatives,
    ::testing::Values(MlpCase{{9, 64, 32, 2}, Activation::tanh, Activation::identity},
                      MlpCase{{5, 16, 3}, Activation::sigmoid, Activation::sigmoid},
                      MlpCase{{4, 8, 8, 8, 1}, Activation::tanh, Activation::tanh},
                      MlpCase{{3, 1}, Activation::tanh, Activation::identity},
                      MlpCase{{6, 10, 2}, Activation::relu, Activation::identity}),
    [](const ::testing::TestParamInfo<MlpCase>& param_info) {
      std::string name;
      for (int s : param_info.param.sizes) name += std::to_string(s) + "_";
      return name + to_string(param_info.param.hidden) + "_" + to_string(param_info.param.output);
    });

// Tests that the float32 network (MlpFloat, the fits' fit_precision: float) computes what the
// float64 one does, to float rounding: outputs, parameter and input gradients, and the
// Jacobian-vector product, on every architecture above, from the same parameters.
TEST_P(MlpDerivatives, FloatNetworkMatchesTheDoubleOne) {
  const MlpCase& param = GetParam();
  std::mt19937_64 rng(7);
  Mlp net(MlpSpec{param.sizes, param.hidden, param.output});
  net.initialize_glorot(rng);
  net.set_parameters(net.parameters() + 0.1 * random_matrix(rng, net.parameter_count(), 1));
  MlpFloat single(net.spec());
  single.set_parameters(net.parameters().cast<float>());
  // values exactly representable in float, so that the inputs are the same numbers
  const Eigen::MatrixXd x = random_matrix(rng, net.input_size(), 300).cast<float>().cast<double>();
  const Eigen::MatrixXd dy = random_matrix(rng, net.output_size(), 300).cast<float>().cast<double>();
  const Eigen::VectorXd v = random_matrix(rng, net.parameter_count(), 1).cast<float>().cast<double>();
  const Eigen::MatrixXf xf = x.cast<float>(), dyf = dy.cast<float>();
  MlpWorkspace ws;
  MlpFloatWorkspace wsf;
  const Eigen::MatrixXd y = net.forward(x, ws);
  const Eigen::MatrixXd yf = single.forward(xf, wsf).cast<double>();
  EXPECT_LE(relative_error(yf, y), 1e-5);
  Eigen::VectorXd grad(net.parameter_count());
  Eigen::VectorXf gradf(net.parameter_count());
  Eigen::MatrixXd input_grad;
  Eigen::MatrixXf input_gradf;
  net.backward(x, ws, dy, grad, &input_grad);
  single.backward(xf, wsf, dyf, gradf, &input_gradf);
  EXPECT_LE(relative_error(gradf.cast<double>(), grad), 1e-5);
  EXPECT_LE(relative_error(input_gradf.cast<double>(), input_grad), 1e-5);
  const Eigen::MatrixXd jv = net.jvp(x, ws, v);
  const Eigen::MatrixXd jvf = single.jvp(xf, wsf, v.cast<float>()).cast<double>();
  EXPECT_LE(relative_error(jvf, jv), 1e-5);
  // and float rounding is there: the two are not the same computation
  EXPECT_GT(relative_error(yf, y), 0.0);
}

// Tests that the flat parameter view round-trips, its layout is [W (column-major), b] per layer,
// and the forward pass equals the layer formula written out by hand.
TEST(Mlp, FlatParametersAndForwardFormula) {
  std::mt19937_64 rng(5);
  Mlp net(MlpSpec{{3, 4, 2}, Activation::tanh, Activation::identity});
  EXPECT_EQ(net.parameter_count(), 3 * 4 + 4 + 4 * 2 + 2);
  const Eigen::VectorXd theta = random_matrix(rng, net.parameter_count(), 1);
  net.set_parameters(theta);
  EXPECT_EQ(net.parameters(), theta);
  const Eigen::Map<const Eigen::MatrixXd> W0(theta.data(), 4, 3);
  const Eigen::Map<const Eigen::VectorXd> b0(theta.data() + 12, 4);
  const Eigen::Map<const Eigen::MatrixXd> W1(theta.data() + 16, 2, 4);
  const Eigen::Map<const Eigen::VectorXd> b1(theta.data() + 24, 2);
  EXPECT_EQ(net.weight(0), W0);
  EXPECT_EQ(net.bias(1), b1);
  const Eigen::MatrixXd x = random_matrix(rng, 3, 7);
  MlpWorkspace ws;
  const Eigen::MatrixXd y = net.forward(x, ws);
  for (Eigen::Index i = 0; i < 7; ++i) {
    const Eigen::VectorXd h = (W0 * x.col(i) + b0).array().tanh();
    EXPECT_LE((y.col(i) - (W1 * h + b1)).norm(), 1e-14);
  }
  EXPECT_THROW(net.set_parameters(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(net.forward(Eigen::MatrixXd::Zero(2, 5), ws), std::invalid_argument);
  EXPECT_THROW(Mlp(MlpSpec{{3}, Activation::tanh, Activation::identity}), std::invalid_argument);
  EXPECT_THROW(Mlp(MlpSpec{{3, 0, 1}, Activation::tanh, Activation::identity}), std::invalid_argument);
}

// Tests that the activations equal their definitions: the vectorised tanh matches std::tanh to
// 4e-16 absolute over the whole range (saturation and NaN included), sigmoid its formula to a
// few ulps (Eigen's vectorised exp against the C library's: 1.1e-16 at 0.47 was seen on one CPU
// and build), relu exactly.
TEST(Activation, MatchesReferenceFunctions) {
  Eigen::ArrayXd x = Eigen::ArrayXd::LinSpaced(200001, -40.0, 40.0);
  x(0) = -800.0;  // exp underflow
  x(1) = 800.0;   // exp overflow
  Eigen::MatrixXd t = x.matrix();
  apply_activation(Activation::tanh, t);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(t(i) - std::tanh(x(i))));
  EXPECT_LE(worst, 4e-16);
  Eigen::MatrixXd s = x.matrix();
  apply_activation(Activation::sigmoid, s);
  for (Eigen::Index i = 2; i < x.size(); i += 997) EXPECT_NEAR(s(i), 1.0 / (1.0 + std::exp(-x(i))), 4e-16);
  Eigen::MatrixXd r = x.matrix();
  apply_activation(Activation::relu, r);
  EXPECT_EQ(r.minCoeff(), 0.0);
  EXPECT_EQ(r.maxCoeff(), 800.0);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Constant(1, 1, std::numeric_limits<double>::quiet_NaN());
  apply_activation(Activation::tanh, nan);
  EXPECT_TRUE(std::isnan(nan(0, 0)));
}

// predict goes over the batch in chunks: every output is the whole-batch forward's, bit for bit,
// for several outputs and a sigmoid output layer, and after a shorter batch; a wrong-sized output
// is refused
TEST(Mlp, PredictIsTheForwardOverTheWholeBatch) {
  std::mt19937_64 rng(6);
  Mlp net(MlpSpec{{5, 64, 3}, Activation::tanh, Activation::sigmoid});
  net.initialize_glorot(rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 2500);  // two whole chunks and a part
  MlpWorkspace whole_ws, ws;
  const Eigen::MatrixXd whole = net.forward(x, whole_ws);
  Eigen::MatrixXd out(3, 2500);
  net.predict(x.leftCols(7), ws, out.leftCols(7));
  net.predict(x, ws, out);
  EXPECT_EQ(out, whole);
  Eigen::MatrixXd wrong(3, 2499);
  EXPECT_THROW(net.predict(x, ws, wrong), std::invalid_argument);
}

// The float tanh (Eigen's vectorised rational approximation) against the double std::tanh: within
// 5e-7 absolute (a few float ulps of 1) over the whole range, +-1 in saturation, NaN kept; the
// matrix is 8 x n, so the values go through the vector code as in a layer.
TEST(Activation, FloatTanhIsWithinAFewUlps) {
  const Eigen::ArrayXd x = Eigen::ArrayXd::LinSpaced(8 * 20001, -40.0, 40.0);
  Eigen::MatrixXf t = Eigen::Map<const Eigen::MatrixXd>(x.data(), 8, 20001).cast<float>();
  const Eigen::MatrixXf input = t;
  apply_activation(Activation::tanh, t);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(t(i)) - std::tanh(static_cast<double>(input(i)))));
  EXPECT_LE(worst, 5e-7);
  EXPECT_EQ(t(0), -1.0f);
  EXPECT_EQ(t(t.size() - 1), 1.0f);
  Eigen::MatrixXf nan = Eigen::MatrixXf::Constant(8, 2, std::numeric_limits<float>::quiet_NaN());
  apply_activation(Activation::tanh, nan);
  EXPECT_TRUE(nan.array().isNaN().all());
}

// Tests Glorot-uniform initialisation: weights within +-sqrt(6/(fan_in+fan_out)), with the
// variance of that uniform law (2/(fan_in+fan_out)), zero biases, and determinism per seed.
TEST(Mlp, GlorotInitialisation) {
  Mlp net(MlpSpec{{200, 300, 1}, Activation::tanh, Activation::identity});
  std::mt19937_64 rng(9);
  net.initialize_glorot(rng);
  const auto W = net.weight(0);
  const double limit = std::sqrt(6.0 / 500.0);
  EXPECT_LE(W.cwiseAbs().maxCoeff(), limit);
  const double variance = W.squaredNorm() / static_cast<double>(W.size());
  EXPECT_NEAR(variance, 2.0 / 500.0, 0.02 * 2.0 / 500.0);
  EXPECT_EQ(net.bias(0).norm(), 0.0);
  Mlp again(net.spec());
  std::mt19937_64 rng2(9);
  again.initialize_glorot(rng2);
  EXPECT_EQ(again.parameters(), net.parameters());
  EXPECT_THROW(parse_activation("swish"), std::invalid_argument);
  EXPECT_EQ(parse_activation(to_string(Activation::relu)), Activation::relu);
}

// Tests the fan-in initialisation against its definition: every weight and bias of layer l in
// [-1/sqrt(fan_in_l), 1/sqrt(fan_in_l)], their spread that of the uniform (variance limit^2 / 3),
// biases drawn too; Glorot keeps zero biases.
TEST(Mlp, FanInInitialisationIsPyTorchsLinearDefault) {
  Mlp net(MlpSpec{{40, 64, 3}, Activation::tanh, Activation::identity});
  std::mt19937_64 rng(3);
  net.initialize(rng, NetworkInit::fan_in);
  for (int l = 0; l < net.layer_count(); ++l) {
    const double limit = 1.0 / std::sqrt(l == 0 ? 40.0 : 64.0);
    const Eigen::MatrixXd w = net.weight(l);
    const Eigen::VectorXd b = net.bias(l);
    EXPECT_LE(w.cwiseAbs().maxCoeff(), limit);
    EXPECT_LE(b.cwiseAbs().maxCoeff(), limit);
    EXPECT_GT(b.cwiseAbs().maxCoeff(), 0.0);
    if (l == 0) {
      EXPECT_NEAR(w.array().square().mean(), limit * limit / 3.0, 0.1 * limit * limit / 3.0);
    }
  }
  net.initialize(rng, NetworkInit::glorot);
  EXPECT_EQ(net.bias(0).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace saferl
