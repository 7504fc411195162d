// Monte Carlo sampling, sharding, summaries and merging; see monte_carlo.hpp.
#include "verification/monte_carlo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "model/config/input_limits.hpp"

namespace saccade::verification {
namespace {

using model::config::ConfigDocument;
using model::config::ConfigNode;

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double number_from(const nlohmann::json& j, const std::string& source) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw std::invalid_argument(source + ": expected a number, \"inf\", \"-inf\" or \"nan\", got " + j.dump());
}

/// numpy's linear percentile of sorted values (non-NaN).
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = (static_cast<double>(sorted.size()) - 1.0) * p / 100.0;
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  if (frac == 0.0 || sorted[lo] == sorted[hi]) return sorted[lo];
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

}  // namespace

Eigen::MatrixXd covariance_factor(const Eigen::MatrixXd& sigma) {
  Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma);
  const Eigen::VectorXd d = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * d.asDiagonal();
}

Eigen::VectorXd draw_from(const ParameterCovariance& c, const Eigen::VectorXd& z) {
  if (z.size() != c.mean.size() || c.covariance.rows() != c.mean.size() || c.covariance.cols() != c.mean.size()) {
    throw std::invalid_argument(fmt::format("draw_from: {} normals for {} parameters", z.size(), c.mean.size()));
  }
  return c.mean + covariance_factor(c.covariance) * z;
}

ParameterCovariance read_parameter_covariance(const ConfigNode& root) {
  ParameterCovariance c;
  c.names = root.get_list<std::string>("parameters");
  (void)root.get_or<std::string>("description", "");
  const auto n = static_cast<Eigen::Index>(c.names.size());
  if (root.has("units")) {
    c.units = root.get_list<std::string>("units");
    if (static_cast<Eigen::Index>(c.units.size()) != n) root.fail("units", fmt::format("must give one unit per parameter ({})", n));
  }
  if (n == 0) root.fail("parameters", "must name at least one parameter");
  std::set<std::string> unique(c.names.begin(), c.names.end());
  if (static_cast<Eigen::Index>(unique.size()) != n) root.fail("parameters", "names a parameter twice");
  const std::vector<double> mean = root.get_numbers("mean", c.names.size());
  const std::vector<double> cov = root.get_numbers("covariance", c.names.size() * c.names.size());
  c.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), n);
  c.covariance = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(cov.data(), n, n);
  if (!c.mean.allFinite()) root.fail("mean", "must be finite");
  if (!c.covariance.allFinite()) root.fail("covariance", "must be finite");
  const double scale = std::max(c.covariance.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  if ((c.covariance - c.covariance.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    root.fail("covariance", "must be symmetric");
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c.covariance).eigenvalues();
  if (eig.minCoeff() < -1e-12 * eig.cwiseAbs().maxCoeff())
    root.fail("covariance", fmt::format("must be positive semi-definite (eigenvalue {:g})", eig.minCoeff()));
  return c;
}

namespace {
ParameterCovariance parameter_covariance_of(const ConfigDocument& doc) {
  ParameterCovariance c = read_parameter_covariance(doc.root());
  doc.check_all_used();
  return c;
}
}  // namespace

ParameterCovariance load_parameter_covariance(const std::string& path) {
  return parameter_covariance_of(ConfigDocument::load_file(path));
}

ParameterCovariance parse_parameter_covariance(const std::string& text, const std::string& name) {
  return parameter_covariance_of(ConfigDocument::load_string(text, name));
}

MonteCarloSpec read_monte_carlo_spec(const ConfigNode& node) {
  MonteCarloSpec s;
  s.samples = node.get<int>("samples");
  (void)node.check_in("samples", s.samples, 1, model::config::kMaxMonteCarloSamples);
  const auto seed = node.get_or<long long>("seed", 1);
  if (seed < 0) node.fail("seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  std::set<std::string> names;
  if (node.has("covariance")) {
    const std::filesystem::path p(node.get<std::string>("covariance"));
    s.covariance_source = node.resolve_path(p.string());
    s.covariance = load_parameter_covariance(s.covariance_source);
    names.insert(s.covariance->names.begin(), s.covariance->names.end());
  }
  if (const auto params = node.optional_child("parameters")) {
    for (const std::string& name : params->keys()) {
      const ConfigNode p = params->child(name);
      if (!names.insert(name).second) params->fail(name, "is sampled twice (also in the covariance?)");
      const auto kind = p.get<std::string>("distribution");
      if (kind == "uniform") {
        const double lo = p.get<double>("min"), hi = p.get<double>("max");
        if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi)) p.fail("max", "must be finite and > min");
        s.ranges.push_back({name, Distribution::kUniform, lo, hi});
      } else if (kind == "normal") {
        const double mean = p.get<double>("mean"), sd = p.get<double>("sd");
        if (!std::isfinite(mean)) p.fail("mean", "must be finite");
        if (!(std::isfinite(sd) && sd > 0.0)) p.fail("sd", "must be finite and > 0");
        s.ranges.push_back({name, Distribution::kNormal, mean, sd});
      } else {
        p.fail("distribution", "must be 'uniform' or 'normal', got '" + kind + "'");
      }
    }
  }
  if (names.empty()) node.fail("parameters", "is missing: give parameters and/or a covariance file to sample");
  return s;
}

