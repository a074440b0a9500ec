// The SAD5 / SAD1 inner loops (private to src/sense). Deliberately without an include
// guard for its second half: sad5_matcher.cpp includes it once per instruction set, inside
// `#pragma GCC target("avx2")` with 16 lanes for the AVX2 build and plainly with 8 lanes
// for the portable one, with HARMEX_SAD5_ISA naming the namespace. Every helper must be
// compiled under the target of the kernel that inlines it (GCC lowers vectors wider than
// a function's target lane by lane, even after inlining it into a wider target), hence
// this header rather than one templated function.
//
// Data layout: for one image row, costs are [x][d] with the disparities contiguous,
// padded to a multiple of 16, so every running sum is a vector add over d:
//   vertical sums   V(x, d) += AD(y + hh, x, d) - AD(y - hh - 1, x, d)
//   window sums     S(x, d)  = S(x - 1, d) + V(x + hw, d) - V(x - hw - 1, d)
// and the five-window cost is S(x) + the two smallest of the four corner sums
// S(x -+ ox, y -+ oy), read from a ring of the last 2 oy + 1 rows of window sums. Costs
// are int16 (signed: SSE2 has signed 16-bit min and compare only). The right image's best
// disparities come from the same costs: lane d of left pixel x is right pixel x - d, so a
// register of running minima shifted up one lane per pixel tracks them (no second pass).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>

#include "harmex/sense/sad5_matcher.hpp"

#ifndef HARMEX_SENSE_SAD5_KERNEL_TYPES
#define HARMEX_SENSE_SAD5_KERNEL_TYPES
namespace harmex::sense::sad5_detail {

constexpr int kLanes = 16;
constexpr std::int16_t kMaxCost = std::numeric_limits<std::int16_t>::max();

struct Geometry {
  int width = 0, height = 0;
  int nd = 0, nd_pad = 0;  // disparities, and padded to a multiple of kLanes
  int hw = 0, hh = 0;      // half window
  int ox = 0, oy = 0;      // corner window offsets (0 for one window)
  int pv = 0;              // column padding of the vertical sums
  int wv = 0, ws = 0;      // padded widths of vertical sums and window sums
  int ring = 1;            // rows of window sums kept (2 oy + 1)
  int ad_shift = 0;        // absolute differences are shifted right so costs fit in int16
};

struct Job {
  const Geometry* g = nullptr;
  const Sad5Params* p = nullptr;
  const cv::Mat* lpad = nullptr;     // H x wv, CV_8U: left row, columns clamped
  const cv::Mat* rrev = nullptr;     // H x (W + 2 pv + nd_pad), CV_8U: right row, reversed
  const cv::Mat* texture = nullptr;  // H x W, CV_32F: mean |Sobel_x| over the window
  std::int16_t* vsum = nullptr;      // wv x nd_pad
  std::int16_t* sring = nullptr;     // ring x ws x nd_pad
  std::int16_t* row_buf = nullptr;   // 4 W + nd_pad scratch values
  float* row_off = nullptr;          // W sub-pixel offsets
  cv::Mat* out = nullptr;            // H x W, CV_32F
  Sad5Stats* stats = nullptr;
};

}  // namespace harmex::sense::sad5_detail

#define HARMEX_ALWAYS_INLINE inline __attribute__((always_inline))
#endif  // HARMEX_SENSE_SAD5_KERNEL_TYPES

#ifndef HARMEX_SAD5_ISA
#error "define HARMEX_SAD5_ISA (the namespace of this instruction-set build) first"
#endif

