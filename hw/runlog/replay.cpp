// Replay is the Simulator's event loop with the integrator taken out: estimation blocks are
// sampled or stateless, so between instants nothing changes and only the instants matter.
#include "hw/runlog/replay.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hw/runlog/diagram_log.hpp"
#include "model/io/atomic_output.hpp"
#include "model/discrete_stepper.hpp"

namespace saccade::hw::runlog {
namespace {

struct InputFeed {
  int exported = -1;
  std::vector<int> columns;  // log column of each element
};

std::vector<InputFeed> map_inputs(const RunLog& log, const model::Diagram& d) {
  std::vector<InputFeed> feeds;
  for (int i = 0; i < d.num_exported_inputs(); ++i) {
    const model::PortSpec& spec = d.exported_input(i);
    if (spec.kind != model::PortKind::kVector)
      throw std::invalid_argument("replay: exported input '" + spec.name + "' is a frame port; run logs hold vectors only");
    InputFeed f;
    f.exported = i;
    for (int k = 0; k < spec.size; ++k) {
      const std::string col = spec.size == 1 ? spec.name : spec.name + "[" + std::to_string(k) + "]";
      const int c = log.schema.find(col);
      if (c < 0 || log.schema.column(c).group != ColumnGroup::kInput)
        throw std::invalid_argument("replay: exported input '" + spec.name + "' needs input column '" + col +
                                    "', which the log does not have");
      f.columns.push_back(c);
    }
    feeds.push_back(std::move(f));
  }
  return feeds;
}

}  // namespace

ReplayResult replay_run_log(const RunLog& log, const model::Diagram& d, std::ostream& csv, ReplayTiming timing) {
  if (d.num_continuous_states() > 0)
    throw std::invalid_argument("replay: the diagram has continuous states; replay runs sampled and stateless blocks only");
  const std::vector<InputFeed> feeds = map_inputs(log, d);

  std::vector<model::PortLocator> outputs;
  std::vector<char> extra(static_cast<size_t>(d.num_blocks()), 0);
  csv << "t";
  for (int o = 0; o < d.num_exported_outputs(); ++o) {
    const model::PortLocator where = d.exported_output(o);
    const model::PortSpec& spec = d.block(where.block).output_ports()[static_cast<size_t>(where.port)];
    if (spec.kind != model::PortKind::kVector)
      throw std::invalid_argument("replay: exported output '" + d.exported_output_name(o) + "' is a frame port");
    outputs.push_back(where);
    extra[static_cast<size_t>(where.block)] = 1;
    for (int k = 0; k < spec.size; ++k) {
      csv << ',' << d.exported_output_name(o);
      if (spec.size > 1) csv << '[' << k << ']';
    }
  }
  csv << '\n';

  ReplayResult result;
  if (log.records() == 0) return result;

  model::DiagramContext ctx = d.create_context();
  model::DiscreteStepper stepper(d);
  const std::vector<char> none;

  auto set_inputs = [&](std::size_t r) {
    for (const InputFeed& f : feeds) {
      Eigen::VectorXd& v = ctx.exported_input(f.exported).vector;
      for (size_t k = 0; k < f.columns.size(); ++k) v[static_cast<Eigen::Index>(k)] = log.value(r, f.columns[k]);
    }
  };
  auto instant = [&](double t, const std::vector<char>& fresh) {
    stepper.step(t, ctx, fresh);
    ++result.instants;
  };

  const double t0 = log.time(0);
  set_inputs(0);
  stepper.start(t0, ctx);
  double t_prev = t0;
  char buf[32];
  for (std::size_t r = 0; r < log.records(); ++r) {
    const double t = log.time(r);
    if (t < t_prev) throw std::invalid_argument("replay: time goes backwards at cycle " + std::to_string(log.cycles[r]));
    t_prev = t;
    if (timing == ReplayTiming::kLoggedCycles) {
      stepper.resume_at(t);  // the loop's rule for the instants of skipped periods
    } else {
      while (stepper.pending_before(t)) instant(stepper.next_instant(), none);
    }
    set_inputs(r);
    instant(t, extra);
    std::snprintf(buf, sizeof buf, "%.17g", t);
    csv << buf;
    for (const model::PortLocator& where : outputs) {
      const Eigen::VectorXd& y = ctx.output(where).vector;
      for (Eigen::Index k = 0; k < y.size(); ++k) {
        std::snprintf(buf, sizeof buf, "%.17g", y[k]);
        csv << ',' << buf;
      }
    }
    csv << '\n';
    ++result.records;
  }
  return result;
}

void check_log_matches_diagram(const RunLog& log, const model::Diagram& diagram) {
  const RunLogSchema expected = make_diagram_log_layout(diagram).schema;
  auto diagram_columns = [](const RunLogSchema& schema) {
    std::vector<Column> out;
    for (const Column& c : schema.columns()) {
      if (c.group == ColumnGroup::kInput || c.group == ColumnGroup::kOutput) out.push_back(c);
    }
    return out;
  };
  const std::vector<Column> want = diagram_columns(expected), have = diagram_columns(log.schema);
  const auto describe = [](const Column& c) { return fmt::format("{} column '{}' [{}]", to_string(c.group), c.name, c.unit); };
  for (std::size_t i = 0; i < std::max(want.size(), have.size()); ++i) {
    if (i < want.size() && i < have.size() && want[i].name == have[i].name && want[i].group == have[i].group &&
        want[i].unit == have[i].unit) {
      continue;
    }
    throw std::invalid_argument(fmt::format(
        "replay: the log does not come from this config's diagram ({} logged input/output columns, the diagram has {}): "
        "at position {} the log has {}, the diagram {}; replay a log with the config that wrote it",
        have.size(), want.size(), i, i < have.size() ? describe(have[i]) : "nothing",
        i < want.size() ? describe(want[i]) : "nothing"));
  }
}

ReplayResult replay_run_log_file(const std::string& log_path, const model::Diagram& diagram, const std::string& csv_path,
                                 ReplayTiming timing, CorruptRecords corrupt) {
  model::io::check_output_file(csv_path);
  const RunLog log = read_run_log(log_path, corrupt);
  check_log_matches_diagram(log, diagram);
  std::ostringstream out;
  ReplayResult result = replay_run_log(log, diagram, out, timing);
  result.skipped_records = log.skipped_records;
  model::io::write_file_atomically(csv_path, out.str());
  return result;
}

}  // namespace saccade::hw::runlog
