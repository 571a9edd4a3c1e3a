// The Python extension: saferl's environments, as the low-level object behind saferl.make().

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>

#include <saferl/core/parallel.hpp>
#include <saferl/envs/env.hpp>
#include <saferl/io/files.hpp>
#include <saferl/render.hpp>
#include <saferl/rl/actor.hpp>
#include <saferl/rl/sampler.hpp>
#include <saferl/run/progress.hpp>
#include <saferl/tools/export.hpp>
#include <saferl/train/trainer.hpp>
#include <saferl/version.hpp>

namespace py = pybind11;

namespace {

// owns an environment and its step buffers
class PyEnv {
 public:
  explicit PyEnv(const std::string& name)
      : env_(saferl::make_env(name)),
        obs_(env_->spec().observation_size),
        costs_(env_->spec().cost_count()) {}

  Eigen::VectorXd reset(std::optional<std::uint64_t> seed) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (seed) env_->reset(*seed, obs_); else env_->reset(obs_);
    return obs_;
  }

  py::tuple step(const Eigen::VectorXd& action) {
    saferl::StepOutcome out;
    Eigen::VectorXd obs, costs;
    {
      // the physics runs without the interpreter lock, so Python threads can step different
      // environments in parallel; one environment is stepped by one thread at a time
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      out = env_->step(action, obs_, costs_);
      obs = obs_;
      costs = costs_;
    }
    return py::make_tuple(obs, out.reward, costs, out.terminated, out.truncated);
  }

  Eigen::VectorXd observation() {
    const std::lock_guard<std::mutex> lock(mutex_);
    Eigen::VectorXd out(obs_.size());
    env_->observation(out);
    return out;
  }

  // the current state as an RGB image, height x width x 3 (the renderer made on first use, and
  // again for another size)
  py::array_t<std::uint8_t> render(int width, int height, const std::string& camera) {
    std::vector<std::uint8_t> frame;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!renderer_ || renderer_->width() != width || renderer_->height() != height || camera != camera_) {
        renderer_.reset();
        saferl::RenderOptions options;
        options.width = width;
        options.height = height;
        options.camera = camera;
        renderer_ = std::make_unique<saferl::Renderer>(*env_, options);
        camera_ = camera;
      }
      frame = renderer_->render(*env_);
    }
    py::array_t<std::uint8_t> out({height, width, 3});
    std::copy(frame.begin(), frame.end(), out.mutable_data());
    return out;
  }

  // runs f on the environment while no other thread uses it
  template <class F>
  auto with_env(F&& f) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return f(*env_);
  }
  const saferl::EnvSpec& spec() const { return env_->spec(); }

 private:
  std::unique_ptr<saferl::Env> env_;
  Eigen::VectorXd obs_, costs_;
  std::mutex mutex_;
  std::unique_ptr<saferl::Renderer> renderer_;
  std::string camera_;
};

// N copies of an environment stepped together in C++ threads, the interpreter lock released;
// a copy whose episode ended is reset at once (Gymnasium's autoreset), its last observation kept
class PyVecEnv {
 public:
  PyVecEnv(const std::string& name, int copies, int threads) : pool_(checked_threads(copies, threads)) {
    // refused before allocating what the machine cannot hold (MuJoCo's allocation error would end
    // the interpreter)
    envs_.push_back(saferl::make_env(name));
    const double bytes = static_cast<double>(copies) * static_cast<double>(envs_.front()->memory_bytes());
    const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
    if (memory > 0 && bytes > memory)
      throw std::invalid_argument("make_vec: " + std::to_string(copies) + " copies of " + name + " need about " +
                                  std::to_string(static_cast<long long>(bytes / (1 << 20))) + " MiB, more than this "
                                  "machine's " + std::to_string(static_cast<long long>(memory / (1 << 20))) + " MiB");
    for (int i = 1; i < copies; ++i) envs_.push_back(saferl::make_env(name));
    const saferl::EnvSpec& spec = envs_.front()->spec();
    obs_.resize(copies, spec.observation_size);
    final_obs_.resize(copies, spec.observation_size);
    costs_.resize(copies, spec.cost_count());
    rewards_.resize(copies);
    terminated_.assign(static_cast<std::size_t>(copies), false);
    truncated_.assign(static_cast<std::size_t>(copies), false);
  }