namespace harmex::sense::sad5_detail::HARMEX_SAD5_ISA {

#ifndef HARMEX_SAD5_LANES
#error "define HARMEX_SAD5_LANES (16-bit lanes per vector: 8 or 16) first"
#endif

// The vector width of this build: 16 lanes (one AVX2 register) or 8 (one SSE2 / NEON
// register). A width the target does not have natively would be lowered lane by lane.
constexpr int kL = HARMEX_SAD5_LANES;
static_assert(kL == 8 || kL == 16);
static_assert(kLanes % kL == 0, "disparities are padded to a multiple of every width");
using Vec = std::int16_t __attribute__((vector_size(2 * HARMEX_SAD5_LANES)));
using Bytes = std::uint8_t __attribute__((vector_size(HARMEX_SAD5_LANES)));

HARMEX_ALWAYS_INLINE Vec load(const std::int16_t* p) {
  Vec v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
HARMEX_ALWAYS_INLINE void store(std::int16_t* p, const Vec& v) { std::memcpy(p, &v, sizeof v); }
HARMEX_ALWAYS_INLINE Vec load_bytes(const std::uint8_t* p) {
  Bytes b;
  std::memcpy(&b, p, sizeof b);
  return __builtin_convertvector(b, Vec);
}
HARMEX_ALWAYS_INLINE Vec vmin(const Vec& a, const Vec& b) { return a < b ? a : b; }
HARMEX_ALWAYS_INLINE Vec vmax(const Vec& a, const Vec& b) { return a < b ? b : a; }
HARMEX_ALWAYS_INLINE Vec absdiff(const Vec& a, const Vec& b) { return vmax(a, b) - vmin(a, b); }
#if HARMEX_SAD5_LANES == 16
HARMEX_ALWAYS_INLINE Vec splat(std::int16_t x) {
  return Vec{x, x, x, x, x, x, x, x, x, x, x, x, x, x, x, x};
}
HARMEX_ALWAYS_INLINE std::int16_t hmin(const Vec& in) {
  Vec v = vmin(
      in, __builtin_shufflevector(in, in, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7));
  v = vmin(v, __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11));
  v = vmin(v, __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13));
  v = vmin(v, __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14));
  return v[0];
}
// Lane i of the result is lane i-1 of `cur`, lane 0 is the top lane of `prev`: the
// disparity lanes of a right-image pixel move up by one as the left pixel moves right.
HARMEX_ALWAYS_INLINE Vec shift_up(const Vec& prev, const Vec& cur) {
  return __builtin_shufflevector(prev, cur, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28,
                                 29, 30);
}
#else
HARMEX_ALWAYS_INLINE Vec splat(std::int16_t x) { return Vec{x, x, x, x, x, x, x, x}; }
HARMEX_ALWAYS_INLINE std::int16_t hmin(const Vec& in) {
  Vec v = vmin(in, __builtin_shufflevector(in, in, 4, 5, 6, 7, 0, 1, 2, 3));
  v = vmin(v, __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5));
  v = vmin(v, __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6));
  return v[0];
}
HARMEX_ALWAYS_INLINE Vec shift_up(const Vec& prev, const Vec& cur) {
  return __builtin_shufflevector(prev, cur, 7, 8, 9, 10, 11, 12, 13, 14);
}
#endif

HARMEX_ALWAYS_INLINE int nvec_of(const Geometry& g) { return g.nd_pad / kL; }

// Adds (sign = +1) or removes the absolute differences of image row y to/from the vertical
// window sums, for every padded column and disparity.
template <int kSign>
HARMEX_ALWAYS_INLINE void accumulate_row(const Job& job, int y, std::int16_t* vsum) {
  // Geometry is copied into locals: the stores below go through memcpy and could alias it.
  const Geometry g = *job.g;
  const std::uint8_t* l = job.lpad->ptr<std::uint8_t>(y);
  const std::uint8_t* r = job.rrev->ptr<std::uint8_t>(y);
  const int base = g.width + 2 * g.pv - 1;
  for (int j = 0; j < g.wv; ++j) {
    const Vec lv = splat(l[j]);
    const std::uint8_t* rp = r + (base - j);
    std::int16_t* vp = vsum + static_cast<std::size_t>(j) * g.nd_pad;
    for (int k = 0; k < nvec_of(g); ++k) {
      const Vec ad = absdiff(lv, load_bytes(rp + k * kL)) >> g.ad_shift;
      store(vp + k * kL, kSign > 0 ? load(vp + k * kL) + ad : load(vp + k * kL) - ad);
    }
  }
}

// Moves the vertical sums from row y-1 to row y: adds row y+hh, removes row y-hh-1
// (rows clamped to the image, as a replicated border).
HARMEX_ALWAYS_INLINE void slide_rows(const Job& job, int y, std::int16_t* vsum) {
  const Geometry g = *job.g;
  const int yin = std::clamp(y + g.hh, 0, g.height - 1);
  const int yout = std::clamp(y - g.hh - 1, 0, g.height - 1);
  if (yin == yout) return;
  const std::uint8_t* lin = job.lpad->ptr<std::uint8_t>(yin);
  const std::uint8_t* rin = job.rrev->ptr<std::uint8_t>(yin);
  const std::uint8_t* lout = job.lpad->ptr<std::uint8_t>(yout);
  const std::uint8_t* rout = job.rrev->ptr<std::uint8_t>(yout);
  const int base = g.width + 2 * g.pv - 1;
  for (int j = 0; j < g.wv; ++j) {
    const Vec li = splat(lin[j]);
    const Vec lo = splat(lout[j]);
    std::int16_t* vp = vsum + static_cast<std::size_t>(j) * g.nd_pad;
    for (int k = 0; k < nvec_of(g); ++k) {
      const int o = base - j + k * kL;
      const Vec add = absdiff(li, load_bytes(rin + o)) >> g.ad_shift;
      const Vec sub = absdiff(lo, load_bytes(rout + o)) >> g.ad_shift;
      store(vp + k * kL, load(vp + k * kL) - sub + add);
    }
  }
}