ParameterSample draw_sample(const MonteCarloSpec& spec, int index) {
  if (index < 0 || index >= spec.samples)
    throw std::invalid_argument(fmt::format("draw_sample: index {} outside 0..{}", index, spec.samples - 1));
  std::seed_seq seq{static_cast<std::uint32_t>(spec.seed & 0xffffffffu), static_cast<std::uint32_t>(spec.seed >> 32),
                    static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(seq);
  ParameterSample out;
  if (spec.covariance) {
    const ParameterCovariance& c = *spec.covariance;
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::VectorXd z(c.mean.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = normal(rng);
    const Eigen::VectorXd x = draw_from(c, z);
    for (size_t i = 0; i < c.names.size(); ++i) out[c.names[i]] = x(static_cast<Eigen::Index>(i));
  }
  for (const ParameterRange& r : spec.ranges) {
    if (r.distribution == Distribution::kUniform) {
      out[r.name] = std::uniform_real_distribution<double>(r.a, r.b)(rng);
    } else {
      out[r.name] = std::normal_distribution<double>(r.a, r.b)(rng);
    }
  }
  return out;
}

std::pair<nlohmann::json, std::filesystem::path> read_shard_document(const std::string& path, const std::string& file_name) {
  std::filesystem::path p(path);
  if (std::filesystem::is_directory(p)) p /= file_name;
  std::ifstream file(p);
  if (!file) throw std::runtime_error(p.string() + ": cannot open the file");
  try {
    return {nlohmann::json::parse(file), p};
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(p.string() + ": invalid JSON: " + e.what());
  }
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s{-1, 0};
  try {
    size_t used_k = 0, used_n = 0;
    if (slash != std::string::npos) {
      s.index = std::stoi(text.substr(0, slash), &used_k);
      s.count = std::stoi(text.substr(slash + 1), &used_n);
      if (used_k != slash || used_n != text.size() - slash - 1) s.count = 0;
    }
  } catch (const std::exception&) {
    s.count = 0;
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument("--shard '" + text + "': expected k/N with 0 <= k < N (e.g. 0/4)");
  return s;
}

std::pair<int, int> shard_range(int samples, Shard shard) {
  const auto s = static_cast<long long>(samples);
  return {static_cast<int>(shard.index * s / shard.count), static_cast<int>((shard.index + 1) * s / shard.count)};
}

MonteCarloRun run_monte_carlo(const MonteCarloSpec& spec, const std::vector<SpecLine>& lines,
                              const SampleEvaluator& evaluate, Shard shard, int jobs) {
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw std::invalid_argument(fmt::format("run_monte_carlo: bad shard {}/{}", shard.index, shard.count));
  if (spec.samples < 1) throw std::invalid_argument("run_monte_carlo: samples must be >= 1");
  MonteCarloRun run;
  run.samples = spec.samples;
  run.seed = spec.seed;
  run.shard = shard;
  for (const SpecLine& l : lines) run.spec.push_back(l.text);
  for (const auto& [name, value] : draw_sample(spec, 0)) run.parameters.push_back(name);
  // Named ints, not a structured binding: the worker lambdas capture them, which clang 14 (the
  // fuzz build's compiler) does not allow for bindings.
  const std::pair<int, int> range = shard_range(spec.samples, shard);
  const int begin = range.first, end = range.second;
  run.results.resize(static_cast<size_t>(end - begin));

  std::atomic<int> next{begin};
  auto worker = [&] {
    for (int i = next++; i < end; i = next++) {
      SampleResult r;
      r.index = i;
      r.parameters = draw_sample(spec, i);
      try {
        r.metrics = evaluate(r.parameters);
        for (const SpecResult& s : check_spec(lines, r.metrics))
          if (!s.passed) r.failed_lines.push_back(s.line.text);
        r.passed = r.failed_lines.empty();
      } catch (const std::exception& e) {
        r.metrics.clear();
        r.error = e.what();
        r.passed = false;
      }
      run.results[static_cast<size_t>(i - begin)] = std::move(r);
    }
  };
  const int threads = std::max(1, std::min(jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency()),
                                           end - begin));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return run;
}

MonteCarloSummary summarise(const MonteCarloRun& run) {
  MonteCarloSummary s;
  s.samples = static_cast<int>(run.results.size());
  for (const std::string& line : run.spec) s.failures[line] = 0;
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, int> nans;
  for (const SampleResult& r : run.results) {
    if (r.passed) ++s.passed;
    if (!r.error.empty()) ++s.errors;
    for (const std::string& line : r.failed_lines) ++s.failures[line];
    for (const auto& [metric, v] : r.metrics) {
      if (std::isnan(v)) {
        ++nans[metric];
        values[metric];
      } else {
        values[metric].push_back(v);
      }
    }
  }
  s.fraction_passing = s.samples > 0 ? static_cast<double>(s.passed) / s.samples : 0.0;
  for (auto& [metric, v] : values) {
    std::sort(v.begin(), v.end());
    MetricDistribution d;
    d.metric = metric;
    d.count = static_cast<int>(v.size());
    d.nan_count = nans[metric];
    d.min = v.empty() ? std::numeric_limits<double>::quiet_NaN() : v.front();
    d.max = v.empty() ? std::numeric_limits<double>::quiet_NaN() : v.back();
    d.p05 = percentile(v, 5.0);
    d.p50 = percentile(v, 50.0);
    d.p95 = percentile(v, 95.0);
    double sum = 0.0;
    int finite = 0;
    for (double x : v)
      if (std::isfinite(x)) sum += x, ++finite;
    d.mean = finite > 0 ? sum / finite : std::numeric_limits<double>::quiet_NaN();
    s.metrics.push_back(d);
  }
  return s;
}

SpecResult fraction_passing_line(double minimum, const MonteCarloSummary& summary) {
  const SpecLine line{"monte_carlo.fraction_passing", Comparison::kGreaterEqual, minimum,
                      fmt::format("monte_carlo.fraction_passing: >= {:g}", minimum)};
  return {line, summary.fraction_passing, summary.fraction_passing >= minimum};
}

nlohmann::json to_json(const MonteCarloSummary& s) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const MetricDistribution& d : s.metrics)
    metrics[d.metric] = {{"count", d.count}, {"nan_count", d.nan_count}, {"min", number(d.min)},
                         {"p05", number(d.p05)}, {"p50", number(d.p50)},    {"p95", number(d.p95)},
                         {"max", number(d.max)},  {"mean", number(d.mean)}};
  return {{"samples", s.samples},
          {"passed", s.passed},
          {"fraction_passing", s.fraction_passing},
          {"errors", s.errors},
          {"failures", s.failures},
          {"metrics", metrics}};
}

