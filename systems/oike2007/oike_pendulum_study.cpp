// Runs, release variation, aggregation and sweep of the pendulum study; see oike_pendulum_study.hpp.
#include "systems/oike2007/oike_pendulum_study.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "systems/run_statistics.hpp"

namespace saccade::systems::oike2007 {

using model::config::ConfigNode;

ReleaseVariation ReleaseVariation::from_yaml(const ConfigNode& node) {
  ReleaseVariation v;
  v.enabled = true;
  v.seed = node.get_or<std::uint64_t>("seed", v.seed);
  v.theta0 = node.get_or_in("theta0", 0.0, 0.0, 0.5);
  v.phase = node.get_or_in("phase", 0.0, 0.0, 1.0);
  return v;
}

Release draw_release(const ReleaseVariation& v, int run) {
  if (!v.enabled) return {};
  std::seed_seq seq{static_cast<std::uint32_t>(v.seed), static_cast<std::uint32_t>(v.seed >> 32),
                    static_cast<std::uint32_t>(run), 0x72656cu /* "rel" */};
  std::mt19937_64 gen(seq);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double z = n01(gen), u = u01(gen);
  return {v.theta0 * z, v.phase * u};
}

namespace {
nlohmann::json aggregate(const std::vector<const nlohmann::json*>& runs, const std::string& where) {
  const nlohmann::json& first = *runs.front();
  if (first.is_number()) {
    std::vector<double> x;
    for (const auto* r : runs) {
      if (!r->is_number()) throw std::invalid_argument("aggregate_runs: " + where + " is not a number in every run");
      x.push_back(r->get<double>());
    }
    return mean(x);
  }
  if (!first.is_object()) return first;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : first.items()) {
    std::vector<const nlohmann::json*> column;
    for (const auto* r : runs) {
      if (!r->contains(key)) throw std::invalid_argument("aggregate_runs: " + where + "." + key + " is missing in a run");
      column.push_back(&(*r)[key]);
    }
    out[key] = aggregate(column, where + "." + key);
    if (key == "avg_deg" && runs.size() >= 2) {
      std::vector<double> x;
      for (const auto* c : column) x.push_back(c->get<double>());
      if (const auto ci = mean_confidence_interval(x)) out["avg_deg_ci95"] = {ci->first, ci->second};
    }
  }
  return out;
}
}  // namespace

nlohmann::json aggregate_runs(const std::vector<nlohmann::json>& runs) {
  if (runs.empty()) throw std::invalid_argument("aggregate_runs: no runs");
  if (runs.size() == 1) return runs.front();
  std::vector<const nlohmann::json*> ptr;
  for (const auto& r : runs) ptr.push_back(&r);
  return aggregate(ptr, "figures");
}

namespace {
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}
}  // namespace

SweepSpec SweepSpec::from_yaml(const ConfigNode& node, const ConfigNode& root) {
  SweepSpec s;
  s.name = node.get<std::string>("name");
  if (s.name.empty() || s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
    node.fail("name", "must be a non-empty name of a-z, 0-9 and _ (it names sweep_<name>.csv)");
  }
  s.key = node.get<std::string>("key");
  s.values = node.get_list<double>("values");
  if (s.values.empty()) node.fail("values", "must list at least one value");
  const auto parts = split_key(s.key);
  if (parts.empty() || parts.front() == "sweep") node.fail("key", "must be a dotted key of the config outside sweep:");
  YAML::Node n = YAML::LoadFile(root.file());
  for (const auto& p : parts) {
    if (!n.IsMap() || !n[p]) node.fail("key", "'" + s.key + "' is not a key of this config (give its base value there)");
    n.reset(n[p]);
  }
  if (!n.IsScalar()) node.fail("key", "'" + s.key + "' must hold a number");
  return s;
}

model::config::ConfigDocument sweep_point_document(const std::string& file, const SweepSpec& sweep, double value) {
  YAML::Node doc = YAML::LoadFile(file);
  doc.remove("sweep");
  const auto parts = split_key(sweep.key);
  YAML::Node n = doc;
  for (size_t i = 0; i + 1 < parts.size(); ++i) n.reset(n[parts[i]]);
  n[parts.back()] = value;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << doc;
  return model::config::ConfigDocument::load_string(e.c_str(), file);
}

double method2_worst_from(const std::vector<double>& values, const std::vector<double>& m1, const std::vector<double>& m2,
                          const std::vector<double>& m3) {
  double from = std::numeric_limits<double>::quiet_NaN();
  for (size_t k = values.size(); k-- > 0;) {
    if (!(m2[k] > m1[k] && m2[k] > m3[k])) break;
    from = values[k];
  }
  return from;
}

}  // namespace saccade::systems::oike2007