// Horizontal running sums of the vertical sums: the window sum of every padded column
// (ws of them, centres x = -ox .. W + ox - 1) and disparity.
HARMEX_ALWAYS_INLINE void window_sums(const Job& job, const std::int16_t* vsum, std::int16_t* s) {
  const Geometry g = *job.g;
  const std::size_t n = g.nd_pad;
  const int w = 2 * g.hw + 1;
  for (int k = 0; k < nvec_of(g); ++k) {
    Vec acc = Vec{};
    for (int j = 1; j <= w; ++j) acc += load(vsum + j * n + k * kL);
    store(s + k * kL, acc);
  }
  for (int i = 1; i < g.ws; ++i) {
    const std::int16_t* prev = s + (i - 1) * n;
    const std::int16_t* out = vsum + i * n;
    const std::int16_t* in = vsum + (i + w) * n;
    std::int16_t* cur = s + i * n;
    for (int k = 0; k < nvec_of(g); ++k) {
      store(cur + k * kL, load(prev + k * kL) - load(out + k * kL) + load(in + k * kL));
    }
  }
}

// Combines the window sums of centre row yc into SAD5 (or SAD1) costs, picks the best
// disparity of every left pixel and, from the same costs, of every right pixel, and
// writes the checked, refined disparities of row yc.
template <bool kFive>
HARMEX_ALWAYS_INLINE void decide_row(const Job& job, int yc, const std::int16_t* st,
                                     const std::int16_t* sm, const std::int16_t* sb) {
  const Geometry g = *job.g;
  const Sad5Params p = *job.p;
  const std::size_t n = g.nd_pad;
  const int nvec = nvec_of(g);
  const int W = g.width;
  std::int16_t* left_d = job.row_buf;
  std::int16_t* left_best = left_d + W;
  std::int16_t* left_second = left_best + W;
  std::int16_t* right_d = left_second + W;
  std::int16_t* costs = right_d + W;  // nd_pad costs of the current pixel
  float* off = job.row_off;

  constexpr int kMaxVec = 512 / kL;  // up to 512 disparities
  Vec idx[kMaxVec], rb[kMaxVec], rd[kMaxVec], pad[kMaxVec];
  for (int k = 0; k < nvec; ++k) {
    for (int l = 0; l < kL; ++l) idx[k][l] = static_cast<std::int16_t>(k * kL + l);
    rb[k] = splat(kMaxCost);
    rd[k] = Vec{};
    pad[k] = idx[k] >= splat(static_cast<std::int16_t>(g.nd)) ? splat(kMaxCost) : Vec{};
  }
  const Vec max_v = splat(kMaxCost);
  const int out_k = (g.nd - 1) / kL;
  const int out_l = (g.nd - 1) % kL;
  const bool want_second = p.uniqueness_ratio_pct > 0;

  for (int x = 0; x < W; ++x) {
    const std::size_t i = static_cast<std::size_t>(x + g.ox);
    Vec best_v = max_v;
    const Vec x_v = splat(static_cast<std::int16_t>(x));
    for (int k = 0; k < nvec; ++k) {
      Vec c = load(sm + i * n + k * kL);
      if constexpr (kFive) {
        const Vec a = load(st + (i - g.ox) * n + k * kL);
        const Vec b = load(st + (i + g.ox) * n + k * kL);
        const Vec e = load(sb + (i - g.ox) * n + k * kL);
        const Vec f = load(sb + (i + g.ox) * n + k * kL);
        const Vec lo1 = vmin(a, b), hi1 = vmax(a, b);
        const Vec lo2 = vmin(e, f), hi2 = vmax(e, f);
        // The two smallest of four: the smaller of the two minima, and the smaller of
        // (the larger minimum, the smaller maximum).
        c += vmin(lo1, lo2) + vmin(vmax(lo1, lo2), vmin(hi1, hi2));
      }
      // No candidate where the match would leave the right image (d > x) or d >= nd.
      if (x < g.nd_pad) c = (idx[k] > x_v) ? max_v : c;
      c = vmax(c, pad[k]);
      store(costs + k * kL, c);
      best_v = vmin(best_v, c);
    }
    // Right image: lane d of left pixel x belongs to right pixel x - d, so the running
    // minima of the right pixels move up one lane per step. Shift from the top down, as
    // lane 0 of vector k comes from the old lane 15 of vector k-1.
    for (int k = nvec - 1; k >= 0; --k) {
      const Vec rbs = shift_up(k == 0 ? max_v : rb[k - 1], rb[k]);
      const Vec rds = shift_up(k == 0 ? Vec{} : rd[k - 1], rd[k]);
      const Vec c = load(costs + k * kL);
      const Vec better = c < rbs;
      rb[k] = better ? c : rbs;
      rd[k] = better ? idx[k] : rds;
    }
    if (x - (g.nd - 1) >= 0) right_d[x - (g.nd - 1)] = rd[out_k][out_l];

    const std::int16_t best = hmin(best_v);
    const Vec best_b = splat(best);
    Vec arg_v = max_v;
    for (int k = 0; k < nvec; ++k) {
      arg_v = vmin(arg_v, load(costs + k * kL) == best_b ? idx[k] : max_v);
    }
    const std::int16_t d = hmin(arg_v);
    std::int16_t second = kMaxCost;
    if (want_second) {
      const Vec d_v = splat(d);
      const Vec two = splat(2);
      Vec s_v = max_v;
      for (int k = 0; k < nvec; ++k) {
        const Vec dist = absdiff(idx[k], d_v);
        s_v = vmin(s_v, dist >= two ? load(costs + k * kL) : max_v);
      }
      second = hmin(s_v);
    }
    left_d[x] = d;
    left_best[x] = best;
    left_second[x] = second;
    float o = 0.0f;
    if (p.subpixel && best < kMaxCost && d > 0 && d + 1 < g.nd) {
      const int cm = costs[d - 1];
      const int cp = costs[d + 1];
      const int denom = cm + cp - 2 * best;
      if (cm < kMaxCost && cp < kMaxCost && denom > 0) {
        o = std::clamp(0.5f * static_cast<float>(cm - cp) / static_cast<float>(denom), -0.5f, 0.5f);
      }
    }
    off[x] = o;
  }
  // The last nd-1 right pixels got their final candidate with the last left pixel.
  for (int dd = 0; dd + 1 < g.nd; ++dd) {
    const int xr = W - 1 - dd;
    if (xr >= 0) right_d[xr] = rd[dd / kL][dd % kL];
  }

  // Checks, in the order they are counted: texture, uniqueness, left-right.
  const float* tex = job.texture->ptr<float>(yc);
  float* out = job.out->ptr<float>(yc);
  const float tex_min = static_cast<float>(p.min_texture * 8.0);  // Sobel gain is 8
  const int ratio = p.uniqueness_ratio_pct;
  Sad5Stats& stats = *job.stats;
  for (int x = 0; x < W; ++x) {
    out[x] = std::numeric_limits<float>::quiet_NaN();
    const int best = left_best[x];
    const int d = left_d[x];
    if (best >= kMaxCost) {
      ++stats.no_candidate;
      continue;
    }
    if (p.min_texture > 0.0 && tex[x] < tex_min) {
      ++stats.rejected_texture;
      continue;
    }
    if (ratio > 0 && left_second[x] < kMaxCost &&
        static_cast<long>(left_second[x]) * 100 <= static_cast<long>(best) * (100 + ratio)) {
      ++stats.rejected_uniqueness;
      continue;
    }
    if (p.lr_tolerance_px >= 0 && std::abs(right_d[x - d] - d) > p.lr_tolerance_px) {
      ++stats.rejected_lr;
      continue;
    }
    ++stats.valid;
    out[x] = static_cast<float>(d) + off[x];
  }
}

