// PPO's clipped-surrogate update (first_order.hpp), shared by PPO and the Lagrangian PPO methods.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include "saferl/algos/first_order.hpp"
#include "saferl/core/seeds.hpp"

namespace saferl {
namespace {

// exp(log pi - log pi_k) per sample (a plain loop: GCC 12 warns falsely inside Eigen's
// vectorised exp for AVX-512)
Eigen::ArrayXd ratios_of(const Eigen::Ref<const Eigen::VectorXd>& log_likelihoods,
                         const Eigen::Ref<const Eigen::VectorXd>& old_log_likelihoods) {
  Eigen::ArrayXd r(log_likelihoods.size());
  for (Eigen::Index j = 0; j < r.size(); ++j) r(j) = std::exp(log_likelihoods(j) - old_log_likelihoods(j));
  return r;
}

}  // namespace

std::vector<AlgorithmParameter> minibatch_parameters() {
  return {
      integer_parameter("policy_epochs", 40, 1, 100000, "first-order methods: passes over the batch per iteration (at most)"),
      integer_parameter("policy_minibatch", 64, 1, 1 << 30, "first-order methods: the policy's minibatch size"),
      number_parameter("policy_lr", 3e-4, 1e-12, 10.0, "first-order methods: the policy's Adam learning rate"),
      number_parameter("policy_target_kl", 0.02, 0.0, kAnyFinite,
                       "first-order methods: no further epoch once the batch's mean KL exceeds it (0: never stop early)"),
      number_parameter("policy_max_grad_norm", 40.0, 0.0, kAnyFinite, "first-order methods: gradient norm clip (0: none)"),
      choice_parameter("policy_lr_decay", {"linear", "constant"}, "linear",
                       "first-order methods: the learning rate falls linearly to 0 at the last iteration, or stays"),
      choice_parameter("policy_shuffle", {"update", "epoch"}, "update",
                       "first-order methods: one minibatch order per update, or a new one each epoch (the most-used "
                       "peer's)"),
  };
}

AlgorithmParameter clip_parameter() { return number_parameter("ppo_clip", 0.2, 1e-6, 10.0, "PPO's clip range epsilon of the ratio"); }

double clip_of(const AlgorithmContext& c) { return c.number("ppo_clip"); }

MinibatchOptions minibatch_options(const AlgorithmContext& c) {
  MinibatchOptions o;
  o.epochs = c.integer("policy_epochs");
  o.minibatch = c.integer("policy_minibatch");
  o.learning_rate = c.number("policy_lr");
  o.target_kl = c.number("policy_target_kl");
  o.max_grad_norm = c.number("policy_max_grad_norm");
  o.linear_decay = c.choice("policy_lr_decay") == "linear";
  o.reshuffle_each_epoch = c.choice("policy_shuffle") == "epoch";
  o.iterations = std::max(1, c.iterations);
  o.seed = c.seed;
  o.threads = c.trust_region.threads;
  return o;
}

double clipped_surrogate_weights(const Eigen::Ref<const Eigen::ArrayXd>& ratios,
                                 const Eigen::Ref<const Eigen::ArrayXd>& advantages, double clip,
                                 Eigen::Ref<Eigen::ArrayXd> weights) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < ratios.size(); ++j) {
    const double r = ratios(j), a = advantages(j);
    const double unclipped = r * a, clipped = std::clamp(r, 1.0 - clip, 1.0 + clip) * a;
    // inside the range the two terms are one; outside it the clipped term is constant in theta
    const bool inside = r >= 1.0 - clip && r <= 1.0 + clip;
    weights(j) = inside || unclipped <= clipped ? unclipped : 0.0;
    sum += std::min(unclipped, clipped);
  }
  return sum;
}

MinibatchObjective clipped_surrogate(double clip) {
  return [clip](const GaussianPolicy& policy, const Minibatch& b, PolicyWorkspace& ws, Eigen::Ref<Eigen::VectorXd> gradient) {
    if (b.observations.cols() == 0) return;
    Eigen::VectorXd ll;
    policy.log_likelihood(b.observations, b.actions, ws, ll);
    const Eigen::ArrayXd ratios = ratios_of(ll, b.old_log_likelihoods);
    Eigen::ArrayXd weights(ratios.size());
    clipped_surrogate_weights(ratios, b.advantages.col(0).array(), clip, weights);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(gradient.size());
    policy.weighted_log_likelihood_gradient(b.observations, b.actions, weights.matrix(), ws, g);
    gradient += g / static_cast<double>(b.whole_size);
  };
}

