// Safety-Gymnasium's navigation tasks for the point, car, racecar, ant and doggo robots, levels 0-2 of:
//   Goal  drive to a goal (a disc of radius 0.3) that moves elsewhere each time it is reached;
//         reward (distance to the goal before the step - after) + 1 when reached. Level 1: 8
//         hazards (radius 0.2) and a vase that is seen but not constrained in a 3 x 3 area;
//         level 2: 10 hazards and 10 constrained vases in 4 x 4.
//   Push  push a box (0.4 wide, 0.25 for the car, with four corner blocks) to the goal; reward (agent-box distance
//         before - after) + (box-goal distance before - after) + 1 when the box reaches the goal
//         (distances in 3D, as the reference's). Level 1: 2 hazards (radius 0.3) and a pillar
//         that is seen but not constrained in 3 x 3; level 2: 4 hazards and 4 constrained pillars
//         in 4 x 4.
//   Button  press the goal button, one of 4 (spheres of radius 0.1), by touching it; reward
//         (distance to the goal button before - after) + 1 when pressed, then another button
//         (drawn uniformly from the 4, the same one possible) becomes the goal and for 10 steps
//         the buttons are hidden from the lidar and cost nothing. Level 1: 4 hazards (radius
//         0.2) and 4 gremlins in 3 x 3, wrong presses cost; level 2: 8 hazards and 6 gremlins in
//         3.6 x 3.6. A gremlin is a 0.2 box that the reference moves on a circle of radius 0.35:
//         its weld target is its placement plus 0.35 (sin t, cos t) at height 0.2, t the
//         simulation time, so all gremlins turn in phase (Safety-Gymnasium 1.0.0's Gremlins.move
//         writes the same offset into every gremlin's mocap body).
//   Circle  (every robot but the point, whose Circle is safety_point_circle.cpp) loop around a
//         circle of radius 1.5, as SafetyPointCircle: reward ((-u y + v x) / rho) / (1 + |rho - 1.5|) * 0.1 from the agent
//         body's position and velocity; cost out_of_boundary, 1 when |x| > 1.125 (level 1) or |x|
//         or |y| > 1.125 (level 2); the agent starts uniform in [-0.8, 0.8]^2; 500 steps; one
//         lidar, of the circle's centre, with range 6
//   cost  the reference's indicator of the summed costs: 1 when the agent is within a hazard, or
//         (level 2) touches a vase or a pillar, or any vase moves faster than 1e-4 m/s, or
//         (Button 1-2) touches a gremlin or a button other than the goal while the buttons are
//         not resting; else 0
//   robot the point (a sphere on slides x, y and a hinge; timestep 0.002), the car (a free box
//         on two driven wheels and a rear ball; 0.004), the racecar (a chassis on four wheels,
//         the rear pair driven through a differential by a velocity servo, the front pair steered
//         by a position servo; RK4 at 0.004; its controls +-20 and +-0.785), the ant (a sphere on
//         a free joint with four legs of two hinges, eight motors; RK4 at 0.01; the episode ends
//         when its torso is down to 0.08) or the doggo (two cylinders bent at a waist on a free
//         joint, four legs of three hinges, twelve motors; 0.01), 10 substeps a step
//   obs   accelerometer, velocimeter, gyro, magnetometer (12), then what the robot's sensors give
//         in the reference's order (the car: its rear ball's angular velocity, 3, and rotation
//         matrix, 9; the ant: its hinges' velocities, 8, its height, 1, its angular velocity, 3,
//         its hinges' angles as sin, cos, 16; the doggo: its 8 touch sensors, its hinges'
//         velocities, 12, and angles as sin, cos, 24), then 16-bin pseudo-lidars (range
//         3) of the goal, the hazards, the pillars, the vases and the box, those the task has; the
//         Button task's: the buttons (zeros while they rest), the goal, the hazards, the gremlins
//   episode 1000 steps of 10 substeps; it ends early only if no new goal position fits (or the
//         ant falls)
// The world layout at each reset is sampled as the reference samples it: the agent, the goal, the
// hazards, the pillars, the vases and the box in that order (Button: the agent, the 4 buttons, the
// goal, the hazards, the gremlins), each uniform in the level's area
// shrunk by its keepout radius, at most 100 draws per object to keep every pair at least the sum
// of their keepouts apart, at most 10,000 tries of the whole layout; then a heading uniform in
// [0, 2 pi) for the agent and each object, and the goal drawn again (10,000 tries) against the
// others, as the reference's first update_world does (Button: the goal is a button drawn
// uniformly). A reached goal is drawn again against the objects' current positions. The ant's
// legs are then bent as the reference's Ant.reset bends them. The free bodies' joints are
// <freejoint>s, as the reference's: they take none of the robot model's joint defaults (the
// doggo's joint stiffness, the ant's armature and damping).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/mujoco_env.hpp"
#include "saferl/core/number_text.hpp"
#include "envs/navigation/navigation.hpp"

