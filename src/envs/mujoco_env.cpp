#include "envs/mujoco_env.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "envs/embedded_models.hpp"
#include "saferl/envs/mujoco_guard.hpp"

namespace saferl::envs {

const std::string& model_text(const std::string& file_name) {
  static const std::map<std::string, std::string> texts = [] {
    std::map<std::string, std::string> out;
    for (int i = 0; i < kEmbeddedModelCount; ++i) out[kEmbeddedModels[i].file_name] = kEmbeddedModels[i].text;
    return out;
  }();
  const auto it = texts.find(file_name);
  if (it == texts.end()) throw std::invalid_argument("no embedded MJCF model named '" + file_name + "'");
  return it->second;
}

namespace {

std::mutex& cache_mutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<std::string, std::shared_ptr<const mjModel>>& cache() {
  static std::map<std::string, std::shared_ptr<const mjModel>> models;
  return models;
}

// compiles an MJCF text through MuJoCo's virtual file system; the caller holds the cache's lock
std::shared_ptr<const mjModel> compile(const std::string& file_name, const std::string& text) {
  // mjVFS holds fixed arrays of names (megabytes): keep it off the stack
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), static_cast<int>(text.size())) != 0)
    throw std::runtime_error("could not create MuJoCo virtual file " + file_name);
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  std::memcpy(vfs->filedata[index], text.data(), text.size());
  char error[1000] = "";
  mjModel* model = nullptr;
  mjVFS* files = vfs.get();
  mujoco_guarded("compiling " + file_name, [&] { model = mj_loadXML(file_name.c_str(), files, error, sizeof(error)); });
  mj_deleteVFS(vfs.get());
  if (model == nullptr) throw std::runtime_error("MuJoCo could not compile " + file_name + ": " + error);
  std::shared_ptr<const mjModel> shared(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
  cache()[file_name] = shared;
  return shared;
}

}  // namespace

// mj_resetData without clearing the computation's scratch. MuJoCo before 2.3 sizes mjData's
// buffer by njmax (efc_AR alone is njmax^2 doubles: 72 MB with the navigation models' njmax 3000),
// and mj_resetData's memset of it took 2-3 ms a reset on MuJoCo 2.2.2, the time of 15-40 steps. The
// rest of the buffer is what mj_forward writes before it reads it; what it does not write,
// mj_resetData resets one by one after its memset ("arrays not affected by mj_forward"), and so
// does this, with the header. Zeroed too, as the memset left them: what mj_forward computes only
// for some models (mj_rnePostConstraint's accelerations and forces, for acceleration and force
// sensors; the subtree velocities, for their sensors) or never (mj_inverse's force), since an
// observation may read them before the first step (the humanoid's reads cfrc_ext). From 2.3 the
// constraint arrays live in an arena that mj_resetData does not clear, and it is called as is.
void reset_data(const mjModel* m, mjData* d) {
#if mjVERSION_HEADER < 230
  d->pstack = 0;
  d->maxuse_stack = d->maxuse_con = d->maxuse_efc = 0;
  std::memset(d->warning, 0, sizeof(d->warning));
  std::memset(d->timer, 0, sizeof(d->timer));
  std::memset(d->solver, 0, sizeof(d->solver));
  d->solver_iter = d->solver_nnz = 0;
  mju_zero(d->solver_fwdinv, 2);
  d->ne = d->nf = d->nefc = d->ncon = 0;
  d->time = 0.0;
  mju_zero(d->energy, 2);
  mju_copy(d->qpos, m->qpos0, m->nq);
  mju_zero(d->qvel, m->nv);
  mju_zero(d->act, m->na);
  mju_zero(d->ctrl, m->nu);
  mju_zero(d->qfrc_applied, m->nv);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  mju_zero(d->qacc, m->nv);
  mju_zero(d->qacc_warmstart, m->nv);
  mju_zero(d->act_dot, m->na);
  mju_zero(d->userdata, m->nuserdata);
  mju_zero(d->sensordata, m->nsensordata);
  mju_zero(d->cacc, 6 * m->nbody);
  mju_zero(d->cfrc_int, 6 * m->nbody);
  mju_zero(d->cfrc_ext, 6 * m->nbody);
  mju_zero(d->subtree_linvel, 3 * m->nbody);
  mju_zero(d->subtree_angmom, 3 * m->nbody);
  mju_zero(d->qfrc_inverse, m->nv);
  for (int i = 0; i < m->nbody; ++i) {
    const int id = m->body_mocapid[i];
    if (id >= 0) {
      mju_copy3(d->mocap_pos + 3 * id, m->body_pos + 3 * i);
      mju_copy4(d->mocap_quat + 4 * id, m->body_quat + 4 * i);
    }
  }
#else
  mj_resetData(m, d);
#endif
}

