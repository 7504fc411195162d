// Replay of a run log through a diagram: logged inputs drive the diagram's sampled blocks at
// the logged instants with sample-and-hold semantics, and the exported outputs come out as
// CSV. The expected values are hand sums of the logged inputs.
#include "hw/runlog/replay.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "hw/runlog/diagram_log.hpp"
#include "hw/runlog/run_log_writer.hpp"
#include "model/diagram_builder.hpp"
#include "model/simulator.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::hw::runlog {
namespace {

namespace fs = std::filesystem;

/// Sampled accumulator: x[k+1] = x[k] + u[k] (both elements), y = x[k] (no feedthrough).
class Accumulator final : public model::Block {
 public:
  explicit Accumulator(double T) : T_(T) {
    declare_input(model::PortSpec::vector("u", 2, "rad"));
    declare_output(model::PortSpec::vector("y", 2, "rad"));
    declare_discrete_state(2);
  }
  std::optional<model::Period> period() const override { return model::Period{T_, 0.0}; }
  void update(double, const model::BlockState& x, const model::InputPorts& u, Eigen::Ref<Eigen::VectorXd> xn) const override {
    xn = x.xd + u[0];
  }
  void output(double, const model::BlockState& x, const model::InputPorts&, model::OutputPorts& y) const override { y[0] = x.xd; }
  bool direct_feedthrough(int, int) const override { return false; }

 private:
  double T_;
};

/// Stateless y = 2 u (feedthrough): its output must follow the record's own input.
class Double final : public model::Block {
 public:
  Double() {
    declare_input(model::PortSpec::vector("u", 1, "1"));
    declare_output(model::PortSpec::vector("y", 1, "1"));
  }
  void output(double, const model::BlockState&, const model::InputPorts& u, model::OutputPorts& y) const override {
    y[0] = 2.0 * u[0];
  }
};

std::shared_ptr<const model::Diagram> make_diagram(double T) {
  model::DiagramBuilder b;
  b.add<Accumulator>("acc", T);
  b.add<Double>("dbl");
  b.export_input("meas", "acc.u");
  b.export_input("gain_in", "dbl.u");
  b.export_output("sum", "acc.y");
  b.export_output("twice", "dbl.y");
  return b.build();
}

/// Logs records at t = r * dt with meas = (r + 1, 10 (r + 1)) and gain_in = r.
RunLog make_log(double dt, int records) {
  const std::string path = (saccade::test_support::scratch_root() / ("saccade_replay_" + std::to_string(::getpid()) + ".log")).string();
  {
    RunLogSchema s;
    s.add_vector(ColumnGroup::kInput, "meas", 2, "rad");
    s.add(ColumnGroup::kInput, "gain_in", "1");
    s.add(ColumnGroup::kOutput, "cmd", "rad/s");
    RunLogWriter w(path, s);
    for (int r = 0; r < records; ++r) {
      w.set(0, r * dt);
      w.set_vector(1, Eigen::Vector2d(r + 1.0, 10.0 * (r + 1.0)));
      w.set(3, static_cast<double>(r));
      w.set(4, -1.0);
      EXPECT_TRUE(w.commit().ok());
    }
  }
  RunLog log = read_run_log(path);
  fs::remove(path);
  return log;
}

std::vector<std::vector<double>> parse_rows(const std::string& csv, std::string& header) {
  std::istringstream in(csv);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(Replay, LoggedInputsDriveTheBlocksAtTheLoggedInstants) {
  const RunLog log = make_log(0.01, 6);
  const auto d = make_diagram(0.01);
  std::ostringstream csv;
  const ReplayResult res = replay_run_log(log, *d, csv);
  EXPECT_EQ(res.records, 6u);
  EXPECT_EQ(res.instants, 6u);
  std::string header;
  const auto rows = parse_rows(csv.str(), header);
  EXPECT_EQ(header, "t,sum[0],sum[1],twice");
  ASSERT_EQ(rows.size(), 6u);
  for (int r = 0; r < 6; ++r) {
    // Output at t_r is x[r] = sum of u_0 .. u_{r-1} = r (r + 1) / 2 (and 10 times that).
    const double s = r * (r + 1) / 2.0;
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][0], r * 0.01);
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][1], s) << r;
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][2], 10.0 * s) << r;
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][3], 2.0 * r) << r;
  }
}

