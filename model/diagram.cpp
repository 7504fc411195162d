// Validation, evaluation order and the evaluation primitives of Diagram; see diagram.hpp.
#include "model/diagram.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "model/parallel_for.hpp"

namespace saccade::model {

namespace {
std::pair<std::string_view, std::string_view> split(std::string_view dotted) {
  const auto dot = dotted.find('.');
  if (dot == std::string_view::npos) {
    throw std::invalid_argument(fmt::format("'{}' is not of the form block.port", dotted));
  }
  return {dotted.substr(0, dot), dotted.substr(dot + 1)};
}

bool feeds_through(const Block& block, int input) {
  for (int o = 0; o < block.num_outputs(); ++o) {
    if (block.direct_feedthrough(input, o)) return true;
  }
  return false;
}

void merge(std::vector<char>& into, const std::vector<char>& from) {
  for (size_t i = 0; i < into.size(); ++i) into[i] = static_cast<char>(into[i] | from[i]);
}
}  // namespace

int Diagram::block_index(std::string_view name) const {
  for (size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  throw std::invalid_argument(fmt::format("no block named '{}'", name));
}

PortLocator Diagram::output_locator(std::string_view dotted) const {
  auto [b, p] = split(dotted);
  const int index = block_index(b);
  try {
    return {index, block(index).output_index(p)};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("block '{}': {}", b, e.what()));
  }
}

PortLocator Diagram::input_locator(std::string_view dotted) const {
  auto [b, p] = split(dotted);
  const int index = block_index(b);
  try {
    return {index, block(index).input_index(p)};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("block '{}': {}", b, e.what()));
  }
}

std::string Diagram::output_name(PortLocator where) const {
  return block_name(where.block) + "." + block(where.block).output_ports()[static_cast<size_t>(where.port)].name;
}

int Diagram::exported_input_index(std::string_view name) const {
  for (size_t i = 0; i < exported_inputs_.size(); ++i) {
    if (exported_inputs_[i].name == name) return static_cast<int>(i);
  }
  throw std::invalid_argument(fmt::format("diagram has no input '{}'", name));
}

int Diagram::exported_output_index(std::string_view name) const {
  for (size_t i = 0; i < exported_output_names_.size(); ++i) {
    if (exported_output_names_[i] == name) return static_cast<int>(i);
  }
  throw std::invalid_argument(fmt::format("diagram has no output '{}'", name));
}