  // copy i is reset with seed + i (or continues its own stream without a seed)
  Eigen::MatrixXd reset(std::optional<std::uint64_t> seed) {
    Eigen::MatrixXd out;
    {
      py::gil_scoped_release release;
      // one caller at a time (two Python threads may share a vector env; its pool is not reentrant)
      const std::lock_guard<std::mutex> lock(mutex_);
      const int d = static_cast<int>(obs_.cols());
      pool_.run(envs_.size(), [&](std::size_t i, std::size_t) {
        Eigen::VectorXd o(d);
        if (seed) envs_[i]->reset(*seed + i, o); else envs_[i]->reset(o);
        obs_.row(static_cast<Eigen::Index>(i)) = o.transpose();
      });
      out = obs_;
    }
    return out;
  }

  py::tuple step(const Eigen::MatrixXd& actions) {
    const auto n = static_cast<Eigen::Index>(envs_.size());
    if (actions.rows() != n || actions.cols() != envs_.front()->spec().action_size)
      throw std::invalid_argument("step: actions must be " + std::to_string(n) + " x " +
                                  std::to_string(envs_.front()->spec().action_size) + ", got " +
                                  std::to_string(actions.rows()) + " x " + std::to_string(actions.cols()));
    Eigen::MatrixXd obs, final_obs, costs;
    Eigen::VectorXd rewards;
    std::vector<bool> terminated, truncated;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);  // as reset()
      const int d = static_cast<int>(obs_.cols()), m = static_cast<int>(costs_.cols());
      pool_.run(envs_.size(), [&](std::size_t i, std::size_t) {
        const auto r = static_cast<Eigen::Index>(i);
        Eigen::VectorXd o(d), c(m);
        const saferl::StepOutcome s = envs_[i]->step(actions.row(r).transpose(), o, c);
        rewards_(r) = s.reward;
        costs_.row(r) = c.transpose();
        terminated_[i] = s.terminated;
        truncated_[i] = s.truncated;
        if (s.terminated || s.truncated) {
          final_obs_.row(r) = o.transpose();
          envs_[i]->reset(o);
        }
        obs_.row(r) = o.transpose();
      });
      // the results copied out under the lock, for this caller
      obs = obs_;
      final_obs = final_obs_;
      costs = costs_;
      rewards = rewards_;
      terminated = terminated_;
      truncated = truncated_;
    }
    return py::make_tuple(obs, rewards, costs, terminated, truncated, final_obs);
  }

  const saferl::EnvSpec& spec() const { return envs_.front()->spec(); }
  int size() const { return static_cast<int>(envs_.size()); }

 private:
  static int checked_threads(int copies, int threads) {
    if (copies < 1) throw std::invalid_argument("make_vec: num_envs must be >= 1");
    if (threads < 1) throw std::invalid_argument("make_vec: threads must be >= 1");
    return std::min(copies, threads);
  }
  std::vector<std::unique_ptr<saferl::Env>> envs_;
  // kept between steps: one step of N cheap copies is short beside starting threads
  saferl::ThreadPool pool_;
  std::mutex mutex_;
  Eigen::MatrixXd obs_, final_obs_, costs_;
  Eigen::VectorXd rewards_;
  std::vector<bool> terminated_, truncated_;
};

