// Replies follow the manual's examples: "<echo> * <value>" in terse mode and "* <sentence>"
// in verbose mode, so both reply styles reach the driver's parser through the real tty.
#include "hw/devsim/ptu_simulator.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "model/imperfections/backlash.hpp"

namespace saccade::hw::devsim {

PtuSimulator::PtuSimulator(PtuSimConfig config)
    : config_(std::move(config)),
      pan_{'P', config_.pan_resolution, config_.pan_min, config_.pan_max, config_.accel},
      tilt_{'T', config_.tilt_resolution, config_.tilt_min, config_.tilt_max, config_.accel},
      echo_(config_.echo),
      verbose_(config_.verbose) {
  start();
}

PtuSimulator::~PtuSimulator() { stop(); }

double PtuSimulator::pan_position() const { std::lock_guard l(mutex_); return pan_.pos; }
double PtuSimulator::tilt_position() const { std::lock_guard l(mutex_); return tilt_.pos; }
double PtuSimulator::pan_speed() const { std::lock_guard l(mutex_); return pan_.speed; }
double PtuSimulator::tilt_speed() const { std::lock_guard l(mutex_); return tilt_.speed; }
bool PtuSimulator::echo() const { std::lock_guard l(mutex_); return echo_; }
bool PtuSimulator::verbose() const { std::lock_guard l(mutex_); return verbose_; }
bool PtuSimulator::velocity_mode() const { std::lock_guard l(mutex_); return velocity_; }
int PtuSimulator::halts() const { std::lock_guard l(mutex_); return halts_; }
double PtuSimulator::pan_acceleration() const { std::lock_guard l(mutex_); return pan_.accel; }
double PtuSimulator::tilt_acceleration() const { std::lock_guard l(mutex_); return tilt_.accel; }

double PtuSimulator::pan_load() const { std::lock_guard l(mutex_); return pan_.load; }
double PtuSimulator::tilt_load() const { std::lock_guard l(mutex_); return tilt_.load; }
double PtuSimulator::pan_load_speed() const { std::lock_guard l(mutex_); return pan_.load_speed; }
double PtuSimulator::tilt_load_speed() const { std::lock_guard l(mutex_); return tilt_.load_speed; }

void PtuSimulator::set_position(double pan, double tilt) {
  std::lock_guard l(mutex_);
  pan_.pos = pan_.target_pos = pan_.load = pan;
  tilt_.pos = tilt_.target_pos = tilt_.load = tilt;
  pan_.load_speed = tilt_.load_speed = 0.0;
}

void PtuSimulator::set_backlash(double pan_width, double tilt_width) {
  if (!(std::isfinite(pan_width) && pan_width >= 0.0) || !(std::isfinite(tilt_width) && tilt_width >= 0.0)) {
    throw std::invalid_argument("PtuSimulator: backlash must be finite and >= 0 positions");
  }
  std::lock_guard l(mutex_);
  pan_.play = pan_width;
  tilt_.play = tilt_width;
  for (Axis* a : {&pan_, &tilt_}) {
    a->load = a->pos;
    a->load_speed = 0.0;
  }
}

void PtuSimulator::step_load(Axis& a) {
  a.load_speed = model::imperfections::play_load_rate(a.load, a.pos, a.speed, a.play);
  a.load = model::imperfections::play_load_angle(a.load, a.pos, a.play);
}

std::size_t PtuSimulator::corrupt_index(std::span<const std::uint8_t> reply) const {
  // Hit the reply marker: the line becomes noise to the driver, as line noise on a real unit.
  for (std::size_t i = 0; i < reply.size(); ++i) {
    if (reply[i] == '*' || reply[i] == '!') return i;
  }
  return 0;
}

void PtuSimulator::on_bytes(std::span<const std::uint8_t> bytes) {
  for (auto b : bytes) {
    const char c = static_cast<char>(b);
    if (c == ' ' || c == '\r' || c == '\n') {
      if (!token_.empty()) execute(token_);
      token_.clear();
    } else if (token_.size() < 64) {
      token_.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    }
  }
}

void PtuSimulator::answer(const std::string& token, bool ok, const std::string& terse, const std::string& verbose) {
  std::string line = echo_ ? token + " " : std::string();
  line += ok ? "*" : "!";
  const std::string& text = verbose_ ? verbose : terse;
  if (!text.empty()) line += " " + text;
  line += eol();
  reply(line);
}

void PtuSimulator::execute(const std::string& token) {
  std::size_t k = 0;
  while (k < token.size() && std::isalpha(static_cast<unsigned char>(token[k]))) ++k;
  const std::string cmd = token.substr(0, k);
  const std::string arg = token.substr(k);
  char* end = nullptr;
  const long value = arg.empty() ? 0 : std::strtol(arg.c_str(), &end, 10);
  const bool has_arg = !arg.empty() && end != nullptr && *end == '\0';
  if (!arg.empty() && !has_arg) return answer(token, false, "Illegal argument", "Illegal command argument");

  auto num = [](double v) {
    std::string s = std::to_string(v);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  if (cmd == "ED" || cmd == "EE") {
    echo_ = cmd == "EE";
    return answer(token, true, "", "");
  }
  if (cmd == "FT" || cmd == "FV") {
    verbose_ = cmd == "FV";
    return answer(token, true, "", "");
  }
  if (cmd == "CV" || cmd == "CI") {
    velocity_ = cmd == "CV";
    pan_.target_speed = tilt_.target_speed = 0.0;
    return answer(token, true, "", "");
  }
  if (cmd == "H") {
    ++halts_;
    for (Axis* a : {&pan_, &tilt_}) {
      a->target_speed = 0.0;
      a->speed = 0.0;
      a->target_pos = a->pos;
    }
    return answer(token, true, "", "");
  }
  if (cmd == "A") return answer(token, true, "", "");
  if (cmd.size() != 2 || (cmd[0] != 'P' && cmd[0] != 'T')) return answer(token, false, "Illegal command", "Illegal command");
  Axis& a = cmd[0] == 'P' ? pan_ : tilt_;
  const std::string axis = cmd[0] == 'P' ? "Pan" : "Tilt";
  const char q = cmd[1];
  if (!has_arg) {
    switch (q) {
      case 'R': return answer(token, true, num(a.resolution), num(a.resolution) + " seconds arc per " + axis + " position");
      case 'N': return answer(token, true, std::to_string(a.min), "Minimum " + axis + " position is " + std::to_string(a.min));
      case 'X': return answer(token, true, std::to_string(a.max), "Maximum " + axis + " position is " + std::to_string(a.max));
      case 'U': return answer(token, true, std::to_string(config_.speed_max), "Maximum " + axis + " speed is " + std::to_string(config_.speed_max) + " positions/sec");
      case 'L': return answer(token, true, std::to_string(config_.speed_min), "Minimum " + axis + " speed is " + std::to_string(config_.speed_min) + " positions/sec");
      case 'A': return answer(token, true, num(a.accel), axis + " acceleration is " + num(a.accel) + " positions/sec^2");
      case 'P': {
        const long p = std::lround(a.pos);
        return answer(token, true, std::to_string(p), "Current " + axis + " position is " + std::to_string(p));
      }
      case 'S': {
        const long s = std::lround(velocity_ ? a.target_speed : a.ps);
        return answer(token, true, std::to_string(s), "Desired " + axis + " speed is " + std::to_string(s) + " positions/sec");
      }
      default: return answer(token, false, "Illegal command", "Illegal command");
    }
  }
  switch (q) {
    case 'A': {
      if (value <= 0) return answer(token, false, "", axis + " acceleration must be positive");
      a.accel = static_cast<double>(value);
      return answer(token, true, "", "");
    }
    case 'S': {
      const long mag = std::labs(value);
      if (mag > config_.speed_max) {
        return answer(token, false, "", axis + " speed cannot exceed " + std::to_string(config_.speed_max) + " positions/sec");
      }
      if (mag != 0 && mag < config_.speed_min) {
        return answer(token, false, "", "Motor speed cannot be less than " + std::to_string(config_.speed_min) + " pos/sec");
      }
      if (velocity_) {
        a.target_speed = static_cast<double>(value);
      } else {
        if (value < 0) return answer(token, false, "", "Negative speed in independent mode");
        a.ps = static_cast<double>(value);
      }
      return answer(token, true, "", "");
    }
    case 'P': {
      if (velocity_) return answer(token, false, "", "Position command in pure velocity mode");
      if (value > a.max) return answer(token, false, "", "Maximum allowable " + axis + " position is " + std::to_string(a.max));
      if (value < a.min) return answer(token, false, "", "Minimum allowable " + axis + " position is " + std::to_string(a.min));
      a.target_pos = static_cast<double>(value);
      return answer(token, true, "", "");
    }
    default: return answer(token, false, "Illegal command", "Illegal command");
  }
}

void PtuSimulator::freeze(bool frozen) {
  std::lock_guard l(mutex_);
  frozen_ = frozen;
}

void PtuSimulator::advance(double dt) {
  if (!banner_sent_) {
    banner_sent_ = true;
    if (!config_.banner.empty()) {
      const std::string b = config_.banner + eol();
      send_raw(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()));
    }
  }
  for (Axis* a : {&pan_, &tilt_}) {
    move(*a, dt);
    step_load(*a);
  }
}

void PtuSimulator::move(Axis& a, double dt) {
  if (frozen_) {
    a.speed = 0.0;
    return;
  }
  if (velocity_) {
    const double dv = a.accel * dt;
    const double err = a.target_speed - a.speed;
    a.speed += std::abs(err) <= dv ? err : std::copysign(dv, err);
  } else {
    const double err = a.target_pos - a.pos;
    const double step = a.ps * dt;
    a.speed = std::abs(err) <= step ? 0.0 : std::copysign(a.ps, err);
    a.pos += std::abs(err) <= step ? err : std::copysign(step, err);
    return;
  }
  a.pos += a.speed * dt;
  const bool over = a.pos > static_cast<double>(a.max), under = a.pos < static_cast<double>(a.min);
  if (over || under) {
    a.pos = static_cast<double>(over ? a.max : a.min);
    a.speed = a.target_speed = 0.0;
    const std::string ev = std::string("!") + a.letter + eol();
    send_raw(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(ev.data()), ev.size()));
  }
}

}  // namespace saccade::hw::devsim
