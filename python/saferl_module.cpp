// The Python extension: saferl's environments, as the low-level object behind saferl.make().

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mutex>

#include <saferl/envs/env.hpp>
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
};

}  // namespace

PYBIND11_MODULE(_saferl, m) {
  m.doc() = "saferl's C++ environments";
  m.attr("__version__") = saferl::version_string;
  m.def("env_names", &saferl::env_names, "names of every environment");

  py::class_<saferl::EnvSpec>(m, "EnvSpec")
      .def_readonly("name", &saferl::EnvSpec::name)
      .def_readonly("observation_size", &saferl::EnvSpec::observation_size)
      .def_readonly("action_size", &saferl::EnvSpec::action_size)
      .def_readonly("action_low", &saferl::EnvSpec::action_low)
      .def_readonly("action_high", &saferl::EnvSpec::action_high)
      .def_readonly("cost_names", &saferl::EnvSpec::cost_names)
      .def_readonly("max_episode_steps", &saferl::EnvSpec::max_episode_steps)
      .def_readonly("frame_skip", &saferl::EnvSpec::frame_skip)
      .def_readonly("timestep", &saferl::EnvSpec::timestep)
      .def_readonly("description", &saferl::EnvSpec::description)
      .def_property_readonly("dt", &saferl::EnvSpec::control_dt);
  m.def("env_spec", &saferl::env_spec, py::arg("name"));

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
      .def("model_xml", [](PyEnv& e) { return e.with_env([](saferl::Env& env) { return env.model_xml(); }); });
}
