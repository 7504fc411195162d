// Validation happens here, once, so a config error names the camera before any thread starts;
// CameraRenderBlock's own checks are reused by building one per camera and discarding it.
#include "hw/sim/simulated_world.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace saccade::hw::sim {

SimulatedWorld::SimulatedWorld(std::shared_ptr<const model::scene::SceneRenderer> renderer, std::vector<SimCamera> cameras,
                               Nanoseconds epoch)
    : renderer_(std::move(renderer)), cameras_(std::move(cameras)), epoch_(epoch.count()) {
  if (!renderer_) throw std::invalid_argument("simulated world: renderer is null");
  if (cameras_.empty()) throw std::invalid_argument("simulated world: no cameras");
  for (size_t i = 0; i < cameras_.size(); ++i) {
    const SimCamera& c = cameras_[i];
    if (c.name.empty()) throw std::invalid_argument(fmt::format("simulated world: camera {} has no name", i));
    for (size_t j = 0; j < i; ++j) {
      if (cameras_[j].name == c.name) throw std::invalid_argument(fmt::format("simulated world: camera '{}' listed twice", c.name));
    }
    if (!c.head) throw std::invalid_argument(fmt::format("simulated world: camera '{}' has no camera head", c.name));
    if (!c.platform) throw std::invalid_argument(fmt::format("simulated world: camera '{}' has no platform angles", c.name));
    if (c.lens && !c.render.zoom_focus_inputs) {
      throw std::invalid_argument(fmt::format("simulated world: camera '{}' has a zoom lens but no zoom/focus render inputs", c.name));
    }
    if (!c.lens && c.render.zoom_focus_inputs) {
      throw std::invalid_argument(fmt::format("simulated world: camera '{}' takes zoom/focus inputs but has no lens", c.name));
    }
    if (c.response.has_value() != c.render.gains_input) {
      throw std::invalid_argument(fmt::format("simulated world: camera '{}': a gains input needs the camera's auto exposure "
                                              "(response), and a response a gains input",
                                              c.name));
    }
    try {
      if (c.response) (void)model::imperfections::CameraAutoExposure(*c.response);
      const model::scene::CameraRenderBlock check(renderer_, c.head, c.render);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("simulated world: camera '{}': {}", c.name, e.what()));
    }
  }
}

const SimCamera* SimulatedWorld::find(std::string_view name) const {
  for (const SimCamera& c : cameras_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::optional<Eigen::Vector2d> SimulatedWorld::true_target_pixel(const SimCamera& camera, double s, size_t target) const {
  const auto& targets = renderer_->scene().targets;
  if (target >= targets.size()) return std::nullopt;
  const Eigen::Vector3d p_W = targets[target].trajectory->at(s).p_W;
  const PlatformAngles q = camera.platform->angles();
  const Eigen::Isometry3d X_WC = camera.head->X_WC(camera.render.camera_number, q.pan, q.tilt);
  return camera.head->camera(camera.render.camera_number).intrinsics.project(X_WC.inverse() * p_W);
}

std::string SimulatedWorld::camera_names() const {
  std::string out;
  for (const SimCamera& c : cameras_) out += (out.empty() ? "" : ", ") + c.name;
  return out;
}

}  // namespace saccade::hw::sim
