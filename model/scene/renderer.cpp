// Background remapping, ellipsoid ray casting, layered defocus and sensor exposure; the method
// is described in renderer.hpp.
#include "model/scene/renderer.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "model/scene/row_parallel.hpp"
#include "model/scene/target_row_cast.hpp"

namespace saccade::model::scene {

namespace {
constexpr float kOutsideGrey = 0.0f;  // radiance where a ray misses the background plane

long long quantise(double v, double q) { return std::llround(v / q); }
}  // namespace

namespace internal {
cv::Mat line_kernel(const Eigen::Vector2d& flow) {
  // The segment [-flow/2, flow/2] sampled every 1/8 px and splatted bilinearly.
  const double length = flow.norm();
  const int half = static_cast<int>(std::ceil(0.5 * length)) + 1;
  cv::Mat k = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
  const int n = std::max(1, static_cast<int>(std::ceil(8.0 * length)));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = flow * ((i + 0.5) / n - 0.5) + Eigen::Vector2d(half, half);
    const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
    const float wx = static_cast<float>(p.x() - x0), wy = static_cast<float>(p.y() - y0);
    k.at<float>(y0, x0) += (1 - wx) * (1 - wy);
    k.at<float>(y0, x0 + 1) += wx * (1 - wy);
    k.at<float>(y0 + 1, x0) += (1 - wx) * wy;
    k.at<float>(y0 + 1, x0 + 1) += wx * wy;
  }
  k /= cv::sum(k)[0];
  return k;
}

cv::Mat convolve_kernels(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat out = cv::Mat::zeros(a.rows + b.rows - 1, a.cols + b.cols - 1, CV_32F);
  for (int r = 0; r < a.rows; ++r) {
    for (int c = 0; c < a.cols; ++c) {
      const float w = a.at<float>(r, c);
      if (w != 0.0f) out(cv::Rect(c, r, b.cols, b.rows)) += w * b;
    }
  }
  return out;
}
}  // namespace internal

namespace {

void append_pose_key(const Eigen::Isometry3d& X, std::vector<long long>& key) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) key.push_back(quantise(X.linear()(r, c), 1e-7));
    key.push_back(quantise(X.translation()[r], 1e-7));
  }
}
}  // namespace

RenderQuality render_quality_from_string(const std::string& name) {
  if (name == "reference") return RenderQuality::kReference;
  if (name == "fast") return RenderQuality::kFast;
  throw std::invalid_argument("unknown render quality '" + name + "' (expected reference or fast)");
}

SceneRenderer::SceneRenderer(std::shared_ptr<const Scene> scene, RenderSettings settings)
    : scene_(std::move(scene)), settings_(settings) {
  if (!scene_) throw std::invalid_argument("SceneRenderer: scene is null");
  if (settings_.max_subsamples < 1) throw std::invalid_argument("render max_subsamples must be >= 1");
  if (!(settings_.subsample_pixels > 0.0)) throw std::invalid_argument("render subsample_pixels must be > 0");
  if (settings_.threads < 1) throw std::invalid_argument("render threads must be >= 1");
  if (settings_.background_cache_entries < 1) throw std::invalid_argument("render background_cache_entries must be >= 1");
  if (!(settings_.background_flow_tolerance_px >= 0.0)) {
    throw std::invalid_argument("render background_flow_tolerance_px must be >= 0");
  }
  for (const auto& t : scene_->targets) {
    if (!t.trajectory) throw std::invalid_argument("SceneRenderer: a target has no trajectory");
  }
}

cv::Mat SceneRenderer::disc_kernel(double diameter) {
  if (!(diameter > 1.0)) return cv::Mat::ones(1, 1, CV_32F);
  const double radius = 0.5 * diameter;
  const int half = static_cast<int>(std::ceil(radius));
  cv::Mat k(2 * half + 1, 2 * half + 1, CV_32F);
  // Coverage of each pixel by the disc: 1 or 0 for pixels wholly inside or outside, else
  // estimated on a 16 x 16 grid of sub-pixel points (a 4 x 4 grid biased the second moment of
  // small discs by several per cent, which the lens identification round trip resolves).
  const double R2 = radius * radius;
  for (int r = -half; r <= half; ++r) {
    for (int c = -half; c <= half; ++c) {
      const double near_x = std::max(0.0, std::abs(c) - 0.5), near_y = std::max(0.0, std::abs(r) - 0.5);
      const double far_x = std::abs(c) + 0.5, far_y = std::abs(r) + 0.5;
      float cover;
      if (near_x * near_x + near_y * near_y >= R2) {
        cover = 0.0f;
      } else if (far_x * far_x + far_y * far_y <= R2) {
        cover = 1.0f;
      } else {
        constexpr int kN = 16;
        int inside = 0;
        for (int i = 0; i < kN; ++i) {
          for (int j = 0; j < kN; ++j) {
            const double x = c + (j + 0.5) / kN - 0.5, y = r + (i + 0.5) / kN - 0.5;
            inside += x * x + y * y <= R2;
          }
        }
        cover = static_cast<float>(inside) / static_cast<float>(kN * kN);
      }
      k.at<float>(r + half, c + half) = cover;
    }
  }
  k /= cv::sum(k)[0];
  return k;
}

