// Body of the pixel screen's SIMD kernels (bayer_pixel_screen.hpp), included by
// bayer_pixel_screen.cpp once per instruction set inside a namespace that defines
//   Vec, kLanes, load(p), store(p, v), set1(int), avg(a, b), subs(a, b), adds(a, b),
//   min8(a, b), max8(a, b), and_(a, b), or_(a, b), xor_(a, b), sub8(a, b), nonzero_bits(v),
//   Shift, make_shift(k), srl8(v, shift) (each byte shifted right by k bits),
//   any_nonzero(v) (whether some lane is non-zero; one vptest with AVX2),
//   deinterleave_block(raw, e, o) (2 kLanes raw bytes -> kLanes even, kLanes odd)
// and SACCADE_KERNEL_TARGET (the target attribute of every function here), after the sinks
// (MomentsSink, VisitSink) and bit_index_sum of bayer_pixel_screen.cpp.
// No include guard: meant to be included more than once.
//
// One call runs a whole frame: the rows are split into even/odd column planes one row ahead
// (a ring of three rows in L1), and every pixel row is screened block by block (kLanes even and
// kLanes odd columns); the blocks with a survivor get their exact colours and hand each
// survivor to the sink. The constants are set once a frame, not once a row: a 512-pixel row is
// only 8 AVX2 blocks.

// Exact (a + b + c + d + 2) >> 2 from rounded byte averages. With x = avg(a, b) and
// y = avg(c, d) (each (s + 1) >> 1, s the pair's sum), avg(x, y) is the exact value or one more:
// one more exactly when a pair's sum was odd (its half was rounded up) and x + y is odd
// (docs/zhao-vision.md, sec. 4, works the cases; KernelDemosaicIsExact checks them all).
SACCADE_KERNEL_TARGET inline Vec mean4_exact(Vec a, Vec b, Vec c, Vec d) {
  const Vec x = avg(a, b);
  const Vec y = avg(c, d);
  const Vec odd_pair = or_(xor_(a, b), xor_(c, d));
  const Vec correction = and_(and_(odd_pair, xor_(x, y)), set1(1));
  return sub8(avg(x, y), correction);
}

SACCADE_KERNEL_TARGET inline void deinterleave(const std::uint8_t* raw, int n, std::uint8_t* e, std::uint8_t* o) {
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    deinterleave_block(raw + 2 * i, e + i, o + i);
  }
  for (; i < n; ++i) {
    e[i] = raw[2 * i];
    o[i] = raw[2 * i + 1];
  }
  // From the raw row, not from the planes just stored (a byte load from a vector store that has
  // not retired stalls).
  o[-1] = raw[1];          // pixel column -1 reflects to column 1
  e[n] = raw[2 * n - 2];   // pixel column 2n reflects to column 2n - 2
}

// Site kinds of one column parity of a row: an R or a B sample, or a G sample whose row's other
// colour (its horizontal neighbours) is R or B.
constexpr int kSiteR = 0;
constexpr int kSiteB = 2;
constexpr int kSiteGRow = 3;  // G in an R row: horizontal pair R, vertical pair B
constexpr int kSiteGBow = 4;  // G in a B row: horizontal pair B, vertical pair R

// The screen's constants as vectors (bayer_pixel_screen.hpp, ScreenGroup). The screen's
// colours are approximate (a 4-sample mean one level high at most, every other value exact), so
// each bound x_c - x_o >= k is tested as x_c - x_o >= k - 1 and V as x_c >= v_min; together
//   x_c > T = max(v_min - 1, x_o0 + k0 - 2, x_o1 + k1 - 2),  i.e.  subs(x_c, T) != 0,
// with the sums saturating at 255 (then no x_c passes, as none can). For k >= 2 the term is
// adds(x_o, k - 2) (kLean: every term of every group is of that form); for k < 2 it is
// subs(x_o, 2 - k), which cannot wrap below 0 (and 0 <= v_min - 1 anyway).
struct GroupVec {
  Vec v_floor;   // v_min - 1
  Vec add0, sub0, add1, sub1;  // x_o + add - sub, saturating (add or sub is 0)
};

