// The one discrete stepper (model/discrete_stepper.hpp): the schedule of a multi-rate diagram
// (which periods fire at an instant, coinciding instants one event), the skip/resume rule
// (dropped instants never run, the state is kept), and the once-per-instant computation of a
// block whose output and update share a step. Times are given by the test (the stepper has no
// clock of its own: each executor supplies its instants), the expected instants are counted by
// hand from t_k = offset + k T.
#include "model/discrete_stepper.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

#include "model/diagram_builder.hpp"
#include "model/simulator.hpp"

namespace saccade::model {
namespace {

/// Sampled block: x_d = [updates so far, instant of the last update]; y = x_d.
class InstantLog final : public Block {
 public:
  explicit InstantLog(Period p) : p_(p) {
    declare_output(PortSpec::vector("log", 2, "1"));
    declare_discrete_state(2);
  }
  std::optional<Period> period() const override { return p_; }
  void update(double t, const BlockState& x, const InputPorts&, Eigen::Ref<Eigen::VectorXd> xd) const override {
    xd[0] = x.xd[0] + 1.0;
    xd[1] = t;
  }
  void output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const override { y[0] = x.xd; }

 private:
  Period p_;
};

// A: T = 0.1 s from 0 (0, 0.1, 0.2, 0.3, 0.4, ...); B: T = 0.25 s from 0.05 (0.05, 0.3, 0.55, ...).
std::shared_ptr<const Diagram> two_rate_diagram() {
  DiagramBuilder b;
  b.add<InstantLog>("a", Period{0.1, 0.0});
  b.add<InstantLog>("b", Period{0.25, 0.05});
  return b.build();
}

TEST(DiscreteStepper, FiresEachPeriodAtItsInstantsAndCoincidingInstantsTogether) {
  auto d = two_rate_diagram();
  DiagramContext ctx = d->create_context();
  DiscreteStepper s(*d);
  s.start(0.0, ctx);
  const int a = d->block_index("a"), b = d->block_index("b");
  // Instants in order, by hand: 0 (a), 0.05 (b), 0.1 (a), 0.2 (a), 0.3 (a and b: one event).
  const double expected[] = {0.0, 0.05, 0.1, 0.2, 0.3};
  for (double t : expected) {
    ASSERT_DOUBLE_EQ(s.next_instant(), t);
    EXPECT_TRUE(s.step(s.next_instant(), ctx, {}));
  }
  EXPECT_EQ(ctx.state(a).xd[0], 4.0);  // 0, 0.1, 0.2, 0.3
  EXPECT_EQ(ctx.state(b).xd[0], 2.0);  // 0.05, 0.3
  EXPECT_DOUBLE_EQ(ctx.state(a).xd[1], 0.3);
  EXPECT_DOUBLE_EQ(ctx.state(b).xd[1], 0.3);
  EXPECT_DOUBLE_EQ(s.next_instant(), 0.4);
  EXPECT_EQ(s.update_count(0) + s.update_count(1), 6);
  // An instant with nothing due updates nothing.
  EXPECT_FALSE(s.step(0.35, ctx, {}));
  EXPECT_EQ(ctx.state(a).xd[0], 4.0);
}

TEST(DiscreteStepper, ResumeDropsThePendingInstantsAndKeepsTheState) {
  auto d = two_rate_diagram();
  DiagramContext ctx = d->create_context();
  DiscreteStepper s(*d);
  s.start(0.0, ctx);
  s.step(0.0, ctx, {});
  // A skip to 0.35 s drops a's 0.1, 0.2, 0.3 and b's 0.05, 0.3: five instants, by hand.
  EXPECT_TRUE(s.pending_before(0.35));
  EXPECT_EQ(s.resume_at(0.35), 5);
  EXPECT_FALSE(s.pending_before(0.35));
  EXPECT_DOUBLE_EQ(s.next_instant(), 0.4);
  const int a = d->block_index("a"), b = d->block_index("b");
  EXPECT_EQ(ctx.state(a).xd[0], 1.0) << "dropped instants never ran";
  EXPECT_EQ(ctx.state(b).xd[0], 0.0);
  // Resuming on an instant that is pending drops nothing before it.
  EXPECT_EQ(s.resume_at(0.4), 0);
  s.step(0.4, ctx, {});
  EXPECT_EQ(ctx.state(a).xd[0], 2.0);
  EXPECT_DOUBLE_EQ(ctx.state(a).xd[1], 0.4);
  EXPECT_DOUBLE_EQ(s.next_instant(), 0.5);
  // b's next instant after 0.35 is 0.55 (= 0.05 + 2 x 0.25).
  EXPECT_EQ(s.resume_at(0.5), 0);
  s.step(0.5, ctx, {});
  EXPECT_DOUBLE_EQ(s.next_instant(), 0.55);
}

TEST(DiscreteStepper, StartSkipsInstantsBeforeTheStartTime) {
  auto d = two_rate_diagram();
  DiagramContext ctx = d->create_context();
  DiscreteStepper s(*d);
  s.start(0.3, ctx);  // 0.3 itself is pending (a and b)
  EXPECT_DOUBLE_EQ(s.next_instant(), 0.3);
  s.step(0.3, ctx, {});
  EXPECT_EQ(s.update_count(0), 1);
  EXPECT_EQ(s.update_count(1), 1);
}

TEST(DiscreteStepper, ExtraPeriodsFireButUpdateNothing) {
  auto d = two_rate_diagram();
  DiagramContext ctx = d->create_context();
  DiscreteStepper s(*d, {Period{0.15, 0.0}});  // 0, 0.15, 0.3
  s.start(0.0, ctx);
  EXPECT_TRUE(s.begin(0.0));
  EXPECT_TRUE(s.extra_due(0));
  s.sample(0.0, ctx, {});
  s.step(0.05, ctx, {});
  EXPECT_FALSE(s.extra_due(0));
  s.step(0.1, ctx, {});
  EXPECT_DOUBLE_EQ(s.next_instant(), 0.15);
  EXPECT_TRUE(s.begin(0.15));
  EXPECT_TRUE(s.extra_due(0));
  s.sample(0.15, ctx, {});
  EXPECT_EQ(s.update_count(0), 2);  // a at 0 and 0.1 only
}

// Counts the calls a sampled block gets. `shared` computes its step in output_and_update.
class CallCounter final : public Block {
 public:
  struct Counts {
    std::atomic<int> output{0}, update{0}, both{0};
  };
  CallCounter(Period p, Counts& c, bool shared, bool with_input) : p_(p), c_(c), shared_(shared) {
    if (with_input) declare_input(PortSpec::vector("u", 1, "1"));
    declare_output(PortSpec::vector("y", 1, "1"));
    declare_discrete_state(1);
  }
  std::optional<Period> period() const override { return p_; }
  bool direct_feedthrough(int, int) const override { return false; }
  void update(double, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xd) const override {
    ++c_.update;
    xd[0] = x.xd[0] + (num_inputs() > 0 ? u[0][0] : 1.0);
  }
  void output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const override {
    ++c_.output;
    y[0][0] = x.xd[0];
  }
  void output_and_update(double t, const BlockState& x, const InputPorts& u, OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd) const override {
    if (!shared_) {
      Block::output_and_update(t, x, u, y, xd);
      return;
    }
    ++c_.both;
    y[0][0] = x.xd[0];
    xd[0] = x.xd[0] + (num_inputs() > 0 ? u[0][0] : 1.0);
  }

