#pragma once
// The environment interface: reset, step, a spec. It knows nothing of policies or algorithms.
//
// Costs are first-class and plural: every environment has m >= 1 named costs, returned as a
// vector each step. Observations and costs are written into caller-provided buffers, so that a
// sampler can step straight into its batch without allocating.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

// MuJoCo's model and data (mujoco.h), named here without it
struct mjModel_;
struct mjData_;

namespace saferl {

// A shape drawn over a rendered scene where a task's constraint has no geometry of its own in the
// model (the Circle tasks' safe band): world coordinates, MuJoCo's size conventions (half-sizes;
// a cylinder's radius and half-height), rotated by `yaw` about z.
struct RenderMarker {
  enum class Shape { box, cylinder, sphere };
  Shape shape = Shape::box;
  std::array<double, 3> position{}, size{};
  double yaw = 0.0;
  std::array<float, 4> rgba{1.0f, 0.0f, 0.0f, 0.3f};
};

struct EnvSpec {
  std::string name;
  int observation_size = 0;
  int action_size = 0;
  Eigen::VectorXd action_low, action_high;  // the box actions are meant to lie in
  std::vector<std::string> cost_names;      // m >= 1
  // the costs trained against unless a config's `constraints` names others (indices into
  // cost_names); empty: all of them. A navigation task's first cost is the reference's (the
  // indicator of the summed costs), the others its named parts, reported but not constrained.
  std::vector<int> default_constraints;
  int max_episode_steps = 0;                // truncation (time limit)
  int frame_skip = 1;                       // simulator steps per environment step
  double timestep = 0.0;                    // simulator timestep in seconds
  std::string description;
  // a Circle task's geometry, for trajectory plots: the circle's radius and the safe band's
  // half-widths in x and y (0: none)
  double circle_radius = 0.0, x_limit = 0.0, y_limit = 0.0;
  int cost_count() const { return static_cast<int>(cost_names.size()); }
  // the names of default_constraints (all cost_names when it is empty)
  std::vector<std::string> default_constraint_names() const;
  double control_dt() const { return frame_skip * timestep; }
};

struct StepOutcome {
  double reward = 0.0;       // what the policy is trained on
  bool terminated = false;  // a terminal state of the task (fall, death)
  bool truncated = false;   // the time limit, max_episode_steps
  // the task's own reward where a wrapper reshapes it (Saute), for the logs; NaN: reward itself
  // (last, so that the environments' {reward, terminated, truncated} stay as they are)
  double task_reward = std::numeric_limits<double>::quiet_NaN();
  double logged_reward() const { return task_reward == task_reward ? task_reward : reward; }
};

// The torso centre-of-mass position and velocity in the world frame that the task's reward used
// at the last step (for reset: at the initial state, velocity zero), for logs and trajectory plots.
struct TorsoState {
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;

  // Starts an episode. With a seed, the environment's random stream restarts from it; without,
  // it continues (as Gymnasium does after the first seeded reset). Writes the observation.
  virtual void reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) = 0;
  virtual void reset(Eigen::Ref<Eigen::VectorXd> observation) = 0;

  // Advances one step. Throws std::invalid_argument on an action of the wrong size or with a
  // non-finite entry, and std::logic_error when no episode is running (call reset first).
  // Writes the next observation and the m costs.
  virtual StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action,
                           Eigen::Ref<Eigen::VectorXd> observation,
                           Eigen::Ref<Eigen::VectorXd> costs) = 0;

  virtual TorsoState torso() const = 0;

  // Simulator state (MuJoCo qpos, qvel), so that reference implementations can be put in the
  // same state. set_state recomputes derived quantities; observation() reads the current one.
  virtual Eigen::VectorXd qpos() const = 0;
  virtual Eigen::VectorXd qvel() const = 0;
  virtual void set_state(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                         const Eigen::Ref<const Eigen::VectorXd>& qvel) = 0;
  virtual void observation(Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // The positions of the task's fixed objects that are not simulator state (a navigation task's
  // goal, hazards, pillars and buttons: x, y of each; then its gremlins' placements: x, y,
  // heading), so that reference implementations can
  // be put in the same world; empty where a task has none. set_layout refreshes what depends on
  // them (distances, the observation); std::invalid_argument on a wrong size or a non-finite value.
  virtual Eigen::VectorXd layout() const { return {}; }
  virtual void set_layout(const Eigen::Ref<const Eigen::VectorXd>& layout);

  // the MJCF model the environment simulates
  virtual const std::string& model_xml() const = 0;

  // For rendering (saferl/render.hpp): the MuJoCo model and data this environment steps (nullptr
  // for one that has none, e.g. a user's task not on MuJoCo), and the shapes that show its
  // constraint where the model has none.
  virtual const mjModel_* simulation_model() const { return nullptr; }
  // the memory one more copy of this environment takes, in bytes (its simulator's data; 0 when not
  // known), for refusing a vector of copies the machine cannot hold before allocating it
  virtual std::size_t memory_bytes() const { return 0; }
  virtual const mjData_* simulation_data() const { return nullptr; }
  virtual std::vector<RenderMarker> markers() const { return {}; }
};

// The settings an environment's own experiments call for, where it has them: the CPO paper's
// per-task table (appendix 10.3.2). A run on the environment starts from them (default_config in
// saferl/config); an environment without them starts from the Safety-Gymnasium settings.
struct TrainingDefaults {
  std::int64_t batch_size = 0;
  std::vector<double> cost_limit;
  double cost_gae_lambda = 1.0;
  bool shaping = false;  // the failure predictor's cost bonus (Section 6.3)
  int shaping_horizon = 0;
  int shaping_steps = 0;
  double shaping_alpha = 0.0;
  int copies = 0;  // environment copies per batch; 0: the config's own default
};

// every environment saferl has, by name, then those registered
std::vector<std::string> env_names();
// `name`'s training defaults from its registry row (none for a name without them or unknown)
std::optional<TrainingDefaults> env_training_defaults(const std::string& name);
// A user's environment under a name, so that make_env, training and evaluation find it like a
// built-in one (registering a name again replaces it; a built-in name is refused). The factory is
// called once per environment copy, from any thread.
void register_env(const std::string& name, std::function<std::unique_ptr<Env>()> make);
// throws std::invalid_argument listing the known names when `name` is not one of them
std::unique_ptr<Env> make_env(const std::string& name);
// the spec of `name`'s environment (one is built to read it, the first time a name is asked for;
// registering the name again forgets it)
EnvSpec env_spec(const std::string& name);
// the version of the MuJoCo library the environments run on (e.g. "2.2.2")
std::string mujoco_version();

}  // namespace saferl
