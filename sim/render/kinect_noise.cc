#include "sim/render/kinect_noise.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "common/gaussian_sampling.h"
#include "common/parallel_rows.h"
#include "common/yaml_fields.h"

namespace singulate::sim {
namespace {

constexpr const char* kSource = "<kinect noise>";

// The cosine of the angle between the surface normal and the camera ray at one pixel of depth
// z0, from its neighbours left, right, above and below (0 = none). The derivatives come from
// a neighbour on the same surface (a depth within `ratio` of the nearer); the result is 1
// where no neighbour along u or along v is on the surface, or where the angle is below 30
// degrees (the angle term is then under 0.03 mm). Written without early exits, so the loop
// over a row's interior vectorises; every pixel does the same float operations either way.
inline float incidenceCosineAt(float z0, float zl, float zr, float zu, float zd, float rx, float ry, float inv_fx,
                               float inv_fy, float ratio) {
  // Bitwise & and | rather than && and ||: no branches in the loop.
  auto same = [ratio](float a, float b) { return (b > 0.0f) & (std::abs(a - b) <= ratio * std::min(a, b)); };
  const bool right = same(z0, zr), left = same(z0, zl), down = same(z0, zd), up = same(z0, zu);
  const float dzdu = right ? zr - z0 : z0 - zl;
  const float dzdv = down ? zd - z0 : z0 - zu;
  // Surface P(u, v) = z(u, v) r(u, v), r = ((u - cx) / fx, (v - cy) / fy, 1):
  // tangents P_u = dz r + z r_u, P_v = dz r + z r_v, with r_u = (1/fx, 0, 0), r_v = (0, 1/fy, 0).
  const float tu[3] = {dzdu * rx + z0 * inv_fx, dzdu * ry, dzdu};
  const float tv[3] = {dzdv * rx, dzdv * ry + z0 * inv_fy, dzdv};
  const float n[3] = {tu[1] * tv[2] - tu[2] * tv[1], tu[2] * tv[0] - tu[0] * tv[2], tu[0] * tv[1] - tu[1] * tv[0]};
  const float nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  const float rr = rx * rx + ry * ry + 1.0f;
  const float dot = n[0] * rx + n[1] * ry + n[2];
  const bool steep = (z0 > 0.0f) & (right | left) & (down | up) & (nn > 0.0f) & (dot * dot < 0.75f * nn * rr);
  return steep ? std::abs(dot) / std::sqrt(nn * rr) : 1.0f;
}

// Rows [v_begin, v_end) of the incidence cosines (CV_32FC1, see incidenceCosineAt).
void incidenceCosineRows(const cv::Mat& depth_m, const CameraIntrinsics& k, double jump_ratio, cv::Mat* cosines,
                         int v_begin, int v_end) {
  const int w = depth_m.cols, h = depth_m.rows;
  const float ratio = static_cast<float>(jump_ratio);
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  for (int v = v_begin; v < v_end; ++v) {
    const float* z = depth_m.ptr<float>(v);
    const float* up = v > 0 ? depth_m.ptr<float>(v - 1) : nullptr;
    const float* down = v + 1 < h ? depth_m.ptr<float>(v + 1) : nullptr;
    float* c = cosines->ptr<float>(v);
    const float ry = (static_cast<float>(v) - cy) * inv_fy;
    auto at = [&](int u) {
      return incidenceCosineAt(z[u], u > 0 ? z[u - 1] : 0.0f, u + 1 < w ? z[u + 1] : 0.0f, up ? up[u] : 0.0f,
                               down ? down[u] : 0.0f, (static_cast<float>(u) - cx) * inv_fx, ry, inv_fx, inv_fy, ratio);
    };
    if (!up || !down || w < 3) {
      for (int u = 0; u < w; ++u) c[u] = at(u);
      continue;
    }
    c[0] = at(0);
    for (int u = 1; u + 1 < w; ++u) {
      c[u] = incidenceCosineAt(z[u], z[u - 1], z[u + 1], up[u], down[u], (static_cast<float>(u) - cx) * inv_fx, ry,
                               inv_fx, inv_fy, ratio);
    }
    c[w - 1] = at(w - 1);
  }
}

void checkImages(const KinectRenderer::Images& im, const CameraIntrinsics& k) {
  Problems p;
  auto check = [&](const cv::Mat& m, int type, const char* name) {
    p.check(m.rows == k.height && m.cols == k.width && m.type() == type, kSource, name,
            fmt::format("expected a {}x{} image of type {}, got {}x{} of type {}", k.width, k.height, type, m.cols,
                        m.rows, m.type()));
  };
  check(im.rgb, CV_8UC3, "images.rgb");
  check(im.depth_m, CV_32FC1, "images.depth_m");
  check(im.labels, CV_16UC1, "images.labels");
  p.throwIfAny();
}

// Nearest millimetre of a non-negative depth, saturated at the format's limit.
std::uint16_t toMillimetres(double z_m) {
  return static_cast<std::uint16_t>(std::min(65535.0, z_m * 1000.0 + 0.5));
}


// Rows [v_begin, v_end) of projectorShadowMask; each row is independent.
void shadowRows(const cv::Mat& depth_m, const CameraIntrinsics& k, const KinectNoiseConfig& c, cv::Mat* mask,
                int v_begin, int v_end) {
  // The projector is the camera shifted by sign * b along x, so a point at depth z
  // and camera column u lands on projector column u - sign * fx b / z in the same
  // row. Walking the row from the projector's side, a point is lit only if its
  // projector column lies beyond every column seen so far; otherwise a surface
  // between it and the projector (nearer on the same projector ray) hides it.
  const double sign = c.projectorSign();
  const double fb = k.fx * c.baseline_m;
  for (int v = v_begin; v < v_end; ++v) {
    const float* z = depth_m.ptr<float>(v);
    std::uint8_t* out = mask->ptr<std::uint8_t>(v);
    std::fill(out, out + depth_m.cols, std::uint8_t{0});
    double extreme = std::numeric_limits<double>::infinity();
    for (int i = 0; i < depth_m.cols; ++i) {
      const int u = sign > 0 ? depth_m.cols - 1 - i : i;
      if (z[u] <= 0.0f) continue;
      // Projector column, mirrored for a left projector so "beyond" is always "less than".
      const double up = sign * (u - sign * fb / z[u]);
      if (up < extreme) {
        extreme = up;
      } else {
        out[u] = 255;
      }
    }
  }
}

// Rows [v_begin, v_end) of depthDiscontinuityMask.
void edgeRows(const cv::Mat& depth_m, const KinectNoiseConfig& c, cv::Mat* mask, int v_begin, int v_end) {
  const float ratio = static_cast<float>(c.edge_jump_ratio);
  auto jump = [&](float a, float b) { return a <= 0.0f || b <= 0.0f || std::abs(a - b) > ratio * std::min(a, b); };
  for (int v = v_begin; v < v_end; ++v) {
    const float* z = depth_m.ptr<float>(v);
    const float* up = v > 0 ? depth_m.ptr<float>(v - 1) : nullptr;
    const float* down = v + 1 < depth_m.rows ? depth_m.ptr<float>(v + 1) : nullptr;
    std::uint8_t* out = mask->ptr<std::uint8_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const bool edge = z[u] > 0.0f && ((u > 0 && jump(z[u], z[u - 1])) ||
                                        (u + 1 < depth_m.cols && jump(z[u], z[u + 1])) ||
                                        (up && jump(z[u], up[u])) || (down && jump(z[u], down[u])));
      out[u] = edge ? 255 : 0;
    }
  }
}

// Random streams: rows are grouped in fixed blocks, each with its own generator
// seeded from one draw of the caller's, so the result does not depend on the
// number of threads.
constexpr int kRowsPerStream = 16;

// The intermediate images of one frame, kept per thread between frames: a frame then
// allocates (and the kernel zero-fills) only its own output images.
struct NoiseWorkspace {
  cv::Mat shadow, edges, cosines, sigma_add;
};
NoiseWorkspace& noiseWorkspace() {
  thread_local NoiseWorkspace workspace;
  return workspace;
}

// Read-only rows of an image by row index, with the data pointer and the row step held in
// locals (a cv::Mat behind a reference is reloaded after every store through another pointer).
template <class T>
struct RowReader {
  explicit RowReader(const cv::Mat& m) : data(m.data), step(m.step[0]) {}
  const T* operator[](int v) const { return reinterpret_cast<const T*>(data + step * static_cast<std::size_t>(v)); }
  const std::uint8_t* data;
  std::size_t step;
};

// The standard deviation of the axial noise to add (metres) before quantisation at depth z_m
// seen at incidence theta_rad: the published sigma_z less the quantisation's own share.
double addedAxialStddev(const KinectNoiseConfig& c, double fx, double z_m, double theta_rad) {
  const double sigma = kinectAxialStddev(c, z_m, theta_rad);
  double variance = sigma * sigma;
  if (c.disparity_step_px > 0) {
    const double step = kinectDepthStep(c, fx, z_m);
    variance -= step * step / 12.0;
  }
  return variance > 0 ? std::sqrt(variance) : 0.0;
}

// One row of addedAxialStddev at normal incidence, -1 where there is no reading (no depth,
// or in the projector's shadow). The same operations as addedAxialStddev(c, fx, z, 0),
// written without branches so the row vectorises.
template <bool kQuantise>
void frontalStddevRow(const KinectNoiseConfig& c, double fx, const float* z, const std::uint8_t* shadowed, float* out,
                      int w) {
  const double base = c.axial_base_m, quadratic = c.axial_quadratic_per_m, offset = c.axial_offset_m;
  const double step_px = c.disparity_step_px, fb = fx * c.baseline_m;
  for (int u = 0; u < w; ++u) {
    const double z_m = z[u];
    const double dz = z_m - offset;
    const double sigma = base + quadratic * dz * dz;
    double variance = sigma * sigma;
    if constexpr (kQuantise) {
      const double step = z_m * z_m * step_px / fb;
      variance -= step * step / 12.0;
    }
    const float added = static_cast<float>(std::sqrt(std::max(0.0, variance)));
    out[u] = ((z[u] <= 0.0f) | (shadowed[u] != 0)) ? -1.0f : added;
  }
}

// The depth the Kinect reports, in millimetres (0 = no reading), for each whole number of
// disparity steps below the table's size: fx b / (steps * step) within the camera's range.
std::vector<std::uint16_t> millimetresPerDisparityStep(const KinectNoiseConfig& c, const CameraIntrinsics& k) {
  const double fb = k.fx * c.baseline_m;
  // Beyond fx b / (min_range step) steps every depth is nearer than the camera's range.
  const double past_range = std::ceil(fb / (k.min_range * c.disparity_step_px)) + 2.0;
  const std::size_t size = static_cast<std::size_t>(std::min(past_range, 65536.0));
  std::vector<std::uint16_t> millimetres(size, 0);
  for (std::size_t steps = 1; steps < size; ++steps) {
    const double z = fb / (static_cast<double>(steps) * c.disparity_step_px);
    if (z >= k.min_range && z <= k.max_range) millimetres[steps] = toMillimetres(z);
  }
  return millimetres;
}

}  // namespace

void KinectNoiseConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(axial_base_m, 0, 0.1, "axial_base_m", "m");
  s.checkRange(axial_quadratic_per_m, 0, 0.1, "axial_quadratic_per_m", "1/m");
  s.checkRange(axial_offset_m, 0, 4, "axial_offset_m", "m");
  s.checkRange(axial_angle_m_sqrt_m, 0, 0.01, "axial_angle_m_sqrt_m");
  s.check(max_incidence_angle_rad >= 0 && max_incidence_angle_rad < std::numbers::pi / 2, "max_incidence_angle_rad",
          fmt::format("must be in [0, pi/2), got {}", max_incidence_angle_rad));
  s.check(lateral_stddev_px >= 0 && lateral_stddev_px <= 20, "lateral_stddev_px",
          fmt::format("must be in [0, 20] pixels, got {}", lateral_stddev_px));
  // The disparity quantisation divides by the step: a tiny step or a huge baseline gives
  // integer disparities beyond any range.
  s.checkRange(baseline_m, 0.01, 0.5, "baseline_m", "m");
  s.check(disparity_step_px == 0 || (disparity_step_px >= 0.01 && disparity_step_px <= 1), "disparity_step_px",
          fmt::format("must be 0 (off) or in [0.01, 1] px, got {}", disparity_step_px));
  s.check(projector_side == "right" || projector_side == "left", "projector_side",
          fmt::format("must be 'right' or 'left', got '{}'", projector_side));
  s.check(edge_jump_ratio > 0 && edge_jump_ratio <= 1, "edge_jump_ratio",
          fmt::format("must be in (0, 1], got {}", edge_jump_ratio));
  s.check(edge_dropout_probability >= 0 && edge_dropout_probability <= 1, "edge_dropout_probability",
          fmt::format("must be in [0, 1], got {}", edge_dropout_probability));
  s.check(rgb_noise_stddev >= 0 && rgb_noise_stddev <= 100, "rgb_noise_stddev",
          fmt::format("must be in [0, 100] levels, got {}", rgb_noise_stddev));
  s.check(threads >= 0 && threads <= 256, "threads", fmt::format("must be in [0, 256], got {}", threads));
}

