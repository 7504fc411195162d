// `saccade verify`: stability margins and step metrics of a configured loop against its spec.
//
//   saccade verify CONFIG.yaml [--out DIR] [--samples N] [--shard k/N] [--jobs J]
//       writes DIR/report.md, verify.json, bode.png, nyquist.png, step.png (and with a
//       monte_carlo section monte_carlo.json / .md); with --shard only that slice's
//       monte_carlo.json / .md (merge them with `verify merge`).
//   saccade verify lti LOOP.yaml [--json]
//       the direct-LTI analysis; --json prints it as JSON on stdout.
//   saccade verify merge OUT1 OUT2 ... --out DIR
//       combines shard outputs (folders or their monte_carlo.json) into DIR/monte_carlo.json,
//       identical to the unsharded run's.
// Exit codes: 0 every spec line passed, 1 a line failed (each failed line is printed), 2 bad
// input or an error.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "apps/cli_numbers.hpp"
#include "apps/commands.hpp"
#include "model/config/input_limits.hpp"
#include "model/io/atomic_output.hpp"
#include "verification/lti_verify.hpp"
#include "verification/monte_carlo.hpp"
#include "verification/report.hpp"
#include "systems/verify_systems.hpp"
#include "verification/verify_config.hpp"

namespace saccade::apps {

namespace {

namespace v = saccade::verification;

int report_lines(const std::vector<v::SpecResult>& lines, std::FILE* stream) {
  int failed = 0;
  for (const v::SpecResult& r : lines) {
    fmt::print(stream, "{}\n", v::describe(r));
    if (!r.passed) ++failed;
  }
  return failed;
}

void print_failed(const std::vector<v::SpecResult>& lines) {
  std::vector<std::string> names;
  for (const v::SpecResult& r : lines)
    if (!r.passed) names.push_back(r.line.text);
  if (names.empty()) return;
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : "; ") + n;
  fmt::print(stderr, "saccade verify: {} spec line(s) failed: {}\n", names.size(), text);
}

struct MainOptions {
  std::string config;
  std::string out;
  std::string shard;
  int samples = 0;
  int jobs = 0;
};

int run_verify(const MainOptions& o) {
  const v::VerifyConfig config = systems::load_system_verify_config(o.config);
  const std::filesystem::path dir =
      o.out.empty() ? std::filesystem::path("out") / std::filesystem::path(o.config).stem() : std::filesystem::path(o.out);
  if (!o.shard.empty()) {
    if (!config.monte_carlo) throw std::invalid_argument(o.config + ": --shard needs a monte_carlo section");
    const v::Shard shard = v::parse_shard(o.shard);
    model::io::StagedFolder staged(dir);
    const v::MonteCarloRun run = v::run_config_monte_carlo(config, shard, o.jobs, o.samples);
    v::write_monte_carlo(staged.path(), run, std::nullopt);
    staged.commit();
    const auto [begin, end] = v::shard_range(run.samples, shard);
    fmt::print("shard {}/{}: samples {}..{} of {} in {}/monte_carlo.json (merge with `saccade verify merge`)\n",
               shard.index, shard.count, begin, end - 1, run.samples, dir.string());
    return 0;
  }
  model::io::StagedFolder staged(dir);
  const v::Verification result = v::verify(config);
  std::optional<v::MonteCarloRun> mc;
  std::optional<v::SpecResult> fraction;
  if (config.monte_carlo) {
    mc = v::run_config_monte_carlo(config, {}, o.jobs, o.samples);
    if (config.min_fraction_passing)
      fraction = v::fraction_passing_line(*config.min_fraction_passing, v::summarise(*mc));
  }
  v::write_verify_report(staged.path(), config, result, mc);
  staged.commit();
  std::vector<v::SpecResult> lines = result.spec;
  if (fraction) lines.push_back(*fraction);
  const int failed = report_lines(lines, stdout);
  const v::StabilityMargins& m = result.outcome.analysis.margins;
  fmt::print("margins: gain {:.4g} ({:.4g} dB) at {:.4g} rad/s, phase {:.4g} deg at {:.4g} rad/s; closed loop {}\n",
             m.gain_margin, m.gain_margin_db, m.phase_crossover_frequency, m.phase_margin_deg,
             m.gain_crossover_frequency, result.outcome.analysis.stable ? "stable" : "UNSTABLE");
  if (const auto& c = result.outcome.step_comparison)
    fmt::print("step_comparison: amplitude {:.4g}, max_abs_error {:.4g}, max_abs_error_fraction {:.4g} ({})\n",
               c->amplitude, c->max_abs_error, c->max_abs_error_fraction, c->output);
  fmt::print("report in {}/report.md\n", dir.string());
  print_failed(lines);
  return failed > 0 ? 1 : 0;
}

}  // namespace