void Diagram::finalize() {
  const int n = num_blocks();

  // Unconnected inputs, all of them in one message.
  std::string unconnected;
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < block(b).num_inputs(); ++i) {
      const InputSource& s = source(b, i);
      if (s.output.block < 0 && s.exported_input < 0) {
        unconnected += (unconnected.empty() ? "" : ", ") + block_name(b) + "." +
                       block(b).input_ports()[static_cast<size_t>(i)].name;
      }
    }
  }
  if (!unconnected.empty()) throw std::invalid_argument("unconnected inputs: " + unconnected);

  for (int b = 0; b < n; ++b) {
    if (block(b).period() && block(b).num_continuous_states() > 0) {
      throw std::invalid_argument(fmt::format(
          "block '{}' has both a period and continuous state; split it into a continuous and a sampled block",
          block_name(b)));
    }
    if (const auto p = block(b).period(); p && (!(p->T > 0.0) || p->offset < 0.0)) {
      throw std::invalid_argument(fmt::format("block '{}': period T must be > 0 and offset >= 0", block_name(b)));
    }
  }

  // Feedthrough graph: edge src -> b when an input of b that feeds through comes from src.
  std::vector<std::vector<int>> successors(static_cast<size_t>(n));
  std::vector<int> indegree(static_cast<size_t>(n), 0);
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < block(b).num_inputs(); ++i) {
      const InputSource& s = source(b, i);
      if (s.exported_input >= 0 || !feeds_through(block(b), i)) continue;
      successors[static_cast<size_t>(s.output.block)].push_back(b);
      ++indegree[static_cast<size_t>(b)];
    }
  }

  // Kahn's algorithm; ties broken by insertion order so the order is reproducible.
  order_.clear();
  std::vector<int> remaining = indegree;
  std::vector<char> placed(static_cast<size_t>(n), 0);
  for (bool progress = true; progress;) {
    progress = false;
    for (int b = 0; b < n; ++b) {
      if (placed[static_cast<size_t>(b)] || remaining[static_cast<size_t>(b)] != 0) continue;
      placed[static_cast<size_t>(b)] = 1;
      order_.push_back(b);
      for (int s : successors[static_cast<size_t>(b)]) --remaining[static_cast<size_t>(s)];
      progress = true;
    }
  }
  if (static_cast<int>(order_.size()) != n) {
    // Name one loop: walk the unplaced blocks (each has an unplaced predecessor) until a
    // block repeats.
    std::vector<int> predecessor(static_cast<size_t>(n), -1);
    for (int b = 0; b < n; ++b) {
      if (placed[static_cast<size_t>(b)]) continue;
      for (int s : successors[static_cast<size_t>(b)]) {
        if (!placed[static_cast<size_t>(s)]) predecessor[static_cast<size_t>(s)] = b;
      }
    }
    int start = 0;
    while (placed[static_cast<size_t>(start)] || predecessor[static_cast<size_t>(start)] < 0) ++start;
    std::vector<int> seen_at(static_cast<size_t>(n), -1);
    std::vector<int> walk;
    for (int b = start; seen_at[static_cast<size_t>(b)] < 0; b = predecessor[static_cast<size_t>(b)]) {
      seen_at[static_cast<size_t>(b)] = static_cast<int>(walk.size());
      walk.push_back(b);
    }
    const int repeat = predecessor[static_cast<size_t>(walk.back())];
    std::vector<int> loop(walk.begin() + seen_at[static_cast<size_t>(repeat)], walk.end());
    std::reverse(loop.begin(), loop.end());  // predecessor walk runs against the signal flow
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());  // start at the first-added
    std::string text;
    for (int b : loop) text += block_name(b) + " -> ";
    text += block_name(loop.front());
    throw std::invalid_argument("algebraic loop through blocks: " + text +
                                " (every block in it declares direct feedthrough; break it with a "
                                "block whose output comes from its state)");
  }

  // Bookkeeping of sampled and continuous blocks.
  is_sampled_.assign(static_cast<size_t>(n), 0);
  sampled_.clear();
  continuous_.clear();
  xc_offset_.assign(static_cast<size_t>(n), 0);
  num_xc_ = 0;
  continuous_input_size_ = 0;
  for (int b : order_) {
    if (block(b).period()) {
      is_sampled_[static_cast<size_t>(b)] = 1;
      sampled_.push_back(b);
    }
  }
  for (int b = 0; b < n; ++b) {
    xc_offset_[static_cast<size_t>(b)] = num_xc_;
    if (block(b).num_continuous_states() > 0) {
      continuous_.push_back(b);
      num_xc_ += block(b).num_continuous_states();
      for (const auto& spec : block(b).input_ports()) {
        if (spec.kind == PortKind::kVector) continuous_input_size_ += spec.size;
      }
    }
  }

  // Dependency masks, built along the evaluation order so sources are done first.
  needs_for_outputs_.assign(static_cast<size_t>(n), std::vector<char>(static_cast<size_t>(n), 0));
  needs_for_inputs_.assign(static_cast<size_t>(n), std::vector<char>(static_cast<size_t>(n), 0));
  for (int b : order_) {
    auto& out = needs_for_outputs_[static_cast<size_t>(b)];
    out[static_cast<size_t>(b)] = 1;
    for (int i = 0; i < block(b).num_inputs(); ++i) {
      const InputSource& s = source(b, i);
      if (s.exported_input >= 0) continue;
      if (feeds_through(block(b), i)) merge(out, needs_for_outputs_[static_cast<size_t>(s.output.block)]);
    }
  }
  for (int b = 0; b < n; ++b) {
    auto& in = needs_for_inputs_[static_cast<size_t>(b)];
    for (int i = 0; i < block(b).num_inputs(); ++i) {
      const InputSource& s = source(b, i);
      if (s.exported_input < 0) merge(in, needs_for_outputs_[static_cast<size_t>(s.output.block)]);
    }
  }
  derivative_mask_.assign(static_cast<size_t>(n), 0);
  for (int b : continuous_) merge(derivative_mask_, needs_for_inputs_[static_cast<size_t>(b)]);
  concurrency_.assign(static_cast<size_t>(n), 1);
  for (int b = 0; b < n; ++b) concurrency_[static_cast<size_t>(b)] = std::max(1, block(b).concurrent_outputs());

  // A block all of whose sources come before it in the evaluation order sees, when its output
  // is evaluated at an instant, the inputs its update would see after the whole instant's
  // evaluation; only such a block's output and update can be computed in one call. (A source
  // reached through an input without feedthrough may come later, closing a loop.)
  std::vector<int> position(static_cast<size_t>(n), 0);
  for (size_t i = 0; i < order_.size(); ++i) position[static_cast<size_t>(order_[i])] = static_cast<int>(i);
  inputs_precede_.assign(static_cast<size_t>(n), 1);
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < block(b).num_inputs(); ++i) {
      const InputSource& s = source(b, i);
      if (s.exported_input < 0 && position[static_cast<size_t>(s.output.block)] > position[static_cast<size_t>(b)]) {
        inputs_precede_[static_cast<size_t>(b)] = 0;
      }
    }
  }
}