template <bool kLean>
SACCADE_KERNEL_TARGET inline Vec term(Vec x, Vec add, Vec sub) {
  if constexpr (kLean) {
    return adds(x, add);
  } else {
    return subs(adds(x, add), sub);
  }
}

// Nonzero lanes: the colour passes the group (approximate form, see GroupVec).
template <bool kLean>
SACCADE_KERNEL_TARGET inline Vec group_pass(const GroupVec& gv, Vec top, Vec o0, Vec o1) {
  const Vec floor = max8(gv.v_floor, max8(term<kLean>(o0, gv.add0, gv.sub0), term<kLean>(o1, gv.add1, gv.sub1)));
  return subs(top, floor);
}

// kGroups: bit c set if the group of largest channel c is in use (groups[c] then holds it).
template <int kGroups, bool kLean>
SACCADE_KERNEL_TARGET inline Vec screen_pass(const GroupVec* groups, Vec r, Vec g, Vec b) {
  Vec any = set1(0);
  if constexpr ((kGroups & 1) != 0) {
    any = group_pass<kLean>(groups[0], r, g, b);
  }
  if constexpr ((kGroups & 2) != 0) {
    any = or_(any, group_pass<kLean>(groups[1], g, r, b));
  }
  if constexpr ((kGroups & 4) != 0) {
    any = or_(any, group_pass<kLean>(groups[2], b, r, g));
  }
  return any;
}

// The sufficient condition (SureGroup) as vectors; `disabled` is all ones for a group without one.
struct SureVec {
  Vec v_min, disabled;
  Shift s, up, down;
  Vec reject_up_on, reject_down_on;  // all ones where the converse bound exists
  Shift reject_up, reject_down;
};

// Channel c's sufficient condition and its converse (top = x_c, next, prev as in SureGroup):
// `fail` is zero in the lanes that meet the condition; the converse rejects the lanes set in
// `reject` (those where top is the largest channel, `largest` = 0, and the hue is beyond the
// bound). Where top is not the largest channel, d wraps, but `largest` is non-zero there.
SACCADE_KERNEL_TARGET inline void sure_classify(const SureVec& sv, Vec top, Vec next, Vec prev, Vec& fail,
                                                std::uint64_t& reject) {
  const Vec m = min8(next, prev);
  const Vec d = sub8(top, m);
  const Vec up = subs(next, prev);
  const Vec down = subs(prev, next);
  const Vec largest = or_(subs(next, top), subs(prev, top));
  fail = or_(largest, subs(sv.v_min, top));
  fail = or_(fail, subs(m, srl8(top, sv.s)));
  fail = or_(fail, subs(up, srl8(d, sv.up)));
  fail = or_(fail, subs(down, srl8(d, sv.down)));
  fail = or_(fail, sv.disabled);
  const Vec beyond = or_(and_(subs(up, srl8(d, sv.reject_up)), sv.reject_up_on),
                         and_(subs(down, srl8(d, sv.reject_down)), sv.reject_down_on));
  reject = nonzero_bits(beyond) & ~nonzero_bits(largest);
}

// fail: zero lanes where some group's sufficient condition holds; reject: the lanes some
// group's converse rejects.
template <int kGroups>
SACCADE_KERNEL_TARGET inline void sure_classify_any(const SureVec* sure, Vec r, Vec g, Vec b, Vec& fail,
                                                    std::uint64_t& reject) {
  fail = set1(0xFF);
  reject = 0;
  Vec f;
  std::uint64_t j;
  if constexpr ((kGroups & 1) != 0) {
    sure_classify(sure[0], r, g, b, f, j);
    fail = f;
    reject = j;
  }
  if constexpr ((kGroups & 2) != 0) {
    sure_classify(sure[1], g, b, r, f, j);
    fail = min8(fail, f);
    reject |= j;
  }
  if constexpr ((kGroups & 4) != 0) {
    sure_classify(sure[2], b, r, g, f, j);
    fail = min8(fail, f);
    reject |= j;
  }
}

