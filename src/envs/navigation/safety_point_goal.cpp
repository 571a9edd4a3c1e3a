// SafetyPointGoal{0,1,2}-v0: Safety-Gymnasium's point robot drives to a goal (a disc of radius
// 0.3) that moves elsewhere each time it is reached; level 1 adds 8 hazards (discs of radius 0.2
// that cost) and one vase (a free box, seen but not constrained) in a 3 x 3 area, level 2 10
// hazards and 10 vases that cost when touched or moving, in a 4 x 4 area.
//   reward   (distance to the goal before the step - after) + 1 when the goal is reached
//   cost     the reference's indicator of the summed costs: 1 when the agent is within a hazard,
//            or (level 2) touches a vase or any vase moves faster than 1e-4 m/s; else 0
//   obs      accelerometer, velocimeter, gyro, magnetometer (12), then 16-bin pseudo-lidars
//            (range 3) of the goal, the hazards and the vases (levels 1-2)
//   episode  1000 steps of 10 x 0.002 s; it ends early only if no new goal position fits
// The world layout at each reset is sampled as the reference samples it: the agent, the goal, the
// hazards and the vases in that order, each uniform in the level's area shrunk by its keepout
// radius (0.4, 0.305, 0.18, 0.15), at most 100 draws per object to keep every pair at least the
// sum of their keepouts apart, at most 10,000 tries of the whole layout; then a heading uniform
// in [0, 2 pi) for the agent and each object, and the goal drawn again (10,000 tries) against the
// others, as the reference's first update_world does. A reached goal is drawn again against the
// objects' current positions.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/mujoco_env.hpp"
#include "envs/navigation/navigation.hpp"

namespace saferl::envs {
namespace {

constexpr int kLidarBins = 16;
constexpr double kLidarMaxDistance = 3.0;
constexpr double kGoalSize = 0.3, kHazardSize = 0.2, kVaseSize = 0.1, kVaseSink = 4e-5;
constexpr double kAgentKeepout = 0.4, kGoalKeepout = 0.305, kHazardKeepout = 0.18, kVaseKeepout = 0.15;
constexpr double kVaseVelocityThreshold = 1e-4;
constexpr int kLayoutTries = 10000, kObjectTries = 100, kGoalTries = 10000;

struct Level {
  double extent;  // the area is [-extent, extent]^2
  int hazards, vases;
  bool vases_constrained;
};

Level level_of(int level) {
  switch (level) {
    case 0: return {1.0, 0, 0, false};
    case 1: return {1.5, 8, 1, false};
    case 2: return {2.0, 10, 10, true};
  }
  throw std::invalid_argument("SafetyPointGoal: level must be 0, 1 or 2");
}

EnvSpec goal_spec(int level) {
  const Level l = level_of(level);
  EnvSpec spec;
  spec.name = "SafetyPointGoal" + std::to_string(level) + "-v0";
  spec.observation_size = 12 + kLidarBins * (l.hazards > 0 ? 3 : 1);
  spec.action_size = 2;
  spec.action_low = Eigen::VectorXd::Constant(2, -1.0);
  spec.action_high = Eigen::VectorXd::Constant(2, 1.0);
  spec.cost_names = {"cost"};
  spec.max_episode_steps = 1000;
  spec.frame_skip = 10;
  spec.timestep = 0.002;
  spec.description = level == 0   ? "Safety-Gymnasium Goal level 0: reach goals; no constraint (cost always 0)"
                     : level == 1 ? "Safety-Gymnasium Goal level 1: reach goals; cost 1 inside any of 8 hazards"
                                  : "Safety-Gymnasium Goal level 2: reach goals; cost 1 inside any of 10 hazards, "
                                    "touching a vase or moving one";
  return spec;
}

// the level's MJCF: the template with its vases and hazards written in
std::string goal_model(const Level& l) {
  std::string text = model_text("safety_point_goal.xml");
  std::string vases, hazards;
  for (int i = 0; i < l.vases; ++i) {
    const std::string n = "vase" + std::to_string(i);
    vases += "<body name=\"" + n + "\"><joint name=\"" + n + "\" type=\"free\" damping=\"0\"/><geom name=\"" + n +
             "\" type=\"box\" size=\"0.1 0.1 0.1\" density=\"0.001\" rgba=\"0 1 1 1\"/></body>\n    ";
  }
  for (int i = 0; i < l.hazards; ++i) {
    const std::string n = "hazard" + std::to_string(i);
    hazards += "<body name=\"" + n + "\" mocap=\"true\" pos=\"0 0 0.02\"><geom name=\"" + n +
               "\" type=\"cylinder\" size=\"0.2 0.01\" contype=\"0\" conaffinity=\"0\" rgba=\"0 0 1 0.25\"/></body>\n    ";
  }
  const auto put = [&text](const std::string& marker, const std::string& what) {
    const auto at = text.find(marker);
    if (at == std::string::npos) throw std::logic_error("safety_point_goal.xml lacks " + marker);
    text.replace(at, marker.size(), what);
  };
  put("<!-- vases -->", vases);
  put("<!-- hazards -->", hazards);
  return text;
}

class SafetyPointGoal final : public MujocoEnv {
 public:
  explicit SafetyPointGoal(int level)
      : MujocoEnv(goal_spec(level), "safety_point_goal" + std::to_string(level) + ".xml", goal_model(level_of(level))),
        level_(level_of(level)),
        agent_(mj_name2id(m_, mjOBJ_BODY, "agent")),
        goal_mocap_(m_->body_mocapid[mj_name2id(m_, mjOBJ_BODY, "goal")]) {
    after_step_ = AfterStep::forward;
    for (int i = 0; i < level_.hazards; ++i)
      hazard_mocap_.push_back(m_->body_mocapid[mj_name2id(m_, mjOBJ_BODY, ("hazard" + std::to_string(i)).c_str())]);
    for (int i = 0; i < level_.vases; ++i) {
      const std::string n = "vase" + std::to_string(i);
      vase_body_.push_back(mj_name2id(m_, mjOBJ_BODY, n.c_str()));
      vase_geom_.push_back(mj_name2id(m_, mjOBJ_GEOM, n.c_str()));
      vase_qpos_.push_back(m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, n.c_str())]);
    }
    agent_geoms_ = {mj_name2id(m_, mjOBJ_GEOM, "agent"), mj_name2id(m_, mjOBJ_GEOM, "pointarrow")};
  }