DiagramContext Diagram::create_context() const {
  DiagramContext ctx;
  const auto n = static_cast<size_t>(num_blocks());
  ctx.states_.reserve(n);
  ctx.outputs_.resize(n);
  ctx.xd_scratch_.resize(n);
  for (size_t b = 0; b < n; ++b) {
    const Block& blk = *blocks_[b];
    BlockState x = blk.initial_state();
    if (x.xc.size() != blk.num_continuous_states() || x.xd.size() != blk.num_discrete_states()) {
      throw std::logic_error(fmt::format("block '{}': initial_state() has the wrong sizes", names_[b]));
    }
    ctx.states_.push_back(std::move(x));
    ctx.xd_scratch_[b].resize(blk.num_discrete_states());
    for (const auto& spec : blk.output_ports()) {
      PortValue v;
      if (spec.kind == PortKind::kVector) {
        v.vector = Eigen::VectorXd::Zero(spec.size);
      } else {
        v.frame = cv::Mat::zeros(spec.frame.rows, spec.frame.cols, spec.frame.type);
      }
      ctx.outputs_[b].push_back(std::move(v));
    }
  }
  for (const auto& spec : exported_inputs_) {
    PortValue v;
    if (spec.kind == PortKind::kVector) {
      v.vector = Eigen::VectorXd::Zero(spec.size);
    } else {
      v.frame = cv::Mat::zeros(spec.frame.rows, spec.frame.cols, spec.frame.type);
    }
    ctx.exported_inputs_.push_back(std::move(v));
  }
  // Input views point into the context's own output storage (stable: no reallocation later).
  ctx.input_values_.resize(n);
  for (size_t b = 0; b < n; ++b) {
    for (const InputSource& s : sources_[b]) {
      ctx.input_values_[b].push_back(
          s.exported_input >= 0 ? &ctx.exported_inputs_[static_cast<size_t>(s.exported_input)]
                                : &ctx.outputs_[static_cast<size_t>(s.output.block)][static_cast<size_t>(s.output.port)]);
    }
  }
  ctx.due_.assign(n, 0);
  ctx.mask_.assign(n, 0);
  ctx.group_.reserve(n);
  return ctx;
}