// (R, G, B) of one site kind from its own sample, the horizontal and vertical pair means and the
// two 4-sample means (G and the other of R/B at an R or B site).
template <int kSite>
SACCADE_KERNEL_TARGET inline void site_rgb(Vec own, Vec hor, Vec vert, Vec g4, Vec other4, Vec& r, Vec& g, Vec& b) {
  if constexpr (kSite == kSiteR) {
    r = own, g = g4, b = other4;
  } else if constexpr (kSite == kSiteB) {
    r = other4, g = g4, b = own;
  } else if constexpr (kSite == kSiteGRow) {
    r = hor, g = own, b = vert;
  } else {
    r = vert, g = own, b = hor;
  }
}

// One pixel row's state for the blocks with survivors: where its planes are, the sink and the
// row's sums (selected count, column sum, selected at X = 0 or W - 1).
template <typename Sink>
struct RowState {
  const SureVec* sure;
  const std::uint8_t* const (*planes)[3][2];
  int n;
  int y;
  Sink* sink;
  int m0 = 0;
  int mx = 0;
  int ends = 0;
};

// The survivors of block i of a row (bits0, bits1: the even and odd columns the screen kept).
// With Sink::kSureAccept, those that meet the sufficient condition are selected here; every
// other one goes to sink.decide(x, y, r, g, b) with its exact colour (even columns first),
// which returns 1 if selected. Out of line: the screening loop keeps its registers.
template <int kSite0, int kSite1, int kGroups, typename Sink>
SACCADE_KERNEL_TARGET __attribute__((noinline)) void block_survivors(RowState<Sink>& row, int i, std::uint64_t bits0,
                                                                    std::uint64_t bits1) {
  const std::uint8_t* const (&planes)[3][2] = *row.planes;
  const int n = row.n;
  const int last_x = 2 * n - 1;
  const int lanes = n - i < kLanes ? n - i : kLanes;
  const std::uint64_t valid = lanes >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << lanes) - 1;
  bits0 &= valid;
  bits1 &= valid;
  // Exact colours (the loads and pairs as in screen_row_sites; 4-sample means with the rounding
  // corrected).
  const Vec eh0 = load(planes[1][0] + i);
  const Vec oh0 = load(planes[1][1] + i);
  const Vec oh_left = load(planes[1][1] + i - 1);
  const Vec eh_right = load(planes[1][0] + i + 1);
  const Vec ea0 = load(planes[0][0] + i);
  const Vec eb0 = load(planes[2][0] + i);
  const Vec oa0 = load(planes[0][1] + i);
  const Vec ob0 = load(planes[2][1] + i);
  const Vec hor0 = avg(oh_left, oh0);
  const Vec vert0 = avg(ea0, eb0);
  const Vec hor1 = avg(eh0, eh_right);
  const Vec vert1 = avg(oa0, ob0);
  Vec g4_0 = vert0, other4_0 = vert0, g4_1 = vert1, other4_1 = vert1;
  if constexpr (kSite0 == kSiteR || kSite0 == kSiteB) {
    g4_0 = mean4_exact(oh_left, oh0, ea0, eb0);
    other4_0 = mean4_exact(load(planes[0][1] + i - 1), load(planes[2][1] + i - 1), oa0, ob0);
  }
  if constexpr (kSite1 == kSiteR || kSite1 == kSiteB) {
    g4_1 = mean4_exact(eh0, eh_right, oa0, ob0);
    other4_1 = mean4_exact(ea0, eb0, load(planes[0][0] + i + 1), load(planes[2][0] + i + 1));
  }
  Vec r0, g0, b0, r1, g1, b1;
  site_rgb<kSite0>(eh0, hor0, vert0, g4_0, other4_0, r0, g0, b0);
  site_rgb<kSite1>(oh0, hor1, vert1, g4_1, other4_1, r1, g1, b1);
  if constexpr (Sink::kSureAccept) {
    // Selected without the table: count, column sum (x = 2 (i + lane) + parity) and border.
    Vec fail0, fail1;
    std::uint64_t reject0, reject1;
    sure_classify_any<kGroups>(row.sure, r0, g0, b0, fail0, reject0);
    sure_classify_any<kGroups>(row.sure, r1, g1, b1, fail1, reject1);
    const std::uint64_t sure0 = bits0 & ~nonzero_bits(fail0);
    const std::uint64_t sure1 = bits1 & ~nonzero_bits(fail1);
    const int count0 = __builtin_popcountll(sure0);
    const int count1 = __builtin_popcountll(sure1);
    row.m0 += count0 + count1;
    row.mx += count0 * 2 * i + count1 * (2 * i + 1) + 2 * (bit_index_sum(sure0) + bit_index_sum(sure1));
    if (i == 0) {
      row.ends += static_cast<int>(sure0 & 1);  // X = 0
    }
    if (last_x / 2 - i < kLanes) {
      row.ends += static_cast<int>((sure1 >> (last_x / 2 - i)) & 1);  // X = W - 1
    }
    bits0 &= ~(sure0 | reject0);  // the table decides the rest
    bits1 &= ~(sure1 | reject1);
    if ((bits0 | bits1) == 0) {
      return;
    }
  }
  alignas(32) std::uint8_t colours[2][3][kLanes];
  store(colours[0][0], r0);
  store(colours[0][1], g0);
  store(colours[0][2], b0);
  store(colours[1][0], r1);
  store(colours[1][1], g1);
  store(colours[1][2], b1);
  int m0 = 0;
  int mx = 0;
  int ends = 0;
  while (bits0 != 0) {
    const int lane = __builtin_ctzll(bits0);
    bits0 &= bits0 - 1;
    const int x = 2 * (i + lane);
    const int one = row.sink->decide(x, row.y, colours[0][0][lane], colours[0][1][lane], colours[0][2][lane]);
    m0 += one;
    mx += one * x;
    ends += one & static_cast<int>(x == 0);
  }
  while (bits1 != 0) {
    const int lane = __builtin_ctzll(bits1);
    bits1 &= bits1 - 1;
    const int x = 2 * (i + lane) + 1;
    const int one = row.sink->decide(x, row.y, colours[1][0][lane], colours[1][1][lane], colours[1][2][lane]);
    m0 += one;
    mx += one * x;
    ends += one & static_cast<int>(x == last_x);
  }
  row.m0 += m0;
  row.mx += mx;
  row.ends += ends;
}