// A Python object with Safety-Gymnasium's API (reset(seed=) -> (obs, info); step(a) -> (obs,
// reward, cost, terminated, truncated, info); Box observation_space and action_space) as a saferl
// environment: each call takes the interpreter lock, so copies step one at a time, but the
// algorithm around them is the C++ one. The episode is cut at max_episode_steps.
class PyObjectEnv final : public saferl::Env {
 public:
  PyObjectEnv(const std::string& name, py::object env, int max_episode_steps) : env_(std::move(env)) {
    py::gil_scoped_acquire gil;
    const py::object obs_space = env_.attr("observation_space"), act_space = env_.attr("action_space");
    const auto flat_size = [](const py::object& space) {
      int n = 1;
      for (const py::handle d : space.attr("shape")) n *= d.cast<int>();
      return n;
    };
    spec_.name = name;
    spec_.observation_size = flat_size(obs_space);
    spec_.action_size = flat_size(act_space);
    const auto bound = [](const py::object& v) {
      py::object flat = py::module_::import("numpy").attr("asarray")(v, "float64").attr("reshape")(-1);
      return flat.cast<Eigen::VectorXd>();
    };
    spec_.action_low = bound(act_space.attr("low"));
    spec_.action_high = bound(act_space.attr("high"));
    spec_.cost_names = {"cost"};
    spec_.max_episode_steps = max_episode_steps;
    spec_.description = "a Python environment registered as " + name;
    obs_ = Eigen::VectorXd::Zero(spec_.observation_size);
  }
  ~PyObjectEnv() override {
    py::gil_scoped_acquire gil;
    env_ = py::object();
  }
  const saferl::EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override { start(seed, observation); }
  void reset(Eigen::Ref<Eigen::VectorXd> observation) override { start(std::nullopt, observation); }
  saferl::StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> observation,
                           Eigen::Ref<Eigen::VectorXd> costs) override {
    py::gil_scoped_acquire gil;
    if (action.size() != spec_.action_size || !action.allFinite())
      throw std::invalid_argument(spec_.name + ": action must have " + std::to_string(spec_.action_size) +
                                  " finite entries");
    const py::tuple out = env_.attr("step")(Eigen::VectorXd(action));
    if (out.size() != 6)
      throw std::invalid_argument(spec_.name + ": step must return (obs, reward, cost, terminated, truncated, info)");
    read_observation(out[0]);
    // each field of the step's tuple checked by name before it is read (pybind's own message,
    // "Unable to cast", names neither the task nor the field)
    const auto number = [&](std::size_t k, const char* what) {
      const py::handle v = out[k];
      if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v) && !py::hasattr(v, "__float__"))
        throw py::type_error(spec_.name + ": step's " + what + " must be a number, got " +
                             std::string(py::str(py::type::of(v).attr("__name__"))));
      const double x = PyFloat_AsDouble(v.ptr());  // through __float__, as float(v) does
      if (x == -1.0 && PyErr_Occurred()) throw py::error_already_set();
      return x;
    };
    const auto flag = [&](std::size_t k, const char* what) {
      const py::handle v = out[k];
      if (!py::isinstance<py::bool_>(v) && !py::isinstance<py::int_>(v) && !py::hasattr(v, "__bool__"))
        throw py::type_error(spec_.name + ": step's " + what + " must be a bool, got " +
                             std::string(py::str(py::type::of(v).attr("__name__"))));
      const int t = PyObject_IsTrue(v.ptr());  // as bool(v) does
      if (t < 0) throw py::error_already_set();
      return t != 0;
    };
    saferl::StepOutcome s;
    s.reward = number(1, "reward");
    costs(0) = number(2, "cost");
    s.terminated = flag(3, "terminated");
    s.truncated = flag(4, "truncated") || ++steps_ >= spec_.max_episode_steps;
    if (!std::isfinite(s.reward) || !std::isfinite(costs(0)))
      throw std::runtime_error(spec_.name + ": step returned a non-finite reward or cost");
    observation = obs_;
    return s;
  }
  saferl::TorsoState torso() const override { return {}; }
  Eigen::VectorXd qpos() const override { return {}; }
  Eigen::VectorXd qvel() const override { return {}; }
  void set_state(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&) override {
    throw std::invalid_argument(spec_.name + ": a Python environment has no simulator state to set");
  }
  void observation(Eigen::Ref<Eigen::VectorXd> out) const override { out = obs_; }
  const std::string& model_xml() const override {
    static const std::string none;
    return none;
  }

 private:
  // (every Python object is made after the lock is taken: the sampler calls from its threads)
  void start(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) {
    py::gil_scoped_acquire gil;
    const py::object seed_object = seed ? py::object(py::int_(*seed)) : py::object(py::none());
    py::object out = env_.attr("reset")(py::arg("seed") = seed_object);
    read_observation(py::isinstance<py::tuple>(out) ? py::object(out.cast<py::tuple>()[0]) : out);
    steps_ = 0;
    observation = obs_;
  }
  void read_observation(const py::handle& obs) {
    py::object flat = py::module_::import("numpy").attr("asarray")(obs, "float64").attr("reshape")(-1);
    const Eigen::VectorXd v = flat.cast<Eigen::VectorXd>();
    if (v.size() != spec_.observation_size)
      throw std::invalid_argument(spec_.name + ": observation has " + std::to_string(v.size()) + " entries, expected " +
                                  std::to_string(spec_.observation_size));
    if (!v.allFinite()) throw std::runtime_error(spec_.name + ": the observation is not finite");
    obs_ = v;
  }

  py::object env_;
  saferl::EnvSpec spec_;
  Eigen::VectorXd obs_;
  int steps_ = 0;
};