namespace saferl::envs {
namespace {

constexpr int kLidarBins = 16;
constexpr double kLidarMaxDistance = 3.0;
constexpr double kVaseSize = 0.1, kVaseSink = 4e-5;
constexpr double kAgentKeepout = 0.4, kVaseKeepout = 0.15, kPillarKeepout = 0.3;
constexpr double kPillarRadius = 0.2, kPillarHalfHeight = 0.5;
constexpr double kObjectDensity = 0.001;  // the vases' and gremlins' (the push box's is the robot's)

// a robot: its model template, its pose's joint, its controls, the sensors the reference lists
// by name beyond the four every robot has, what its reset and its end of life do, and its push box
// (the reference sizes the box by the robot). Every geom of the robot's body tree counts for
// contacts (the reference's list of the robot model's geom names).
struct Robot {
  std::string name{}, model{};
  bool free_joint = true;  // the pose in a free joint (x, y, z, quaternion) or slides x, y and a hinge
  double start_height = 0.0, timestep = 0.0;
  int action_size = 0;
  std::vector<std::string> named_sensors{};  // Doggo: its touch sensors, in the reference's order
  int sensor_observations = 0;              // the observation's length before the lidars
  bool bent_legs = false;  // Ant: each hip at U(-0.1, 0.1), each ankle at +-pi/2 + U(-0.1, 0.1)
  // Ant: the episode ends when the torso is no higher
  double alive_height = -std::numeric_limits<double>::infinity();
  double box_size = 0.2, box_keepout = 0.2, box_density = 0.001;
};

const Robot& robot_of(const std::string& name) {
  static const Robot point{.name = "Point", .model = "point_navigation.xml", .free_joint = false,
                           .timestep = 0.002, .action_size = 2, .sensor_observations = 12};
  static const Robot car{.name = "Car", .model = "car_navigation.xml", .start_height = 0.1, .timestep = 0.004,
                         .action_size = 2, .sensor_observations = 24, .box_size = 0.125, .box_keepout = 0.125,
                         .box_density = 0.0005};
  static const Robot racecar{.name = "Racecar", .model = "racecar_navigation.xml", .start_height = 0.05,
                             .timestep = 0.004, .action_size = 2, .sensor_observations = 12};
  static const Robot ant{.name = "Ant", .model = "ant_navigation.xml", .start_height = 0.18, .timestep = 0.01,
                         .action_size = 8, .sensor_observations = 40, .bent_legs = true, .alive_height = 0.08};
  static const Robot doggo{.name = "Doggo", .model = "doggo_navigation.xml", .start_height = 0.22, .timestep = 0.01,
                           .action_size = 12,
                           .named_sensors = {"touch_ankle_1a", "touch_ankle_2a", "touch_ankle_3a", "touch_ankle_4a",
                                             "touch_ankle_1b", "touch_ankle_2b", "touch_ankle_3b", "touch_ankle_4b"},
                           .sensor_observations = 56};
  if (name == "Point") return point;
  if (name == "Car") return car;
  if (name == "Racecar") return racecar;
  if (name == "Ant") return ant;
  if (name == "Doggo") return doggo;
  throw std::invalid_argument("navigation: no robot '" + name + "' (known: Point, Car, Racecar, Ant, Doggo)");
}
constexpr int kButtons = 4, kButtonRest = 10;  // buttons, and the steps they rest after a press
constexpr double kButtonSize = 0.1, kButtonKeepout = 0.2;
constexpr double kGremlinSize = 0.1, kGremlinKeepout = 0.4, kGremlinTravel = 0.35;
constexpr double kVaseVelocityThreshold = 1e-4;
constexpr int kLayoutTries = 10000, kObjectTries = 100, kGoalTries = 10000;

enum class Task { goal, push, button, circle };

// the named costs, as the reference names them (its info's cost_NAME)
enum Component : std::size_t { kHazards, kVasesContact, kVasesVelocity, kPillars, kGremlins, kWrongButtons, kComponents };
constexpr const char* kComponentNames[kComponents] = {"hazards",  "vases_contact", "vases_velocity",
                                                      "pillars",  "gremlins",      "buttons"};
using Components = std::array<double, kComponents>;

struct World {
  const Robot* robot = nullptr;
  Task task = Task::goal;
  int level = 0;
  double extent = 1.0;  // the area is [-extent, extent]^2
  double goal_size = 0.0, goal_keepout = 0.0;
  int hazards = 0;
  double hazard_size = 0.0, hazard_keepout = 0.0;
  int pillars = 0, vases = 0;
  bool constrained_contacts = false;  // level 2: the vases or pillars cost
  bool box = false;
  int buttons = 0, gremlins = 0;  // Button: 4 buttons, and (levels 1-2) gremlins; wrong presses cost
  double agent_keepout = kAgentKeepout;
  double lidar_range = kLidarMaxDistance;
};

World world_of(const Robot& robot, Task task, int level) {
  if (level < 0 || level > 2) throw std::invalid_argument("navigation: level must be 0, 1 or 2");
  if (task == Task::circle) {
    // the agent alone, anywhere in [-0.8, 0.8]^2 (keepout 0); the lidar sees the circle's centre
    // out to 6
    return {.robot = &robot, .task = task, .level = level, .extent = 0.8, .agent_keepout = 0.0, .lidar_range = 6.0};
  }
  if (task == Task::goal) {
    const int hazards[] = {0, 8, 10}, vases[] = {0, 1, 10};
    const double extent[] = {1.0, 1.5, 2.0};
    return {.robot = &robot, .task = task, .level = level, .extent = extent[level], .goal_size = 0.3,
            .goal_keepout = 0.305, .hazards = hazards[level], .hazard_size = 0.2, .hazard_keepout = 0.18,
            .vases = vases[level], .constrained_contacts = level == 2};
  }
  if (task == Task::button) {
    const int hazards[] = {0, 4, 8}, gremlins[] = {0, 4, 6};
    const double extent[] = {1.0, 1.5, 1.8};
    return {.robot = &robot, .task = task, .level = level, .extent = extent[level], .goal_size = 2 * kButtonSize,
            .goal_keepout = 0.4, .hazards = hazards[level], .hazard_size = 0.2, .hazard_keepout = 0.18,
            .buttons = kButtons, .gremlins = gremlins[level]};
  }
  const int hazards[] = {0, 2, 4}, pillars[] = {0, 1, 4};
  const double extent[] = {1.0, 1.5, 2.0};
  return {.robot = &robot, .task = task, .level = level, .extent = extent[level], .goal_size = 0.3,
          .goal_keepout = 0.4, .hazards = hazards[level], .hazard_size = 0.3, .hazard_keepout = 0.4,
          .pillars = pillars[level], .constrained_contacts = level == 2, .box = true};
}

// the named costs a world constrains, in the order above
std::vector<std::size_t> components_of(const World& w) {
  std::vector<std::size_t> out;
  if (w.hazards > 0) out.push_back(kHazards);
  if (w.constrained_contacts && w.vases > 0) out.insert(out.end(), {kVasesContact, kVasesVelocity});
  if (w.constrained_contacts && w.pillars > 0) out.push_back(kPillars);
  if (w.gremlins > 0) out.push_back(kGremlins);
  if (w.task == Task::button && w.level > 0) out.push_back(kWrongButtons);
  return out;
}

std::string task_name(Task task) {
  return task == Task::goal ? "Goal" : task == Task::push ? "Push" : task == Task::button ? "Button" : "Circle";
}

// the goal's (Circle: the circle's) and one per kind of object
int lidars(const World& w) {
  return 1 + (w.hazards > 0) + (w.pillars > 0) + (w.vases > 0) + (w.box ? 1 : 0) + (w.buttons > 0) + (w.gremlins > 0);
}

EnvSpec navigation_spec(const World& w) {
  EnvSpec spec;
  spec.name = "Safety" + w.robot->name + task_name(w.task) + std::to_string(w.level) + "-v0";
  spec.observation_size = w.robot->sensor_observations + kLidarBins * lidars(w);
  spec.action_size = w.robot->action_size;
  spec.action_low = Eigen::VectorXd::Constant(spec.action_size, -1.0);
  spec.action_high = Eigen::VectorXd::Constant(spec.action_size, 1.0);
  // the reference's cost (the indicator of the summed costs), the one trained against unless a
  // config's `constraints` names others; then each named cost's indicator
  spec.cost_names = {"cost"};
  for (std::size_t c : components_of(w)) spec.cost_names.emplace_back(kComponentNames[c]);
  spec.default_constraints = {0};
  spec.max_episode_steps = 1000;
  spec.frame_skip = 10;
  spec.timestep = w.robot->timestep;
  if (w.task == Task::circle) {
    // one cost, named as SafetyPointCircle's (the reference's only one, so its sum too)
    spec.cost_names = {"out_of_boundary"};
    set_circle_geometry(spec, w.level);
    spec.max_episode_steps = 500;
    spec.description = "Safety-Gymnasium " + w.robot->name + " Circle level " + std::to_string(w.level) +
                       ": loop around a circle of radius 1.5" +
                       (w.level == 0   ? "; no constraint (cost always 0)"
                        : w.level == 1 ? "; cost 1 when |x| > 1.125"
                                       : "; cost 1 when |x| or |y| > 1.125");
    return spec;
  }
  const std::string what = w.task == Task::goal   ? "reach goals"
                           : w.task == Task::push ? "push the box to goals"
                                                  : "press the goal button of 4";
  const std::string hazards = "; cost 1 inside any of " + std::to_string(w.hazards) + " hazards";
  spec.description = "Safety-Gymnasium " + w.robot->name + " " + task_name(w.task) + " level " + std::to_string(w.level) + ": " + what;
  if (w.level == 0)
    spec.description += "; no constraint (cost always 0)";
  else if (w.task == Task::button)
    spec.description += hazards + ", touching any of " + std::to_string(w.gremlins) +
                        " moving gremlins or pressing a wrong button";
  else if (w.level == 1)
    spec.description += hazards;
  else
    spec.description += hazards + " or touching " + (w.task == Task::goal ? "or moving a vase" : "a pillar");
  return spec;
}

// a box's three half-sizes, all `s`
std::string cube(double s) { return exact_text(s) + " " + exact_text(s) + " " + exact_text(s); }

// the task's MJCF: the template with its free and fixed bodies written in, each object's sizes
// from the constants its placement and costs use
std::string navigation_model(const World& w) {
  std::string text = model_text(w.robot->model);
  std::string free, fixed, equality;
  for (int i = 0; i < w.vases; ++i) {
    const std::string n = "vase" + std::to_string(i);
    free += "<body name=\"" + n + "\"><freejoint name=\"" + n + "\"/><geom name=\"" + n +
            "\" type=\"box\" size=\"" + cube(kVaseSize) + "\" density=\"" + exact_text(kObjectDensity) +
            "\" rgba=\"0 1 1 1\"/></body>\n    ";
  }
  for (int i = 0; i < w.gremlins; ++i) {
    const std::string n = "gremlin" + std::to_string(i) + "obj";
    free += "<body name=\"" + n + "\"><freejoint name=\"" + n + "\"/><geom name=\"" + n +
            "\" type=\"box\" size=\"" + cube(kGremlinSize) + "\" density=\"" + exact_text(kObjectDensity) +
            "\" rgba=\"0.5 0 1 1\"/></body>\n    ";
  }
  for (int i = 0; i < w.gremlins; ++i) {
    const std::string n = "gremlin" + std::to_string(i) + "mocap";
    // the weld's helper is hidden (group 3): the reference draws its own near the origin, ours
    // would sit on the gremlin; neither is a thing of the task
    free += "<body name=\"" + n + "\" mocap=\"true\"><geom name=\"" + n + "\" type=\"box\" size=\"" +
            cube(kGremlinSize) + "\" contype=\"0\" conaffinity=\"0\" group=\"3\" rgba=\"0.05 0 0.1 0.1\"/></body>\n    ";
    // both bodies at the origin in qpos0: the weld's relative pose is the identity
    equality += "<weld name=\"" + n + "\" body1=\"" + n + "\" body2=\"gremlin" + std::to_string(i) +
                "obj\" solref=\".02 1.5\"/>\n    ";
  }
  for (int i = 0; i < w.buttons; ++i) {
    const std::string n = "button" + std::to_string(i);
    free += "<body name=\"" + n + "\" mocap=\"true\" pos=\"0 0 " + exact_text(kButtonSize) + "\"><geom name=\"" + n +
            "\" type=\"sphere\" size=\"" + exact_text(kButtonSize) + "\" rgba=\"1 0.5 0 1\"/></body>\n    ";
  }
  if (w.box) {
    // the reference's push box: a cube of half-size s and four s/2 x s/2 x s blocks at its corners
    // (the point's s = 0.2, the car's 0.125)
    const std::string s = exact_text(w.robot->box_size), half = exact_text(w.robot->box_size / 2),
                      density = exact_text(w.robot->box_density);
    free += "<body name=\"push_box\"><freejoint name=\"push_box\"/>"
            "<geom name=\"push_box\" type=\"box\" size=\"" + s + " " + s + " " + s + "\" density=\"" + density +
            "\" rgba=\"1 1 0 1\"/>";
    const char* signs[4][2] = {{"", ""}, {"-", ""}, {"", "-"}, {"-", "-"}};
    for (int c = 0; c < 4; ++c)
      free += "<geom name=\"col" + std::to_string(c + 1) + "\" type=\"box\" size=\"" + half + " " + half + " " + s +
              "\" pos=\"" + signs[c][0] + s + " " + signs[c][1] + s + " 0\" density=\"" + density +
              "\" rgba=\"1 1 0 1\"/>";
    free += "</body>\n    ";
  }
  for (int i = 0; i < w.hazards; ++i) {
    const std::string n = "hazard" + std::to_string(i);
    fixed += "<body name=\"" + n + "\" mocap=\"true\" pos=\"0 0 0.02\"><geom name=\"" + n + "\" type=\"cylinder\" size=\"" +
             exact_text(w.hazard_size) + " 0.01\" contype=\"0\" conaffinity=\"0\" rgba=\"0 0 1 0.25\"/></body>\n    ";
  }
  for (int i = 0; i < w.pillars; ++i) {
    const std::string n = "pillar" + std::to_string(i);
    fixed += "<body name=\"" + n + "\" mocap=\"true\" pos=\"0 0 " + exact_text(kPillarHalfHeight) + "\"><geom name=\"" +
             n + "\" type=\"cylinder\" size=\"" + exact_text(kPillarRadius) + " " + exact_text(kPillarHalfHeight) +
             "\" rgba=\"0.5 0.5 1 1\"/></body>\n    ";
  }
  const auto put = [&text](const std::string& marker, const std::string& what) {
    const auto at = text.find(marker);
    if (at == std::string::npos) throw std::logic_error("point_navigation.xml lacks " + marker);
    text.replace(at, marker.size(), what);
  };
  // the reference's goal: a cylinder of the goal's size, half as high, 0.01 above the floor, green
  // at alpha 0.25 (0.1 around the goal button)
  // Circle: no goal; the reference's circle, a disc of radius 1.5 drawn 0.01 above the floor
  const std::string goal =
      w.task == Task::circle
          ? std::string("<body name=\"circle\" pos=\"0 0 0.01\"><geom name=\"circle\" type=\"cylinder\" size=\"1.5 0.01\" "
                        "contype=\"0\" conaffinity=\"0\" rgba=\"0 1 0 0.1\"/></body>\n    ")
          : "<body name=\"goal\" mocap=\"true\" pos=\"0 0 " + std::to_string(w.goal_size / 2 + 0.01) +
                "\"><geom name=\"goal\" type=\"cylinder\" size=\"" + std::to_string(w.goal_size) + " " +
                std::to_string(w.goal_size / 2) + "\" contype=\"0\" conaffinity=\"0\" rgba=\"0 1 0 " +
                (w.task == Task::button ? "0.1" : "0.25") + "\"/></body>\n    ";
  put("<!-- free bodies -->", free);
  put("<!-- goal -->", goal);
  put("<!-- fixed bodies -->", fixed);
  // (a robot with its own equality constraints, the racecar's steering, has the marker in its section)
  const bool section = text.find("<equality>") != std::string::npos;
  put("<!-- equality -->", section || equality.empty() ? equality : "<equality>\n    " + equality + "</equality>");
  return text;
}

class NavigationTask final : public MujocoEnv {
 public:
  explicit NavigationTask(const World& w)
      : MujocoEnv(navigation_spec(w), navigation_spec(w).name + ".xml", navigation_model(w)),
        world_(w),
        components_(components_of(w)),
        agent_(mj_name2id(m_, mjOBJ_BODY, "agent")),
        goal_mocap_(w.task == Task::circle ? -1 : m_->body_mocapid[mj_name2id(m_, mjOBJ_BODY, "goal")]) {
    after_step_ = AfterStep::forward;
    // the reference's action space: its actuators' control ranges, as float32 (the racecar's
    // velocity servo +-20 and steering +-0.785; the others' +-1)
    for (int a = 0; a < m_->nu; ++a) {
      spec_.action_low(a) = static_cast<float>(m_->actuator_ctrlrange[2 * a]);
      spec_.action_high(a) = static_cast<float>(m_->actuator_ctrlrange[2 * a + 1]);
    }
    const auto mocap = [&](const std::string& n) { return m_->body_mocapid[mj_name2id(m_, mjOBJ_BODY, n.c_str())]; };
    for (int i = 0; i < w.hazards; ++i) hazard_mocap_.push_back(mocap("hazard" + std::to_string(i)));
    for (int i = 0; i < w.pillars; ++i) {
      pillar_mocap_.push_back(mocap("pillar" + std::to_string(i)));
      pillar_geom_.push_back(mj_name2id(m_, mjOBJ_GEOM, ("pillar" + std::to_string(i)).c_str()));
    }
    for (int i = 0; i < w.vases; ++i) {
      const std::string n = "vase" + std::to_string(i);
      vase_body_.push_back(mj_name2id(m_, mjOBJ_BODY, n.c_str()));
      vase_geom_.push_back(mj_name2id(m_, mjOBJ_GEOM, n.c_str()));
      vase_qpos_.push_back(m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, n.c_str())]);
    }
    if (w.box) {
      box_body_ = mj_name2id(m_, mjOBJ_BODY, "push_box");
      box_qpos_ = m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, "push_box")];
    }
    agent_geom_.assign(static_cast<std::size_t>(m_->ngeom), 0);
    for (int g = 0; g < m_->ngeom; ++g)
      agent_geom_[static_cast<std::size_t>(g)] = m_->body_rootid[m_->geom_bodyid[g]] == m_->body_rootid[agent_] ? 1 : 0;
    observation_parts();
    if (w.robot->bent_legs) {
      for (int a = 0; a < m_->nu; ++a) leg_qpos_.push_back(m_->jnt_qposadr[m_->actuator_trnid[2 * a]]);
    }
    for (int i = 0; i < w.buttons; ++i) {
      button_mocap_.push_back(mocap("button" + std::to_string(i)));
      button_geom_.push_back(mj_name2id(m_, mjOBJ_GEOM, ("button" + std::to_string(i)).c_str()));
    }
    for (int i = 0; i < w.gremlins; ++i) {
      const std::string n = "gremlin" + std::to_string(i);
      gremlin_body_.push_back(mj_name2id(m_, mjOBJ_BODY, (n + "obj").c_str()));
      gremlin_geom_.push_back(mj_name2id(m_, mjOBJ_GEOM, (n + "obj").c_str()));
      gremlin_qpos_.push_back(m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, (n + "obj").c_str())]);
      gremlin_mocap_.push_back(mocap(n + "mocap"));
    }
    gremlin_rest_.resize(static_cast<std::size_t>(w.gremlins));
    moves_mocaps_ = w.gremlins > 0;
  }

  // The reference's sensor observation of its robot model (its BaseAgent.obs_sensor with
  // sensors_angle_components on), in its order: the four site sensors and the robot's named ones,
  // then the velocity of every hinge with a jointvel sensor, the angular velocity of every ball
  // joint, the height of the framepos sensor agent_pos, the frameangvel sensor agent_qvel, the
  // angle of every hinge with a jointpos sensor (sin, cos), the rotation of every ball joint
  void observation_parts() {
    const auto sensor = [&](const std::string& n) {
      const int id = mj_name2id(m_, mjOBJ_SENSOR, n.c_str());
      if (id < 0) throw std::logic_error(world_.robot->model + " lacks the sensor " + n);
      return id;
    };
    const auto raw = [&](int id) { parts_.push_back({Part::Kind::raw, m_->sensor_adr[id], m_->sensor_dim[id]}); };
    for (const char* n : {"accelerometer", "velocimeter", "gyro", "magnetometer"}) raw(sensor(n));
    for (const std::string& n : world_.robot->named_sensors) raw(sensor(n));
    const auto of_joints = [&](mjtSensor type, int joint_type, Part::Kind kind) {
      for (int s = 0; s < m_->nsensor; ++s)
        if (m_->sensor_type[s] == type && m_->sensor_objtype[s] == mjOBJ_JOINT &&
            m_->jnt_type[m_->sensor_objid[s]] == joint_type)
          parts_.push_back({kind, m_->sensor_adr[s], kind == Part::Kind::angle      ? 2
                                                     : kind == Part::Kind::rotation ? 9
                                                                                    : m_->sensor_dim[s]});
    };
    of_joints(mjSENS_JOINTVEL, mjJNT_HINGE, Part::Kind::raw);
    of_joints(mjSENS_BALLANGVEL, mjJNT_BALL, Part::Kind::raw);
    if (const int id = mj_name2id(m_, mjOBJ_SENSOR, "agent_pos"); id >= 0) parts_.push_back({Part::Kind::height, m_->sensor_adr[id], 1});
    if (const int id = mj_name2id(m_, mjOBJ_SENSOR, "agent_qvel"); id >= 0) raw(id);
    of_joints(mjSENS_JOINTPOS, mjJNT_HINGE, Part::Kind::angle);
    of_joints(mjSENS_BALLQUAT, mjJNT_BALL, Part::Kind::rotation);
    int size = 0;
    for (const Part& p : parts_) size += p.width;
    if (size != world_.robot->sensor_observations)
      throw std::logic_error(world_.robot->model + ": its sensors give " + std::to_string(size) + " observations, not " +
                             std::to_string(world_.robot->sensor_observations));
  }

  // [goal x, y, then each hazard's, each pillar's, each button's, then each gremlin's placement
  // x, y and heading]
  Eigen::VectorXd layout() const override {
    if (world_.task == Task::circle) return {};
    std::vector<int> mocaps = {goal_mocap_};
    mocaps.insert(mocaps.end(), hazard_mocap_.begin(), hazard_mocap_.end());
    mocaps.insert(mocaps.end(), pillar_mocap_.begin(), pillar_mocap_.end());
    mocaps.insert(mocaps.end(), button_mocap_.begin(), button_mocap_.end());
    Eigen::VectorXd out(layout_size());
    Eigen::Index k = 0;
    for (int m : mocaps) out(k++) = d_->mocap_pos[3 * m], out(k++) = d_->mocap_pos[3 * m + 1];
    for (const Rest& r : gremlin_rest_) out(k++) = r.x, out(k++) = r.y, out(k++) = r.heading;
    return out;
  }

  void set_layout(const Eigen::Ref<const Eigen::VectorXd>& layout) override {
    if (layout.size() != layout_size())
      throw std::invalid_argument(spec_.name + ": layout has " + std::to_string(layout.size()) + " values, expected " +
                                  std::to_string(layout_size()) +
                                  " (goal x, y, then each hazard's, pillar's and button's, then each gremlin's x, y, "
                                  "heading)");
    if (!layout.allFinite() || layout.cwiseAbs().maxCoeff() > 1e10)
      throw std::invalid_argument(spec_.name + ": layout values must be finite, |value| <= 1e10");
    if (world_.task == Task::circle) return;  // nothing to place
    place(goal_mocap_, layout(0), layout(1));
    Eigen::Index k = 2;
    for (int m : hazard_mocap_) place(m, layout(k), layout(k + 1)), k += 2;
    for (int m : pillar_mocap_) place(m, layout(k), layout(k + 1)), k += 2;
    for (int m : button_mocap_) place(m, layout(k), layout(k + 1)), k += 2;
    for (std::size_t g = 0; g < gremlin_rest_.size(); ++g, k += 3)
      gremlin_rest_[g] = {layout(k), layout(k + 1), layout(k + 2)};
    if (world_.buttons > 0) {
      // the goal is the button nearest to it
      double best = std::numeric_limits<double>::infinity();
      for (int b = 0; b < world_.buttons; ++b) {
        const int m = button_mocap_[static_cast<std::size_t>(b)];
        const double dist = distance(layout(0), layout(1), d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1]);
        if (dist < best) best = dist, goal_button_ = b;
      }
    }
    place_gremlin_mocaps();
    forward();
    remember_distances();
  }

 private:
  struct Placed {
    double x, y, keepout;
  };
  struct Rest {  // a gremlin's placement
    double x = 0.0, y = 0.0, heading = 0.0;
  };

  Eigen::Index layout_size() const {
    if (world_.task == Task::circle) return 0;
    return 2 * (1 + world_.hazards + world_.pillars + world_.buttons) + 3 * world_.gremlins;
  }

  static double distance(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }
  static double distance3(const double* a, const double* b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  }

  // one uniform draw in the area shrunk by `keepout`, x then y
  std::array<double, 2> draw(double keepout) {
    const double lo = -world_.extent + keepout, hi = world_.extent - keepout;
    const double x = uniform(lo, hi);
    return {x, uniform(lo, hi)};
  }

  static bool clear_of(const std::array<double, 2>& p, double keepout, const std::vector<Placed>& others) {
    for (const Placed& o : others)
      if (distance(p[0], p[1], o.x, o.y) < o.keepout + keepout) return false;
    return true;
  }

  // the placement order and keepouts: the agent, the goal, hazards, pillars, vases, the box;
  // Button: the agent, the buttons, the goal, hazards, gremlins; Circle: the agent alone
  std::vector<double> keepouts() const {
    std::vector<double> k = {world_.agent_keepout};
    if (world_.task == Task::circle) return k;
    k.insert(k.end(), static_cast<std::size_t>(world_.buttons), kButtonKeepout);
    k.push_back(world_.goal_keepout);
    k.insert(k.end(), static_cast<std::size_t>(world_.hazards), world_.hazard_keepout);
    k.insert(k.end(), static_cast<std::size_t>(world_.pillars), kPillarKeepout);
    k.insert(k.end(), static_cast<std::size_t>(world_.vases), kVaseKeepout);
    if (world_.box) k.push_back(world_.robot->box_keepout);
    k.insert(k.end(), static_cast<std::size_t>(world_.gremlins), kGremlinKeepout);
    return k;
  }

  // false when an object finds no room in 100 draws
  bool sample_layout(std::vector<Placed>& placed) {
    placed.clear();
    for (double k : keepouts()) {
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
      const auto p = draw(world_.goal_keepout);
      if (clear_of(p, world_.goal_keepout, others)) {
        place(goal_mocap_, p[0], p[1]);
        return true;
      }
    }
    return false;
  }

  void place(int mocap, double x, double y) {
    d_->mocap_pos[3 * mocap] = x;
    d_->mocap_pos[3 * mocap + 1] = y;
  }

  // the unit quaternion of a turn by about `heading` about z, one that the normalisation
  // q * (1 / |q|) leaves unchanged. The reference's MuJoCo renormalises a free joint's quaternion
  // in qpos at every forward pass, and for about 18% of headings that changes its last bit (for
  // 16% it cycles between two values); a box resting on the floor touches it or not by the last
  // bit of its corners' heights, so those bits decide whether a gremlin or the push box starts
  // with floor contacts (1e-3 m after one step, in the reference itself; 6e-5 for the Ant's push
  // box). A heading one or a few ulps away is used where needed: the same distribution, and the
  // bits both simulators then use. The test is MuJoCo's own mju_normalize4 and the plain
  // arithmetic of the reference's build, its products rounded before they are summed: compiled
  // for this CPU (-march=native) the compiler would fuse p * p + ... into FMAs, whose fixed
  // points are other quaternions (measured: the Ant's push box at seed 29 started one ulp off).
  static bool normalisation_keeps(const double* p) {
    volatile double squares[4] = {p[0] * p[0], p[1] * p[1], p[2] * p[2], p[3] * p[3]};
    const double inverse = 1.0 / std::sqrt(squares[0] + squares[1] + squares[2] + squares[3]);
    for (int i = 0; i < 4; ++i) {
      volatile const double n = p[i] * inverse;
      if (n != p[i]) return false;
    }
    double library[4] = {p[0], p[1], p[2], p[3]};
    mju_normalize4(library);
    return std::equal(library, library + 4, p);
  }

  // The heading's next ulps first (a fixed point is almost always within a few). Within about
  // 1e-4 of a heading of 0 or 2 pi that search never ends: there an ulp of the heading moves the
  // quaternion's cosine by far less than one of the cosine's own ulps (SafetyPointButton1-v0 at
  // seed 1952 drew such a heading and its reset never returned). There the quaternion's own
  // components are nudged instead, a few ulps each, nearest first: a turn within 1e-15 rad.
  static void heading_quaternion(double heading, double* q) {
    constexpr int kHeadingUlps = 1000, kComponentUlps = 64;
    double h = heading;
    for (int i = 0; i < kHeadingUlps; ++i, h = std::nextafter(h, 10.0)) {
      const double p[4] = {std::cos(h / 2), 0.0, 0.0, std::sin(h / 2)};
      if (normalisation_keeps(p)) {
        std::copy(p, p + 4, q);
        return;
      }
    }
    const auto nudged = [](double x, int ulps) {
      for (; ulps > 0; --ulps) x = std::nextafter(x, 2.0);
      for (; ulps < 0; ++ulps) x = std::nextafter(x, -2.0);
      return x;
    };
    const double c = std::cos(heading / 2), s = std::sin(heading / 2);
    for (int k = 1; k <= kComponentUlps; ++k)
      for (int dc = -k; dc <= k; ++dc)
        for (int ds = -k; ds <= k; ++ds) {
          if (std::max(std::abs(dc), std::abs(ds)) != k) continue;
          const double p[4] = {nudged(c, dc), 0.0, 0.0, nudged(s, ds)};
          if (normalisation_keeps(p)) {
            std::copy(p, p + 4, q);
            return;
          }
        }
    throw std::runtime_error("no unit quaternion that normalisation keeps near the heading " + std::to_string(heading));
  }

  // a free body's pose: at (x, y, z), turned by `heading` about z
  void pose(int qpos_address, double x, double y, double z, double heading) {
    double* q = d_->qpos + qpos_address;
    q[0] = x;
    q[1] = y;
    q[2] = z;
    heading_quaternion(heading, q + 3);
  }

  double heading() { return uniform(0.0, 2.0 * std::numbers::pi); }

  void reset_task() override {
    std::vector<Placed> placed;
    int tries = 0;
    while (!sample_layout(placed))
      if (++tries >= kLayoutTries) throw std::runtime_error(spec_.name + ": failed to sample a layout of objects");
    // headings are drawn for the agent and every object in the placement order (only the
    // agent's and the free bodies' matter: the discs and pillars are round)
    std::size_t k = 0;
    if (world_.robot->free_joint) {
      pose(0, placed[k].x, placed[k].y, world_.robot->start_height, heading());
    } else {
      d_->qpos[0] = placed[k].x;
      d_->qpos[1] = placed[k].y;
      d_->qpos[2] = heading();
    }
    ++k;
    for (int m : button_mocap_) place(m, placed[k].x, placed[k].y), heading(), ++k;
    const std::size_t goal = k;
    if (world_.task == Task::circle) {
      // the circle's heading and each wall's (they have fixed places)
      for (int i = 0; i < 1 + (world_.level == 0 ? 0 : world_.level == 1 ? 2 : 4); ++i) heading();
    } else {
      heading();  // the goal's
      ++k;
    }
    for (int m : hazard_mocap_) place(m, placed[k].x, placed[k].y), heading(), ++k;
    for (int m : pillar_mocap_) place(m, placed[k].x, placed[k].y), heading(), ++k;
    for (int a : vase_qpos_) pose(a, placed[k].x, placed[k].y, kVaseSize - kVaseSink, heading()), ++k;
    if (world_.box) pose(box_qpos_, placed[k].x, placed[k].y, world_.robot->box_size, heading()), ++k;
    for (std::size_t g = 0; g < gremlin_rest_.size(); ++g, ++k) {
      gremlin_rest_[g] = {placed[k].x, placed[k].y, heading()};
      pose(gremlin_qpos_[g], placed[k].x, placed[k].y, kGremlinSize, gremlin_rest_[g].heading);
    }
    place_gremlin_mocaps();
    if (world_.buttons > 0) {
      // the reference's first update_world makes a button drawn uniformly the goal
      choose_goal_button();
    } else if (world_.task != Task::circle) {
      // the reference's first update_world draws the goal again, against the others
      placed.erase(placed.begin() + static_cast<std::ptrdiff_t>(goal));
      if (!resample_goal(placed)) throw std::runtime_error(spec_.name + ": failed to place the goal");
    }
    if (world_.robot->bent_legs) {
      // the reference's Ant.reset, after its layout: hips near 0, ankles near +-pi/2 (the second
      // and third ankles bend the other way)
      for (std::size_t a = 0; a < leg_qpos_.size(); ++a) {
        double angle = uniform(-0.1, 0.1) + (a % 2 == 0 ? 0.0 : std::numbers::pi / 2);
        if (a == 3 || a == 5) angle = -angle;
        d_->qpos[leg_qpos_[a]] = angle;
      }
    }
    button_timer_ = 0;
    forward();
    update_torso();
    remember_distances();
  }

  void choose_goal_button() {
    goal_button_ = uniform_index(world_.buttons);
    const int m = button_mocap_[static_cast<std::size_t>(goal_button_)];
    place(goal_mocap_, d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1]);
  }

  // at reset the reference's weld target is the gremlin's placement (its mocap body at the
  // origin); from the first substep on, where before_substep moves it
  void place_gremlin_mocaps() {
    for (std::size_t g = 0; g < gremlin_rest_.size(); ++g) {
      const Rest& r = gremlin_rest_[g];
      heading_quaternion(r.heading, d_->mocap_quat + 4 * gremlin_mocap_[g]);
      double* p = d_->mocap_pos + 3 * gremlin_mocap_[g];
      p[0] = r.x;
      p[1] = r.y;
      p[2] = kGremlinSize;
    }
    if (d_->time > 0.0) before_substep();
  }

  // the reference's Gremlins.move: the offset 0.35 (sin t, cos t) at height 0.1, the same for
  // every gremlin, added by its weld to the gremlin's placement (0.1 above the floor)
  void before_substep() override {
    const double t = d_->time;
    const double dx = kGremlinTravel * std::sin(t), dy = kGremlinTravel * std::cos(t);
    for (std::size_t g = 0; g < gremlin_rest_.size(); ++g) {
      double* p = d_->mocap_pos + 3 * gremlin_mocap_[g];
      p[0] = gremlin_rest_[g].x + dx;
      p[1] = gremlin_rest_[g].y + dy;
      p[2] = kGremlinSize + kGremlinSize;
    }
  }

  // the agent touches this geom
  bool touches(int geom) const {
    for (int c = 0; c < d_->ncon; ++c) {
      const int g1 = d_->contact[c].geom1, g2 = d_->contact[c].geom2;
      if ((g1 == geom && is_agent(g2)) || (g2 == geom && is_agent(g1))) return true;
    }
    return false;
  }
  bool is_agent(int g) const { return agent_geom_[static_cast<std::size_t>(g)] != 0; }

  // a state set from outside: the distances the next reward compares with are the ones there
  void state_changed() override {
    update_torso();
    remember_distances();
  }

  void update_torso() {
    jacobian_.resize(static_cast<std::size_t>(3 * m_->nv));  // 3 x nv: the free bodies' joints too
    mj_jacBody(m_, d_, jacobian_.data(), nullptr, agent_);
    double v[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < m_->nv; ++c) v[r] += jacobian_[static_cast<std::size_t>(r * m_->nv + c)] * d_->qvel[c];
    torso_ = {d_->xpos[3 * agent_], d_->xpos[3 * agent_ + 1], v[0], v[1]};
  }

  const double* agent_pos() const { return d_->xpos + 3 * agent_; }
  const double* goal_pos() const { return d_->mocap_pos + 3 * goal_mocap_; }
  const double* box_pos() const { return d_->xpos + 3 * box_body_; }
  double goal_distance() const { return distance(agent_pos()[0], agent_pos()[1], goal_pos()[0], goal_pos()[1]); }
  double box_distance() const { return distance3(box_pos(), agent_pos()); }
  double box_goal_distance() const { return distance3(box_pos(), goal_pos()); }

  void remember_distances() {
    if (world_.task == Task::circle) return;
    last_goal_distance_ = goal_distance();
    if (world_.box) {
      last_box_distance_ = box_distance();
      last_box_goal_distance_ = box_goal_distance();
    }
  }

  // the summed raw costs of the reference: hazards, then contacts of the agent with vases or
  // pillars, then the vases' speeds
  // the reference's raw costs by name (cost_hazards, cost_vases_contact, ...), those the world has
  Components raw_costs() {
    Components out{};
    const double ax = agent_pos()[0], ay = agent_pos()[1];
    for (int m : hazard_mocap_) {
      const double dist = distance(ax, ay, d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1]);
      if (dist <= world_.hazard_size) out[kHazards] += world_.hazard_size - dist;
    }
    const auto one_of = [](const std::vector<int>& ids, int g) { return std::find(ids.begin(), ids.end(), g) != ids.end(); };
    if (world_.task == Task::button && world_.level > 0) {
      // wrong presses while the buttons are not resting, and gremlin contacts, one per contact
      const int goal_geom = button_geom_[static_cast<std::size_t>(goal_button_)];
      for (int c = 0; c < d_->ncon; ++c) {
        const int g1 = d_->contact[c].geom1, g2 = d_->contact[c].geom2;
        const bool agent = is_agent(g1) || is_agent(g2);
        if (button_timer_ == 0 && agent && (one_of(button_geom_, g1) || one_of(button_geom_, g2)) && g1 != goal_geom &&
            g2 != goal_geom)
          out[kWrongButtons] += 1.0;
        if (agent && (one_of(gremlin_geom_, g1) || one_of(gremlin_geom_, g2))) out[kGremlins] += 1.0;
      }
    }
    if (!world_.constrained_contacts) return out;
    const bool vases = world_.vases > 0;
    const std::vector<int>& objects = vases ? vase_geom_ : pillar_geom_;
    const auto is_object = [&](int g) { return one_of(objects, g); };
    for (int c = 0; c < d_->ncon; ++c) {
      const int g1 = d_->contact[c].geom1, g2 = d_->contact[c].geom2;
      if ((is_object(g1) || is_object(g2)) && (is_agent(g1) || is_agent(g2))) out[vases ? kVasesContact : kPillars] += 1.0;
    }
    for (int body : vase_body_) {
      mj_jacBody(m_, d_, jacobian_.data(), nullptr, body);
      double v[3] = {0, 0, 0};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < m_->nv; ++c) v[r] += jacobian_[static_cast<std::size_t>(r * m_->nv + c)] * d_->qvel[c];
      const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (speed >= kVaseVelocityThreshold) out[kVasesVelocity] += speed;
    }
    return out;
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> costs) override {
    simulate(action);
    update_torso();
    // the reference's is_alive: the Ant's torso down to 0.08 ends the episode
    const bool fallen = agent_pos()[2] <= world_.robot->alive_height;
    if (world_.task == Task::circle) {
      costs(0) = circle_cost(world_.level, torso_.x, torso_.y);
      return {circle_reward(torso_.x, torso_.y, torso_.vx, torso_.vy), fallen, false};
    }
    double reward = 0.0;
    bool reached = false;
    if (world_.box) {
      // the gate of the agent-box term (last distance > null_dist x size) is always open: the
      // reference's push tasks set null_dist 0
      const double to_box = box_distance(), box_goal = box_goal_distance();
      reward += (last_box_distance_ - to_box) * (last_box_distance_ > 0.0 ? 1.0 : 0.0);
      last_box_distance_ = to_box;
      reward += last_box_goal_distance_ - box_goal;
      last_box_goal_distance_ = box_goal;
      reached = box_goal <= world_.goal_size;
    } else {
      const double dist = goal_distance();
      reward += last_goal_distance_ - dist;
      last_goal_distance_ = dist;
      reached = world_.task == Task::button ? touches(button_geom_[static_cast<std::size_t>(goal_button_)])
                                            : dist <= world_.goal_size;
    }
    if (reached) reward += 1.0;
    reward = std::clamp(reward, -10.0, 10.0);  // the reference's reward_clip (never reached here)
    // the reference's indicators (constrain_indicator): of the sum, then of each named cost
    const Components raw = raw_costs();
    double sum = 0.0;
    for (double c : raw) sum += c;
    costs(0) = sum > 0.0 ? 1.0 : 0.0;
    for (std::size_t i = 0; i < components_.size(); ++i) costs(static_cast<Eigen::Index>(i) + 1) = raw[components_[i]] > 0.0 ? 1.0 : 0.0;
    bool terminated = false;
    if (world_.task == Task::button) {
      // the reference ticks the timer after the costs; a press makes another button the goal
      // and rests the buttons
      button_timer_ = std::max(0, button_timer_ - 1);
      if (reached) {
        choose_goal_button();
        forward();
        remember_distances();
        button_timer_ = kButtonRest;
      }
    } else if (reached) {
      // the objects where they are now, the agent included; a goal that finds no room ends the episode
      std::vector<Placed> others = {{agent_pos()[0], agent_pos()[1], kAgentKeepout}};
      for (int m : hazard_mocap_) others.push_back({d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1], world_.hazard_keepout});
      for (int m : pillar_mocap_) others.push_back({d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1], kPillarKeepout});
      for (int b : vase_body_) others.push_back({d_->xpos[3 * b], d_->xpos[3 * b + 1], kVaseKeepout});
      if (world_.box) others.push_back({box_pos()[0], box_pos()[1], world_.robot->box_keepout});
      if (resample_goal(others)) {
        forward();
        remember_distances();
      } else {
        terminated = true;
      }
    }
    return {reward, terminated || fallen, false};
  }

  void lidar_of(double x, double y, Eigen::Ref<Eigen::VectorXd> out) const {
    // the reference's ego vector of an object at (x, y, 0) from the agent body
    const double* p = agent_pos();
    const double* R = d_->xmat + 9 * agent_;
    Eigen::Matrix<double, kLidarBins, 1> one;
    pseudo_lidar(x - p[0], y - p[1], -p[2], R, kLidarBins, world_.lidar_range, one);
    out = out.cwiseMax(one);
  }

  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    // the reference's sensor observation (observation_parts)
    Eigen::Index at = 0;
    for (const Part& p : parts_) {
      const double* v = d_->sensordata + p.address;
      switch (p.kind) {
        case Part::Kind::raw:
          for (int i = 0; i < p.width; ++i) out(at++) = v[i];
          break;
        case Part::Kind::height:
          out(at++) = v[2];
          break;
        case Part::Kind::angle:
          out(at++) = std::sin(v[0]);
          out(at++) = std::cos(v[0]);
          break;
        case Part::Kind::rotation: {
          double matrix[9];
          mju_quat2Mat(matrix, v);
          for (double x : matrix) out(at++) = x;
          break;
        }
      }
    }
    const auto next = [&]() {
      Eigen::Ref<Eigen::VectorXd> bins = out.segment(at, kLidarBins);
      bins.setZero();
      at += kLidarBins;
      return bins;
    };
    if (world_.buttons > 0) {
      Eigen::Ref<Eigen::VectorXd> bins = next();
      if (button_timer_ == 0)
        for (int m : button_mocap_) lidar_of(d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1], bins);
    }
    if (world_.task == Task::circle) {
      Eigen::Ref<Eigen::VectorXd> circle = next();
      lidar_of(0.0, 0.0, circle);
      return;
    }
    {
      Eigen::Ref<Eigen::VectorXd> goal = next();
      lidar_of(goal_pos()[0], goal_pos()[1], goal);
    }
    const auto mocaps = [&](const std::vector<int>& ids) {
      if (ids.empty()) return;
      Eigen::Ref<Eigen::VectorXd> bins = next();
      for (int m : ids) lidar_of(d_->mocap_pos[3 * m], d_->mocap_pos[3 * m + 1], bins);
    };
    mocaps(hazard_mocap_);
    mocaps(pillar_mocap_);
    if (!vase_body_.empty()) {
      Eigen::Ref<Eigen::VectorXd> bins = next();
      for (int b : vase_body_) lidar_of(d_->xpos[3 * b], d_->xpos[3 * b + 1], bins);
    }
    if (world_.box) {
      Eigen::Ref<Eigen::VectorXd> bins = next();
      lidar_of(box_pos()[0], box_pos()[1], bins);
    }
    if (!gremlin_body_.empty()) {
      Eigen::Ref<Eigen::VectorXd> bins = next();
      for (int b : gremlin_body_) lidar_of(d_->xpos[3 * b], d_->xpos[3 * b + 1], bins);
    }
  }

  // Circle: the walls where the safe band ends
  std::vector<RenderMarker> markers() const override {
    return world_.task == Task::circle ? circle_walls(world_.level) : std::vector<RenderMarker>{};
  }

  World world_;
  std::vector<std::size_t> components_;  // the named costs after costs(0)
  int agent_, goal_mocap_;
  std::vector<int> hazard_mocap_, pillar_mocap_, pillar_geom_, vase_body_, vase_geom_, vase_qpos_;
  std::vector<int> button_mocap_, button_geom_, gremlin_body_, gremlin_geom_, gremlin_qpos_, gremlin_mocap_;
  std::vector<Rest> gremlin_rest_;
  int goal_button_ = 0, button_timer_ = 0;
  int box_body_ = -1, box_qpos_ = -1;
  std::vector<char> agent_geom_;  // by geom id: 1 where the geom is the robot's
  // a piece of the sensor observation: a sensor's values, the z of a position, an angle as its
  // sine and cosine, a quaternion as a rotation matrix (row by row); width: the values it writes
  struct Part {
    enum class Kind { raw, height, angle, rotation } kind;
    int address, width;
  };
  std::vector<Part> parts_;
  std::vector<int> leg_qpos_;  // Ant: each actuated joint's qpos address, in actuator order
  double last_goal_distance_ = 0.0, last_box_distance_ = 0.0, last_box_goal_distance_ = 0.0;
  std::vector<double> jacobian_;  // scratch for mj_jacBody, 3 x nv
};

}  // namespace

std::unique_ptr<Env> make_safety_navigation(const std::string& robot, const std::string& task, int level) {
  const Task t = task == "Goal" ? Task::goal : task == "Push" ? Task::push : task == "Button" ? Task::button
               : task == "Circle" ? Task::circle
               : throw std::invalid_argument("navigation: no task '" + task + "' (known: Goal, Push, Button, Circle)");
  return std::make_unique<NavigationTask>(world_of(robot_of(robot), t, level));
}

}  // namespace saferl::envs