void Diagram::evaluate_block(double t, int b, DiagramContext& ctx, bool at_instant) const {
  const auto bi = static_cast<size_t>(b);
  auto& outs = ctx.outputs_[bi];
  OutputPorts y(std::span<PortValue>(outs.data(), outs.size()));
  const Block& blk = *blocks_[bi];
  if (at_instant && ctx.due_[bi] && blk.num_discrete_states() > 0 && inputs_precede_[bi]) {
    // The block's instant: its output and x_d[k+1] in one call (Block::output_and_update), the
    // latter into the scratch, committed by sample() once every due update has read x_d[k].
    ctx.xd_scratch_[bi] = ctx.states_[bi].xd;
    blk.output_and_update(t, ctx.states_[bi], ctx.inputs(b), y, ctx.xd_scratch_[bi]);
  } else {
    blk.output(t, ctx.states_[bi], ctx.inputs(b), y);
  }
  const auto& specs = blocks_[bi]->output_ports();
  for (size_t o = 0; o < specs.size(); ++o) {
    if (specs[o].kind == PortKind::kVector) {
      SACCADE_CHECK(outs[o].vector.size() == specs[o].size);
    } else {
      SACCADE_CHECK(outs[o].frame.rows == specs[o].frame.rows && outs[o].frame.cols == specs[o].frame.cols &&
                    outs[o].frame.type() == specs[o].frame.type);
    }
  }
}

void Diagram::evaluate_masked(double t, DiagramContext& ctx, const std::vector<char>& mask, bool at_instant,
                              bool held_too) const {
  auto active = [&](int b) {
    const auto bi = static_cast<size_t>(b);
    // A sampled block holds its output between its instants (except for the first outputs).
    return mask[bi] && (held_too || !is_sampled_[bi] || ctx.due_[bi]);
  };
  const size_t n = order_.size();
  for (size_t i = 0; i < n; ++i) {
    const int b = order_[i];
    if (!active(b)) continue;
    if (concurrency_[static_cast<size_t>(b)] <= 1) {
      evaluate_block(t, b, ctx, at_instant);
      continue;
    }
    // A run of active blocks that may evaluate side by side (Block::concurrent_outputs) and
    // that do not read each other, in evaluation order; blocks not evaluated now do not end it.
    auto& group = ctx.group_;
    group.clear();
    group.push_back(b);
    int parts = concurrency_[static_cast<size_t>(b)];
    size_t j = i + 1;
    for (; j < n; ++j) {
      const int c = order_[j];
      if (!active(c)) continue;
      if (concurrency_[static_cast<size_t>(c)] <= 1) break;
      bool independent = true;
      for (int a : group) {
        independent = independent && !needs_for_inputs_[static_cast<size_t>(c)][static_cast<size_t>(a)] &&
                      !needs_for_inputs_[static_cast<size_t>(a)][static_cast<size_t>(c)];
      }
      if (!independent) break;
      group.push_back(c);
      parts = std::min(parts, concurrency_[static_cast<size_t>(c)]);
    }
    i = j - 1;
    if (group.size() == 1) {
      evaluate_block(t, b, ctx, at_instant);
      continue;
    }
    parallel_for(static_cast<int>(group.size()), parts, [&](int begin, int end) {
      for (int k = begin; k < end; ++k) evaluate_block(t, group[static_cast<size_t>(k)], ctx, at_instant);
    });
  }
}

void Diagram::gather_continuous_state(const DiagramContext& ctx, Eigen::Ref<Eigen::VectorXd> xc) const {
  SACCADE_CHECK(xc.size() == num_xc_);
  for (int b : continuous_) {
    const auto& x = ctx.states_[static_cast<size_t>(b)].xc;
    xc.segment(xc_offset_[static_cast<size_t>(b)], x.size()) = x;
  }
}

void Diagram::scatter_continuous_state(Eigen::Ref<const Eigen::VectorXd> xc, DiagramContext& ctx) const {
  SACCADE_CHECK(xc.size() == num_xc_);
  for (int b : continuous_) {
    auto& x = ctx.states_[static_cast<size_t>(b)].xc;
    x = xc.segment(xc_offset_[static_cast<size_t>(b)], x.size());
  }
}

