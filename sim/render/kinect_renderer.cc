#include "sim/render/kinect_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common/yaml_fields.h"
#include "sim/render/osmesa_context.h"
#include "sim/render/shaders.h"

namespace singulate::sim {
namespace {

constexpr const char* kSource = "<renderer>";

// Interleaved vertex layout: position (3), normal (3), uv (2), rgb (3).
constexpr int kFloatsPerVertex = 11;

struct GpuMesh {
  GLuint vao = 0;
  GLuint vbo = 0;
  GLuint ibo = 0;
  GLuint texture = 0;  // 0 = untextured
  GLsizei index_count = 0;
  Eigen::Vector3d centre_M = Eigen::Vector3d::Zero();  // bounding sphere, mesh frame, metres
  double radius = 0.0;
};

struct Instance {
  int mesh = 0;
  std::uint16_t label = 0;
  bool visible = true;
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
};

bool isFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Checks a mesh's arrays against each other before anything reaches GL.
void validateMesh(const TriMesh& m, int mesh_number) {
  const std::string field = fmt::format("mesh {}", mesh_number);
  Problems p;
  const std::size_t n = m.positions.size();
  p.check(n > 0, kSource, field, "has no vertices");
  p.check(!m.indices.empty() && m.indices.size() % 3 == 0, kSource, field,
          fmt::format("index count must be a positive multiple of 3, got {}", m.indices.size()));
  p.check(m.normals.size() == n, kSource, field + ".normals",
          fmt::format("expected {} normals (one per vertex), got {}", n, m.normals.size()));
  p.check(m.uvs.empty() || m.uvs.size() == n, kSource, field + ".uvs",
          fmt::format("expected 0 or {} texture coordinates, got {}", n, m.uvs.size()));
  p.check(m.colours.empty() || m.colours.size() == n, kSource, field + ".colours",
          fmt::format("expected 0 or {} colours, got {}", n, m.colours.size()));
  for (std::size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= n) {
      p.add(kSource, field + ".indices", fmt::format("index {} at {} is out of range ({} vertices)", m.indices[i], i, n));
      break;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.positions[i].allFinite() || (i < m.normals.size() && !m.normals[i].allFinite())) {
      p.add(kSource, field + ".positions", fmt::format("vertex {} has a non-finite position or normal", i));
      break;
    }
  }
  if (!m.texture.empty()) {
    p.check(m.texture.type() == CV_8UC3, kSource, field + ".texture", "must be a CV_8UC3 BGR image");
    p.check(m.uvs.size() == n, kSource, field + ".uvs", "a textured mesh needs one texture coordinate per vertex");
  }
  p.throwIfAny();
}

// Column-major float copy of a double matrix, as glUniformMatrix*fv wants it.
template <int R, int C>
std::array<float, R * C> toGl(const Eigen::Matrix<double, R, C>& m) {
  std::array<float, R * C> out{};
  Eigen::Map<Eigen::Matrix<float, R, C>>(out.data()) = m.template cast<float>();
  return out;
}

}  // namespace

void KinectRendererConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.check(light_direction_B.allFinite() && light_direction_B.norm() > 1e-9, "light_direction_B",
          fmt::format("must be a non-zero finite vector, got [{}, {}, {}]", light_direction_B.x(),
                      light_direction_B.y(), light_direction_B.z()));
  s.check(ambient >= 0 && ambient <= 1, "ambient", fmt::format("must be in [0, 1], got {}", ambient));
  s.check(diffuse >= 0 && diffuse <= 1, "diffuse", fmt::format("must be in [0, 1], got {}", diffuse));
  s.check(background_rgb.allFinite() && background_rgb.minCoeff() >= 0 && background_rgb.maxCoeff() <= 1,
          "background_rgb", "each component must be in [0, 1]");
  s.check(near_clip_m > 0 && std::isfinite(near_clip_m), "near_clip_m",
          fmt::format("must be positive, got {}", near_clip_m));
  s.check(far_clip_m > near_clip_m && std::isfinite(far_clip_m), "far_clip_m",
          fmt::format("must exceed near_clip_m ({}), got {}", near_clip_m, far_clip_m));
}

