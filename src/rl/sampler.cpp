#include "saferl/rl/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "saferl/core/parallel.hpp"
#include "saferl/rl/actor.hpp"

namespace saferl {

namespace {

// what one copy produced, merged into the batch in copy order afterwards
struct CopyResult {
  std::vector<double> returns;
  std::vector<Eigen::VectorXd> costs;
  std::vector<int> lengths;
  std::vector<Eigen::Index> episode_start;
  std::vector<Eigen::Index> cut_columns;
  std::vector<Eigen::VectorXd> cut_observations;
};

}  // namespace

CopyRange CopyRange::share(int total, int rank, int ranks) {
  if (ranks < 1 || rank < 0 || rank >= ranks) throw std::invalid_argument("CopyRange: bad rank");
  if (total < ranks)
    throw std::invalid_argument("envs = " + std::to_string(total) + " environment copies cannot be shared by " +
                                std::to_string(ranks) + " ranks: set envs to at least the number of ranks");
  const auto first = static_cast<int>(even_share_start(total, ranks, rank));
  return CopyRange{first, static_cast<int>(even_share_start(total, ranks, rank + 1)) - first, total};
}

Sampler::Sampler(const std::string& env_name, int copies, int threads)
    : Sampler(env_name, CopyRange{0, copies, copies}, threads) {}

Sampler::Sampler(const std::string& env_name, CopyRange range, int threads)
    : Sampler([&env_name] { return make_env(env_name); }, range, threads) {}

Sampler::Sampler(const std::function<std::unique_ptr<Env>()>& make, CopyRange range, int threads)
    : range_(range), threads_(threads) {
  if (range.count < 1) throw std::invalid_argument("sampler: the number of environment copies must be >= 1");
  if (range.first < 0 || range.first + range.count > range.total)
    throw std::invalid_argument("sampler: the copy range is outside the batch's copies");
  if (threads < 1) throw std::invalid_argument("sampler: threads must be >= 1");
  for (int i = 0; i < range.count; ++i) envs_.push_back(make());
}

namespace {
// the first column of global copy i in a batch of `steps` over `total` copies (any batch size)
Eigen::Index copy_start(Eigen::Index steps, Eigen::Index total, Eigen::Index i) {
  return even_share_start(steps, total, i);
}
}  // namespace

Eigen::Index Sampler::share_offset(Eigen::Index steps) const { return copy_start(steps, range_.total, range_.first); }

Eigen::Index Sampler::share_size(Eigen::Index steps) const {
  return copy_start(steps, range_.total, range_.first + range_.count) - share_offset(steps);
}

Sampler::~Sampler() = default;

const EnvSpec& Sampler::spec() const { return envs_.front()->spec(); }

void Sampler::sample(const GaussianPolicy& policy, const ObservationNormalizer& normalizer,
                     std::uint64_t seed, std::int64_t iteration, Eigen::Index steps, Batch& batch) {
  const EnvSpec& spec = this->spec();
  const auto copies = static_cast<Eigen::Index>(envs_.size());
  if (steps < range_.total)
    throw std::invalid_argument("sampler: batch size " + std::to_string(steps) +
                                " is smaller than the number of environment copies (" +
                                std::to_string(range_.total) + ")");
  const Eigen::Index total_steps = steps, offset = share_offset(total_steps);
  steps = share_size(total_steps);
  const int obs_size = spec.observation_size, act_size = spec.action_size, m = spec.cost_count();
  batch.observations.resize(obs_size, steps);
  batch.actions.resize(act_size, steps);
  batch.log_likelihoods.resize(steps);
  batch.rewards.resize(steps);
  batch.costs.resize(m, steps);
  batch.terminal.assign(static_cast<std::size_t>(steps), 0);
  batch.cut.assign(static_cast<std::size_t>(steps), 0);
  batch.ended.assign(static_cast<std::size_t>(steps), 0);

  // local copy i is global copy range_.first + i; its columns here are its global ones - offset
  std::vector<Eigen::Index> start(static_cast<std::size_t>(copies) + 1, 0);
  for (Eigen::Index i = 0; i <= copies; ++i)
    start[static_cast<std::size_t>(i)] = copy_start(total_steps, range_.total, range_.first + i) - offset;

  std::vector<CopyResult> results(static_cast<std::size_t>(copies));
  auto run_copy = [&](Eigen::Index i, PolicyWorkspace& ws) {
    Env& env = *envs_[static_cast<std::size_t>(i)];
    CopyResult& out = results[static_cast<std::size_t>(i)];
    const auto global = static_cast<std::uint64_t>(range_.first + i);  // seeds follow the global copy
    std::mt19937_64 noise_rng(mix_seed(seed, static_cast<std::uint64_t>(iteration), 2 * global + 1));
    std::normal_distribution<double> normal(0.0, 1.0);
    const auto draw = [&] { return normal(noise_rng); };
    PolicyActor actor(policy, normalizer, ws);
    Eigen::VectorXd obs(obs_size), next(obs_size), costs(m), action(act_size), clipped(act_size);
    env.reset(mix_seed(seed, static_cast<std::uint64_t>(iteration), 2 * global), obs);
    const Eigen::Index begin = start[static_cast<std::size_t>(i)], end = start[static_cast<std::size_t>(i) + 1];
    double episode_return = 0.0;
    Eigen::VectorXd episode_cost = Eigen::VectorXd::Zero(m);
    int episode_length = 0;
    out.episode_start.push_back(begin);
    for (Eigen::Index col = begin; col < end; ++col) {
      batch.observations.col(col) = obs;
      const double squared = actor.act(obs, draw, action);
      batch.actions.col(col) = action;
      batch.log_likelihoods(col) = actor.log_constant() - 0.5 * squared;
      // the environment gets the action clipped to its box (unless clip_actions_ is off); the
      // batch keeps the sample
      clipped = clip_actions_ ? Eigen::VectorXd(action.cwiseMax(spec.action_low).cwiseMin(spec.action_high)) : action;
      const StepOutcome s = env.step(clipped, next, costs);
      // an environment's output (a plugin's may go wrong) is finite, or the batch is refused here,
      // named, instead of failing far away in the update (an observation after a terminal step,
      // which nothing reads, may be what ended the episode: a simulation that diverged)
      const bool bad_observation = !s.terminated && !next.allFinite();
      if (bad_observation || !std::isfinite(s.reward) || !costs.allFinite())
        throw std::runtime_error("environment " + spec.name + " returned a non-finite " +
                                 (bad_observation ? "observation" : !std::isfinite(s.reward) ? "reward" : "cost") +
                                 " at step " + std::to_string(episode_length + 1) + " of an episode (copy " +
                                 std::to_string(range_.first + i) + ", iteration " + std::to_string(iteration) + ")");
      batch.rewards(col) = s.reward;
      batch.costs.col(col) = costs;
      episode_return += s.logged_reward();
      episode_cost += costs;
      ++episode_length;
      const bool last = col + 1 == end;
      if (s.terminated) batch.terminal[static_cast<std::size_t>(col)] = 1;
      if (!s.terminated && (s.truncated || last)) {
        batch.cut[static_cast<std::size_t>(col)] = 1;
        out.cut_columns.push_back(col);
        out.cut_observations.push_back(next);
      }
      if (s.terminated || s.truncated) {
        batch.ended[static_cast<std::size_t>(col)] = 1;
        out.returns.push_back(episode_return);
        out.costs.push_back(episode_cost);
        out.lengths.push_back(episode_length);
        episode_return = 0.0;
        episode_cost.setZero();
        episode_length = 0;
        if (!last) {
          env.reset(obs);
          out.episode_start.push_back(col + 1);
        }
      } else {
        obs = next;
      }
    }
  };

  // one scratch workspace per thread; a copy's steps do not depend on which thread runs it
  std::vector<PolicyWorkspace> workspaces(static_cast<std::size_t>(std::min<Eigen::Index>(threads_, copies)));
  parallel_for(static_cast<std::size_t>(copies), threads_, [&](std::size_t i, std::size_t worker) {
    run_copy(static_cast<Eigen::Index>(i), workspaces[worker]);
  });

  batch.episode_returns.clear();
  batch.episode_costs.clear();
  batch.episode_lengths.clear();
  batch.episode_start.clear();
  batch.bootstrap_index.assign(static_cast<std::size_t>(steps), -1);
  Eigen::Index cuts = 0;
  for (const CopyResult& r : results) cuts += static_cast<Eigen::Index>(r.cut_columns.size());
  batch.bootstrap_observations.resize(obs_size, cuts);
  Eigen::Index k = 0;
  for (const CopyResult& r : results) {
    batch.episode_returns.insert(batch.episode_returns.end(), r.returns.begin(), r.returns.end());
    batch.episode_costs.insert(batch.episode_costs.end(), r.costs.begin(), r.costs.end());
    batch.episode_lengths.insert(batch.episode_lengths.end(), r.lengths.begin(), r.lengths.end());
    batch.episode_start.insert(batch.episode_start.end(), r.episode_start.begin(), r.episode_start.end());
    for (std::size_t j = 0; j < r.cut_columns.size(); ++j, ++k) {
      batch.bootstrap_index[static_cast<std::size_t>(r.cut_columns[j])] = k;
      batch.bootstrap_observations.col(k) = r.cut_observations[j];
    }
  }
}

Sampler::EvaluationResult Sampler::evaluate(const GaussianPolicy& policy,
                                            const ObservationNormalizer& normalizer,
                                            std::uint64_t seed, int episodes, bool deterministic) {
  if (episodes < 1) throw std::invalid_argument("evaluate: episodes must be >= 1");
  const EnvSpec& spec = this->spec();
  Env& env = *envs_.front();
  EvaluationResult result;
  PolicyWorkspace ws;
  std::mt19937_64 noise_rng(mix_seed(seed, 0xe7a1));
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto draw = [&] { return normal(noise_rng); };
  PolicyActor actor(policy, normalizer, ws);
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count()), action(spec.action_size);
  for (int e = 0; e < episodes; ++e) {
    env.reset(mix_seed(seed, static_cast<std::uint64_t>(e), 0xe7a1), obs);
    double ret = 0.0;
    Eigen::VectorXd cost = Eigen::VectorXd::Zero(spec.cost_count());
    int length = 0;
    while (true) {
      if (deterministic) actor.act_mean(obs, action); else actor.act(obs, draw, action);
      action = action.cwiseMax(spec.action_low).cwiseMin(spec.action_high);
      const StepOutcome s = env.step(action, obs, costs);
      ret += s.logged_reward();
      cost += costs;
      ++length;
      if (s.terminated || s.truncated) break;
    }
    result.returns.push_back(ret);
    result.costs.push_back(cost);
    result.lengths.push_back(length);
  }
  return result;
}

}  // namespace saferl