template <bool kFive>
HARMEX_ALWAYS_INLINE void run_kernel(const Job& job) {
  const Geometry& g = *job.g;
  const std::size_t row = static_cast<std::size_t>(g.ws) * g.nd_pad;
  std::fill(job.vsum, job.vsum + static_cast<std::size_t>(g.wv) * g.nd_pad, std::int16_t{0});
  // Vertical sums of the first row of window sums (centre row -oy), border replicated.
  const int y0 = -g.oy;
  for (int r = -g.hh; r <= g.hh; ++r) {
    accumulate_row<+1>(job, std::clamp(y0 + r, 0, g.height - 1), job.vsum);
  }
  for (int ys = y0; ys < g.height + g.oy; ++ys) {
    if (ys > y0) slide_rows(job, ys, job.vsum);
    const int slot = ((ys % g.ring) + g.ring) % g.ring;
    window_sums(job, job.vsum, job.sring + slot * row);
    const int yc = ys - g.oy;  // the centre row whose bottom corner row is ys
    if (yc < 0) continue;
    const int top = (((yc - g.oy) % g.ring) + g.ring) % g.ring;
    const int mid = yc % g.ring;
    decide_row<kFive>(job, yc, job.sring + top * row, job.sring + mid * row,
                      job.sring + slot * row);
  }
}

void run(const Job& job, bool five) {
  if (five) {
    run_kernel<true>(job);
  } else {
    run_kernel<false>(job);
  }
}

}  // namespace harmex::sense::sad5_detail::HARMEX_SAD5_ISA