nlohmann::json to_json(const MonteCarloRun& run) {
  nlohmann::json results = nlohmann::json::array();
  for (const SampleResult& r : run.results) {
    nlohmann::json params = nlohmann::json::object(), metrics = nlohmann::json::object();
    for (const auto& [k, v] : r.parameters) params[k] = number(v);
    for (const auto& [k, v] : r.metrics) metrics[k] = number(v);
    results.push_back({{"index", r.index},
                       {"parameters", params},
                       {"metrics", metrics},
                       {"passed", r.passed},
                       {"failed_lines", r.failed_lines},
                       {"error", r.error}});
  }
  return {{"samples", run.samples},
          {"seed", run.seed},
          {"shard", {{"index", run.shard.index}, {"count", run.shard.count}}},
          {"spec", run.spec},
          {"parameters", run.parameters},
          {"summary", to_json(summarise(run))},
          {"results", results}};
}

MonteCarloRun monte_carlo_run_from_json(const nlohmann::json& doc, const std::string& source) {
  try {
    MonteCarloRun run;
    run.samples = doc.at("samples").get<int>();
    run.seed = doc.at("seed").get<std::uint64_t>();
    run.shard = {doc.at("shard").at("index").get<int>(), doc.at("shard").at("count").get<int>()};
    run.spec = doc.at("spec").get<std::vector<std::string>>();
    run.parameters = doc.at("parameters").get<std::vector<std::string>>();
    for (const auto& j : doc.at("results")) {
      SampleResult r;
      r.index = j.at("index").get<int>();
      for (const auto& [k, v] : j.at("parameters").items()) r.parameters[k] = number_from(v, source);
      for (const auto& [k, v] : j.at("metrics").items()) r.metrics[k] = number_from(v, source);
      r.passed = j.at("passed").get<bool>();
      r.failed_lines = j.at("failed_lines").get<std::vector<std::string>>();
      r.error = j.at("error").get<std::string>();
      run.results.push_back(std::move(r));
    }
    return run;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(source + ": not a Monte Carlo result (monte_carlo.json): " + e.what());
  }
}