void Diagram::derivatives(double t, DiagramContext& ctx, Eigen::Ref<Eigen::VectorXd> xcdot) const {
  SACCADE_CHECK(xcdot.size() == num_xc_);
  evaluate_masked(t, ctx, derivative_mask_, false);
  for (int b : continuous_) {
    const auto bi = static_cast<size_t>(b);
    blocks_[bi]->derivatives(t, ctx.states_[bi], ctx.inputs(b),
                             xcdot.segment(xc_offset_[bi], blocks_[bi]->num_continuous_states()));
  }
}

void Diagram::continuous_block_inputs(double t, DiagramContext& ctx, Eigen::Ref<Eigen::VectorXd> u) const {
  SACCADE_CHECK(u.size() == continuous_input_size_);
  evaluate_masked(t, ctx, derivative_mask_, false);
  int offset = 0;
  for (int b : continuous_) {
    const InputPorts in = ctx.inputs(b);
    const auto& specs = blocks_[static_cast<size_t>(b)]->input_ports();
    for (size_t i = 0; i < specs.size(); ++i) {
      if (specs[i].kind != PortKind::kVector) continue;
      u.segment(offset, specs[i].size) = in[static_cast<int>(i)];
      offset += specs[i].size;
    }
  }
}

void Diagram::set_due(DiagramContext& ctx, const std::vector<char>& due) const {
  SACCADE_CHECK(due.size() == sampled_.size());
  std::fill(ctx.due_.begin(), ctx.due_.end(), 0);
  for (size_t i = 0; i < sampled_.size(); ++i) ctx.due_[static_cast<size_t>(sampled_[i])] = due[i];
}

void Diagram::sample(double t, DiagramContext& ctx, const std::vector<char>& extra_outputs) const {
  auto& mask = ctx.mask_;
  std::fill(mask.begin(), mask.end(), 0);
  for (int b : sampled_) {
    const auto bi = static_cast<size_t>(b);
    if (!ctx.due_[bi]) continue;
    merge(mask, needs_for_inputs_[bi]);
    mask[bi] = 1;  // a due block's own held output is refreshed at its instant
  }
  if (!extra_outputs.empty()) {
    for (size_t b = 0; b < mask.size(); ++b) {
      if (extra_outputs[b]) merge(mask, needs_for_outputs_[b]);
    }
  }
  // Every due block is in the mask: each whose inputs precede it computes its output and
  // x_d[k+1] here, in one call; the others' updates follow, once their inputs are all fresh.
  evaluate_masked(t, ctx, mask, true);
  for (int b : sampled_) {
    const auto bi = static_cast<size_t>(b);
    if (!ctx.due_[bi] || blocks_[bi]->num_discrete_states() == 0 || inputs_precede_[bi]) continue;
    ctx.xd_scratch_[bi] = ctx.states_[bi].xd;
    blocks_[bi]->update(t, ctx.states_[bi], ctx.inputs(b), ctx.xd_scratch_[bi]);
  }
  // All due updates read x_d[k]; commit x_d[k+1] only after every one has been computed.
  for (int b : sampled_) {
    const auto bi = static_cast<size_t>(b);
    if (!ctx.due_[bi] || blocks_[bi]->num_discrete_states() == 0) continue;
    ctx.states_[bi].xd.swap(ctx.xd_scratch_[bi]);
  }
  std::fill(ctx.due_.begin(), ctx.due_.end(), 0);
}

void Diagram::evaluate(double t, DiagramContext& ctx, const std::vector<char>& blocks_needed) const {
  auto& mask = ctx.mask_;
  std::fill(mask.begin(), mask.end(), 0);
  for (size_t b = 0; b < mask.size(); ++b) {
    if (blocks_needed[b]) merge(mask, needs_for_outputs_[b]);
  }
  evaluate_masked(t, ctx, mask, false);
}

void Diagram::initialize_outputs(double t, DiagramContext& ctx) const {
  std::fill(ctx.mask_.begin(), ctx.mask_.end(), 1);
  evaluate_masked(t, ctx, ctx.mask_, false, true);
}

std::vector<char> Diagram::dependencies_of_output(PortLocator where) const {
  return needs_for_outputs_[static_cast<size_t>(where.block)];
}

}  // namespace saccade::model
