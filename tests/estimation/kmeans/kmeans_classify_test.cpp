// The K-means tracker's classification kernel (eq. 3-4, estimation/kmeans/kmeans_classify.hpp)
// against the exhaustive loop written out here: every pixel's distance to every target centre,
// their minimum, and the minimum over all non-target centres, in the kernel's documented float
// expression. The dispatched kernel (AVX2 with its lower-bound skipping on a CPU that has it) and
// the portable one must give the same d_t and d_ti bit for bit, the same target/non-target
// decision for every pixel, and the exhaustive d_n on every pixel not decided early (every target
// pixel among them).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <random>

#include "estimation/kmeans/kmeans_classify.hpp"

namespace saccade::estimation::kmeans::internal {
namespace {

using Centres = ScaledCentres<kMaxAllNonTargetCentres>;

struct Chunk {
  alignas(32) std::array<float, kChunk> ky{}, ku{}, kv{}, fx{};
};

float distance(const Chunk& c, int q, const Centres& k, int j, float fy) {
  const float a = k.y[j] - c.ky[q];
  const float b = k.u[j] - c.ku[q];
  const float d = k.v[j] - c.kv[q];
  const float g = k.px[j] - c.fx[q];
  const float row = (k.py[j] - fy) * (k.py[j] - fy);
  return a * a + b * b + d * d + g * g + row;
}

using Kernel = void (*)(int, const float*, const float*, const float*, const float*, float, const CentreArrays&, int,
                        const CentreArrays&, const int*, int, int, float, float*, float*, float (*)[kChunk],
                        ChunkScratch&) noexcept;

// Runs `kernel` on random chunks whose pixels and centres are drawn around a few shared colours
// (so that many pixels are near ties and the lower bound both keeps and skips centres) and
// compares with the exhaustive loop; `targets` counts the target pixels seen.
void check_kernel(Kernel kernel, unsigned seed, long& targets) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  targets = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // A palette of colours shared by pixels and centres (scaled 8-bit levels).
    std::array<std::array<float, 3>, 6> palette{};
    for (auto& p : palette) {
      p = {255.0f * unit(rng), 255.0f * unit(rng), 255.0f * unit(rng)};
    }
    const auto pick = [&](float spread, float* out) {
      const auto& p = palette[static_cast<std::size_t>(rng() % palette.size())];
      for (int c = 0; c < 3; ++c) out[c] = p[static_cast<std::size_t>(c)] + spread * noise(rng);
    };
    const int len = 1 + static_cast<int>(rng() % kChunk);
    const int n = 1 + static_cast<int>(rng() % kMaxTargetCentres);
    const int m_all = 1 + static_cast<int>(rng() % kMaxAllNonTargetCentres);
    const int first = static_cast<int>(rng() % (kFirstCentres + 1));
    // The ratio that decides a pixel early (d_n <= decided d_t): 1, the plain classification,
    // or below it (the interior centres' clear non-target pixels, KMeansTrackerParams::
    // interior_min_reliability).
    const float decided = std::array<float, 3>{1.0f, 1.0f / 3.0f, 0.8f}[static_cast<std::size_t>(trial % 3)];
    const float sp = 16.0f / (10.0f + 80.0f * unit(rng));  // position_scale / rho
    const float fy = sp * (60.0f * unit(rng) - 30.0f);
    Chunk chunk;
    const int x0 = -static_cast<int>(rng() % 60);
    for (int q = 0; q < kChunk; ++q) {
      float k[3];
      pick(trial % 2 == 0 ? 3.0f : 20.0f, k);
      chunk.ky[static_cast<std::size_t>(q)] = k[0];
      chunk.ku[static_cast<std::size_t>(q)] = k[1];
      chunk.kv[static_cast<std::size_t>(q)] = k[2];
      chunk.fx[static_cast<std::size_t>(q)] = sp * static_cast<float>(x0 + q);
    }
    Centres tc{};
    Centres nc{};
    const auto fill = [&](Centres& c, int count) {
      for (int j = 0; j < count; ++j) {
        float k[3];
        pick(8.0f, k);
        c.y[static_cast<std::size_t>(j)] = k[0];
        c.u[static_cast<std::size_t>(j)] = k[1];
        c.v[static_cast<std::size_t>(j)] = k[2];
        c.px[static_cast<std::size_t>(j)] = sp * (200.0f * unit(rng) - 100.0f);
        c.py[static_cast<std::size_t>(j)] = sp * (200.0f * unit(rng) - 100.0f);
      }
    };
    fill(tc, n);
    fill(nc, m_all);
    if (trial % 5 == 0 && m_all > 1) {
      nc.y[1] = tc.y[0];  // a non-target centre of exactly a target colour: exact ties
      nc.u[1] = tc.u[0];
      nc.v[1] = tc.v[0];
      nc.px[1] = tc.px[0];
      nc.py[1] = tc.py[0];
    }
    std::array<int, kMaxAllNonTargetCentres> order{};
    for (int j = 0; j < m_all; ++j) order[static_cast<std::size_t>(j)] = m_all - 1 - j;  // any permutation
    alignas(32) float d_t[kChunk];
    alignas(32) float d_n[kChunk];
    alignas(32) float d_ti[kMaxTargetCentres][kChunk];
    ChunkScratch scratch;
    kernel(len, chunk.ky.data(), chunk.ku.data(), chunk.kv.data(), chunk.fx.data(), fy, tc.arrays(), n, nc.arrays(),
           order.data(), m_all, first, decided, d_t, d_n, d_ti, scratch);
    for (int q = 0; q < len; ++q) {
      float want_t = std::numeric_limits<float>::infinity();
      for (int i = 0; i < n; ++i) {
        const float d = distance(chunk, q, tc, i, fy);
        ASSERT_EQ(d_ti[i][q], d) << "trial " << trial << " pixel " << q << " target centre " << i;
        want_t = std::min(want_t, d);
      }
      float want_n = std::numeric_limits<float>::infinity();
      for (int j = 0; j < m_all; ++j) want_n = std::min(want_n, distance(chunk, q, nc, j, fy));
      ASSERT_EQ(d_t[q], want_t) << "trial " << trial << " pixel " << q;
      const bool target = want_t < want_n;
      ASSERT_EQ(d_t[q] < d_n[q], target) << "trial " << trial << " pixel " << q;
      // d_n is exact unless the pixel is decided (want_n <= decided want_t), which it tells.
      ASSERT_EQ(d_n[q] <= decided * d_t[q], want_n <= decided * want_t) << "trial " << trial << " pixel " << q;
      if (decided * want_t < want_n) {
        ASSERT_EQ(d_n[q], want_n) << "trial " << trial << " pixel " << q;
      }
      targets += target ? 1 : 0;
    }
  }
}

TEST(KMeansClassifyChunk, PortableKernelEqualsTheExhaustiveLoop) {
  long targets = 0;
  check_kernel(&classify_chunk_portable, 7, targets);
  EXPECT_GT(targets, 1000);
}

TEST(KMeansClassifyChunk, DispatchedKernelEqualsTheExhaustiveLoop) {
  std::printf("classify_chunk uses %s\n", classify_chunk_uses_avx2() ? "AVX2" : "the portable kernel");
  for (const unsigned seed : {7u, 8u}) {
    long targets = 0;
    check_kernel(&classify_chunk, seed, targets);
    EXPECT_GT(targets, 1000);
  }
}

}  // namespace
}  // namespace saccade::estimation::kmeans::internal