MonteCarloRun merge_runs(const std::vector<MonteCarloRun>& shards) {
  if (shards.empty()) throw std::invalid_argument("merge: no shard outputs given");
  const MonteCarloRun& first = shards.front();
  MonteCarloRun out;
  out.samples = first.samples;
  out.seed = first.seed;
  out.spec = first.spec;
  out.parameters = first.parameters;
  for (size_t k = 0; k < shards.size(); ++k) {
    const MonteCarloRun& s = shards[k];
    if (s.samples != first.samples || s.seed != first.seed || s.spec != first.spec || s.parameters != first.parameters)
      throw std::invalid_argument(fmt::format(
          "merge: shard output {} (shard {}/{}) comes from a different sweep (samples, seed, spec or parameters "
          "differ from the first)", k + 1, s.shard.index, s.shard.count));
    out.results.insert(out.results.end(), s.results.begin(), s.results.end());
  }
  std::sort(out.results.begin(), out.results.end(),
            [](const SampleResult& a, const SampleResult& b) { return a.index < b.index; });
  std::string repeated, missing;
  int expected = 0;
  for (size_t i = 0; i < out.results.size(); ++i) {
    const int idx = out.results[i].index;
    if (idx < expected) {
      repeated += (repeated.empty() ? "" : ", ") + std::to_string(idx);
      continue;
    }
    for (; expected < idx && expected < out.samples; ++expected) missing += (missing.empty() ? "" : ", ") + std::to_string(expected);
    expected = idx + 1;
  }
  for (; expected < out.samples; ++expected) missing += (missing.empty() ? "" : ", ") + std::to_string(expected);
  if (!repeated.empty()) throw std::invalid_argument("merge: samples given more than once: " + repeated);
  if (!missing.empty()) throw std::invalid_argument("merge: samples missing (a shard not given?): " + missing);
  if (!out.results.empty() && out.results.back().index >= out.samples)
    throw std::invalid_argument("merge: sample index beyond samples");
  return out;
}

}  // namespace saccade::verification