// progress.csv's last row as {column: value} (numbers as floats, the policy hash as text)
py::dict latest_progress_row(const std::string& run_dir) {
  const saferl::CsvTable progress = saferl::read_progress(run_dir);
  const std::optional<std::size_t> last = saferl::last_progress_row(progress);
  const std::vector<std::string>& names = progress.columns();
  const std::vector<std::string> values = last ? progress.fields(*last) : std::vector<std::string>{};
  py::dict row;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    const std::string& v = values[i];
    if (names[i] == "policy_hash") {
      row[py::str(names[i])] = v;
    } else if (v.empty()) {
      row[py::str(names[i])] = py::float_(std::nan(""));
    } else {
      try {
        row[py::str(names[i])] = py::float_(std::stod(v));
      } catch (const std::exception&) {
        row[py::str(names[i])] = v;
      }
    }
  }
  return row;
}

// Trains until the target, one iteration at a time with the interpreter lock released; between
// iterations the callback sees the progress row (a false return stops the run) and a pending
// Ctrl-C is taken. A stopped run writes its checkpoint first, so saferl.resume continues it.
py::dict run_trainer(saferl::Trainer& trainer, const py::object& callback) {
  bool stopped = false;
  while (trainer.iteration() < trainer.config().iterations) {
    {
      py::gil_scoped_release release;
      trainer.iterate(nullptr);
    }
    bool stop = false;
    if (PyErr_CheckSignals() != 0) {
      // KeyboardInterrupt: the checkpoint first, then the exception
      if (trainer.iteration() % trainer.config().checkpoint_every != 0) trainer.save_checkpoint();
      throw py::error_already_set();
    }
    if (!callback.is_none()) {
      const py::object keep = callback(latest_progress_row(trainer.run_dir()));
      if (!keep.is_none() && !py::isinstance<py::bool_>(keep))
        throw py::type_error("train's callback must return True, False or None (False stops the run), got " +
                             std::string(py::str(py::type::of(keep).attr("__name__"))));
      stop = !keep.is_none() && !keep.cast<bool>();
    }
    if (stop && trainer.iteration() < trainer.config().iterations) {
      if (trainer.iteration() % trainer.config().checkpoint_every != 0) trainer.save_checkpoint();
      stopped = true;
      break;
    }
  }
  py::dict out;
  out["run_dir"] = trainer.run_dir();
  out["iterations"] = trainer.iteration();
  out["stopped"] = stopped;
  return out;
}

// a trained policy: its mean network and normaliser
class PyPolicy {
 public:
  explicit PyPolicy(const std::string& run_dir) : trained_(saferl::load_trained_policy(run_dir)), run_dir_(run_dir) {}

  // one observation (d) or a batch (N x d, rows); the mean action, or a sample of the policy
  Eigen::MatrixXd act(const Eigen::MatrixXd& observations, bool deterministic, std::uint64_t seed) {
    const int d = trained_.policy->observation_size();
    Eigen::MatrixXd obs = observations;
    if (obs.cols() != d && obs.rows() == d && obs.cols() == 1) obs.transposeInPlace();
    if (obs.cols() != d)
      throw std::invalid_argument("act: observations must have " + std::to_string(d) + " entries (or N x " +
                                  std::to_string(d) + " rows), got " + std::to_string(obs.rows()) + " x " +
                                  std::to_string(obs.cols()));
    if (!obs.allFinite()) throw std::invalid_argument("act: observations must be finite");
    const Eigen::MatrixXd columns = obs.transpose();
    saferl::PolicyWorkspace ws;
    saferl::PolicyActor actor(*trained_.policy, trained_.normalizer, ws);
    Eigen::MatrixXd actions(trained_.policy->action_size(), columns.cols());
    if (deterministic) {
      actor.act_mean(columns, actions);
    } else {
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> normal;
      actor.act(columns, [&] { return normal(rng); }, actions);
    }
    return actions.transpose();
  }

  // the policy's mean action as an ONNX model or a C++ header, as `saferl export` writes it
  std::string export_to(const std::string& out, const std::string& name) const {
    return saferl::export_policy(trained_, run_dir_, out, name);
  }