double kinectAxialStddev(const KinectNoiseConfig& c, double z_m, double theta_rad) {
  // Nguyen, Izadi & Lovell 2012, eq. for sigma_z: quadratic in depth, plus an
  // incidence-angle term that matters only beyond about 60 degrees.
  const double dz = z_m - c.axial_offset_m;
  double sigma = c.axial_base_m + c.axial_quadratic_per_m * dz * dz;
  const double theta = std::clamp(theta_rad, 0.0, c.max_incidence_angle_rad);
  if (c.axial_angle_m_sqrt_m > 0 && theta > 0 && z_m > 0) {
    const double g = std::numbers::pi / 2 - theta;
    sigma += c.axial_angle_m_sqrt_m / std::sqrt(z_m) * theta * theta / (g * g);
  }
  return sigma;
}

double kinectDepthStep(const KinectNoiseConfig& c, double fx, double z_m) {
  // Khoshelham & Elberink 2012: dZ = Z^2 (1/8) / (f b).
  return z_m * z_m * c.disparity_step_px / (fx * c.baseline_m);
}

double quantiseKinectDepth(const KinectNoiseConfig& c, double fx, double z_m) {
  if (c.disparity_step_px <= 0) return z_m;
  if (z_m <= 0) return 0.0;
  // Z = f b / d with the disparity d rounded to the nearest 1/8 px.
  const double fb = fx * c.baseline_m;
  const double d = std::round(fb / z_m / c.disparity_step_px) * c.disparity_step_px;
  return d > 0 ? fb / d : 0.0;
}

