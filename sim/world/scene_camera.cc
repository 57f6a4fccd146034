#include "sim/world/scene_camera.h"

#include <set>

#include "sim/geometry/mesh.h"
#include "sim/render/kinect_noise.h"

namespace singulate::sim {
namespace {

TriMesh visualMesh(const Geometry& g, const Eigen::Vector4d& rgba) {
  TriMesh m;
  switch (g.type) {
    case Geometry::Type::kBox: m = makeBoxMesh(g.box_size); break;
    case Geometry::Type::kCylinder: m = makeCylinderMesh(g.radius, g.length, 24); break;
    case Geometry::Type::kSphere: m = makeSphereMesh(g.radius, 12); break;
    case Geometry::Type::kMesh: {
      // Several parts are merged: a robot visual is one drawable.
      for (TriMesh part : loadMeshFile(g.mesh_path)) {
        const auto offset = static_cast<std::uint32_t>(m.positions.size());
        for (auto& p : part.positions) p = p.cwiseProduct(g.mesh_scale.cast<float>());
        m.positions.insert(m.positions.end(), part.positions.begin(), part.positions.end());
        m.normals.insert(m.normals.end(), part.normals.begin(), part.normals.end());
        for (auto i : part.indices) m.indices.push_back(i + offset);
      }
      break;
    }
  }
  m.uvs.clear();  // robot links are plain-coloured
  m.texture.release();
  m.colour = rgba.head<3>().cast<float>();
  return m;
}

}  // namespace

void addTableAndFloor(KinectRenderer* renderer, const TableSpec& t) {
  TriMesh table = makeBoxMesh(Eigen::Vector3d(t.size.x(), t.size.y(), t.thickness));
  table.colour = {0.72f, 0.6f, 0.45f};
  table.uvs.clear();
  Eigen::Isometry3d X_B_table = Eigen::Isometry3d::Identity();
  X_B_table.translation() << t.centre, t.height - 0.5 * t.thickness;
  renderer->setPose(renderer->addInstance(renderer->addMesh(table), 0), X_B_table);
  TriMesh floor = makeBoxMesh(Eigen::Vector3d(8.0, 8.0, 0.01));
  floor.colour = {0.45f, 0.45f, 0.47f};
  floor.uvs.clear();
  Eigen::Isometry3d X_B_floor = Eigen::Isometry3d::Identity();
  X_B_floor.translation() << 0, 0, -0.005;
  renderer->setPose(renderer->addInstance(renderer->addMesh(floor), 0), X_B_floor);
}

SceneCamera::SceneCamera(Scene& scene, std::uint16_t robot_label) : scene_(scene) {
  const ScenarioSpec& spec = scene.spec();
  renderer_ = std::make_unique<KinectRenderer>(spec.camera);

  addTableAndFloor(renderer_.get(), spec.table);

  // Robot links (label 0: the robot is never an item).
  const RobotModel& model = scene.robotModel();
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const VisualGeometry& v : model.links()[l].visuals) {
      const int mesh = renderer_->addMesh(visualMesh(v.geometry, v.rgba));
      robot_visuals_.push_back({renderer_->addInstance(mesh, robot_label), static_cast<int>(l), v.geometry.X_LG});
    }
  }
  // Items: label = item id. Meshes are uploaded once per item type.
  std::map<std::string, std::vector<int>> type_meshes;
  World& world = scene.world();
  for (int id = 1; id <= world.itemCount(); ++id) {
    const ItemType& type = world.itemType(id);
    auto& meshes = type_meshes[type.name];
    if (meshes.empty()) {
      for (const TriMesh& part : type.parts) meshes.push_back(renderer_->addMesh(part));
    }
    std::vector<int> instances;
    for (int mesh : meshes) instances.push_back(renderer_->addInstance(mesh, static_cast<std::uint16_t>(id)));
    item_instances_.push_back(instances);
  }
}

Eigen::Isometry3d SceneCamera::X_BC() const {
  return scene_.world().robot()->linkPose(kOpticalFrame);
}

void SceneCamera::updatePoses() {
  const World& world = scene_.world();
  const auto X_BL = world.robot()->linkPoses();
  for (const RobotVisual& v : robot_visuals_) {
    renderer_->setPose(v.instance, X_BL[static_cast<std::size_t>(v.link)] * v.X_LG);
  }
  for (int id = 1; id <= world.itemCount(); ++id) {
    const Eigen::Isometry3d X_BM = world.item(id).X_BM;
    for (int instance : item_instances_[static_cast<std::size_t>(id - 1)]) renderer_->setPose(instance, X_BM);
  }
}

Frame SceneCamera::capture(RandomGenerator& rng) {
  updatePoses();
  const Eigen::Isometry3d X_BC = this->X_BC();
  return makeKinectFrame(renderer_->render(X_BC), scene_.spec().camera, X_BC, scene_.spec().noise, rng);
}

Frame SceneCamera::captureIdeal() {
  KinectNoiseConfig off = scene_.spec().noise;
  off.enabled = false;
  updatePoses();
  const Eigen::Isometry3d X_BC = this->X_BC();
  RandomGenerator unused(0);
  return makeKinectFrame(renderer_->render(X_BC), scene_.spec().camera, X_BC, off, unused);
}

std::vector<std::uint16_t> visibleLabels(const cv::Mat& labels) {
  std::set<std::uint16_t> seen;
  for (int v = 0; v < labels.rows; ++v) {
    const auto* row = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < labels.cols; ++u)
      if (row[u] != 0) seen.insert(row[u]);
  }
  return {seen.begin(), seen.end()};
}

}  // namespace singulate::sim