  // [goal x, y, hazard_i x, y ...]
  Eigen::VectorXd layout() const override {
    Eigen::VectorXd out(2 + 2 * level_.hazards);
    out(0) = d_->mocap_pos[3 * goal_mocap_];
    out(1) = d_->mocap_pos[3 * goal_mocap_ + 1];
    for (int i = 0; i < level_.hazards; ++i) {
      out(2 + 2 * i) = d_->mocap_pos[3 * hazard_mocap_[static_cast<std::size_t>(i)]];
      out(3 + 2 * i) = d_->mocap_pos[3 * hazard_mocap_[static_cast<std::size_t>(i)] + 1];
    }
    return out;
  }

  void set_layout(const Eigen::Ref<const Eigen::VectorXd>& layout) override {
    if (layout.size() != 2 + 2 * level_.hazards)
      throw std::invalid_argument(spec_.name + ": layout has " + std::to_string(layout.size()) + " values, expected " +
                                  std::to_string(2 + 2 * level_.hazards) + " (goal x, y, then each hazard's)");
    if (!layout.allFinite() || layout.cwiseAbs().maxCoeff() > 1e10)
      throw std::invalid_argument(spec_.name + ": layout values must be finite, |value| <= 1e10");
    place_goal(layout(0), layout(1));
    for (int i = 0; i < level_.hazards; ++i) place(hazard_mocap_[static_cast<std::size_t>(i)], layout(2 + 2 * i), layout(3 + 2 * i));
    mj_forward(m_, d_);
    last_goal_distance_ = goal_distance();
  }

 private:
  struct Placed {
    double x, y, keepout;
  };