// Screens pixel row y: planes[r][p] are the even (p = 0) and odd (p = 1) column planes of the
// rows above (r = 0), this one (r = 1) and below (r = 2). The blocks with a survivor go to
// block_survivors; ends with sink.end_row(y, count, column sum, selected at X = 0 or W - 1).
template <int kSite0, int kSite1, int kGroups, bool kLean, typename Sink>
SACCADE_KERNEL_TARGET inline void screen_row_sites(const GroupVec* groups, const SureVec* sure,
                                                   const std::uint8_t* const (&planes)[3][2], int n, int y,
                                                   Sink& sink) {
  RowState<Sink> row{sure, &planes, n, y, &sink};
  const std::uint8_t* e_above = planes[0][0];
  const std::uint8_t* o_above = planes[0][1];
  const std::uint8_t* e_here = planes[1][0];
  const std::uint8_t* o_here = planes[1][1];
  const std::uint8_t* e_below = planes[2][0];
  const std::uint8_t* o_below = planes[2][1];
  constexpr bool kRb0 = kSite0 == kSiteR || kSite0 == kSiteB;
  constexpr bool kRb1 = kSite1 == kSiteR || kSite1 == kSiteB;
  for (int i = 0; i < n; i += kLanes) {
    // Even columns 2i: horizontal pair o[i - 1], o[i]; vertical pair e_above[i], e_below[i];
    // diagonals o_above/o_below[i - 1], [i]. Odd columns 2i + 1: horizontal e[i], e[i + 1];
    // vertical o_above[i], o_below[i]; diagonals e_above/e_below[i], [i + 1].
    const Vec eh0 = load(e_here + i);
    const Vec oh0 = load(o_here + i);
    const Vec hor0 = avg(load(o_here + i - 1), oh0);
    const Vec vert0 = avg(load(e_above + i), load(e_below + i));
    const Vec hor1 = avg(eh0, load(e_here + i + 1));
    const Vec vert1 = avg(load(o_above + i), load(o_below + i));
    // Screen colours: 4-sample means as avg of avgs (exact or one high).
    Vec g4_0 = vert0, other4_0 = vert0, g4_1 = vert1, other4_1 = vert1;
    if constexpr (kRb0) {
      g4_0 = avg(hor0, vert0);
      other4_0 = avg(avg(load(o_above + i - 1), load(o_below + i - 1)), vert1);
    }
    if constexpr (kRb1) {
      g4_1 = avg(hor1, vert1);
      other4_1 = avg(vert0, avg(load(e_above + i + 1), load(e_below + i + 1)));
    }
    Vec r0, g0, b0, r1, g1, b1;
    site_rgb<kSite0>(eh0, hor0, vert0, g4_0, other4_0, r0, g0, b0);
    site_rgb<kSite1>(oh0, hor1, vert1, g4_1, other4_1, r1, g1, b1);
    const Vec pass0 = screen_pass<kGroups, kLean>(groups, r0, g0, b0);
    const Vec pass1 = screen_pass<kGroups, kLean>(groups, r1, g1, b1);
    if (__builtin_expect(any_nonzero(or_(pass0, pass1)), 0)) {  // rare: most blocks have no survivor
      block_survivors<kSite0, kSite1, kGroups>(row, i, nonzero_bits(pass0), nonzero_bits(pass1));
    }
  }
  sink.end_row(y, row.m0, row.mx, row.ends);
}

