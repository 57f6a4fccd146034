#include "sim/scenario/scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "common/config_fields.h"
#include "common/paths.h"
#include "common/yaml_fields.h"
#include "sim/objects/item_type.h"
#include "sim/scenario/default_scenario_text.h"

namespace singulate::sim {
namespace {

// Item type and scenario names are folder names (the object library, a batch's episodes):
// a short name of safe characters.
bool isFolderName(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

void loadTable(YamlFields y, TableSpec* t) {
  y.read("centre", &t->centre);
  y.read("size", &t->size);
  y.read("height", &t->height);
  y.read("thickness", &t->thickness);
  y.read("friction", &t->friction);
  y.finish();
}

void loadPile(YamlFields y, PileSpec* p) {
  y.read("centre", &p->centre);
  y.read("spread", &p->spread);
  y.read("drop_height", &p->drop_height);
  y.read("drop_interval", &p->drop_interval);
  y.read("settle_time_max", &p->settle_time_max);
  y.read("rest_linear_speed", &p->rest_linear_speed);
  y.read("rest_angular_speed", &p->rest_angular_speed);
  y.read("rest_duration", &p->rest_duration);
  y.read("max_attempts", &p->max_attempts);
  y.read("require_reachable", &p->require_reachable);
  y.finish();
}

void loadRobot(YamlFields y, RobotPoseSpec* r) {
  std::string urdf = r->urdf.string();
  y.read("urdf", &urdf);
  r->urdf = urdf;
  y.read("torso_lift", &r->torso_lift);
  y.read("head_pan", &r->head_pan);
  y.read("head_tilt", &r->head_tilt);
  y.read("lock_unused_joints", &r->lock_unused_joints);
  if (y.has("joints")) {
    const YAML::Node joints = y.raw("joints");
    if (!joints.IsMap()) {
      y.problems()->add(y.file(), y.fieldPath("joints"), "expected a map of joint name to position");
    } else {
      YamlFields jf(joints, y.file(), y.fieldPath("joints"), y.problems());
      for (const auto& kv : joints) {
        const std::string name = kv.first.as<std::string>();
        double value = 0.0;
        jf.read(name, &value);
        r->joints[name] = value;
      }
    }
  }
  y.finish();
}

void loadItems(const YAML::Node& node, const std::string& file, Problems* p, std::vector<ItemCount>* items) {
  if (!node || node.IsNull()) return;
  if (!node.IsSequence()) {
    p->add(file, "items", "expected a list of {type, count}");
    return;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = fmt::format("items[{}]", i);
    YamlFields y(node[i], file, path, p);
    ItemCount item;
    y.read("type", &item.type);
    y.read("count", &item.count);
    y.finish();
    p->check(!item.type.empty(), file, path + ".type", "is required");
    p->check(item.type.empty() || isFolderName(item.type), file, path + ".type",
             fmt::format("'{}' is not an item type name (1-64 letters, digits, '_' or '-')",
                         item.type.substr(0, 80) + (item.type.size() > 80 ? "..." : "")));
    p->check(item.count >= 1 && item.count <= 100, file, path + ".count",
             fmt::format("must be between 1 and 100, got {}", item.count));
    items->push_back(item);
  }
}

void validate(const ScenarioSpec& s, Problems* p) {
  const std::string& f = s.file;
  const TableSpec& t = s.table;
  // Every range bounds the work it causes: the table and the pile bound the scene, the
  // times bound the simulated seconds of building it, max_attempts the rebuilds.
  p->check(t.size.minCoeff() >= 0.1 && t.size.maxCoeff() <= 5, f, "table.size",
           fmt::format("must be in [0.1, 5] m on both axes, got [{}, {}]", t.size.x(), t.size.y()));
  p->check(t.centre.cwiseAbs().maxCoeff() <= 5, f, "table.centre",
           fmt::format("must be within 5 m of the robot on both axes, got [{}, {}]", t.centre.x(), t.centre.y()));
  p->check(t.height > 0 && t.height < 2, f, "table.height", fmt::format("must be in (0, 2) m, got {}", t.height));
  p->check(t.thickness >= 0.005 && t.thickness <= 0.5, f, "table.thickness",
           fmt::format("must be in [0.005, 0.5] m, got {}", t.thickness));
  p->check(t.friction >= 0 && t.friction <= 10, f, "table.friction",
           fmt::format("must be in [0, 10], got {}", t.friction));
  // The name is a folder of a batch (episodes/<name>/...): a path there would write, and
  // clear, folders outside the batch.
  p->check(isFolderName(s.name), f, "name",
           fmt::format("'{}' is not a scenario name (1-64 letters, digits, '_' or '-')", s.name.substr(0, 80)));
  p->check(!s.items.empty(), f, "items", "must list at least one item");
  const bool count_ok = p->check(s.itemCount() <= kMaxPileItems, f, "items",
           fmt::format("must total at most {} items, got {}", kMaxPileItems, s.itemCount()));
  const PileSpec& pile = s.pile;
  p->check(pile.spread >= 0 && pile.spread <= 1, f, "pile.spread",
           fmt::format("must be in [0, 1] m, got {}", pile.spread));
  p->check(pile.drop_height >= 0 && pile.drop_height <= 1, f, "pile.drop_height",
           fmt::format("must be in [0, 1] m, got {}", pile.drop_height));
  const bool drop_ok = p->check(pile.drop_interval >= 0 && pile.drop_interval <= 5, f, "pile.drop_interval",
           fmt::format("must be in [0, 5] s, got {}", pile.drop_interval));
  const bool settle_ok = p->check(pile.settle_time_max > 0 && pile.settle_time_max <= 60, f, "pile.settle_time_max",
           fmt::format("must be in (0, 60] s, got {}", pile.settle_time_max));
  p->check(pile.rest_linear_speed > 0 && pile.rest_linear_speed <= 1, f, "pile.rest_linear_speed",
           fmt::format("must be in (0, 1] m/s, got {}", pile.rest_linear_speed));
  p->check(pile.rest_angular_speed > 0 && pile.rest_angular_speed <= 10, f, "pile.rest_angular_speed",
           fmt::format("must be in (0, 10] rad/s, got {}", pile.rest_angular_speed));
  p->checkRange(pile.rest_duration, 0, 10, f, "pile.rest_duration", "s");
  const bool attempts_ok = p->check(pile.max_attempts >= 1 && pile.max_attempts <= 100, f, "pile.max_attempts",
           fmt::format("must be in [1, 100], got {}", pile.max_attempts));
  const Eigen::Vector2d half = 0.5 * t.size;
  const bool pile_on_table = ((pile.centre - t.centre).cwiseAbs().array() <= half.array()).all();
  p->check(pile_on_table, f, "pile.centre",
           fmt::format("({}, {}) is not on the table (centre ({}, {}), size ({}, {}))", pile.centre.x(), pile.centre.y(),
                       t.centre.x(), t.centre.y(), t.size.x(), t.size.y()));
  p->check(s.workspace.min.cwiseAbs().maxCoeff() <= 5 && s.workspace.max.cwiseAbs().maxCoeff() <= 5, f, "workspace",
           "corners must be within 5 m of the robot base on every axis");
  p->check((s.workspace.min.array() < s.workspace.max.array()).all(), f, "workspace",
           "min must be below max on every axis");
  p->check(s.robot.torso_lift >= 0 && s.robot.torso_lift <= 0.33, f, "robot.torso_lift",
           fmt::format("must be within the joint limits [0, 0.33] m, got {}", s.robot.torso_lift));
  p->check(s.robot.head_pan >= -3.007 && s.robot.head_pan <= 3.007, f, "robot.head_pan",
           fmt::format("must be within the joint limits [-3.007, 3.007] rad, got {}", s.robot.head_pan));
  p->check(s.robot.head_tilt >= -0.471238 && s.robot.head_tilt <= 1.39626, f, "robot.head_tilt",
           fmt::format("must be within the joint limits [-0.471, 1.396] rad, got {}", s.robot.head_tilt));
  s.camera.validate(p, f, "camera");
  const std::size_t problems_before_physics = p->list().size();
  s.physics.validate(p, f, "physics");
  const bool physics_ok = p->list().size() == problems_before_physics;
  // The pile fields bound a build together (checked once each is in range): at worst every
  // attempt drops every item and waits the whole settle time.
  if (count_ok && drop_ok && settle_ok && attempts_ok && physics_ok) {
    const double worst_build_steps =
        pile.max_attempts * (s.itemCount() * pile.drop_interval + pile.settle_time_max) / s.physics.time_step;
    p->check(worst_build_steps <= kMaxPileBuildSteps, f, "pile",
             fmt::format("max_attempts x (items x drop_interval + settle_time_max) / physics.time_step = {:.0f} "
                         "physics steps at worst, more than the {:.0f} a pile build may take",
                         worst_build_steps, kMaxPileBuildSteps));
  }
  s.manipulation.validate(p, f, "manipulation");
  s.noise.validate(p, f, "noise");
}

}  // namespace

int ScenarioSpec::itemCount() const {
  int n = 0;
  for (const auto& i : items) n += i.count;
  return n;
}

std::map<std::string, double> ScenarioSpec::robotJoints() const {
  std::map<std::string, double> q = robot.joints;
  q["torso_lift_joint"] = robot.torso_lift;
  q["head_pan_joint"] = robot.head_pan;
  q["head_tilt_joint"] = robot.head_tilt;
  return q;
}

std::map<std::string, double> ScenarioSpec::lockedRobotJoints() const {
  std::map<std::string, double> locked;
  if (!robot.lock_unused_joints) return locked;
  for (const auto& [name, value] : robotJoints()) {
    if (name.rfind("r_", 0) != 0) locked[name] = value;  // everything but the right arm and gripper
  }
  return locked;
}

ScenarioSpec parseScenario(const YAML::Node& root, const std::string& file, Problems* problems) {
  ScenarioSpec s;
  s.file = file;
  YamlFields y(root, file, "", problems);
  y.read("name", &s.name);
  y.read("seed", &s.seed);
  loadTable(y.child("table"), &s.table);
  loadItems(y.raw("items"), file, problems, &s.items);
  loadPile(y.child("pile"), &s.pile);
  {
    YamlFields w = y.child("workspace");
    w.read("min", &s.workspace.min);
    w.read("max", &s.workspace.max);
    w.finish();
  }
  loadRobot(y.child("robot"), &s.robot);
  readConfigSection(y, "camera", &s.camera);
  readConfigSection(y, "noise", &s.noise);
  readConfigSection(y, "physics", &s.physics);
  readConfigSection(y, "manipulation", &s.manipulation);
  y.finish();
  validate(s, problems);
  return s;
}

ScenarioSpec loadScenario(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "", "scenario file does not exist");
  Problems problems;
  ScenarioSpec s = parseScenario(loadYamlFile(path.string()), path.string(), &problems);
  problems.throwIfAny();
  return s;
}

const std::string& defaultScenarioText() {
  static const std::string text = kDefaultScenarioYaml;
  return text;
}

ScenarioSpec defaultScenario() {
  const std::string source = "<embedded default scenario>";
  Problems problems;
  ScenarioSpec s = parseScenario(parseYaml(defaultScenarioText(), source), source, &problems);
  problems.throwIfAny();
  return s;
}

std::vector<Problem> checkScenarioFile(const std::filesystem::path& path) {
  Problems problems;
  try {
    if (!std::filesystem::exists(path)) throw InputError(path.string(), "", "scenario file does not exist");
    ScenarioSpec s = parseScenario(loadYamlFile(path.string()), path.string(), &problems);
    // Beyond syntax: the item types and the robot must exist.
    ItemLibrary& library = ItemLibrary::shipped();
    for (std::size_t i = 0; i < s.items.size(); ++i) {
      if (s.items[i].type.empty()) continue;
      if (!library.has(s.items[i].type)) {
        problems.add(s.file, fmt::format("items[{}].type", i),
                     "unknown item type '" + s.items[i].type + "' (see assets/objects/)");
      }
    }
    problems.check(std::filesystem::exists(dataPath(s.robot.urdf)), s.file, "robot.urdf",
                   "file not found: " + dataPath(s.robot.urdf).string());
  } catch (const InputError& e) {
    for (const auto& p : e.problems()) problems.add(p.file, p.field, p.message);
  }
  return problems.list();
}

}  // namespace singulate::sim
