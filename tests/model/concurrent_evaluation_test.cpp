// Blocks of one instant evaluated side by side (Block::concurrent_outputs, model/diagram.hpp):
// two independent blocks do run at once (each waits, with a generous bound, for the other to
// be inside its output()); a block that reads another is never run beside it; the states and
// outputs equal those of the serial order, counted by hand; an exception from one block of a
// run reaches the caller after the others finished.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "model/diagram_builder.hpp"
#include "model/discrete_stepper.hpp"

namespace saccade::model {
namespace {

using namespace std::chrono_literals;

// How many blocks were inside their output() at once, and a wait for a number of them.
struct Rendezvous {
  std::mutex mutex;
  std::condition_variable cv;
  int inside = 0, most = 0;
};

// Sampled every 0.1 s, x_d[n+1] = x_d[n] + k (plus its input, if it has one), y = x_d[n] (plus
// the input): at each instant, once inside output(), it waits up to `wait` until `partners`
// blocks have been inside at once. Concurrency as given.
class SideBySide final : public Block {
 public:
  SideBySide(int concurrency, double k, std::shared_ptr<Rendezvous> r, int partners, std::chrono::milliseconds wait,
             bool with_input = false, bool throws = false, double x0 = 0.0)
      : concurrency_(concurrency), k_(k), r_(std::move(r)), partners_(partners), wait_(wait), throws_(throws), x0_(x0) {
    if (with_input) declare_input(PortSpec::vector("u", 1, "1"));
    declare_output(PortSpec::vector("y", 1, "1"));
    declare_discrete_state(1);
  }
  std::optional<Period> period() const override { return Period{0.1, 0.0}; }
  BlockState initial_state() const override { return {Eigen::VectorXd(), Eigen::VectorXd::Constant(1, x0_)}; }
  int concurrent_outputs() const override { return concurrency_; }
  void output(double, const BlockState& x, const InputPorts& u, OutputPorts& y) const override {
    meet();
    if (throws_) throw std::runtime_error("side-by-side block failed");
    y[0][0] = x.xd[0] + (num_inputs() > 0 ? u[0][0] : 0.0);
  }
  void update(double, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xd) const override {
    xd[0] = x.xd[0] + k_ + (num_inputs() > 0 ? u[0][0] : 0.0);
  }