void SceneRenderer::ensure_rays(const optics::CameraIntrinsics& K, RenderCache& cache) const {
  const auto& d = K.distortion();
  const std::vector<double> key{K.fx(), K.fy(), K.cx(), K.cy(), d.k1, d.k2, d.p1, d.p2, d.k3,
                                static_cast<double>(K.width()), static_cast<double>(K.height())};
  if (key == cache.ray_key_) return;
  cache.ray_key_ = key;
  cache.rays_.create(K.height(), K.width(), CV_32FC3);
  for (int r = 0; r < K.height(); ++r) {
    auto* row = cache.rays_.ptr<cv::Vec3f>(r);
    for (int c = 0; c < K.width(); ++c) {
      const Eigen::Vector3d ray = K.ray(Eigen::Vector2d(c, r));
      row[c] = cv::Vec3f(static_cast<float>(ray.x()), static_cast<float>(ray.y()), static_cast<float>(ray.z()));
    }
  }
  cache.backgrounds_.clear();
  cache.next_slot_ = 0;
}

int SceneRenderer::background_level(const CameraOptics& camera) const {
  // Mip level whose texel is closest to (not larger than) the pixel footprint on the plane.
  const Background& bg = *scene_->background;
  const BackgroundSettings& s = bg.settings();
  const double footprint = s.distance / camera.intrinsics.fx();
  return std::clamp(static_cast<int>(std::floor(std::log2(std::max(1.0, footprint / s.texel)))), 0,
                    static_cast<int>(bg.pyramid().size()) - 1);
}

double SceneRenderer::background_blur_px(const CameraOptics& camera, const Eigen::Isometry3d& X_WC) const {
  // One blur circle for the plane: c at its axial distance from the optical centre.
  const double depth = scene_->background->settings().distance - X_WC.translation().z();
  return settings_.defocus ? camera.lens.circle_of_confusion(std::max(depth, 1e-6)) / camera.pixel_pitch : 0.0;
}

float SceneRenderer::background_shade() const {
  // Lambertian shading of the plane (normal -z towards the cameras).
  return static_cast<float>(scene_->illumination *
                            (scene_->ambient + (1.0 - scene_->ambient) * std::max(0.0, -scene_->light_direction_W.z())));
}

std::shared_ptr<const PrefilteredPlaneTexture> SceneRenderer::prefiltered_texture(int level, double diameter) const {
  // Diameters on a ladder of 2^(1/16) (4.4 % steps, <= 2.2 % from the exact one), so that a
  // zooming or refocusing lens does not filter the texture anew every frame.
  const int key = diameter > 1.0 ? static_cast<int>(std::lround(16.0 * std::log2(diameter))) : -1;
  const double quantised = key < 0 ? 0.0 : std::exp2(key / 16.0);
  constexpr size_t kMaxEntries = 6;
  const std::lock_guard lock(prefiltered_->mutex);
  auto& entries = prefiltered_->entries;
  ++prefiltered_->uses;
  for (auto& e : entries) {
    if (e.level == level && e.diameter_key == key) {
      e.last_use = prefiltered_->uses;
      return e.texture;
    }
  }
  auto texture = std::make_shared<const PrefilteredPlaneTexture>(scene_->background->pyramid()[static_cast<size_t>(level)],
                                                                 quantised);
  if (entries.size() >= kMaxEntries) {
    entries.erase(std::min_element(entries.begin(), entries.end(),
                                   [](const auto& a, const auto& b) { return a.last_use < b.last_use; }));
  }
  entries.push_back({level, key, prefiltered_->uses, texture});
  return texture;
}

void SceneRenderer::render_fast_background(const CameraOptics& camera, const Eigen::Isometry3d& X_start,
                                           const Eigen::Isometry3d& X_end, std::optional<SensorOutput> mosaic,
                                           RenderCache& cache, cv::Mat& image) const {
  const BackgroundSettings& s = scene_->background->settings();
  const int level = background_level(camera);
  const cv::Mat& level_texture = scene_->background->pyramid()[static_cast<size_t>(level)];
  // The disc in texels of this level: the blur in pixels times the pixel footprint on the
  // plane at the image centre.
  const double depth = s.distance - X_end.translation().z();
  const double texels_per_px = depth / camera.intrinsics.fx() / (s.width / level_texture.cols);
  const auto texture = prefiltered_texture(level, background_blur_px(camera, X_end) * texels_per_px);
  const cv::Size size(level_texture.cols, level_texture.rows);
  integrate_plane(*texture, plane_texture_map(s, size, X_start), plane_texture_map(s, size, X_end), *cache.pixel_rays_,
                  background_shade(), image, mosaic, settings_.threads);
}