std::shared_ptr<const mjModel> shared_model(const std::string& file_name) {
  const std::lock_guard<std::mutex> lock(cache_mutex());
  if (auto it = cache().find(file_name); it != cache().end()) return it->second;
  return compile(file_name, model_text(file_name));
}

std::shared_ptr<const mjModel> shared_model_from_text(const std::string& key, const std::string& text) {
  const std::lock_guard<std::mutex> lock(cache_mutex());
  if (auto it = cache().find(key); it != cache().end()) return it->second;
  return compile(key, text);
}

MujocoEnv::MujocoEnv(EnvSpec spec, std::string model_file)
    : spec_(std::move(spec)),
      model_file_(std::move(model_file)),
      model_xml_(model_text(model_file_)),
      model_(shared_model(model_file_)) {
  check_model();
}

MujocoEnv::MujocoEnv(EnvSpec spec, std::string key, std::string model_xml)
    : spec_(std::move(spec)),
      model_file_(std::move(key)),
      model_xml_(std::move(model_xml)),
      model_(shared_model_from_text(model_file_, model_xml_)) {
  check_model();
}

void MujocoEnv::check_model() {
  m_ = model_.get();
  mujoco_guarded(spec_.name, [&] { d_ = mj_makeData(m_); });
  if (d_ == nullptr) throw std::runtime_error("MuJoCo could not allocate data for " + model_file_);
  if (std::abs(m_->opt.timestep - spec_.timestep) > 1e-12)
    throw std::logic_error(spec_.name + ": spec timestep differs from the model's");
  if (m_->nu != spec_.action_size) throw std::logic_error(spec_.name + ": action size differs from the model's");
  forward();
}

void MujocoEnv::forward() {
  mujoco_guarded(spec_.name, [this] { mj_forward(m_, d_); });
}

MujocoEnv::~MujocoEnv() { mj_deleteData(d_); }

std::size_t MujocoEnv::memory_bytes() const {
  // mjData's main buffer and its stack (counted in bytes as narena since MuJoCo 3), and this object
#if mjVERSION_HEADER >= 300
  const std::size_t stack = static_cast<std::size_t>(d_->narena);
#else
  const std::size_t stack = static_cast<std::size_t>(d_->nstack) * sizeof(mjtNum);
#endif
  return static_cast<std::size_t>(d_->nbuffer) + stack + sizeof(*this);
}

void MujocoEnv::reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) {
  rng_.seed(seed);
  reset(observation);
}

void MujocoEnv::reset(Eigen::Ref<Eigen::VectorXd> observation) {
  if (observation.size() != spec_.observation_size)
    throw std::invalid_argument(spec_.name + ": observation buffer has size " +
                                std::to_string(observation.size()) + ", expected " +
                                std::to_string(spec_.observation_size));
  mujoco_guarded(spec_.name, [this] { reset_data(m_, d_); });
  torso_ = TorsoState{};
  reset_task();
  steps_ = 0;
  running_ = true;
  write_observation(observation);
}