 private:
  void meet() const {
    std::unique_lock lock(r_->mutex);
    ++r_->inside;
    r_->most = std::max(r_->most, r_->inside);
    r_->cv.notify_all();
    r_->cv.wait_for(lock, wait_, [&] { return r_->most >= partners_; });
    --r_->inside;
  }
  int concurrency_;
  double k_;
  std::shared_ptr<Rendezvous> r_;
  int partners_;
  std::chrono::milliseconds wait_;
  bool throws_;
  double x0_;
};

// Steps `d` through its instants 0, 0.1, ..., (n - 1) 0.1, clearing the rendezvous' count
// before each; returns the largest count of blocks seen inside at once at any instant.
int step_instants(const Diagram& d, DiagramContext& ctx, Rendezvous& r, int n) {
  DiscreteStepper s(d);
  s.start(0.0, ctx);  // the first outputs: side by side as well
  int most = 0;
  for (int k = 0; k < n; ++k) {
    {
      const std::lock_guard lock(r.mutex);
      r.most = 0;
    }
    s.step(s.next_instant(), ctx, {});
    most = std::max(most, r.most);
  }
  return most;
}

TEST(ConcurrentEvaluation, TwoIndependentBlocksOfAnInstantRunAtOnce) {
  // Each waits up to 60 s for the other to be inside too: one after the other they would not
  // meet, and the test would fail on the bound.
  auto r = std::make_shared<Rendezvous>();
  DiagramBuilder b;
  b.add<SideBySide>("a", 2, 1.0, r, 2, 60s);
  b.add<SideBySide>("b", 2, 10.0, r, 2, 60s);
  auto d = b.build();
  DiagramContext ctx = d->create_context();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(step_instants(*d, ctx, *r, 3), 2);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 60s) << "the blocks met: no wait ran to its bound";
  // Three updates each: 3 k, by hand; the output holds x_d before the last update, 2 k.
  EXPECT_EQ(ctx.state(d->block_index("a")).xd[0], 3.0);
  EXPECT_EQ(ctx.state(d->block_index("b")).xd[0], 30.0);
  EXPECT_EQ(ctx.output({d->block_index("a"), 0}).vector[0], 2.0);
  EXPECT_EQ(ctx.output({d->block_index("b"), 0}).vector[0], 20.0);
}

TEST(ConcurrentEvaluation, ABlockThatReadsAnotherIsNeverRunBesideIt) {
  // b reads a's output at the same instant: b runs after a, so they are never inside at once
  // (each gives up waiting for a partner after 200 ms). b's state and output by hand, from
  // a's: x_a = k, 2k, 3k (k = 1); y_a = 0, 1, 2 at the three instants; x_b[n+1] = x_b[n] + 10 + y_a
  // gives 10, 21, 33; y_b = x_b[n] + y_a = 0 + 0, 10 + 1, 21 + 2.
  auto r = std::make_shared<Rendezvous>();
  DiagramBuilder b;
  b.add<SideBySide>("a", 2, 1.0, r, 2, 200ms);
  b.add<SideBySide>("b", 2, 10.0, r, 2, 200ms, true);
  b.connect("a.y", "b.u");
  auto d = b.build();
  DiagramContext ctx = d->create_context();
  EXPECT_EQ(step_instants(*d, ctx, *r, 3), 1);
  EXPECT_EQ(ctx.state(d->block_index("b")).xd[0], 33.0);
  EXPECT_EQ(ctx.output({d->block_index("b"), 0}).vector[0], 23.0);
}

TEST(ConcurrentEvaluation, FourBlocksOnTwoThreadsGiveTheSerialStatesAndASerialBlockEndsTheRun) {
  // Four side-by-side blocks (concurrency 2: two at a time), then one that may not run beside
  // any: the four meet in pairs (never more than 2 inside), and every state is n k.
  auto r = std::make_shared<Rendezvous>();
  DiagramBuilder b;
  for (int i = 0; i < 4; ++i) b.add<SideBySide>("cam" + std::to_string(i), 2, 1.0 + i, r, 2, 60s);
  b.add<SideBySide>("serial", 1, 100.0, r, 1, 0ms);
  auto d = b.build();
  DiagramContext ctx = d->create_context();
  EXPECT_EQ(step_instants(*d, ctx, *r, 4), 2);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ctx.state(d->block_index("cam" + std::to_string(i))).xd[0], 4.0 * (1.0 + i)) << i;
  EXPECT_EQ(ctx.state(d->block_index("serial")).xd[0], 400.0);
}

TEST(ConcurrentEvaluation, AnExceptionFromOneBlockReachesTheCallerAfterTheOthersFinished) {
  // The first outputs (DiscreteStepper::start) are evaluated side by side too: "bad" throws
  // once both are inside; "good" still writes its output, x0 = 5.
  auto r = std::make_shared<Rendezvous>();
  DiagramBuilder b;
  b.add<SideBySide>("good", 2, 1.0, r, 2, 60s, false, false, 5.0);
  b.add<SideBySide>("bad", 2, 1.0, r, 2, 60s, false, true);
  auto d = b.build();
  DiagramContext ctx = d->create_context();
  DiscreteStepper s(*d);
  try {
    s.start(0.0, ctx);
    FAIL() << "the block's exception must reach the caller";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "side-by-side block failed");
  }
  EXPECT_EQ(r->most, 2);
  EXPECT_EQ(ctx.output({d->block_index("good"), 0}).vector[0], 5.0);
}

}  // namespace
}  // namespace saccade::model