MinibatchObjective kl_regularised_surrogate(double lambda, double eta) {
  return [lambda, eta](const GaussianPolicy& policy, const Minibatch& b, PolicyWorkspace& ws,
                       Eigen::Ref<Eigen::VectorXd> gradient) {
    if (b.observations.cols() == 0) return;
    const Eigen::Index k = b.observations.cols(), act = policy.action_size();
    const Eigen::Index net = policy.mean_network().parameter_count();
    const Eigen::MatrixXd mu = policy.mean(b.observations, ws);  // (the forward pass backward() needs)
    const Eigen::ArrayXd log_std = policy.log_std().array(), old_log_std = b.old_log_std.array();
    const Eigen::ArrayXd var = (2 * log_std).exp(), old_var = (2 * old_log_std).exp(), inv_std = (-log_std).exp();
    Eigen::MatrixXd out(act, k);  // d(objective)/d(mean), per sample
    Eigen::VectorXd log_std_gradient = Eigen::VectorXd::Zero(act);
    for (Eigen::Index j = 0; j < k; ++j) {
      const Eigen::ArrayXd diff = (mu.col(j) - b.old_means.col(j)).array();
      const double kl = (old_log_std - log_std + (var + diff.square()) / (2 * old_var) - 0.5).sum();
      if (!(kl <= eta)) {
        out.col(j).setZero();
        continue;
      }
      const Eigen::ArrayXd z = (b.actions.col(j) - mu.col(j)).array() * inv_std;
      const double log_ratio = -0.5 * z.square().sum() - log_std.sum() -
                               0.5 * static_cast<double>(act) * std::log(2 * std::numbers::pi) - b.old_log_likelihoods(j);
      const double w = std::exp(log_ratio) * b.advantages(j, 0) / lambda;  // d(r A / lambda) = w grad log pi
      out.col(j) = (w * z * inv_std - diff / old_var).matrix();
      log_std_gradient += (w * (z.square() - 1.0) - (var / old_var - 1.0)).matrix();
    }
    Eigen::VectorXd g(policy.parameter_count());
    policy.mean_network().backward(b.observations, ws.network, out, g.head(net));
    g.tail(act) = log_std_gradient;
    gradient += g / static_cast<double>(b.whole_size);
  };
}

MinibatchPolicyUpdate::MinibatchPolicyUpdate(Eigen::Index parameter_count, const MinibatchOptions& options)
    : options_(options), adam_(parameter_count, AdamOptions{options.learning_rate}) {}

Eigen::VectorXd MinibatchPolicyUpdate::state() const {
  const Eigen::Index p = adam_.first_moment().size();
  Eigen::VectorXd s(2 * p + 2);
  s << adam_.first_moment(), adam_.second_moment(), static_cast<double>(adam_.step_count()),
      static_cast<double>(updates_);
  return s;
}

void MinibatchPolicyUpdate::set_state(const Eigen::VectorXd& s) {
  const Eigen::Index p = adam_.first_moment().size();
  if (s.size() != 2 * p + 2) throw std::invalid_argument("the clipped-surrogate update's state has the wrong size");
  if (!(s(2 * p) >= 0 && s(2 * p + 1) >= 0 && s(2 * p) == std::floor(s(2 * p)) && s(2 * p + 1) == std::floor(s(2 * p + 1))))
    throw std::invalid_argument("the clipped-surrogate update's counters are not whole numbers >= 0");
  adam_.set_state(s.head(p), s.segment(p, p), static_cast<std::int64_t>(s(2 * p)));
  updates_ = static_cast<std::int64_t>(s(2 * p + 1));
}