const cv::Mat& SceneRenderer::background_layer(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end,
                                               double exposure, std::optional<SensorOutput> mosaic, const std::vector<Eigen::Isometry3d>& poses,
                                               RenderCache& cache) const {
  std::vector<long long> key;
  append_pose_key(poses.front(), key);
  append_pose_key(poses.back(), key);
  key.push_back(static_cast<long long>(poses.size()));
  key.push_back(quantise(camera.lens.focal_length(), 1e-9));
  key.push_back(quantise(camera.lens.focus_distance(), 1e-7));
  key.push_back(quantise(camera.lens.f_number(), 1e-6));
  key.push_back(quantise(scene_->illumination, 1e-9));
  const bool mosaic_only = settings_.quality == RenderQuality::kFast && mosaic && *mosaic != SensorOutput::kBgr;
  key.push_back(mosaic_only ? 1 + static_cast<long long>(*mosaic) : 0);
  for (const auto& entry : cache.backgrounds_) {
    if (entry.key == key) {
      ++cache.hits_;
      return entry.image;
    }
  }
  ++cache.misses_;
  if (cache.backgrounds_.size() < static_cast<size_t>(settings_.background_cache_entries)) {
    cache.backgrounds_.push_back({});
  }
  RenderCache::Entry& entry = cache.backgrounds_[cache.next_slot_];
  cache.next_slot_ = (cache.next_slot_ + 1) % static_cast<size_t>(settings_.background_cache_entries);
  entry.key = key;
  const std::optional<SensorOutput> mosaic_of = mosaic_only ? mosaic : std::nullopt;
  draw_background(camera, X_WC, t_end, exposure, mosaic_of, poses, cache, entry.image);
  if (scene_->background && scene_->light.enabled()) {
    apply_background_light(scene_->light, camera.intrinsics, X_WC(t_end - 0.5 * exposure),
                           scene_->background->settings().distance, mosaic_of, entry.image);
  }
  return entry.image;
}