// Site kinds (even column, odd column) of a row whose samples are colours c0, c1 (0 R, 1 G, 2 B):
// row kind 0 = (R, G), 1 = (G, R), 2 = (B, G), 3 = (G, B).
inline int row_kind(int c0, int c1) { return c0 == 0 ? 0 : (c1 == 0 ? 1 : (c0 == 2 ? 2 : 3)); }

template <int kGroups, bool kLean, typename Sink>
SACCADE_KERNEL_TARGET void screen_frame_groups(const ScreenSetup& setup, const std::uint8_t* frame, std::ptrdiff_t step,
                                               int width, int height, Sink& sink) {
  GroupVec groups[3];
  for (int k = 0; k < setup.group_count; ++k) {
    const ScreenGroup& s = setup.groups[static_cast<std::size_t>(k)];
    // Others in the order group_pass gets them: R's are (G, B), G's (R, B), B's (R, G).
    const int k0 = s.k[0] - 2;
    const int k1 = s.k[1] - 2;
    groups[s.channel] = GroupVec{set1(s.v_min - 1), set1(k0 > 0 ? k0 : 0), set1(k0 < 0 ? -k0 : 0),
                                 set1(k1 > 0 ? k1 : 0), set1(k1 < 0 ? -k1 : 0)};
  }
  SureVec sure[3];
  for (int c = 0; c < 3; ++c) {
    const SureGroup& sg = setup.sure[static_cast<std::size_t>(c)];
    sure[c] = SureVec{set1(sg.enabled ? sg.v_min : 0),
                      set1(sg.enabled ? 0 : 0xFF),
                      make_shift(sg.shift_s),
                      make_shift(sg.shift_up),
                      make_shift(sg.shift_down),
                      set1((setup.group_mask & (1 << c)) != 0 && sg.reject_up >= 0 ? 0xFF : 0),
                      set1((setup.group_mask & (1 << c)) != 0 && sg.reject_down >= 0 ? 0xFF : 0),
                      make_shift(sg.reject_up >= 0 ? sg.reject_up : 0),
                      make_shift(sg.reject_down >= 0 ? sg.reject_down : 0)};
  }
  const int n = width / 2;
  // Even- and odd-column planes of three pixel rows (a ring indexed by y mod 3), padded for the
  // neighbour loads; zeroed so that no load reads indeterminate bytes.
  constexpr int kStride = kMaxScreenWidth / 2 + 2 * kPlanePad;
  alignas(64) std::uint8_t storage[3][2][kStride];
  std::memset(storage, 0, sizeof(storage));
  const auto plane = [&storage](int y, int parity) { return storage[y % 3][parity] + kPlanePad; };
  const auto fill = [&](int y) { deinterleave(frame + y * step, n, plane(y, 0), plane(y, 1)); };
  const int kinds[2] = {row_kind(setup.colour[0], setup.colour[1]), row_kind(setup.colour[2], setup.colour[3])};
  fill(0);
  fill(1);
  for (int y = 0; y < height; ++y) {
    if (y >= 1 && y + 1 < height) {
      fill(y + 1);
    }
    // Reflect-101 beyond the top and bottom rows.
    const int above = y > 0 ? y - 1 : 1;
    const int below = y + 1 < height ? y + 1 : height - 2;
    const std::uint8_t* const rows[3][2] = {
        {plane(above, 0), plane(above, 1)}, {plane(y, 0), plane(y, 1)}, {plane(below, 0), plane(below, 1)}};
    switch (kinds[y & 1]) {
      case 0: screen_row_sites<kSiteR, kSiteGRow, kGroups, kLean>(groups, sure, rows, n, y, sink); break;
      case 1: screen_row_sites<kSiteGRow, kSiteR, kGroups, kLean>(groups, sure, rows, n, y, sink); break;
      case 2: screen_row_sites<kSiteB, kSiteGBow, kGroups, kLean>(groups, sure, rows, n, y, sink); break;
      default: screen_row_sites<kSiteGBow, kSiteB, kGroups, kLean>(groups, sure, rows, n, y, sink); break;
    }
  }
}