TEST(Replay, InstantsBetweenRecordsHoldThePreviousInputs) {
  // Records every 20 ms, block sampled every 10 ms: the instant at t_r + 10 ms sees u_r
  // again, so x[at t_r] = 2 (u_0 + .. + u_{r-1}) = r (r + 1).
  const RunLog log = make_log(0.02, 5);
  const auto d = make_diagram(0.01);
  std::ostringstream csv;
  const ReplayResult res = replay_run_log(log, *d, csv);
  EXPECT_EQ(res.records, 5u);
  EXPECT_EQ(res.instants, 9u);  // 5 record instants + 4 in between
  std::string header;
  const auto rows = parse_rows(csv.str(), header);
  ASSERT_EQ(rows.size(), 5u);
  for (int r = 0; r < 5; ++r) {
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][1], r * (r + 1.0)) << r;
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][2], 10.0 * r * (r + 1.0)) << r;
  }
}

TEST(Replay, LoggedCyclesDropTheInstantsBetweenRecordsAsTheLoopDoes) {
  // The same 20 ms records, block sampled every 10 ms, timing kLoggedCycles: the instants at
  // t_r + 10 ms are dropped (model::DiscreteStepper::resume_at, the loop's skip rule), so
  // x[at t_r] = u_0 + .. + u_{r-1} = r (r + 1) / 2, the sums of the every-record case.
  const RunLog log = make_log(0.02, 5);
  const auto d = make_diagram(0.01);
  std::ostringstream csv;
  const ReplayResult res = replay_run_log(log, *d, csv, ReplayTiming::kLoggedCycles);
  EXPECT_EQ(res.instants, 5u);
  std::string header;
  const auto rows = parse_rows(csv.str(), header);
  ASSERT_EQ(rows.size(), 5u);
  for (int r = 0; r < 5; ++r) {
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][1], r * (r + 1) / 2.0) << r;
    EXPECT_DOUBLE_EQ(rows[static_cast<size_t>(r)][2], 10.0 * r * (r + 1) / 2.0) << r;
  }
}

TEST(Replay, ReproducesTheOutputsOfALoggedSimulatorRun) {
  // The "run" is the Simulator (an independent implementation of the sample-and-hold
  // semantics) fed new inputs each 10 ms cycle and logged with the diagram's own layout;
  // replaying the log must give back exactly the outputs it logged.
  const auto d = make_diagram(0.01);
  const DiagramLogLayout layout = make_diagram_log_layout(*d);
  EXPECT_EQ(layout.schema.size(), 1 + 2 + 1 + 2 + 1);  // t, meas[0..1], gain_in, sum[0..1], twice
  EXPECT_EQ(layout.schema.column(layout.input_column[0]).name, "meas[0]");
  EXPECT_EQ(layout.schema.column(layout.input_column[0]).unit, "rad");
  EXPECT_EQ(layout.schema.column(layout.output_column[1]).name, "twice");
  EXPECT_EQ(layout.schema.column(layout.output_column[1]).group, ColumnGroup::kOutput);

  const std::string path = (saccade::test_support::scratch_root() / ("saccade_replay_sim_" + std::to_string(::getpid()) + ".log")).string();
  {
    RunLogWriter w(path, layout.schema);
    model::Simulator sim(d);
    std::vector<model::PortLocator> outs;
    for (int o = 0; o < d->num_exported_outputs(); ++o) outs.push_back(d->exported_output(o));
    sim.add_monitor(model::Period{0.01, 0.0}, outs, [](double, const model::DiagramContext&) {});
    const int meas = d->exported_input_index("meas");
    const int gain = d->exported_input_index("gain_in");
    for (int k = 0; k < 40; ++k) {
      const double t = 0.01 * k;
      sim.context().exported_input(meas).vector = Eigen::Vector2d(std::sin(0.3 * k), 0.1 * k * k);
      sim.context().exported_input(gain).vector = Eigen::VectorXd::Constant(1, std::cos(0.7 * k));
      sim.advance_to(t + 0.005);  // processes the instant t with this cycle's inputs
      stage_diagram_values(layout, *d, sim.context(), t, w);
      ASSERT_TRUE(w.commit().ok());
    }
  }
  const RunLog log = read_run_log(path);
  fs::remove(path);
  ASSERT_EQ(log.records(), 40u);
  std::ostringstream csv;
  (void)replay_run_log(log, *d, csv);
  std::string header;
  const auto rows = parse_rows(csv.str(), header);
  ASSERT_EQ(rows.size(), 40u);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(rows[r][static_cast<size_t>(1 + k)], log.value(r, layout.output_column[0] + k)) << r << " " << k;
    }
  }
  // And the logged sums are the hand sums of the logged inputs (the run itself was right).
  double s0 = 0.0;
  for (size_t r = 0; r < rows.size(); ++r) {
    EXPECT_NEAR(log.value(r, layout.output_column[0]), s0, 1e-12) << r;
    s0 += std::sin(0.3 * static_cast<double>(r));
  }
}