Eigen::Matrix4d kinectProjection(const CameraIntrinsics& k, double n, double f) {
  const double w = k.width, h = k.height;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  // Window x of point (x, y, z) in C is fx x / z + cx + 1/2: pixel u's centre sits
  // at window x = u + 1/2, so it sees the ray with x / z = (u - cx) / fx. Same in y,
  // with image row v at window row v (no flip).
  P(0, 0) = 2.0 * k.fx / w;
  P(0, 2) = 2.0 * (k.cx + 0.5) / w - 1.0;
  P(1, 1) = 2.0 * k.fy / h;
  P(1, 2) = 2.0 * (k.cy + 0.5) / h - 1.0;
  // NDC depth -1 at z = n, +1 at z = f; clip w is the optical z.
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

struct KinectRenderer::Impl {
  CameraIntrinsics intrinsics;
  KinectRendererConfig config;
  OsMesaContext context;
  GLuint program = 0;
  GLuint fbo = 0;
  GLuint colour_rb = 0, label_rb = 0, depth_out_rb = 0, depth_rb = 0;
  GLint u_clip_from_M = -1, u_z_row_CM = -1, u_R_BM = -1, u_texture = -1, u_has_texture = -1, u_label = -1,
        u_light_B = -1, u_ambient = -1, u_diffuse = -1;
  Eigen::Matrix4d projection;
  std::vector<GpuMesh> meshes;
  std::vector<Instance> instances;
  std::vector<std::pair<double, std::size_t>> draw_order;  // (front depth, instance), reused per frame
  RenderStats stats;
  cv::Mat bgra;  // colour read-back buffer, reused

  Impl(const CameraIntrinsics& k, const KinectRendererConfig& c) : intrinsics(k), config(c) {}

  Instance& instance(int id) {
    if (id < 0 || id >= static_cast<int>(instances.size())) {
      throw InputError(kSource, "instance_id", fmt::format("no instance {} ({} instances)", id, instances.size()));
    }
    return instances[static_cast<std::size_t>(id)];
  }

  void createFramebuffer() {
    const GLsizei w = intrinsics.width, h = intrinsics.height;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto attach = [&](GLuint* rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, rb);
      glBindRenderbuffer(GL_RENDERBUFFER, *rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *rb);
    };
    attach(&colour_rb, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    attach(&label_rb, GL_R16UI, GL_COLOR_ATTACHMENT1);
    attach(&depth_out_rb, GL_R32F, GL_COLOR_ATTACHMENT2);
    attach(&depth_rb, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError(fmt::format("renderer framebuffer {}x{} is incomplete (status 0x{:x})", w, h, status));
    }
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(3, buffers);
  }

  void createProgram() {
    program = buildShaderProgram(kSceneVertexShader, kSceneFragmentShader);
    auto loc = [&](const char* name) { return glGetUniformLocation(program, name); };
    u_clip_from_M = loc("u_clip_from_M");
    u_z_row_CM = loc("u_z_row_CM");
    u_R_BM = loc("u_R_BM");
    u_texture = loc("u_texture");
    u_has_texture = loc("u_has_texture");
    u_label = loc("u_label");
    u_light_B = loc("u_light_B");
    u_ambient = loc("u_ambient");
    u_diffuse = loc("u_diffuse");
    glUseProgram(program);
    glUniform1i(u_texture, 0);
    const Eigen::Vector3f light = config.light_direction_B.normalized().cast<float>();
    glUniform3f(u_light_B, light.x(), light.y(), light.z());
    glUniform1f(u_ambient, static_cast<float>(config.ambient));
    glUniform1f(u_diffuse, static_cast<float>(config.diffuse));
  }

  ~Impl() {
    // GL names belong to this context: make it current before freeing them.
    try {
      context.makeCurrent();
    } catch (const RenderError&) {
      return;  // the context's destructor frees everything with it
    }
    for (const GpuMesh& m : meshes) {
      glDeleteVertexArrays(1, &m.vao);
      glDeleteBuffers(1, &m.vbo);
      glDeleteBuffers(1, &m.ibo);
      if (m.texture) glDeleteTextures(1, &m.texture);
    }
    const GLuint rbs[] = {colour_rb, label_rb, depth_out_rb, depth_rb};
    glDeleteRenderbuffers(4, rbs);
    glDeleteFramebuffers(1, &fbo);
    glDeleteProgram(program);
  }
};

namespace {

// Validates before any GL work so that bad input never reaches OSMesa.
const CameraIntrinsics& validated(const CameraIntrinsics& k, const KinectRendererConfig& c) {
  Problems p;
  k.validate(&p, kSource, "camera");
  c.validate(&p, kSource, "renderer");
  p.throwIfAny();
  return k;
}

}  // namespace

KinectRenderer::KinectRenderer(const CameraIntrinsics& intrinsics, const KinectRendererConfig& config)
    : impl_(std::make_unique<Impl>(validated(intrinsics, config), config)) {
  Impl& s = *impl_;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (intrinsics.width > max_size || intrinsics.height > max_size) {
    throw InputError(kSource, "camera.width", fmt::format("image {}x{} exceeds the GL limit of {} pixels",
                                                          intrinsics.width, intrinsics.height, max_size));
  }
  s.projection = kinectProjection(intrinsics, config.near_clip_m, config.far_clip_m);
  s.createFramebuffer();
  s.createProgram();
  glViewport(0, 0, intrinsics.width, intrinsics.height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  if (config.cull_back_faces) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  }
  glFrontFace(GL_CW);  // see kinectProjection: the image is drawn top row first
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
}

KinectRenderer::~KinectRenderer() = default;

int KinectRenderer::addMesh(const TriMesh& mesh) {
  Impl& s = *impl_;
  validateMesh(mesh, static_cast<int>(s.meshes.size()));
  s.context.makeCurrent();

  // Interleave the vertex arrays; a missing array takes its default.
  const std::size_t n = mesh.positions.size();
  std::vector<float> vertices(n * kFloatsPerVertex);
  for (std::size_t i = 0; i < n; ++i) {
    float* v = &vertices[i * kFloatsPerVertex];
    const Eigen::Vector3f& p = mesh.positions[i];
    const Eigen::Vector3f& nrm = mesh.normals[i];
    const Eigen::Vector2f uv = mesh.uvs.empty() ? Eigen::Vector2f::Zero() : mesh.uvs[i];
    const Eigen::Vector3f rgb = mesh.colours.empty() ? mesh.colour : mesh.colours[i];
    const float values[kFloatsPerVertex] = {p.x(),  p.y(),  p.z(),   nrm.x(), nrm.y(), nrm.z(),
                                            uv.x(), uv.y(), rgb.x(), rgb.y(), rgb.z()};
    std::copy(values, values + kFloatsPerVertex, v);
  }

  GpuMesh g;
  g.index_count = static_cast<GLsizei>(mesh.indices.size());
  const auto [lo, hi] = mesh.bounds();
  g.centre_M = (0.5 * (lo + hi)).cast<double>();
  g.radius = 0.5 * static_cast<double>((hi - lo).norm());
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  auto attribute = [&](GLuint location, GLint size, int offset_floats) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset_floats) * sizeof(float)));
  };
  attribute(0, 3, 0);
  attribute(1, 3, 3);
  attribute(2, 2, 6);
  attribute(3, 3, 8);
  glBindVertexArray(0);

  // Texture: OpenCV rows run top-down, texture coordinate v = 0 is the image's
  // bottom (OBJ/assimp convention), so the rows are flipped on upload.
  if (!mesh.texture.empty()) {
    cv::Mat flipped;
    cv::flip(mesh.texture, flipped, 0);
    glGenTextures(1, &g.texture);
    glBindTexture(GL_TEXTURE_2D, g.texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, flipped.cols, flipped.rows, 0, GL_BGR, GL_UNSIGNED_BYTE, flipped.data);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
  if (glGetError() != GL_NO_ERROR) throw RenderError(fmt::format("OpenGL error uploading mesh {}", s.meshes.size()));
  s.meshes.push_back(g);
  return static_cast<int>(s.meshes.size()) - 1;
}