 private:
  Period p_;
  Counts& c_;
  bool shared_;
};

TEST(DiscreteStepper, ABlockWithASharedStepComputesItOncePerInstant) {
  CallCounter::Counts c;
  DiagramBuilder b;
  b.add<CallCounter>("k", Period{0.01, 0.0}, c, true, false);
  b.export_output("y", "k.y");
  Simulator sim(b.build());
  sim.advance_to(0.1 + 0.005);  // instants 0, 0.01, ..., 0.1: 11
  EXPECT_EQ(c.both.load(), 11);
  EXPECT_EQ(c.update.load(), 0);
  EXPECT_EQ(c.output.load(), 1) << "only the initial held value, before the first instant";
  EXPECT_EQ(sim.context().state(0).xd[0], 11.0);
}

// A block fed (without feedthrough) by a block that comes after it in the evaluation order
// closes a loop; its update must see that source's output of this instant, so it gets output()
// and, after the instant's evaluation, update(): the hand-computed sums prove which value it saw.
TEST(DiscreteStepper, ABlockClosingALoopUpdatesAfterItsSources) {
  CallCounter::Counts c, c2;
  DiagramBuilder b;
  b.add<CallCounter>("first", Period{0.01, 0.0}, c, true, true);
  b.add<CallCounter>("second", Period{0.01, 0.0}, c2, true, true);
  b.connect("first.y", "second.u");
  b.connect("second.y", "first.u");
  auto d = b.build();
  // Seed first = 1; the simultaneous update x1' = x1 + x2, x2' = x2 + x1 (each adds the other's
  // held output of the same instant) gives, by hand, (1, 0) -> (1, 1) -> (2, 2) -> (4, 4). A
  // block whose update read its source's value of the previous instant would give otherwise.
  DiagramContext ctx2 = d->create_context();
  ctx2.state(d->block_index("first")).xd[0] = 1.0;
  DiscreteStepper s2(*d);
  s2.start(0.0, ctx2);
  for (int k = 0; k < 3; ++k) s2.step(0.01 * k, ctx2, {});
  EXPECT_EQ(ctx2.state(d->block_index("first")).xd[0], 4.0);
  EXPECT_EQ(ctx2.state(d->block_index("second")).xd[0], 4.0);
  // The one placed after its source shares its step; the other cannot.
  EXPECT_EQ(c.both.load() + c2.both.load(), 3);
  EXPECT_EQ(c.update.load() + c2.update.load(), 3);
}

}  // namespace
}  // namespace saccade::model
