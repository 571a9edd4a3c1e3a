#pragma once
// MuJoCo plumbing shared by every environment: models loaded from the embedded MJCF through
// MuJoCo's virtual file system, one immutable mjModel per model file shared by all environments
// (mj_step only reads it), one mjData and one random stream per environment.

#include <mujoco/mujoco.h>

#include <memory>
#include <random>
#include <string>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

// the embedded MJCF text of a model file; throws std::invalid_argument if there is none
const std::string& model_text(const std::string& file_name);
// compiled once per process and shared; thread-safe
std::shared_ptr<const mjModel> shared_model(const std::string& file_name);
// the same for a generated MJCF text, cached under `key` (one text per key)
std::shared_ptr<const mjModel> shared_model_from_text(const std::string& key, const std::string& text);

// mj_resetData's result for everything mj_forward reads, without its clearing of the whole buffer
// (on MuJoCo 2.2, over 72 MB with njmax 3000): what every environment's reset starts from
void reset_data(const mjModel* m, mjData* d);

class MujocoEnv : public Env {
 public:
  ~MujocoEnv() override;
  MujocoEnv(const MujocoEnv&) = delete;
  MujocoEnv& operator=(const MujocoEnv&) = delete;

  const EnvSpec& spec() const final { return spec_; }
  void reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) final;
  void reset(Eigen::Ref<Eigen::VectorXd> observation) final;
  StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action,
                   Eigen::Ref<Eigen::VectorXd> observation, Eigen::Ref<Eigen::VectorXd> costs) final;
  TorsoState torso() const final { return torso_; }
  Eigen::VectorXd qpos() const final;
  Eigen::VectorXd qvel() const final;
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                 const Eigen::Ref<const Eigen::VectorXd>& qvel) final;
  void observation(Eigen::Ref<Eigen::VectorXd> out) const final { write_observation(out); }
  const std::string& model_xml() const final { return model_xml_; }
  // the compiled model this environment simulates (shared by every copy)
  std::shared_ptr<const mjModel> model() const { return model_; }
  const mjModel* simulation_model() const final { return m_; }
  const mjData* simulation_data() const final { return d_; }
  std::size_t memory_bytes() const final;

 protected:
  // spec.frame_skip and spec.timestep are checked against the model
  MujocoEnv(EnvSpec spec, std::string model_file);
  // a model generated at run time (its text, cached under `key`)
  MujocoEnv(EnvSpec spec, std::string key, std::string model_xml);

  // the task: initial state (after the equivalent of mj_resetData), one step (simulate, reward, costs), observation
  virtual void reset_task() = 0;
  virtual StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                                Eigen::Ref<Eigen::VectorXd> costs) = 0;
  virtual void write_observation(Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // mj_forward on this environment's data, a MuJoCo error thrown naming the task
  void forward();
  // after set_state: a task that keeps quantities of the state (a distance) refreshes them
  virtual void state_changed() {}
  // before each of a step's mj_step calls: a task that drives mocap bodies (moving obstacles)
  // sets them here from d_->time, as the reference's mocap move() does
  virtual void before_substep() {}
  bool moves_mocaps_ = false;  // set by such a task, so that the others skip the call

  // ctrl = action, then frame_skip mj_step calls, then what after_step_ says: Gymnasium's MuJoCo
  // environments call mj_rnePostConstraint (for cfrc_ext and friends), Safety-Gymnasium's
  // navigation tasks mj_forward (fresh positions and sensors at the new state)
  void simulate(const Eigen::Ref<const Eigen::VectorXd>& action);
  enum class AfterStep { rne_post_constraint, forward };
  AfterStep after_step_ = AfterStep::rne_post_constraint;
  // qpos/qvel written, then mj_forward
  void set_physics_state(const double* qpos, const double* qvel);
  double uniform(double low, double high) { return std::uniform_real_distribution<double>(low, high)(rng_); }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }
  // uniform in {0, ..., n - 1}
  int uniform_index(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  // qpos0 + U(-scale_pos, scale_pos), qvel = U(-scale_vel, scale_vel) or scale_vel * N(0, 1)
  void reset_with_noise(double scale_pos, double scale_vel, bool normal_velocity);

  const mjModel* m_;
  mjData* d_;
  TorsoState torso_;
  EnvSpec spec_;

 private:
  void check_model();
  std::string model_file_;
  std::string model_xml_;
  std::shared_ptr<const mjModel> model_;
  std::mt19937_64 rng_;
  int steps_ = 0;
  bool running_ = false;
};

// sum of squares of the action, for control costs
inline double squared_norm(const Eigen::Ref<const Eigen::VectorXd>& a) { return a.squaredNorm(); }

}  // namespace saferl::envs