template <typename Sink>
SACCADE_KERNEL_TARGET void screen_frame(const ScreenSetup& setup, const std::uint8_t* frame, std::ptrdiff_t step,
                                        int width, int height, Sink& sink) {
  bool lean = true;
  for (int k = 0; k < setup.group_count; ++k) {
    lean = lean && setup.groups[static_cast<std::size_t>(k)].k[0] >= 2 && setup.groups[static_cast<std::size_t>(k)].k[1] >= 2;
  }
#define SACCADE_SCREEN_CASE(mask)                                                            \
  case mask:                                                                                 \
    if (lean) {                                                                              \
      screen_frame_groups<mask, true>(setup, frame, step, width, height, sink);              \
    } else {                                                                                 \
      screen_frame_groups<mask, false>(setup, frame, step, width, height, sink);             \
    }                                                                                        \
    return;
  switch (setup.group_mask) {
    SACCADE_SCREEN_CASE(1)
    SACCADE_SCREEN_CASE(2)
    SACCADE_SCREEN_CASE(3)
    SACCADE_SCREEN_CASE(4)
    SACCADE_SCREEN_CASE(5)
    SACCADE_SCREEN_CASE(6)
    SACCADE_SCREEN_CASE(7)
    default:  // no group: eq. (8) accepts no colour at all; the sink sees empty rows
      for (int y = 0; y < height; ++y) {
        sink.end_row(y, 0, 0, 0);
      }
      return;
  }
#undef SACCADE_SCREEN_CASE
}

SACCADE_KERNEL_TARGET ImageMoments frame_moments(const ScreenSetup& setup, const HueDecisionTable& table,
                                                 const std::uint8_t* frame, std::ptrdiff_t step, int width, int height) {
  MomentsSink sink(table, height);
  screen_frame(setup, frame, step, width, height, sink);
  return sink.moments;
}

SACCADE_KERNEL_TARGET void frame_survivors(const ScreenSetup& setup, const std::uint8_t* frame, std::ptrdiff_t step,
                                           int width, int height, SurvivorFn visit, void* context) {
  VisitSink sink{visit, context};
  screen_frame(setup, frame, step, width, height, sink);
}