StepOutcome MujocoEnv::step(const Eigen::Ref<const Eigen::VectorXd>& action,
                            Eigen::Ref<Eigen::VectorXd> observation, Eigen::Ref<Eigen::VectorXd> costs) {
  if (!running_) throw std::logic_error(spec_.name + ": no episode is running: call reset first");
  if (action.size() != spec_.action_size)
    throw std::invalid_argument(spec_.name + ": action has size " + std::to_string(action.size()) +
                                ", expected " + std::to_string(spec_.action_size));
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action(i)))
      throw std::invalid_argument(spec_.name + ": action[" + std::to_string(i) + "] is not finite");
  }
  if (observation.size() != spec_.observation_size || costs.size() != spec_.cost_count())
    throw std::invalid_argument(spec_.name + ": observation or cost buffer has the wrong size");
  StepOutcome out = step_task(action, costs);
  ++steps_;
  write_observation(observation);
  if (!out.terminated && !(observation.allFinite() && std::isfinite(out.reward) && costs.allFinite()))
    throw std::runtime_error(spec_.name + ": the simulation became non-finite at step " +
                             std::to_string(steps_) + " (state diverged)");
  out.truncated = !out.terminated && steps_ >= spec_.max_episode_steps;
  if (out.terminated || out.truncated) running_ = false;
  return out;
}

void MujocoEnv::simulate(const Eigen::Ref<const Eigen::VectorXd>& action) {
  for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = action(i);
  for (int k = 0; k < spec_.frame_skip; ++k) {
    if (moves_mocaps_) before_substep();
    mujoco_guarded(spec_.name, [this] { mj_step(m_, d_); });
  }
  if (after_step_ == AfterStep::forward) {
    forward();
  } else {
    mujoco_guarded(spec_.name, [this] { mj_rnePostConstraint(m_, d_); });
  }
}

void MujocoEnv::set_physics_state(const double* qpos, const double* qvel) {
  std::memcpy(d_->qpos, qpos, sizeof(double) * static_cast<std::size_t>(m_->nq));
  std::memcpy(d_->qvel, qvel, sizeof(double) * static_cast<std::size_t>(m_->nv));
  forward();
}

void MujocoEnv::reset_with_noise(double scale_pos, double scale_vel, bool normal_velocity) {
  for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = m_->qpos0[i] + uniform(-scale_pos, scale_pos);
  for (int i = 0; i < m_->nv; ++i)
    d_->qvel[i] = normal_velocity ? scale_vel * normal() : uniform(-scale_vel, scale_vel);
  forward();
}

Eigen::VectorXd MujocoEnv::qpos() const { return Eigen::Map<const Eigen::VectorXd>(d_->qpos, m_->nq); }
Eigen::VectorXd MujocoEnv::qvel() const { return Eigen::Map<const Eigen::VectorXd>(d_->qvel, m_->nv); }

void MujocoEnv::set_state(const Eigen::Ref<const Eigen::VectorXd>& qpos,
                          const Eigen::Ref<const Eigen::VectorXd>& qvel) {
  if (qpos.size() != m_->nq || qvel.size() != m_->nv)
    throw std::invalid_argument(spec_.name + ": state must have " + std::to_string(m_->nq) +
                                " positions and " + std::to_string(m_->nv) + " velocities");
  // MuJoCo treats |value| > mjMAXVAL (1e10) as a diverged simulation and resets it; such a state,
  // or a non-finite one, is refused here with its index, so it can never yield a reward
  const auto check = [&](const Eigen::Ref<const Eigen::VectorXd>& values, const char* what) {
    for (Eigen::Index i = 0; i < values.size(); ++i)
      if (!(std::abs(values(i)) <= mjMAXVAL))
        throw std::invalid_argument(spec_.name + ": " + what + "[" + std::to_string(i) + "] = " +
                                    std::to_string(values(i)) + " is not a state (finite, |value| <= 1e10)");
  };
  check(qpos, "qpos");
  check(qvel, "qvel");
  const Eigen::VectorXd p = qpos, v = qvel;
  set_physics_state(p.data(), v.data());
  state_changed();
}

}  // namespace saferl::envs

namespace saferl {
std::string mujoco_version() { return mj_versionString(); }
}  // namespace saferl