int KinectRenderer::addInstance(int mesh_id, std::uint16_t label) {
  Impl& s = *impl_;
  if (mesh_id < 0 || mesh_id >= static_cast<int>(s.meshes.size())) {
    throw InputError(kSource, "mesh_id", fmt::format("no mesh {} ({} meshes)", mesh_id, s.meshes.size()));
  }
  Instance inst;
  inst.mesh = mesh_id;
  inst.label = label;
  s.instances.push_back(inst);
  return static_cast<int>(s.instances.size()) - 1;
}

void KinectRenderer::setPose(int instance_id, const Eigen::Isometry3d& X_BM) {
  Instance& inst = impl_->instance(instance_id);
  if (!isFinite(X_BM)) throw InputError(kSource, fmt::format("instance {}.X_BM", instance_id), "pose is not finite");
  inst.X_BM = X_BM;
}

void KinectRenderer::setVisible(int instance_id, bool visible) { impl_->instance(instance_id).visible = visible; }

KinectRenderer::Images KinectRenderer::render(const Eigen::Isometry3d& X_BC) {
  Impl& s = *impl_;
  if (!isFinite(X_BC)) throw InputError(kSource, "X_BC", "camera pose is not finite");
  s.context.makeCurrent();
  const auto t0 = std::chrono::steady_clock::now();

  // Clear: background colour, label 0, depth 0 (= nothing), z-buffer far.
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  glUseProgram(s.program);
  const Eigen::Vector3f bg = s.config.background_rgb.cast<float>();
  const GLfloat clear_bgra[4] = {bg.z(), bg.y(), bg.x(), 1.0f};
  const GLuint clear_label[4] = {0, 0, 0, 0};
  const GLfloat clear_depth_out[4] = {0, 0, 0, 0};
  const GLfloat clear_z = 1.0f;
  glClearBufferfv(GL_COLOR, 0, clear_bgra);
  glClearBufferuiv(GL_COLOR, 1, clear_label);
  glClearBufferfv(GL_COLOR, 2, clear_depth_out);
  glClearBufferfv(GL_DEPTH, 0, &clear_z);

  // Draw order: by the depth of the far side of each instance's bounding sphere,
  // so that small near things (the arm, then the pile) come first and large
  // background ones (the table) last, and the z-test rejects hidden fragments
  // before llvmpipe shades them. Ties keep the order of addition, so equal
  // poses always draw in the same order.
  const Eigen::Isometry3d X_CB = X_BC.inverse();
  s.draw_order.clear();
  for (std::size_t i = 0; i < s.instances.size(); ++i) {
    const Instance& inst = s.instances[i];
    if (!inst.visible) continue;
    const GpuMesh& g = s.meshes[static_cast<std::size_t>(inst.mesh)];
    const double z = (X_CB * (inst.X_BM * g.centre_M)).z() + g.radius;
    s.draw_order.emplace_back(z, i);
  }
  std::stable_sort(s.draw_order.begin(), s.draw_order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });

  // Draw each visible instance: only its transforms change from frame to frame.
  s.stats = RenderStats{};
  for (const auto& [front_z, index] : s.draw_order) {
    const Instance& inst = s.instances[index];
    const GpuMesh& g = s.meshes[static_cast<std::size_t>(inst.mesh)];
    const Eigen::Matrix4d X_CM = (X_CB * inst.X_BM).matrix();
    const auto clip_from_M = toGl<4, 4>(s.projection * X_CM);
    const Eigen::Vector4d z_row = X_CM.row(2).transpose();
    const auto R_BM = toGl<3, 3>(inst.X_BM.linear());
    glUniformMatrix4fv(s.u_clip_from_M, 1, GL_FALSE, clip_from_M.data());
    glUniform4f(s.u_z_row_CM, static_cast<float>(z_row[0]), static_cast<float>(z_row[1]),
                static_cast<float>(z_row[2]), static_cast<float>(z_row[3]));
    glUniformMatrix3fv(s.u_R_BM, 1, GL_FALSE, R_BM.data());
    glUniform1ui(s.u_label, inst.label);
    glUniform1i(s.u_has_texture, g.texture != 0 ? 1 : 0);
    if (g.texture) {
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, g.texture);
    }
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
    ++s.stats.instances_drawn;
    s.stats.triangles_drawn += static_cast<std::size_t>(g.index_count / 3);
  }
  glBindVertexArray(0);
  glFinish();
  const auto t1 = std::chrono::steady_clock::now();

  // Read back: rows come out top-first (see kinectProjection).
  const int w = s.intrinsics.width, h = s.intrinsics.height;
  Images out;
  out.labels.create(h, w, CV_16UC1);
  out.depth_m.create(h, w, CV_32FC1);
  // Colour is stored B, G, R, 1: reading all four channels is a plain copy in
  // Mesa, and OpenCV drops the fourth faster than GL's format conversion.
  s.bgra.create(h, w, CV_8UC4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, s.bgra.data);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out.labels.data);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, out.depth_m.data);
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw RenderError(fmt::format("OpenGL error 0x{:x} while rendering", error));
  cv::cvtColor(s.bgra, out.rgb, cv::COLOR_BGRA2BGR);
  s.stats.draw_s = seconds(t1 - t0);
  s.stats.readback_s = seconds(std::chrono::steady_clock::now() - t1);
  return out;
}

const CameraIntrinsics& KinectRenderer::intrinsics() const { return impl_->intrinsics; }
const KinectRendererConfig& KinectRenderer::config() const { return impl_->config; }
int KinectRenderer::meshCount() const { return static_cast<int>(impl_->meshes.size()); }
int KinectRenderer::instanceCount() const { return static_cast<int>(impl_->instances.size()); }
const RenderStats& KinectRenderer::lastRenderStats() const { return impl_->stats; }
const std::string& KinectRenderer::glVersion() const { return impl_->context.version(); }

}  // namespace singulate::sim
