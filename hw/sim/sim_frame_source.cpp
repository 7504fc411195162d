// The render thread owns the back slot of the triple buffer and the render block's inputs;
// the real-time reader touches only the front slot (NewestFrameBuffer's contract).
#include "hw/sim/sim_frame_source.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "model/imperfections/camera_auto_exposure.hpp"
#include "model/imperfections/frame_latency_line.hpp"

namespace saccade::hw::sim {

SimFrameSource::SimFrameSource(std::string name, std::shared_ptr<const SimulatedWorld> world, std::string camera,
                               const TimeSource& clock)
    : FrameSource(std::move(name)), world_(std::move(world)), camera_(std::move(camera)), clock_(clock) {
  if (!world_) throw std::invalid_argument("sim:" + camera_ + ": no simulated world (a run needs a `world:` section)");
  if (camera_.empty()) throw std::invalid_argument("sim: camera name is empty");
}

SimFrameSource::~SimFrameSource() { stop_thread(); }

Status SimFrameSource::fail(std::string message) {
  error_ = "sim:" + camera_ + ": " + std::move(message);
  return Status::error(error_);
}

Status SimFrameSource::on_configure() {
  cam_ = world_->find(camera_);
  if (!cam_) return fail(fmt::format("no camera '{}' in the simulated world (has: {})", camera_, world_->camera_names()));
  block_.emplace(world_->renderer(), cam_->head, cam_->render);
  const model::PortSpec& out = block_->output_ports()[model::scene::CameraRenderBlock::kFrameOutput];
  settings_.width = out.frame.cols;
  settings_.height = out.frame.rows;
  settings_.cv_type = out.frame.type;
  settings_.fps = 1.0 / cam_->render.frame_period;
  frame_period_ = from_seconds(cam_->render.frame_period);
  if (frame_period_.count() <= 0) return fail("frame period below 1 ns");
  settings_.fourcc = "sim";
  settings_.buffers = 3;
  settings_.exposure_s = cam_->render.exposure;
  frames_.allocate(settings_.height, settings_.width, settings_.cv_type);
  return Status::success();
}

Nanoseconds SimFrameSource::due_time(std::uint64_t n) const {
  // The frame period in whole nanoseconds, as the fixed-rate loop rounds its period: a camera
  // at the loop's rate then has its frames due exactly at the loop's deadlines (1/30 s would
  // otherwise put frame n up to n/3 ns after deadline n, one frame late on a lockstep clock).
  return t0_ + static_cast<std::int64_t>(n) * frame_period_;
}

std::uint64_t SimFrameSource::newest_due(Nanoseconds t) const {
  if (t < t0_) return 0;
  return static_cast<std::uint64_t>((t - t0_).count() / frame_period_.count());
}

Status SimFrameSource::on_activate() {
  t0_ = clock_.now();
  rendered_ = 0;
  render_cpu_ns_ = 0;
  last_sequence_ = -1;
  failed_ = false;
  frames_.discard_unread();  // the thread is parked: a frame of the last activation goes
  {
    const std::lock_guard lock(control_mutex_);
    ++generation_;
    parked_ = false;
    const std::lock_guard rendered_lock(rendered_mutex_);
    running_ = true;
  }
  control_cv_.notify_all();
  if (!thread_.joinable()) thread_ = std::thread([this] { worker(); });
  return Status::success();
}

// One thread for the source's lifetime: it renders while the source is active and parks in
// between, so a restart after a safe stop (deactivate, activate) reuses the thread and the
// renderer's per-thread buffers instead of freeing them and allocating them again (which, over
// the soak's restarts, fragmented the heap: docs/soak.md).
void SimFrameSource::worker() {
  // Lowering one's own priority is always permitted; a failure only leaves it unchanged.
  const auto tid = static_cast<id_t>(::gettid());
  errno = 0;
  const int nice = ::getpriority(PRIO_PROCESS, tid);
  if (errno == 0) (void)::setpriority(PRIO_PROCESS, tid, std::min(nice + kRenderNice, 19));
  std::uint64_t served = 0;
  for (;;) {
    {
      std::unique_lock lock(control_mutex_);
      parked_ = true;
      control_cv_.notify_all();
      control_cv_.wait(lock, [&] { return exit_ || generation_ != served; });
      if (exit_) return;
      served = generation_;
      parked_ = false;
    }
    render_loop();
  }
}

namespace {
/// The calling thread's CPU time, ns (CLOCK_THREAD_CPUTIME_ID: a vDSO call, no allocation).
std::int64_t thread_cpu_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

void SimFrameSource::render_loop() {
  // The state the unit and the lens report at the render instant, and the render block's
  // inputs (the same values, or through the frame latency line those of N frames ago). Allocated
  // once per activation, before the first frame.
  const bool lens = cam_->lens != nullptr;
  const size_t pose_ports = lens ? 4 : 2;  // angles, rates[, focal_length, focus_distance]
  std::array<model::PortValue, 4> now{model::PortValue{Eigen::VectorXd::Zero(2), {}}, model::PortValue{Eigen::VectorXd::Zero(2), {}},
                                      model::PortValue{Eigen::VectorXd::Zero(1), {}}, model::PortValue{Eigen::VectorXd::Zero(1), {}}};
  std::array<model::PortValue, 4> delayed = now;
  std::array<const model::PortValue*, 4> now_inputs{&now[0], &now[1], &now[2], &now[3]};
  const model::InputPorts u_now(std::span<const model::PortValue* const>(now_inputs.data(), pose_ports));
  model::OutputPorts y_delayed(std::span<model::PortValue>(delayed.data(), pose_ports));

  std::optional<model::imperfections::FrameLatencyLine> latency_line;
  model::BlockState line_state;
  Eigen::VectorXd line_next;
  if (cam_->render.latency > 0.0) {
    model::imperfections::FrameLatencyLineParams lp;
    lp.ports = {{"angles", 2, "rad"}, {"rates", 2, "rad/s"}};
    if (lens) {
      lp.ports.push_back({"focal_length", 1, "m"});
      lp.ports.push_back({"focus_distance", 1, "m"});
    }
    lp.latency = cam_->render.latency;
    lp.frame_period = cam_->render.frame_period;
    latency_line.emplace(lp);
    line_state = latency_line->initial_state();
    line_next = line_state.xd;
  }
  const std::array<model::PortValue, 4>& pose = latency_line ? delayed : now;

  std::optional<model::imperfections::CameraAutoExposure> response;
  model::BlockState response_state;
  Eigen::VectorXd response_next;
  model::PortValue gains{Eigen::VectorXd::Ones(3), {}}, metered;
  const model::PortValue* metered_input[1] = {&metered};
  const model::InputPorts u_metered(std::span<const model::PortValue* const>(metered_input, 1));
  if (cam_->response) {
    response.emplace(*cam_->response);
    response_state = response->initial_state();
    response_next = response_state.xd;
  }

  std::vector<const model::PortValue*> render_inputs;
  for (size_t i = 0; i < pose_ports; ++i) render_inputs.push_back(&pose[i]);
  if (response) render_inputs.push_back(&gains);  // CameraRenderBlock::gains_input_index()
  const model::InputPorts u(std::span<const model::PortValue* const>(render_inputs.data(), render_inputs.size()));
  model::PortValue output;
  const model::BlockState x;
  std::uint64_t next = 0;
  try {
    while (running_.load(std::memory_order_relaxed)) {
      const Nanoseconds now_t = clock_.now();
      const Nanoseconds due = due_time(next);
      if (now_t < due) {
        clock_.wait_until(due, kMaxPoll);
        continue;
      }
      const std::uint64_t n = std::max(newest_due(now_t), next);
      const Nanoseconds t_n = due_time(n);
      const double s_n = world_->scene_time(t_n);
      const PlatformAngles a = cam_->platform->angles();
      now[0].vector << a.pan, a.tilt;
      now[1].vector << a.pan_rate, a.tilt_rate;
      if (lens) {
        const LensState l = cam_->lens->lens();
        now[2].vector[0] = l.focal_length;
        now[3].vector[0] = l.focus_distance;
      }
      if (latency_line) {
        // The frames skipped since the last render step the line too (with the state sampled
        // now, the only one the thread has), so it stays N due frames long.
        for (std::uint64_t k = next; k < n; ++k) {
          latency_line->update(s_n, line_state, u_now, line_next);
          line_state.xd.swap(line_next);
        }
        latency_line->output(s_n, line_state, u_now, y_delayed);
        latency_line->update(s_n, line_state, u_now, line_next);
        line_state.xd.swap(line_next);
      }
      if (response) gains.vector = model::imperfections::CameraAutoExposure::gains_of(response_state.xd);
      camera::Frame& f = frames_.back();
      output.frame = f.image;  // render into the slot (same size and type: no reallocation)
      model::OutputPorts y(std::span<model::PortValue>(&output, 1));
      const std::int64_t cpu_before = thread_cpu_ns();
      block_->output(s_n, x, u, y);
      if (output.frame.data != f.image.data) output.frame.copyTo(f.image);
      if (response) {
        // The camera meters the frame it output and sets the next one's gains.
        metered.frame = f.image;
        response->update(s_n, response_state, u_metered, response_next);
        response_state.xd.swap(response_next);
      }
      render_cpu_ns_.fetch_add(thread_cpu_ns() - cpu_before, std::memory_order_relaxed);
      f.time = t_n;
      f.device_time = t_n - t0_;
      f.sequence = n;
      f.device_frame_id = n;
      frames_.publish();
      next = n + 1;
      {
        const std::lock_guard lock(rendered_mutex_);
        last_sequence_.store(static_cast<long long>(n));
        rendered_.fetch_add(1);
      }
      rendered_cv_.notify_all();
    }
  } catch (const std::exception& e) {
    render_error_ = "sim:" + camera_ + ": render failed: " + e.what();
    {
      const std::lock_guard lock(rendered_mutex_);
      failed_.store(true, std::memory_order_release);
    }
    rendered_cv_.notify_all();
  }
}

void SimFrameSource::wait_ready(Nanoseconds t) {
  if (!running_.load() || t < t0_) return;
  const auto n = static_cast<long long>(newest_due(t));
  // In lockstep the world waits for its frame however slow the renderer is. A slow render is
  // not a dead simulator: under ASan on a loaded machine the first frame set of a Zhao run
  // (whose first render also prepares each camera's textures) took longer than the devices'
  // 5 s settle bound, cycle 0 then read no frame set (one device error) and its command came
  // from the held initial values, so two runs of one config differed. A render thread that
  // died has set failed_ or stopped running, which ends the wait.
  std::unique_lock lock(rendered_mutex_);
  rendered_cv_.wait_for(lock, kRenderStall, [&] {
    return last_sequence_.load() >= n || failed_.load() || !running_.load();
  });
}

void SimFrameSource::park() {
  {
    const std::lock_guard lock(rendered_mutex_);
    running_ = false;
  }
  rendered_cv_.notify_all();
  std::unique_lock lock(control_mutex_);
  control_cv_.wait(lock, [&] { return parked_ || !thread_.joinable(); });
}

void SimFrameSource::stop_thread() {
  {
    const std::lock_guard lock(control_mutex_);
    exit_ = true;
    const std::lock_guard rendered_lock(rendered_mutex_);
    running_ = false;
  }
  control_cv_.notify_all();
  rendered_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

Status SimFrameSource::on_read(camera::Frame& out) {
  if (!frames_.take()) {
    if (failed_.load(std::memory_order_acquire)) return Status::deactivate(render_error_);
    return Status::error(camera::kNoNewFrame);
  }
  camera::hand_out(frames_.front(), out);
  return Status::success();
}

Status SimFrameSource::on_deactivate() {
  park();
  return Status::success();
}

Status SimFrameSource::on_cleanup() {
  block_.reset();
  return Status::success();
}

Status SimFrameSource::on_reset() {
  park();
  block_.reset();
  return Status::success();
}

}  // namespace saccade::hw::sim