void add_verify_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("verify", "Check a loop's stability margins and step response against its spec");
  auto o = std::make_shared<MainOptions>();
  cmd->add_option("config", o->config, "Verification config (YAML), e.g. configs/verification/joint_servo.yaml");
  cmd->add_option("--out", o->out, "Output folder (default: out/<config name>)");
  cmd->add_option("--samples", o->samples, "Monte Carlo samples (overrides the config's)")
      ->check(integer_in(1, model::config::kMaxMonteCarloSamples));
  cmd->add_option("--shard", o->shard, "Run only Monte Carlo shard k of N (k/N, 0 <= k < N)");
  cmd->add_option("--jobs", o->jobs, "Threads for the Monte Carlo sweep (default: all cores)")->check(integer_in(0, 1024));

  auto* lti = cmd->add_subcommand("lti", "Analyse a direct LTI loop (num/den or A, B, C, D)");
  auto lti_file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  lti->add_option("loop", *lti_file, "LOOP.yaml")->required()->check(CLI::ExistingFile);
  lti->add_flag("--json", *json, "Print the analysis as JSON");
  lti->callback([lti_file, json, &exit_code] {
    const v::LtiVerification r = v::verify_lti(v::load_lti_loop(*lti_file));
    if (*json) {
      fmt::print("{}\n", v::to_json(r.analysis).dump(2));
      report_lines(r.spec, stderr);
    } else {
      const auto& m = r.analysis.margins;
      fmt::print("gain margin {:.6g} ({:.6g} dB) at {:.6g} rad/s; phase margin {:.6g} deg at {:.6g} rad/s; {}\n",
                 m.gain_margin, m.gain_margin_db, m.phase_crossover_frequency, m.phase_margin_deg,
                 m.gain_crossover_frequency, r.analysis.stable ? "stable" : "UNSTABLE");
      report_lines(r.spec, stdout);
    }
    print_failed(r.spec);
    exit_code = r.passed ? 0 : 1;
  });

  auto* merge = cmd->add_subcommand("merge", "Combine Monte Carlo shard outputs into the whole sweep");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  auto min_fraction = std::make_shared<double>(-1.0);
  merge->add_option("outputs", *inputs, "Shard output folders (or their monte_carlo.json)")->required();
  merge->add_option("--out", *merge_out, "Folder for the merged monte_carlo.json and .md")->required();
  merge->add_option("--min-fraction-passing", *min_fraction, "Fail (exit 1) below this fraction passing")
      ->check(finite_number(0.0, 1.0));
  merge->callback([inputs, merge_out, min_fraction, &exit_code] {
    std::vector<v::MonteCarloRun> runs;
    for (const std::string& in : *inputs) {
      const auto [doc, p] = v::read_shard_document(in, "monte_carlo.json");
      runs.push_back(v::monte_carlo_run_from_json(doc, p.string()));
    }
    const v::MonteCarloRun merged = v::merge_runs(runs);
    const v::MonteCarloSummary summary = v::summarise(merged);
    std::optional<v::SpecResult> fraction;
    if (*min_fraction >= 0.0) fraction = v::fraction_passing_line(*min_fraction, summary);
    model::io::StagedFolder staged{std::filesystem::path(*merge_out)};
    v::write_monte_carlo(staged.path(), merged, fraction);
    staged.commit();
    fmt::print("merged {} shard output(s): {} samples, fraction passing {:.4g}; {}/monte_carlo.json\n", runs.size(),
               summary.samples, summary.fraction_passing, *merge_out);
    exit_code = 0;
    if (fraction) {
      fmt::print("{}\n", v::describe(*fraction));
      print_failed({*fraction});
      exit_code = fraction->passed ? 0 : 1;
    }
  });

  cmd->callback([cmd, lti, merge, o, &exit_code] {
    if (cmd->got_subcommand(lti) || cmd->got_subcommand(merge)) return;
    if (o->config.empty()) throw CLI::RequiredError("verify: CONFIG.yaml (or the lti / merge subcommand)");
    if (!std::filesystem::exists(o->config)) throw std::runtime_error(o->config + ": cannot open the file");
    exit_code = run_verify(*o);
  });
}

}  // namespace saccade::apps