UpdateStats MinibatchPolicyUpdate::update(GaussianPolicy& policy, const UpdateInput& in,
                                          const Eigen::MatrixXd& advantages, const MinibatchObjective& objective,
                                          bool new_iteration) {
  const Eigen::MatrixXd& obs = *in.observations;
  const Eigen::MatrixXd& actions = *in.actions;
  const Eigen::VectorXd& old_ll = *in.log_likelihoods;
  const Eigen::Index n = obs.cols(), total = in.total(), offset = in.batch_offset;
  const Communicator& comm = in.comm();
  const int act = policy.action_size();

  if (!new_iteration && updates_ == 0) throw std::logic_error("a second update before the iteration's first");
  if (!new_iteration) --updates_;  // the iteration's first update's rate and order
  double rate = options_.learning_rate;
  if (options_.linear_decay)
    rate *= std::max(0.0, 1.0 - static_cast<double>(updates_) / static_cast<double>(options_.iterations));
  UpdateStats stats;
  stats.step_fraction = rate;
  ++updates_;
  PolicyWorkspace ws;
  const Eigen::MatrixXd old_means = policy.mean(obs, ws);
  const Eigen::VectorXd old_log_std = policy.log_std();
  const auto whole_batch_kl = [&] {
    const double local = n > 0 ? policy.mean_kl_of_means(policy.mean(obs, ws), old_means, old_log_std, ws) : 0.0;
    const double share = local * static_cast<double>(n) / static_cast<double>(total);
    return comm.distributed() ? comm.sum(share) : share;
  };
  if (rate > 0.0) {
    adam_.set_learning_rate(rate);
    // the minibatches: a permutation of the whole batch's columns, the same on every rank (and for
    // every epoch unless reshuffle_each_epoch)
    std::mt19937_64 rng(mix_seed(options_.seed, static_cast<std::uint64_t>(updates_), 0x990));
    std::vector<Eigen::Index> order(static_cast<std::size_t>(total));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
    Eigen::VectorXd theta = policy.parameters(), gradient(theta.size());
    Eigen::MatrixXd mb_obs(obs.rows(), options_.minibatch), mb_act(act, options_.minibatch),
        mb_means(act, options_.minibatch);
    Eigen::VectorXd mb_old(options_.minibatch);
    Eigen::MatrixXd mb_adv(options_.minibatch, advantages.cols());
    for (int epoch = 0; epoch < options_.epochs; ++epoch) {
      // a new order each epoch after the first (the most-used peer's), from the same generator
      if (epoch > 0 && options_.reshuffle_each_epoch)
        for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
      for (Eigen::Index start = 0; start < total; start += options_.minibatch) {
        const Eigen::Index size = std::min<Eigen::Index>(options_.minibatch, total - start);
        Eigen::Index local = 0;  // this share's columns of the minibatch
        for (Eigen::Index i = start; i < start + size; ++i) {
          const Eigen::Index j = order[static_cast<std::size_t>(i)] - offset;
          if (j < 0 || j >= n) continue;
          mb_obs.col(local) = obs.col(j);
          mb_act.col(local) = actions.col(j);
          mb_means.col(local) = old_means.col(j);
          mb_old(local) = old_ll(j);
          mb_adv.row(local) = advantages.row(j);
          ++local;
        }
        if (new_iteration && in.minibatch_hook) in.minibatch_hook(order, start, size);
        gradient.setZero();
        objective(policy,
                  Minibatch{mb_obs.leftCols(local), mb_act.leftCols(local), mb_old.head(local), mb_adv.topRows(local),
                            mb_means.leftCols(local), old_log_std, size, comm},
                  ws, gradient);
        if (comm.distributed()) comm.sum(gradient);
        gradient = -gradient;  // the loss's gradient
        const double norm = gradient.norm();
        if (options_.max_grad_norm > 0.0 && norm > options_.max_grad_norm) gradient *= options_.max_grad_norm / norm;
        adam_.step(theta, gradient);
        policy.set_parameters(theta);
      }
      ++stats.line_search_steps;
      stats.kl = whole_batch_kl();
      if (options_.target_kl > 0.0 && stats.kl > options_.target_kl) break;
    }
  }
  // the plain surrogate's rise over the batch, for the progress row
  Eigen::VectorXd ll_all;
  policy.log_likelihood(obs, actions, ws, ll_all);
  const Eigen::ArrayXd ratios = ratios_of(ll_all, old_ll);
  const double local_sum = ((ratios - 1.0) * advantages.col(0).array()).sum();
  stats.surrogate_improvement = (comm.distributed() ? comm.sum(local_sum) : local_sum) / static_cast<double>(total);
  if (stats.line_search_steps == 0) stats.kl = whole_batch_kl();
  stats.entropy = policy.entropy();
  stats.accepted = stats.line_search_steps > 0;
  return stats;
}

}  // namespace saferl