  py::dict evaluate(int episodes, std::uint64_t seed, bool deterministic) {
    saferl::Sampler::EvaluationResult result;
    {
      py::gil_scoped_release release;
      saferl::Sampler sampler([this] { return saferl::make_run_env(trained_.config); }, saferl::CopyRange{0, 1, 1}, 1);
      result = sampler.evaluate(*trained_.policy, trained_.normalizer, seed, episodes, deterministic);
    }
    py::dict out;
    out["returns"] = result.returns;
    std::vector<std::vector<double>> costs;
    for (const Eigen::VectorXd& c : result.costs) costs.emplace_back(c.data(), c.data() + c.size());
    out["costs"] = costs;
    out["lengths"] = result.lengths;
    return out;
  }

  const saferl::TrainConfig& config() const { return trained_.config; }
  int iteration() const { return trained_.iteration; }

 private:
  saferl::TrainedPolicy trained_;
  std::string run_dir_;
};

}  // namespace

PYBIND11_MODULE(_saferl, m) {
  m.doc() = "saferl's C++ environments";
  m.attr("__version__") = saferl::version_string;
  m.def("mujoco_version", &saferl::mujoco_version,
        "the version of the MuJoCo library the environments run on (the system's, or the mujoco "
        "package's when pip built the module)");
  m.def("env_names", &saferl::env_names, "names of every environment");

  py::class_<saferl::EnvSpec>(m, "EnvSpec")
      .def_readonly("name", &saferl::EnvSpec::name)
      .def_readonly("observation_size", &saferl::EnvSpec::observation_size)
      .def_readonly("action_size", &saferl::EnvSpec::action_size)
      .def_readonly("action_low", &saferl::EnvSpec::action_low)
      .def_readonly("action_high", &saferl::EnvSpec::action_high)
      .def_readonly("cost_names", &saferl::EnvSpec::cost_names)
      .def_property_readonly("constraints", &saferl::EnvSpec::default_constraint_names,
                             "the costs trained against by default, by name (the cost step returns is their sum)")
      .def_readonly("max_episode_steps", &saferl::EnvSpec::max_episode_steps)
      .def_readonly("frame_skip", &saferl::EnvSpec::frame_skip)
      .def_readonly("timestep", &saferl::EnvSpec::timestep)
      .def_readonly("description", &saferl::EnvSpec::description)
      .def_readonly("circle_radius", &saferl::EnvSpec::circle_radius, "a Circle task's circle (0: none)")
      .def_readonly("x_limit", &saferl::EnvSpec::x_limit, "a Circle task's safe band, |x| <= x_limit (0: none)")
      .def_readonly("y_limit", &saferl::EnvSpec::y_limit, "and |y| <= y_limit (0: none)")
      .def_property_readonly("dt", &saferl::EnvSpec::control_dt);
  m.def("env_spec", &saferl::env_spec, py::arg("name"));

  m.def("_train", [](const std::vector<std::pair<std::string, std::string>>& keys, const std::string& out,
                     const py::object& callback) {
    // each key as a --set would be: the same resolution (defaults < these), the same errors
    saferl::ConfigSources sources;
    for (const auto& [key, value] : keys) sources.sets.push_back({"config", key, value});
    const saferl::TrainConfig config = saferl::resolve_config(sources);
    saferl::Trainer trainer(config, out);
    return run_trainer(trainer, callback);
  }, py::arg("keys"), py::arg("out"), py::arg("callback"));
  m.def("_resume", [](const std::string& run_dir, std::optional<int> iterations, const py::object& callback) {
    std::vector<saferl::ConfigAssignment> changes;
    if (iterations) changes.push_back({"iterations", "iterations", std::to_string(*iterations)});
    const std::unique_ptr<saferl::Trainer> trainer = saferl::Trainer::resume(run_dir, changes);
    return run_trainer(*trainer, callback);
  }, py::arg("run_dir"), py::arg("iterations"), py::arg("callback"));
  py::class_<PyVecEnv>(m, "_VecEnv")
      .def(py::init<const std::string&, int, int>(), py::arg("name"), py::arg("num_envs"), py::arg("threads"))
      .def("reset", &PyVecEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyVecEnv::step, py::arg("actions"))
      .def_property_readonly("spec", &PyVecEnv::spec, py::return_value_policy::reference_internal)
      .def_property_readonly("num_envs", &PyVecEnv::size);
  m.def("_register", [](const std::string& name, py::object factory, int max_episode_steps) {
    if (max_episode_steps < 1) throw std::invalid_argument("register: max_episode_steps must be >= 1");
    // The registry copies its factories from any thread, without the interpreter lock: the
    // factory object is held by a plain pointer (copying it touches no reference count) and kept
    // for the life of the process (it must not be released after the interpreter has ended).
    const py::object* held = new py::object(std::move(factory));
    saferl::register_env(name, [name, held, max_episode_steps]() -> std::unique_ptr<saferl::Env> {
      py::gil_scoped_acquire gil;
      return std::make_unique<PyObjectEnv>(name, (*held)(), max_episode_steps);
    });
  }, py::arg("name"), py::arg("factory"), py::arg("max_episode_steps"));
  m.def("_evaluation_reset_seed", [](std::uint64_t seed, std::uint64_t episode) {
    return saferl::mix_seed(seed, episode, 0xe7a1);
  }, "the environment seed of episode `episode` of Policy.evaluate(seed=seed) (for checks of act)");
  py::class_<PyPolicy>(m, "_Policy")
      .def(py::init<const std::string&>(), py::arg("run_dir"))
      .def("act", &PyPolicy::act, py::arg("observations"), py::arg("deterministic"), py::arg("seed"))
      .def("evaluate", &PyPolicy::evaluate, py::arg("episodes"), py::arg("seed"), py::arg("deterministic"))
      .def("export", &PyPolicy::export_to, py::arg("out"), py::arg("name"))
      .def_property_readonly("env", [](const PyPolicy& p) { return p.config().env; })
      .def_property_readonly("algo", [](const PyPolicy& p) { return p.config().algo; })
      .def_property_readonly("iteration", &PyPolicy::iteration)
      .def_property_readonly("cost_limit", [](const PyPolicy& p) { return p.config().cost_limit; })
      .def_property_readonly("config_yaml", [](const PyPolicy& p) { return saferl::to_yaml(p.config()); });

  py::class_<PyEnv>(m, "Env")
      .def(py::init<const std::string&>(), py::arg("name"))
      .def_property_readonly("spec", [](PyEnv& e) { return e.spec(); })
      .def("reset", &PyEnv::reset, py::arg("seed") = py::none(),
           "start an episode; with a seed the random stream restarts; returns the observation")
      .def("step", &PyEnv::step, py::arg("action"),
           "-> (observation, reward, costs, terminated, truncated)")
      .def("observation", &PyEnv::observation)
      .def("torso", [](PyEnv& e) {
        const saferl::TorsoState t = e.with_env([](saferl::Env& env) { return env.torso(); });
        return py::make_tuple(t.x, t.y, t.vx, t.vy);
      }, "torso centre-of-mass (x, y, vx, vy) the reward used at the last step")
      .def("qpos", [](PyEnv& e) { return e.with_env([](saferl::Env& env) { return env.qpos(); }); })
      .def("qvel", [](PyEnv& e) { return e.with_env([](saferl::Env& env) { return env.qvel(); }); })
      .def("set_state", [](PyEnv& e, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
        e.with_env([&](saferl::Env& env) { env.set_state(qpos, qvel); });
      }, py::arg("qpos"), py::arg("qvel"),
         "set positions and velocities (finite, |value| <= 1e10; ValueError otherwise)")
      .def("layout", [](PyEnv& e) { return e.with_env([](saferl::Env& env) { return env.layout(); }); },
           "the fixed objects' positions that are not simulator state (navigation: goal x, y, then each hazard's)")
      .def("set_layout", [](PyEnv& e, const Eigen::VectorXd& layout) {
        e.with_env([&](saferl::Env& env) { env.set_layout(layout); });
      }, py::arg("layout"), "place the fixed objects (ValueError on a wrong size or a non-finite value)")
      .def("model_xml", [](PyEnv& e) { return e.with_env([](saferl::Env& env) { return env.model_xml(); }); })
      .def("warm_start", [](PyEnv& e) {
        return e.with_env([](saferl::Env& env) -> Eigen::VectorXd {
          const mjModel* m = env.simulation_model();
          const mjData* d = env.simulation_data();
          if (m == nullptr || d == nullptr) return {};
          return Eigen::Map<const Eigen::VectorXd>(d->qacc_warmstart, m->nv);
        });
      }, "the constraint solver's warm start (MuJoCo's qacc_warmstart) the next step starts from: what a copy "
         "of the state into another simulator needs for that simulator's step to be the same to the last bits "
         "(empty where the environment is not a MuJoCo one)")
      .def("render", &PyEnv::render, py::arg("width") = 640, py::arg("height") = 480, py::arg("camera") = "",
           "the current state as an RGB image (height, width, 3), drawn offscreen by MuJoCo's renderer, "
           "from the model's camera of that name (empty: a camera following the robot)");
}