void SceneRenderer::draw_background(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end, double exposure,
                                    std::optional<SensorOutput> mosaic_only, const std::vector<Eigen::Isometry3d>& poses,
                                    RenderCache& cache, cv::Mat& image) const {
  const int rows = camera.intrinsics.height(), cols = camera.intrinsics.width();
  // Fast mode for a Bayer sensor: one channel a pixel, its filter's (a mosaic radiance).
  image.create(rows, cols, mosaic_only ? CV_32FC1 : CV_32FC3);
  const Background* bg = scene_->background.get();
  if (!bg) {
    image.setTo(cv::Scalar::all(0));
    return;
  }
  const BackgroundSettings& s = bg->settings();
  if (settings_.quality == RenderQuality::kFast) {
    render_fast_background(camera, poses.front(), poses.back(), mosaic_only, cache, image);
    return;
  }
  const int level = background_level(camera);
  const cv::Mat& texture = bg->pyramid()[static_cast<size_t>(level)];
  const double texel = s.width / texture.cols;
  const double texel_y = s.height / texture.rows;
  const double shade = background_shade();

  cache.accum_.create(rows, cols, CV_32FC3);
  cache.accum_.setTo(cv::Scalar::all(0));
  const bool pinhole = camera.intrinsics.distortion_free();
  const Eigen::Matrix3d K_inv = camera.intrinsics.K().inverse();
  auto sample_at = [&](const Eigen::Isometry3d& X_WC_s) {
    if (pinhole) {
      // Texture coordinates of pixel p: with d = R K^-1 p, the ray c + t d meets z = D at
      // t = (D - c_z)/d_z, so tx = ((D - c_z) d_x + (c_x + W/2) d_z) / (texel d_z) - 1/2: a
      // homography of p (and likewise ty), valid while d_z > 0 over the image, which holds
      // when it holds at the four corners (d_z is linear in p).
      const Eigen::Vector3d c = X_WC_s.translation();
      const double depth = s.distance - c.z();
      Eigen::Matrix3d A;
      A << depth / texel, 0, (c.x() + 0.5 * s.width) / texel - 0.5, 0, depth / texel_y,
          (c.y() + 0.5 * s.height) / texel_y - 0.5, 0, 0, 1;
      const Eigen::Matrix3d RK = X_WC_s.linear() * K_inv;
      bool in_front = depth > 0.0;
      for (const auto& corner : {Eigen::Vector3d(-0.5, -0.5, 1), Eigen::Vector3d(cols - 0.5, -0.5, 1),
                                 Eigen::Vector3d(-0.5, rows - 0.5, 1), Eigen::Vector3d(cols - 0.5, rows - 0.5, 1)}) {
        in_front = in_front && (RK * corner).z() > 1e-6;
      }
      if (in_front) {
        const Eigen::Matrix3d H = A * RK;
        cv::Matx33d M;
        for (int r = 0; r < 3; ++r) {
          for (int col = 0; col < 3; ++col) M(r, col) = H(r, col);
        }
        cv::warpPerspective(texture, cache.sample_, M, cv::Size(cols, rows), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                            cv::BORDER_CONSTANT, cv::Scalar::all(kOutsideGrey));
        return;
      }
    }
    cache.map_x_.create(rows, cols, CV_32F);
    cache.map_y_.create(rows, cols, CV_32F);
    const Eigen::Matrix3f R = X_WC_s.linear().cast<float>();
    const Eigen::Vector3d c = X_WC_s.translation();
    for (int r = 0; r < rows; ++r) {
      const auto* ray = cache.rays_.ptr<cv::Vec3f>(r);
      auto* mx = cache.map_x_.ptr<float>(r);
      auto* my = cache.map_y_.ptr<float>(r);
      for (int col = 0; col < cols; ++col) {
        const Eigen::Vector3f d = R * Eigen::Vector3f(ray[col][0], ray[col][1], ray[col][2]);
        if (d.z() <= 1e-6f) {
          mx[col] = my[col] = -1e6f;
          continue;
        }
        const double t = (s.distance - c.z()) / d.z();
        const double X = c.x() + t * d.x(), Y = c.y() + t * d.y();
        mx[col] = static_cast<float>((X + 0.5 * s.width) / texel - 0.5);
        my[col] = static_cast<float>((Y + 0.5 * s.height) / texel_y - 0.5);
      }
    }
    cv::remap(texture, cache.sample_, cache.map_x_, cache.map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar::all(kOutsideGrey));
  };

  const double blur = background_blur_px(camera, poses.back());
  const cv::Mat disc = blur > 1.0 ? disc_kernel(blur) : cv::Mat();

  // Fast motion blur. The flow of pixel p over [t0, t1]: p seen at X_WC(t0) lies on the plane
  // at X, which projects at X_WC(t1). If the flow over the exposure differs between the
  // centre and the corners by D px, M = ceil(D / tolerance) segments each have a nearly
  // uniform flow: each is one warp at its mid-instant convolved with a line kernel along its
  // centre flow (and the defocus disc). Used when M is below the S_bg sub-exposures.
  auto flow = [&](const Eigen::Isometry3d& X0, const Eigen::Isometry3d& X1, const Eigen::Vector2d& px)
      -> std::optional<Eigen::Vector2d> {
    const Eigen::Vector3d d = X0.linear() * camera.intrinsics.ray(px);
    const Eigen::Vector3d c0 = X0.translation();
    if (d.z() <= 1e-6) return std::nullopt;
    const Eigen::Vector3d X = c0 + (s.distance - c0.z()) / d.z() * d;
    const auto q = camera.intrinsics.project(X1.inverse() * X);
    if (!q) return std::nullopt;
    return *q - px;
  };
  const Eigen::Vector2d centre_px(0.5 * (cols - 1), 0.5 * (rows - 1));
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(0, 0), Eigen::Vector2d(cols - 1, 0),
                                               Eigen::Vector2d(0, rows - 1), Eigen::Vector2d(cols - 1, rows - 1)};
  int segments = 0;
  if (poses.size() > 1 && settings_.background_flow_tolerance_px > 0.0) {
    const Eigen::Isometry3d X0 = X_WC(t_end - exposure), X1 = X_WC(t_end);
    const auto centre = flow(X0, X1, centre_px);
    double spread = centre ? 0.0 : 1e300;
    for (const auto& corner : corners) {
      const auto f = centre ? flow(X0, X1, corner) : std::nullopt;
      spread = f ? std::max(spread, (*f - *centre).norm()) : 1e300;
    }
    const double m = std::ceil(spread / settings_.background_flow_tolerance_px);
    if (m < static_cast<double>(poses.size())) segments = std::max(1, static_cast<int>(m));
  }
  if (segments > 0) {
    for (int m = 0; m < segments; ++m) {
      const double ta = t_end - exposure + m * exposure / segments, tb = ta + exposure / segments;
      const auto f = flow(X_WC(ta), X_WC(tb), centre_px);
      cv::Mat kernel = internal::line_kernel(f ? *f : Eigen::Vector2d::Zero());
      if (!disc.empty()) kernel = internal::convolve_kernels(kernel, disc);
      sample_at(X_WC(0.5 * (ta + tb)));
      cv::filter2D(cache.sample_, cache.blurred_, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
      cache.accum_ += cache.blurred_;
    }
    cache.accum_.convertTo(image, CV_32FC3, shade / segments);
    return;
  }
  for (const Eigen::Isometry3d& X : poses) {
    sample_at(X);
    cache.accum_ += cache.sample_;
  }
  cache.accum_ *= shade / static_cast<double>(poses.size());
  if (!disc.empty()) {
    cv::filter2D(cache.accum_, image, -1, disc, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  } else {
    cache.accum_.copyTo(image);
  }
  return;
}

SceneRenderer::TargetPlan SceneRenderer::plan_target(const SceneTarget& target, const CameraOptics& camera,
                                                     const std::vector<double>& times,
                                                     const std::vector<Eigen::Isometry3d>& poses) const {
  const optics::CameraIntrinsics& K = camera.intrinsics;
  const double bound = target.shape.bounding_radius();
  TargetPlan plan;
  // Union of the projected bounding discs over the exposure, plus the defocus margin.
  const Eigen::Vector3d p_end = target.trajectory->at(times.back()).p_W;
  const double z_end = (poses.back().inverse() * p_end).z();
  if (z_end <= bound) return plan;
  plan.blur = settings_.defocus ? camera.lens.circle_of_confusion(z_end) / camera.pixel_pitch : 0.0;
  double u_min = 1e18, u_max = -1e18, v_min = 1e18, v_max = -1e18;
  plan.discs.assign(times.size(), Eigen::Vector3d::Zero());
  for (size_t s = 0; s < times.size(); ++s) {
    const Eigen::Vector3d p_C = poses[s].inverse() * target.trajectory->at(times[s]).p_W;
    if (p_C.z() <= bound) continue;
    const auto uv = K.project(p_C);
    if (!uv) continue;
    const double r_px = 1.2 * std::max(K.fx(), K.fy()) * bound / (p_C.z() - bound) + 1.0;
    plan.discs[s] = Eigen::Vector3d(uv->x(), uv->y(), r_px);
    plan.r_px_max = std::max(plan.r_px_max, r_px);
    u_min = std::min(u_min, uv->x() - r_px);
    u_max = std::max(u_max, uv->x() + r_px);
    v_min = std::min(v_min, uv->y() - r_px);
    v_max = std::max(v_max, uv->y() + r_px);
  }
  if (plan.r_px_max == 0.0) return plan;
  // A target entirely off the image is skipped; the rest is clamped before the int casts.
  if (u_max < -1e6 || u_min > 1e6 || v_max < -1e6 || v_min > 1e6) return plan;
  u_min = std::max(u_min, -1e6), v_min = std::max(v_min, -1e6);
  u_max = std::min(u_max, 1e6), v_max = std::min(v_max, 1e6);
  const int margin = static_cast<int>(std::ceil(0.5 * plan.blur)) + 2;
  plan.bbox = cv::Rect(cv::Point(static_cast<int>(std::floor(u_min)) - margin, static_cast<int>(std::floor(v_min)) - margin),
                       cv::Point(static_cast<int>(std::ceil(u_max)) + margin + 1, static_cast<int>(std::ceil(v_max)) + margin + 1)) &
              cv::Rect(0, 0, K.width(), K.height());
  return plan;
}

void SceneRenderer::composite_target(const SceneTarget& target, const TargetPlan& plan, const CameraOptics& camera,
                                     const std::vector<double>& times, const std::vector<Eigen::Isometry3d>& poses,
                                     RenderCache& cache, cv::Mat& radiance, const PixelRays* rays,
                                     const cv::Mat& motion_kernel, std::optional<SensorOutput> mosaic) const {
  const optics::CameraIntrinsics& K = camera.intrinsics;
  const Eigen::Vector3d a = target.shape.semi_axes();
  const cv::Rect bbox = plan.bbox;
  const double blur = plan.blur;
  const double r_px_max = plan.r_px_max;
  if (bbox.area() == 0) return;

  // Rays per pixel side: enough that a small target is sampled by many rays.
  // Motion blur already averages S sub-exposures, so targets wider than 3 px need fewer
  // rays per pixel when they move: about 36 samples per pixel in all (at least 2 x 2).
  const int ss_size = r_px_max < 6 ? 6 : r_px_max < 15 ? 4 : r_px_max < 40 ? 3 : r_px_max < 100 ? 2 : 1;
  const int S = static_cast<int>(times.size());
  const int ss = r_px_max < 3 ? ss_size
                              : std::min(ss_size, std::max(2, static_cast<int>(std::lround(std::sqrt(36.0 / S)))));
  const float weight = 1.0f / static_cast<float>(ss * ss * static_cast<int>(times.size()));
  cache.layer_.create(bbox.height, bbox.width, CV_32FC3);
  cache.alpha_.create(bbox.height, bbox.width, CV_32F);
  cache.layer_.setTo(cv::Scalar::all(0));
  cache.alpha_.setTo(0.0f);
  const Eigen::Vector3d l = scene_->light_direction_W.normalized();
  const double emission = target.shape.emission();
  const int rows = K.height(), cols = K.width();
  for (size_t s = 0; s < times.size(); ++s) {
    const Eigen::Vector3d& disc_s = plan.discs[s];
    if (disc_s.z() == 0.0) continue;
    const double cull2 = disc_s.z() * disc_s.z();  // r already has 20 % and 1 px of margin
    const Eigen::Vector3d p_W = target.trajectory->at(times[s]).p_W;
    // The light gradient at the target's centre (scene_light.hpp); exactly the scene's
    // illumination without one.
    const double illumination =
        scene_->light.gradient.enabled() ? scene_->illumination * scene_->light.gradient.at(p_W) : scene_->illumination;
    const Eigen::Matrix3d R = poses[s].linear();
    const Eigen::Vector3d o = (poses[s].translation() - p_W).cwiseQuotient(a);
    const double oo = o.squaredNorm() - 1.0;
    // Fast mode, pinhole camera: the scaled world ray of pixel (u, v) is M (u, v, 1) with
    // M = diag(1/a) R K^-1, one product for the instant (equal to the general path's
    // (R K^-1 (u, v, 1)) / a up to rounding).
    const bool pinhole_rays = rays && rays->affine();
    const Eigen::Matrix3d M = pinhole_rays ? Eigen::Matrix3d(a.cwiseInverse().asDiagonal() * R * rays->K_inv())
                                           : Eigen::Matrix3d::Zero();
    if (pinhole_rays && target_row_cast_available()) {
      // The same rays 8 pixels at a time in float (target_row_cast.hpp).
      const TargetInstant instant{M, o, a.cwiseInverse(), l, disc_s.head<2>(), cull2, illumination, scene_->ambient, emission};
      for (int r = 0; r < bbox.height; ++r) {
        target_row_cast(target.shape, instant, bbox.y + r, bbox.x, bbox.width, ss, weight, cache.layer_.ptr<float>(r),
                        cache.alpha_.ptr<float>(r));
      }
      continue;
    }
    for (int r = 0; r < bbox.height; ++r) {
      const int row = bbox.y + r;
      auto* layer = cache.layer_.ptr<cv::Vec3f>(r);
      auto* alpha = cache.alpha_.ptr<float>(r);
      const double dv_row = row - disc_s.y();
      for (int c = 0; c < bbox.width; ++c) {
        const int col = bbox.x + c;
        const double du_col = col - disc_s.x();
        if (du_col * du_col + dv_row * dv_row > cull2) continue;  // outside the bounding disc at t_s
        for (int i = 0; i < ss; ++i) {
          for (int j = 0; j < ss; ++j) {
            // Sub-pixel ray by bilinear interpolation of the cached pixel-centre rays (fast
            // mode: the pinhole ray itself, or the interpolated undistorted (x, y, 1)).
            const double du = (j + 0.5) / ss - 0.5, dv = (i + 0.5) / ss - 0.5;
            Eigen::Vector3d d;
            if (pinhole_rays) {
              d = M.col(0) * (col + du) + M.col(1) * (row + dv) + M.col(2);
            } else {
              Eigen::Vector3d d_C;
              const int c1 = std::clamp(du >= 0 ? col + 1 : col - 1, 0, cols - 1);
              const int r1 = std::clamp(dv >= 0 ? row + 1 : row - 1, 0, rows - 1);
              const double wu = std::abs(du), wv = std::abs(dv);
              const cv::Mat& table = rays ? rays->xy() : cache.rays_;
              const int n = rays ? 2 : 3;
              auto at = [&](int r_, int c_, int k) { return table.ptr<float>(r_)[n * c_ + k]; };
              for (int k = 0; k < n; ++k) {
                d_C[k] = (1 - wv) * ((1 - wu) * at(row, col, k) + wu * at(row, c1, k)) +
                         wv * ((1 - wu) * at(r1, col, k) + wu * at(r1, c1, k));
              }
              if (rays) d_C.z() = 1.0;
              d = (R * d_C).cwiseQuotient(a);
            }
            // |o + t d|^2 = 1, nearest positive root.
            const double A = d.squaredNorm(), B = 2.0 * o.dot(d);
            const double disc = B * B - 4.0 * A * oo;
            if (disc < 0.0) continue;
            const double t = (-B - std::sqrt(disc)) / (2.0 * A);
            if (t <= 0.0) continue;
            const Eigen::Vector3d n_s = o + t * d;                      // on the unit sphere
            const Eigen::Vector3d n_W = n_s.cwiseQuotient(a).normalized();  // ellipsoid normal
            const double shade = illumination * (scene_->ambient + (1.0 - scene_->ambient) * std::max(0.0, n_W.dot(l)));
            const Eigen::Vector3f albedo = target.shape.albedo(n_s);
            for (int k = 0; k < 3; ++k) layer[c][k] += weight * static_cast<float>(albedo[k] * shade + emission);
            alpha[c] += weight;
          }
        }
      }
    }
  }
  // The unblurred case reads layer_/alpha_ directly: aliasing blurred_ to layer_ (a header
  // copy) would make a later blurred target filter its own buffer in place.
  const bool defocused = blur > 1.0 || !motion_kernel.empty();
  if (defocused) {
    const cv::Mat kernel = motion_kernel.empty() ? disc_kernel(blur)
                           : blur > 1.0          ? internal::convolve_kernels(motion_kernel, disc_kernel(blur))
                                                 : motion_kernel;
    cv::filter2D(cache.layer_, cache.blurred_, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    cv::filter2D(cache.alpha_, cache.blurred_alpha_, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
  }
  const cv::Mat& final_layer = defocused ? cache.blurred_ : cache.layer_;
  const cv::Mat& final_alpha = defocused ? cache.blurred_alpha_ : cache.alpha_;
  if (radiance.channels() == 1) {  // a mosaic radiance: each pixel's filter channel
    CV_Assert(mosaic && *mosaic != SensorOutput::kBgr);
    for (int r = 0; r < bbox.height; ++r) {
      auto* out = radiance.ptr<float>(bbox.y + r) + bbox.x;
      const auto* layer = final_layer.ptr<cv::Vec3f>(r);
      const auto* alpha = final_alpha.ptr<float>(r);
      const int channel_of[2] = {bayer_channel(*mosaic, bbox.y + r, 0), bayer_channel(*mosaic, bbox.y + r, 1)};
      for (int c = 0; c < bbox.width; ++c) {
        const float keep = 1.0f - std::clamp(alpha[c], 0.0f, 1.0f);
        out[c] = out[c] * keep + layer[c][channel_of[(bbox.x + c) & 1]];
      }
    }
    return;
  }
  for (int r = 0; r < bbox.height; ++r) {
    auto* out = radiance.ptr<cv::Vec3f>(bbox.y + r) + bbox.x;
    const auto* layer = final_layer.ptr<cv::Vec3f>(r);
    const auto* alpha = final_alpha.ptr<float>(r);
    for (int c = 0; c < bbox.width; ++c) {
      const float keep = 1.0f - std::clamp(alpha[c], 0.0f, 1.0f);
      out[c] = out[c] * keep + layer[c];
    }
  }
}

SceneRenderer::Composed SceneRenderer::compose(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end,
                                               double exposure, std::optional<SensorOutput> mosaic,
                                               RenderCache& cache) const {
  if (!(exposure >= 0.0)) throw std::invalid_argument("exposure must be >= 0");
  const bool fast = settings_.quality == RenderQuality::kFast;
  const optics::CameraIntrinsics& K = camera.intrinsics;
  // Fast mode needs no per-pixel unit rays (PixelRays are K^-1 for pinhole cameras).
  if (fast) {
    if (!cache.pixel_rays_ || !cache.pixel_rays_->made_from(K)) cache.pixel_rays_.emplace(K);
  } else {
    ensure_rays(K, cache);
  }

  // Sub-exposure counts from the largest image motion during the exposure: the camera's
  // rotation for the background, and that or any target's motion relative to the camera.
  int S_bg = 1, S = 1;
  if (settings_.motion_blur && exposure > 0.0) {
    const double t0 = t_end - exposure;
    const Eigen::Isometry3d X0 = X_WC(t0), X1 = X_WC(t_end);
    const double axis_angle = std::acos(std::clamp(X0.linear().col(2).dot(X1.linear().col(2)), -1.0, 1.0));
    const double camera_motion = axis_angle * std::max(K.fx(), K.fy());
    double motion = camera_motion;
    for (const auto& target : scene_->targets) {
      const Eigen::Vector3d a = X0.inverse() * target.trajectory->at(t0).p_W;
      const Eigen::Vector3d b = X1.inverse() * target.trajectory->at(t_end).p_W;
      const auto ua = K.project(a), ub = K.project(b);
      if (ua && ub) motion = std::max(motion, (*ua - *ub).norm());
    }
    auto count = [&](double m) {
      return std::clamp(static_cast<int>(std::ceil(m / settings_.subsample_pixels)) + 1, 1, settings_.max_subsamples);
    };
    S_bg = camera_motion > 0.0 ? count(camera_motion) : 1;
    if (S_bg % 2 == 0) S_bg = S_bg < settings_.max_subsamples ? S_bg + 1 : S_bg - 1;  // odd: a sample at mid-exposure
    S = count(motion);
  }
  auto instants = [&](int n, std::vector<double>& times, std::vector<Eigen::Isometry3d>& poses) {
    times.resize(static_cast<size_t>(n));
    poses.resize(static_cast<size_t>(n));
    for (int s = 0; s < n; ++s) {
      times[static_cast<size_t>(s)] = n == 1 ? t_end : t_end - exposure + (s + 0.5) * exposure / n;
      poses[static_cast<size_t>(s)] = X_WC(times[static_cast<size_t>(s)]);
    }
  };
  std::vector<double> times, bg_times;
  std::vector<Eigen::Isometry3d> poses, bg_poses;
  instants(S, times, poses);
  instants(S_bg, bg_times, bg_poses);
  Composed out;
  if (fast) {
    // The line integral between the exposure's start and end poses (render_fast_background).
    const bool moving = settings_.motion_blur && exposure > 0.0;
    out.background = &background_layer(camera, X_WC, t_end, exposure, mosaic,
                                       moving ? std::vector<Eigen::Isometry3d>{X_WC(t_end - exposure), X_WC(t_end)}
                                              : std::vector<Eigen::Isometry3d>{X_WC(t_end)},
                                       cache);
  } else {
    out.background = &background_layer(camera, X_WC, t_end, exposure, mosaic, bg_poses, cache);
  }

  // Far targets first so nearer ones cover them.
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < scene_->targets.size(); ++i) {
    order.emplace_back((poses.back().inverse() * scene_->targets[i].trajectory->at(t_end).p_W).z(), i);
  }
  std::sort(order.rbegin(), order.rend());
  std::vector<TargetPlan> plans;
  for (const auto& [depth, i] : order) {
    plans.push_back(plan_target(scene_->targets[i], camera, times, poses));
    if (plans.back().bbox.area() > 0) out.dirty = out.dirty.area() > 0 ? (out.dirty | plans.back().bbox) : plans.back().bbox;
  }
  if (out.dirty.area() == 0) return out;
  cache.radiance_.create(K.height(), K.width(), out.background->type());
  (*out.background)(out.dirty).copyTo(cache.radiance_(out.dirty));
  for (size_t j = 0; j < order.size(); ++j) {
    const SceneTarget& target = scene_->targets[order[j].second];
    const TargetPlan& plan = plans[j];
    // Fast mode, a target of 40 px or more: cast once at mid-exposure and smeared along the line
    // between its image positions at the exposure's first and last sub-exposure instants (a
    // large target costs rays per pixel per instant; for small ones the edge pixels decide the
    // front end's M0 and the sub-exposure casts are cheap, so they are cast as in reference
    // mode; docs/renderer.md, "Fast mode").
    constexpr double kSmearFromPx = 40.0;
    const size_t mid = times.size() / 2;
    if (fast && plan.r_px_max >= kSmearFromPx && times.size() > 1 && plan.discs.front().z() > 0.0 &&
        plan.discs.back().z() > 0.0 && plan.discs[mid].z() > 0.0) {
      const Eigen::Vector2d flow =
          (plan.discs.back() - plan.discs.front()).head<2>() * (static_cast<double>(times.size()) / (times.size() - 1.0));
      TargetPlan once = plan;
      once.discs = {plan.discs[mid]};
      const double t_mid = t_end - 0.5 * exposure;
      composite_target(target, once, camera, {t_mid}, {X_WC(t_mid)}, cache, cache.radiance_, &*cache.pixel_rays_,
                       internal::line_kernel(flow), mosaic);
      continue;
    }
    composite_target(target, plan, camera, times, poses, cache, cache.radiance_, fast ? &*cache.pixel_rays_ : nullptr,
                     cv::Mat(), mosaic);
  }
  return out;
}

void SceneRenderer::render_radiance(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end, double exposure,
                                    RenderCache& cache, cv::Mat& radiance) const {
  const Composed c = compose(camera, X_WC, t_end, exposure, std::nullopt, cache);
  c.background->copyTo(radiance);
  if (c.dirty.area() > 0) cache.radiance_(c.dirty).copyTo(radiance(c.dirty));
  if (camera.filter.enabled()) apply_optical_filter(camera.filter, camera.pixel_pitch, radiance);
}

void SceneRenderer::render(const CameraOptics& camera, const SensorSettings& sensor, const PoseAtTime& X_WC, double t_end,
                           double exposure, std::uint64_t noise_seed, RenderCache& cache, cv::Mat& image) const {
  if (sensor.width != camera.intrinsics.width() || sensor.height != camera.intrinsics.height()) {
    throw std::invalid_argument("sensor size differs from the camera intrinsics' image size");
  }
  image.create(sensor.height, sensor.width, sensor.output != SensorOutput::kBgr ? CV_8UC1 : CV_8UC3);
  if (camera.filter.enabled()) {
    // The PSF and the OLPF act on the whole RGB irradiance: compose in RGB, filter, expose all.
    render_radiance(camera, X_WC, t_end, exposure, cache, cache.filtered_);
    parallel_rows(sensor.height, settings_.threads, [&](int begin, int end) {
      expose_region(sensor, cache.filtered_, cv::Rect(0, begin, sensor.width, end - begin), exposure, noise_seed, image);
    });
    return;
  }
  const Composed c = compose(camera, X_WC, t_end, exposure, sensor.output, cache);
  // expose() in parts of rows (each pixel's DN depends on nothing but the pixel).
  parallel_rows(sensor.height, settings_.threads, [&](int begin, int end) {
    expose_region(sensor, *c.background, cv::Rect(0, begin, sensor.width, end - begin), exposure, noise_seed, image);
  });
  if (c.dirty.area() > 0) expose_region(sensor, cache.radiance_, c.dirty, exposure, noise_seed, image);
}

}  // namespace saccade::model::scene
