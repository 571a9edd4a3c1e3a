// The Python extension: saferl's environments, as the low-level object behind saferl.make().

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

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
    if (seed) env_->reset(*seed, obs_); else env_->reset(obs_);
    return obs_;
  }

  py::tuple step(const Eigen::VectorXd& action) {
    saferl::StepOutcome out;
    {
      // the physics runs without the interpreter lock, so Python threads can step in parallel
      py::gil_scoped_release release;
      out = env_->step(action, obs_, costs_);
    }
    return py::make_tuple(obs_, out.reward, costs_, out.terminated, out.truncated);
  }

  Eigen::VectorXd observation() const {
    Eigen::VectorXd out(obs_.size());
    env_->observation(out);
    return out;
  }

  saferl::Env& env() { return *env_; }

 private:
  std::unique_ptr<saferl::Env> env_;
  Eigen::VectorXd obs_, costs_;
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
      .def_property_readonly("spec", [](PyEnv& e) { return e.env().spec(); })
      .def("reset", &PyEnv::reset, py::arg("seed") = py::none(),
           "start an episode; with a seed the random stream restarts; returns the observation")
      .def("step", &PyEnv::step, py::arg("action"),
           "-> (observation, reward, costs, terminated, truncated)")
      .def("observation", &PyEnv::observation)
      .def("torso", [](PyEnv& e) {
        const saferl::TorsoState t = e.env().torso();
        return py::make_tuple(t.x, t.y, t.vx, t.vy);
      }, "torso centre-of-mass (x, y, vx, vy) the reward used at the last step")
      .def("qpos", [](PyEnv& e) { return e.env().qpos(); })
      .def("qvel", [](PyEnv& e) { return e.env().qvel(); })
      .def("set_state", [](PyEnv& e, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
        e.env().set_state(qpos, qvel);
      }, py::arg("qpos"), py::arg("qvel"))
      .def("model_xml", [](PyEnv& e) { return e.env().model_xml(); });
}
