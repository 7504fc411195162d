// Monte Carlo robustness: plant parameters drawn from ranges (uniform / normal) or from an
// identification's covariance, every sample verified against the spec, and the distribution of
// the margins and the fraction passing reported. Sample i always gets the same draw, whatever
// the sharding or the number of threads, so a sweep splits into shards (`--shard k/N`, one per
// cluster array task) whose outputs merge into exactly the unsharded result.
//
// Seeding: sample i draws from std::mt19937_64 seeded with std::seed_seq{seed_lo, seed_hi, i}
// (the 64-bit seed split into 32-bit halves). Covariance parameters are drawn first (as
// mean + F z, F F^T = Sigma, z standard normal), then the ranges in the config's order.
// std::normal_distribution's algorithm is the standard library's: results are reproducible
// with the same library (libstdc++ here), not necessarily across libraries.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "model/config/yaml_config.hpp"
#include "verification/spec.hpp"

namespace saccade::verification {

enum class Distribution { kUniform, kNormal };

/// One independently drawn parameter: uniform on [a, b] (a < b) or normal with mean a and
/// standard deviation b (> 0).
struct ParameterRange {
  std::string name;
  Distribution distribution;
  double a;
  double b;
};

/// A multivariate normal over named parameters, as an identification writes it.
///
/// File format (YAML, read by load_parameter_covariance):
///   parameters: [resistance, torque_constant, viscous_friction]   # names, e.g. DcMotorParams fields
///   mean: [4.0, 0.02, 1.0e-3]                                     # SI units
///   covariance: [c11, c12, c13,                                   # row-major n x n,
///                c21, c22, c23,                                   # symmetric positive
///                c31, c32, c33]                                   # semi-definite
///   units: [ohm, N m/A, N m s/rad]                               # optional, one per parameter
///   description: "..."                                            # optional
struct ParameterCovariance {
  std::vector<std::string> names;
  std::vector<std::string> units;  ///< empty when the file gives none
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
};

/// Reads and checks such a mapping at `node` (a file's root, or a block inside a larger document
/// such as a calibration report); the caller checks the document's unused keys.
/// @throws model::config::ConfigError as load_parameter_covariance, naming `node`'s keys.
ParameterCovariance read_parameter_covariance(const model::config::ConfigNode& node);

/// F with F F^T = covariance: the Cholesky factor L when the covariance is positive definite,
/// else V sqrt(max(D, 0)) of its eigen decomposition (a semi-definite covariance, e.g. a
/// parameter held fixed).
[[nodiscard]] Eigen::MatrixXd covariance_factor(const Eigen::MatrixXd& covariance);

/// The draw mean + F z of `c` for the standard normal vector z (size n).
/// @throws std::invalid_argument if the sizes disagree.
[[nodiscard]] Eigen::VectorXd draw_from(const ParameterCovariance& c, const Eigen::VectorXd& z);

/// @throws model::config::ConfigError naming the file and key: unreadable, unknown keys,
///         sizes that disagree, repeated names, a covariance that is not symmetric (to 1e-12
///         relative) or has a negative eigenvalue below -1e-12 max|eigenvalue|.
ParameterCovariance load_parameter_covariance(const std::string& path);

/// The same checks on the text of such a file, `name` standing for the file in messages (so a
/// writer can refuse a file this loader would reject before writing it). @throws as above.
ParameterCovariance parse_parameter_covariance(const std::string& text, const std::string& name);

/// What to sample.
struct MonteCarloSpec {
  int samples = 100;                                ///< N >= 1
  std::uint64_t seed = 1;
  std::vector<ParameterRange> ranges;
  std::optional<ParameterCovariance> covariance;
  std::string covariance_source;                    ///< the covariance file, for the report
};

/// Reads a `monte_carlo:` mapping:
///   samples: 200
///   seed: 1
///   covariance: FILE            optional, relative to the config's folder
///   parameters:                 optional
///     load_inertia: {distribution: uniform, min: 5.0e-4, max: 8.0e-4}
///     resistance: {distribution: normal, mean: 4.0, sd: 0.2}
/// @throws model::config::ConfigError naming the file and key (bad numbers, an unknown
///         distribution, a name given twice or present in the covariance too, nothing to sample).
MonteCarloSpec read_monte_carlo_spec(const model::config::ConfigNode& node);

/// Named parameter values of one sample (ordered by name).
using ParameterSample = std::map<std::string, double>;

/// The parameters of sample `index` (0 <= index < samples; see the file comment).
/// @throws std::invalid_argument if index is out of range or the spec is inconsistent.
ParameterSample draw_sample(const MonteCarloSpec& spec, int index);

/// One slice of the samples: shard k of N (0 <= k < N) holds the indices
/// [floor(k S / N), floor((k + 1) S / N)).
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses "k/N". @throws std::invalid_argument quoting the text unless 0 <= k < N.
Shard parse_shard(const std::string& text);

/// One shard's output document for a merge: `path` itself, or `path`/`file_name` when `path` is
/// a folder (the merge commands take either). Returns the document and the file read.
/// @throws std::runtime_error "FILE: cannot open the file" or "FILE: invalid JSON: ...".
std::pair<nlohmann::json, std::filesystem::path> read_shard_document(const std::string& path, const std::string& file_name);

/// The slice's [begin, end) of S samples.
std::pair<int, int> shard_range(int samples, Shard shard);

/// What one sample gave.
struct SampleResult {
  int index = 0;
  ParameterSample parameters;
  std::map<std::string, double> metrics;  ///< empty when the evaluation failed
  std::vector<std::string> failed_lines;  ///< spec line texts that failed
  bool passed = false;
  std::string error;                      ///< evaluation error (the sample counts as failing)
};

/// Metrics of one sample from its parameters. Called concurrently from several threads: it
/// must not share mutable state between calls. A thrown std::exception marks the sample failed.
using SampleEvaluator = std::function<std::map<std::string, double>(const ParameterSample&)>;

/// A run (one shard, or the merged whole).
struct MonteCarloRun {
  int samples = 0;          ///< N of the whole sweep
  std::uint64_t seed = 0;
  Shard shard;
  std::vector<std::string> spec;        ///< spec line texts
  std::vector<std::string> parameters;  ///< sampled parameter names
  std::vector<SampleResult> results;    ///< in increasing index
};

/// Evaluates the shard's samples on `jobs` threads (0 = std::thread::hardware_concurrency())
/// and checks each against `lines`. Results do not depend on jobs.
/// @throws std::invalid_argument for a bad shard or spec.
MonteCarloRun run_monte_carlo(const MonteCarloSpec& spec, const std::vector<SpecLine>& lines,
                              const SampleEvaluator& evaluate, Shard shard = {}, int jobs = 0);

/// Distribution of one metric over the samples that have it: NaN values are counted apart;
/// percentiles interpolate linearly between order statistics (numpy's default, position
/// (n - 1) p / 100); the mean is over finite values (NaN if none).
struct MetricDistribution {
  std::string metric;
  int count = 0;      ///< samples with a non-NaN value
  int nan_count = 0;
  double min, p05, p50, p95, max, mean;
};

struct MonteCarloSummary {
  int samples = 0;
  int passed = 0;
  double fraction_passing = 0.0;
  int errors = 0;                          ///< samples whose evaluation threw
  std::map<std::string, int> failures;     ///< per spec line text
  std::vector<MetricDistribution> metrics; ///< by metric name
};

MonteCarloSummary summarise(const MonteCarloRun& run);

/// The sweep's own spec line "monte_carlo.fraction_passing: >= minimum" checked on `summary`.
SpecResult fraction_passing_line(double minimum, const MonteCarloSummary& summary);

/// The run as JSON: samples, seed, shard, spec, parameters, results (index, parameters,
/// metrics, passed, failed_lines, error) and summary. Non-finite numbers are written as the
/// strings "inf", "-inf", "nan"; finite ones round-trip exactly, so from_json(to_json(r)) == r.
nlohmann::json to_json(const MonteCarloRun& run);
nlohmann::json to_json(const MonteCarloSummary& summary);

/// @throws std::invalid_argument naming `source` when the document is not a run.
MonteCarloRun monte_carlo_run_from_json(const nlohmann::json& doc, const std::string& source);

/// Merges shard runs into the whole sweep (shard 0/1): they must agree on samples, seed, spec
/// and parameters, and together hold every index 0..N-1 exactly once. The result equals
/// run_monte_carlo on all samples, so to_json of it is identical to the unsharded run's.
/// @throws std::invalid_argument naming the disagreement or the missing / repeated indices.
MonteCarloRun merge_runs(const std::vector<MonteCarloRun>& shards);

}  // namespace saccade::verification