cv::Mat projectorShadowMask(const cv::Mat& depth_m, const CameraIntrinsics& k, const KinectNoiseConfig& c) {
  cv::Mat mask(depth_m.size(), CV_8UC1);
  shadowRows(depth_m, k, c, &mask, 0, depth_m.rows);
  return mask;
}

cv::Mat depthDiscontinuityMask(const cv::Mat& depth_m, const KinectNoiseConfig& c) {
  cv::Mat mask(depth_m.size(), CV_8UC1);
  edgeRows(depth_m, c, &mask, 0, depth_m.rows);
  return mask;
}

Frame makeKinectFrame(const KinectRenderer::Images& images, const CameraIntrinsics& k, const Eigen::Isometry3d& X_BC,
                      const KinectNoiseConfig& c, RandomGenerator& rng) {
  {
    Problems p;
    k.validate(&p, kSource, "camera");
    c.validate(&p, kSource, "noise");
    p.throwIfAny();
  }
  checkImages(images, k);
  Frame frame;
  frame.intrinsics = k;
  frame.X_BC = X_BC;
  frame.depth_scale = 0.001;
  frame.labels = images.labels.clone();  // ground truth stays ideal
  frame.depth.create(k.height, k.width, CV_16UC1);
  const int w = k.width, h = k.height;

  // Noise off: the ideal depth in millimetres, within the camera's range.
  if (!c.enabled) {
    frame.rgb = images.rgb.clone();
    for (int v = 0; v < h; ++v) {
      const float* z = images.depth_m.ptr<float>(v);
      std::uint16_t* out = frame.depth.ptr<std::uint16_t>(v);
      for (int u = 0; u < w; ++u) out[u] = (z[u] >= k.min_range && z[u] <= k.max_range) ? toMillimetres(z[u]) : 0;
    }
    return frame;
  }

  const int threads = c.threads > 0 ? c.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool lateral = c.lateral_stddev_px > 0;
  const std::vector<std::int16_t> lateral_table =
      lateral ? roundedGaussianTable(c.lateral_stddev_px) : std::vector<std::int16_t>();
  const std::vector<std::int16_t> rgb_table =
      c.rgb_noise_stddev > 0 ? roundedGaussianTable(c.rgb_noise_stddev) : std::vector<std::int16_t>();
  const bool quantise = c.disparity_step_px > 0;
  const bool angle_term = c.axial_angle_m_sqrt_m > 0;
  const bool dropout = c.edge_dropout_probability > 0;
  const double fb = k.fx * c.baseline_m;
  const std::vector<std::uint16_t> millimetres_per_step =
      quantise ? millimetresPerDisparityStep(c, k) : std::vector<std::uint16_t>();

  // Phase 1, no randomness: what the projector cannot light, pixels beside depth
  // discontinuities, and the standard deviation of the axial noise to add at
  // each pixel (metres; -1 = no reading: nothing there, or in shadow).
  // Axial noise after Nguyen et al. 2012. Their fit is of real, already quantised
  // depth, so only the variance the quantisation does not supply (step^2 / 12)
  // is added: the measured spread then matches the published sigma_z.
  NoiseWorkspace& ws = noiseWorkspace();
  ws.shadow.create(h, w, CV_8UC1);
  ws.sigma_add.create(h, w, CV_32FC1);
  if (dropout) ws.edges.create(h, w, CV_8UC1);
  if (angle_term) ws.cosines.create(h, w, CV_32FC1);
  // Below 30 degrees the angle term is under 0.03 mm: incidenceCosineAt reports 1 there.
  const float cos_30deg = static_cast<float>(std::cos(std::numbers::pi / 6));
  parallelRows(h, threads, [&](int v0, int v1) {
    if (c.projector_shadow) {
      shadowRows(images.depth_m, k, c, &ws.shadow, v0, v1);
    } else {
      ws.shadow.rowRange(v0, v1).setTo(cv::Scalar(0));
    }
    if (dropout) edgeRows(images.depth_m, c, &ws.edges, v0, v1);
    if (angle_term) incidenceCosineRows(images.depth_m, k, c.edge_jump_ratio, &ws.cosines, v0, v1);
    for (int v = v0; v < v1; ++v) {
      const float* z = images.depth_m.ptr<float>(v);
      float* out = ws.sigma_add.ptr<float>(v);
      if (quantise) {
        frontalStddevRow<true>(c, k.fx, z, ws.shadow.ptr<std::uint8_t>(v), out, w);
      } else {
        frontalStddevRow<false>(c, k.fx, z, ws.shadow.ptr<std::uint8_t>(v), out, w);
      }
      if (!angle_term) continue;
      const float* cosine = ws.cosines.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        if (out[u] >= 0.0f && cosine[u] < cos_30deg) {
          out[u] = static_cast<float>(addedAxialStddev(c, k.fx, z[u], std::acos(static_cast<double>(cosine[u]))));
        }
      }
    }
  });

  // Phase 2, random: each block of rows draws from its own stream, pixels in
  // row-major order within it. Depth streams are 2i, colour streams 2i + 1.
  const std::uint64_t frame_seed = rng.bits();
  const ZigguratNormal& normal = zigguratNormal();
  frame.rgb.create(h, w, CV_8UC3);
  const int blocks = (h + kRowsPerStream - 1) / kRowsPerStream;
  parallelRows(blocks, threads, [&](int b0, int b1) {
    // What the colour loop reads is a local of this body: a store through a byte pointer
    // may alias anything the body reaches by reference, which would be reloaded per pixel.
    const double step_px = c.disparity_step_px, p_dropout = c.edge_dropout_probability;
    const double min_range = k.min_range, max_range = k.max_range;
    const RowReader<float> ideal_depth(images.depth_m), sigma_add(ws.sigma_add);
    const RowReader<std::uint8_t> edges(dropout ? ws.edges : ws.shadow), ideal_rgb(images.rgb);
    const std::int16_t* const lateral_offsets = lateral_table.data();
    const std::int16_t* const rgb_offsets = rgb_table.data();
    const std::uint16_t* const quantised_mm = millimetres_per_step.data();
    const auto quantised_size = static_cast<std::int64_t>(millimetres_per_step.size());
    for (int block = b0; block < b1; ++block) {
      const int v0 = block * kRowsPerStream, v1 = std::min(h, v0 + kRowsPerStream);
      RandomGenerator depth_rng(deriveSeed(frame_seed, 2 * static_cast<std::uint64_t>(block)));
      std::uint64_t spare_bits = 0;
      bool has_spare = false;
      for (int v = v0; v < v1; ++v) {
        std::uint16_t* out = frame.depth.ptr<std::uint16_t>(v);
        std::uint64_t lateral_bits = 0;
        for (int u = 0; u < w; ++u) {
          // Lateral jitter (Nguyen et al. 2012, sigma_L = 0.8 px): read a displaced
          // neighbour, so edges wander by a pixel or two. 16 bits per offset.
          int su = u, sv = v;
          if (lateral) {
            if (u % 2 == 0) lateral_bits = depth_rng.bits();
            su = std::clamp(u + lateral_offsets[lateral_bits & 0xFFFF], 0, w - 1);
            sv = std::clamp(v + lateral_offsets[(lateral_bits >> 16) & 0xFFFF], 0, h - 1);
            lateral_bits >>= 32;
          }
          std::uint16_t reading = 0;
          const float sigma = sigma_add[sv][su];
          if (sigma >= 0.0f && !(dropout && edges[sv][su] && depth_rng.uniform01() < p_dropout)) {
            double z = ideal_depth[sv][su];
            if (sigma > 0.0f) z += sigma * normal(depth_rng, &spare_bits, &has_spare);
            // Disparity quantisation (Khoshelham & Elberink 2012): Z = f b / d with d
            // rounded to the nearest 1/8 px; then the camera's range.
            if (!quantise) {
              if (z >= min_range && z <= max_range) reading = toMillimetres(z);
            } else if (z > 0.0) {
              const auto steps = static_cast<std::int64_t>(fb / z / step_px + 0.5);
              if (steps < quantised_size) {
                reading = steps > 0 ? quantised_mm[steps] : 0;
              } else {
                const double zq = fb / (static_cast<double>(steps) * step_px);
                if (zq >= min_range && zq <= max_range) reading = toMillimetres(zq);
              }
            }
          }
          out[u] = reading;
        }
      }

      // Mild colour noise: each channel plus round(N(0, sigma)) levels, saturated;
      // four channels per 64-bit draw.
      if (!rgb_offsets) {
        images.rgb.rowRange(v0, v1).copyTo(frame.rgb.rowRange(v0, v1));
        continue;
      }
      RandomGenerator rgb_rng(deriveSeed(frame_seed, 2 * static_cast<std::uint64_t>(block) + 1));
      const int row_values = 3 * w;
      for (int v = v0; v < v1; ++v) {
        const std::uint8_t* in = ideal_rgb[v];
        std::uint8_t* px = frame.rgb.ptr<std::uint8_t>(v);
        std::uint64_t bits = 0;
        for (int i = 0; i < row_values; ++i) {
          if (i % 4 == 0) bits = rgb_rng.bits();
          const int value = in[i] + rgb_offsets[bits & 0xFFFF];
          bits >>= 16;
          px[i] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
        }
      }
    }
  });
  return frame;
}

}  // namespace singulate::sim