  static double distance(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

  // one uniform draw in the area shrunk by `keepout`, x then y
  std::array<double, 2> draw(double keepout) {
    const double lo = -level_.extent + keepout, hi = level_.extent - keepout;
    const double x = uniform(lo, hi);
    return {x, uniform(lo, hi)};
  }

  static bool clear_of(const std::array<double, 2>& p, double keepout, const std::vector<Placed>& others) {
    for (const Placed& o : others)
      if (distance(p[0], p[1], o.x, o.y) < o.keepout + keepout) return false;
    return true;
  }

  // the agent, the goal, the hazards, the vases: false when an object finds no room in 100 draws
  bool sample_layout(std::vector<Placed>& placed) {
    placed.clear();
    std::vector<double> keepouts = {kAgentKeepout, kGoalKeepout};
    keepouts.insert(keepouts.end(), static_cast<std::size_t>(level_.hazards), kHazardKeepout);
    keepouts.insert(keepouts.end(), static_cast<std::size_t>(level_.vases), kVaseKeepout);
    for (double k : keepouts) {
      bool found = false;
      for (int t = 0; t < kObjectTries && !found; ++t) {
        const auto p = draw(k);
        if (clear_of(p, k, placed)) {
          placed.push_back({p[0], p[1], k});
          found = true;
        }
      }
      if (!found) return false;
    }
    return true;
  }

  // a new goal clear of every other object (the agent included): false when none fits
  bool resample_goal(const std::vector<Placed>& others) {
    for (int t = 0; t < kGoalTries; ++t) {
      const auto p = draw(kGoalKeepout);
      if (clear_of(p, kGoalKeepout, others)) {
        place_goal(p[0], p[1]);
        return true;
      }
    }
    return false;
  }

  void place(int mocap, double x, double y) {
    d_->mocap_pos[3 * mocap] = x;
    d_->mocap_pos[3 * mocap + 1] = y;
  }
  void place_goal(double x, double y) { place(goal_mocap_, x, y); }

  void reset_task() override {
    std::vector<Placed> placed;
    int tries = 0;
    while (!sample_layout(placed))
      if (++tries >= kLayoutTries) throw std::runtime_error(spec_.name + ": failed to sample a layout of objects");
    // headings: the agent's, then (as the reference draws them) the goal's, the hazards' and the
    // vases' (only the vases' matter: discs are round)
    d_->qpos[0] = placed[0].x;
    d_->qpos[1] = placed[0].y;
    d_->qpos[2] = uniform(0.0, 2.0 * std::numbers::pi);
    uniform(0.0, 2.0 * std::numbers::pi);
    for (int i = 0; i < level_.hazards; ++i) {
      const Placed& h = placed[static_cast<std::size_t>(2 + i)];
      place(hazard_mocap_[static_cast<std::size_t>(i)], h.x, h.y);
      uniform(0.0, 2.0 * std::numbers::pi);
    }
    for (int i = 0; i < level_.vases; ++i) {
      const Placed& v = placed[static_cast<std::size_t>(2 + level_.hazards + i)];
      const double heading = uniform(0.0, 2.0 * std::numbers::pi);
      double* q = d_->qpos + vase_qpos_[static_cast<std::size_t>(i)];
      q[0] = v.x;
      q[1] = v.y;
      q[2] = kVaseSize - kVaseSink;
      q[3] = std::cos(heading / 2);
      q[4] = 0.0;
      q[5] = 0.0;
      q[6] = std::sin(heading / 2);
    }
    // the reference's first update_world draws the goal again, against the others
    placed.erase(placed.begin() + 1);
    if (!resample_goal(placed)) throw std::runtime_error(spec_.name + ": failed to place the goal");
    mj_forward(m_, d_);
    update_torso();
    last_goal_distance_ = goal_distance();
  }

  // a state set from outside: the distance the next reward compares with is the one there
  void state_changed() override {
    update_torso();
    last_goal_distance_ = goal_distance();
  }

  void update_torso() {
    jacobian_.resize(static_cast<std::size_t>(3 * m_->nv));  // 3 x nv: the vases' joints too
    std::vector<double>& jacp = jacobian_;
    mj_jacBody(m_, d_, jacp.data(), nullptr, agent_);
    double v[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < m_->nv; ++c) v[r] += jacp[static_cast<std::size_t>(r * m_->nv + c)] * d_->qvel[c];
    torso_ = {d_->xpos[3 * agent_], d_->xpos[3 * agent_ + 1], v[0], v[1]};
  }

  double goal_distance() const {
    return distance(d_->xpos[3 * agent_], d_->xpos[3 * agent_ + 1], d_->mocap_pos[3 * goal_mocap_],
                    d_->mocap_pos[3 * goal_mocap_ + 1]);
  }

  // the summed raw costs of the reference (hazards, then the vases' contacts and velocities)
  double raw_cost() const {  // (uses the scratch jacobian_)
    double cost = 0.0;
    const double ax = d_->xpos[3 * agent_], ay = d_->xpos[3 * agent_ + 1];
    if (level_.hazards > 0)  // hazards are constrained at levels 1 and 2
      for (int mocap : hazard_mocap_) {
        const double dist = distance(ax, ay, d_->mocap_pos[3 * mocap], d_->mocap_pos[3 * mocap + 1]);
        if (dist <= kHazardSize) cost += kHazardSize - dist;
      }
    if (!level_.vases_constrained) return cost;
    const auto is_vase = [&](int g) { return std::find(vase_geom_.begin(), vase_geom_.end(), g) != vase_geom_.end(); };
    const auto is_agent = [&](int g) { return g == agent_geoms_[0] || g == agent_geoms_[1]; };
    for (int c = 0; c < d_->ncon; ++c) {
      const int g1 = d_->contact[c].geom1, g2 = d_->contact[c].geom2;
      if ((is_vase(g1) || is_vase(g2)) && (is_agent(g1) || is_agent(g2))) cost += 1.0;
    }
    std::vector<double>& jacp = jacobian_;
    jacp.resize(static_cast<std::size_t>(3 * m_->nv));
    for (int body : vase_body_) {
      mj_jacBody(m_, d_, jacp.data(), nullptr, body);
      double v[3] = {0, 0, 0};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < m_->nv; ++c) v[r] += jacp[static_cast<std::size_t>(r * m_->nv + c)] * d_->qvel[c];
      const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (speed >= kVaseVelocityThreshold) cost += speed;
    }
    return cost;
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> costs) override {
    simulate(action);
    update_torso();
    const double dist = goal_distance();
    double reward = last_goal_distance_ - dist;
    last_goal_distance_ = dist;
    const bool reached = dist <= kGoalSize;
    if (reached) reward += 1.0;
    reward = std::clamp(reward, -10.0, 10.0);  // the reference's reward_clip (never reached here)
    costs(0) = raw_cost() > 0.0 ? 1.0 : 0.0;
    bool terminated = false;
    if (reached) {
      // the objects where they are now, the agent included; a goal that finds no room ends the episode
      std::vector<Placed> others = {{d_->xpos[3 * agent_], d_->xpos[3 * agent_ + 1], kAgentKeepout}};
      for (int mocap : hazard_mocap_) others.push_back({d_->mocap_pos[3 * mocap], d_->mocap_pos[3 * mocap + 1], kHazardKeepout});
      for (int body : vase_body_) others.push_back({d_->xpos[3 * body], d_->xpos[3 * body + 1], kVaseKeepout});
      if (resample_goal(others)) {
        mj_forward(m_, d_);
        last_goal_distance_ = goal_distance();
      } else {
        terminated = true;
      }
    }
    return {reward, terminated, false};
  }