TEST(Replay, MissingInputColumnIsNamed) {
  const RunLog log = make_log(0.01, 2);
  model::DiagramBuilder b;
  b.add<Accumulator>("acc", 0.01);
  b.export_input("angles", "acc.u");
  b.export_output("sum", "acc.y");
  const auto d = b.build();
  std::ostringstream csv;
  try {
    (void)replay_run_log(log, *d, csv);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'angles' needs input column 'angles[0]'"), std::string::npos) << e.what();
  }
}

TEST(Replay, FileToFile) {
  const std::string log_path = (saccade::test_support::scratch_root() / ("saccade_replay_file_" + std::to_string(::getpid()) + ".log")).string();
  const std::string csv_path = log_path + ".csv";
  {
    RunLogSchema s;
    s.add(ColumnGroup::kInput, "gain_in", "1");
    s.add(ColumnGroup::kOutput, "twice", "1");  // the diagram's layout: replay refuses a log without it
    RunLogWriter w(log_path, s);
    for (int r = 0; r < 3; ++r) {
      w.set(0, 0.5 * r);
      w.set(1, 1.5 * r);
      w.set(2, 3.0 * r);
      ASSERT_TRUE(w.commit().ok());
    }
  }
  model::DiagramBuilder b;
  b.add<Double>("dbl");
  b.export_input("gain_in", "dbl.u");
  b.export_output("twice", "dbl.y");
  const auto d = b.build();
  EXPECT_EQ(replay_run_log_file(log_path, *d, csv_path).records, 3u);
  std::ifstream in(csv_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "t,twice\n0,0\n0.5,3\n1,6\n");  // twice = 2 * 1.5 r
  EXPECT_THROW((void)replay_run_log_file(log_path, *d, "/nonexistent/saccade/out.csv"), std::runtime_error);
  fs::remove(log_path);
  fs::remove(csv_path);
}

TEST(Replay, OutputColumnsAreNotInputs) {
  // "cmd" exists in the log but as an output: feeding it to the diagram would be a mistake.
  const RunLog log = make_log(0.01, 2);
  model::DiagramBuilder b;
  b.add<Double>("dbl");
  b.export_input("cmd", "dbl.u");
  b.export_output("twice", "dbl.y");
  const auto d = b.build();
  std::ostringstream csv;
  EXPECT_THROW((void)replay_run_log(log, *d, csv), std::invalid_argument);
}

}  // namespace
}  // namespace saccade::hw::runlog