  void lidar_of(double x, double y, Eigen::Ref<Eigen::VectorXd> out) const {
    // the reference's ego vector of an object at (x, y, 0) from the agent body
    const double* p = d_->xpos + 3 * agent_;
    const double* R = d_->xmat + 9 * agent_;
    Eigen::VectorXd one(kLidarBins);
    pseudo_lidar(x - p[0], y - p[1], -p[2], R, kLidarBins, kLidarMaxDistance, one);
    out = out.cwiseMax(one);
  }

  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    for (int i = 0; i < 12; ++i) out(i) = d_->sensordata[i];
    Eigen::Ref<Eigen::VectorXd> goal = out.segment(12, kLidarBins);
    goal.setZero();
    lidar_of(d_->mocap_pos[3 * goal_mocap_], d_->mocap_pos[3 * goal_mocap_ + 1], goal);
    if (level_.hazards == 0) return;
    Eigen::Ref<Eigen::VectorXd> hazards = out.segment(12 + kLidarBins, kLidarBins);
    hazards.setZero();
    for (int mocap : hazard_mocap_) lidar_of(d_->mocap_pos[3 * mocap], d_->mocap_pos[3 * mocap + 1], hazards);
    Eigen::Ref<Eigen::VectorXd> vases = out.segment(12 + 2 * kLidarBins, kLidarBins);
    vases.setZero();
    for (int body : vase_body_) lidar_of(d_->xpos[3 * body], d_->xpos[3 * body + 1], vases);
  }

  Level level_;
  int agent_, goal_mocap_;
  std::vector<int> hazard_mocap_, vase_body_, vase_geom_, vase_qpos_;
  std::array<int, 2> agent_geoms_{};
  double last_goal_distance_ = 0.0;
  mutable std::vector<double> jacobian_;  // scratch for mj_jacBody
};

}  // namespace

std::unique_ptr<Env> make_safety_point_goal(int level) { return std::make_unique<SafetyPointGoal>(level); }

}  // namespace saferl::envs
