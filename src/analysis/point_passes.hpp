// Library-internal: the analysis's passes over all the points (map_analysis.cpp), the FINDNN
// and FINDNR of a subsample in one pass, and exact height quantiles that ride along such passes.
#pragma once

#include "core/parallel.hpp"
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace torrt::analysis_detail {

/// The samples listed in a cell, kLanes to a group: a group's coordinates and point indices fill
/// one cache line, so a point meets kLanes samples per line read. A padding entry lies at
/// infinity: it is never within r, and never nearer than another point.
constexpr std::size_t kLanes = 4;
constexpr std::uint32_t kNoSample = std::numeric_limits<std::uint32_t>::max();
struct alignas(64) Group {
  float x[kLanes], y[kLanes], z[kLanes];
  std::uint32_t point[kLanes];
};
/// One thread's running results for a group's entries: the smallest squared distance to another
/// point, and the count of points within r.
struct alignas(32) Tally {
  float near[kLanes];
  std::uint32_t within[kLanes];
};

/// Point p (index k) against the groups [g0, g1): per entry, one more in `within` if the squared
/// float distance (summed x, y, z, as the kd-tree does) is below r2, and the smallest such
/// distance to another point in `near`. Four entries at a time where SSE2 is there (every
/// x86-64), with the same float operations in the same order.
inline void meetGroups(const Group* groups, std::size_t g0, std::size_t g1, const Vec3f& p, std::uint32_t k, float r2,
                       Tally* tally) {
#if defined(__SSE2__)
  const __m128 px = _mm_set1_ps(p.x()), py = _mm_set1_ps(p.y()), pz = _mm_set1_ps(p.z());
  const __m128 vr2 = _mm_set1_ps(r2), inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128i vk = _mm_set1_epi32(static_cast<int>(k));
  for (std::size_t g = g0; g < g1; ++g) {
    const Group& e = groups[g];
    const __m128 dx = _mm_sub_ps(_mm_load_ps(e.x), px);
    const __m128 dy = _mm_sub_ps(_mm_load_ps(e.y), py);
    const __m128 dz = _mm_sub_ps(_mm_load_ps(e.z), pz);
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    __m128i* w = reinterpret_cast<__m128i*>(tally[g].within);
    _mm_store_si128(w, _mm_sub_epi32(_mm_load_si128(w), _mm_castps_si128(_mm_cmplt_ps(d2, vr2))));  // -1 = true
    const __m128 self =
        _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(e.point)), vk));
    const __m128 other = _mm_or_ps(_mm_and_ps(self, inf), _mm_andnot_ps(self, d2));
    _mm_store_ps(tally[g].near, _mm_min_ps(_mm_load_ps(tally[g].near), other));
  }
#else
  for (std::size_t g = g0; g < g1; ++g)
    for (std::size_t l = 0; l < kLanes; ++l) {
      const Group& e = groups[g];
      const float dx = e.x[l] - p.x(), dy = e.y[l] - p.y(), dz = e.z[l] - p.z();
      const float d2 = (dx * dx + dy * dy) + dz * dz;
      tally[g].within[l] += d2 < r2 ? 1u : 0u;  // branch-free: about half the entries fall inside r, unpredictably
      const float other = k != e.point[l] ? d2 : std::numeric_limits<float>::infinity();
      tally[g].near[l] = other < tally[g].near[l] ? other : tally[g].near[l];
    }
#endif
}

/// FINDNN and FINDNR of every sample in one pass over the points: each sample is listed in the
/// cells of a horizontal grid that its disc of radius r meets, and each point is compared with
/// the samples of its cell only. Distances are squared float distances summed x, y, z, as the
/// kd-tree computes them, with the kd-tree's strict "< r^2" for the count; the nearest other
/// point is found here when it is closer than r (nn_d2 stays infinite otherwise).
struct SampleStats {
  std::vector<float> nn_d2;          ///< per sample: squared distance to the nearest other point
  std::vector<std::uint32_t> count;  ///< per sample: points (itself included) closer than r
};

/// A horizontal grid of square cells over the map's footprint, the side at least `cell_min` and
/// coarser where there would be over ~4 M cells. Any non-decreasing map from a coordinate to its
/// cell lists every point near a sample: the integer part, clamped (below x0 it is 0 either way).
/// A value type, copied into each pass so that its fields stay in registers.
struct CellGrid {
  CellGrid(const Aabb& bounds, double cell_min) {
    const Vec3 ext = bounds.size();
    cell = std::max({cell_min, std::sqrt(ext.x() * ext.y() / 4e6), 1e-9});
    nx = static_cast<long>(std::floor(ext.x() / cell)) + 1;
    ny = static_cast<long>(std::floor(ext.y() / cell)) + 1;
    x0 = bounds.min_m.x();
    y0 = bounds.min_m.y();
    inv = 1.0 / cell;
  }
  std::size_t cells() const { return static_cast<std::size_t>(nx * ny); }
  long cx(double x) const { return std::clamp(static_cast<long>((x - x0) * inv), 0L, nx - 1); }
  long cy(double y) const { return std::clamp(static_cast<long>((y - y0) * inv), 0L, ny - 1); }
  std::size_t of(const Vec3f& p) const { return static_cast<std::size_t>(cy(p.y()) * nx + cx(p.x())); }
  /// Calls f(cell) for the cells whose square meets the disc of radius `reach` around p. Edge
  /// cells reach on to the grid's border (points there are clamped into them).
  template <class F>
  void forCellsNear(const Vec3f& p, double reach, F&& f) const {
    const double px = p.x(), py = p.y(), reach2 = reach * reach;
    for (long j = cy(py - reach); j <= cy(py + reach); ++j) {
      const double ylo = y0 + double(j) * cell, yhi = ylo + cell;
      const double dy = py < ylo ? ylo - py : (py > yhi ? py - yhi : 0.0);
      for (long i = cx(px - reach); i <= cx(px + reach); ++i) {
        const double xlo = x0 + double(i) * cell, xhi = xlo + cell;
        const double dx = px < xlo ? xlo - px : (px > xhi ? px - xhi : 0.0);
        const bool edge = i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
        if (edge || dx * dx + dy * dy <= reach2) f(static_cast<std::size_t>(j * nx + i));
      }
    }
  }

  double x0, y0, cell, inv;
  long nx, ny;
};

/// The pass splits the points between `threads`; visitor(t) gives thread t a callable that sees
/// every point of its share, for other statistics that ride along the same pass. Given the map's
/// run boxes (PointCloudMap::runBoxes), it reads only the runs whose box meets a cell with a
/// sample listed (and the visitors see only their points): a pass for a few samples then reads
/// a few runs.
template <class Visitor>
SampleStats sampleStats(const std::vector<Vec3f>& pts, const Aabb& bounds, const std::vector<std::size_t>& samples,
                        double r, unsigned threads, Visitor&& visitor, const std::vector<Aabb>* runs = nullptr) {
  const std::size_t m = samples.size();
  // Cells of r: a point then meets ~5 sample discs on a surface, and the lists stay small
  // enough for the caches.
  const CellGrid grid(bounds, r);
  // A margin beyond r: a point whose float distance rounds below r^2 is never outside the cells listed.
  const double reach = r * (1.0 + 1e-4) + 1e-6;
  std::vector<std::uint32_t> start(grid.cells() + 1, 0);
  // The samples' coordinates, gathered in the order of the points' runs (a counting sort; the
  // order within a run does not matter): on a large map each random read costs a cache and TLB
  // miss, reads in order share pages (3x faster listing on AHN3 x 16).
  std::vector<std::uint32_t> order(m);
  {
    constexpr std::size_t kRun = PointCloudMap::kRunLength;
    std::vector<std::uint32_t> at(pts.size() / kRun + 2, 0);
    for (std::size_t i = 0; i < m; ++i) ++at[samples[i] / kRun + 1];
    for (std::size_t b = 1; b < at.size(); ++b) at[b] += at[b - 1];
    for (std::size_t i = 0; i < m; ++i) order[at[samples[i] / kRun]++] = static_cast<std::uint32_t>(i);
  }
  // Gathered, counted per cell and listed on two threads for many samples, each over a share of
  // them: in a cell, thread 0's entries come first (the order within a cell does not matter).
  const unsigned lt = detail::passThreads(m, 50000);
  std::vector<Vec3f> q(m);
  std::vector<std::vector<std::uint32_t>> fill(lt);  // per thread and cell: a count, then where its next entry goes
  detail::runThreads(lt, [&](unsigned t) {
    const detail::Share s = detail::shareOf(m, t, lt);
    for (std::size_t i = s.lo; i < s.hi; ++i) q[i] = pts[samples[order[i]]];
    std::vector<std::uint32_t>& count = fill[t];
    count.assign(grid.cells(), 0);
    for (std::size_t i = s.lo; i < s.hi; ++i) grid.forCellsNear(q[i], reach, [&](std::size_t c) { ++count[c]; });
  });
  // start[] counts groups: each cell's samples side by side, padded to whole groups. The minima
  // and counts are kept per entry and summed per sample at the end (a point lies in one cell,
  // so it meets each sample through one entry at most).
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    std::uint32_t entries = 0;
    for (unsigned t = 0; t < lt; ++t) {
      const std::uint32_t mine = fill[t][c];
      fill[t][c] = start[c] * kLanes + entries;
      entries += mine;
    }
    start[c + 1] = start[c] + (entries + kLanes - 1) / kLanes;
  }
  const std::size_t groups = start.back();
  Group padding;
  std::fill(std::begin(padding.x), std::end(padding.x), std::numeric_limits<float>::infinity());
  std::fill(std::begin(padding.y), std::end(padding.y), std::numeric_limits<float>::infinity());
  std::fill(std::begin(padding.z), std::end(padding.z), std::numeric_limits<float>::infinity());
  std::fill(std::begin(padding.point), std::end(padding.point), kNoSample);
  std::vector<Group> listed(groups);
  std::vector<std::uint32_t> slot(groups * kLanes);  // entry -> sample
  detail::runThreads(lt, [&](unsigned t) {
    const detail::Share g = detail::shareOf(groups, t, lt);
    std::fill(listed.begin() + static_cast<std::ptrdiff_t>(g.lo), listed.begin() + static_cast<std::ptrdiff_t>(g.hi),
              padding);
    std::fill(slot.begin() + static_cast<std::ptrdiff_t>(g.lo * kLanes),
              slot.begin() + static_cast<std::ptrdiff_t>(g.hi * kLanes), kNoSample);
  });
  detail::runThreads(lt, [&](unsigned t) {
    const detail::Share s = detail::shareOf(m, t, lt);
    std::vector<std::uint32_t>& next = fill[t];
    for (std::size_t i = s.lo; i < s.hi; ++i)
      grid.forCellsNear(q[i], reach, [&](std::size_t c) {
        const std::uint32_t e = next[c]++;
        Group& g = listed[e / kLanes];
        const std::size_t l = e % kLanes;
        g.x[l] = q[i].x();
        g.y[l] = q[i].y();
        g.z[l] = q[i].z();
        g.point[l] = static_cast<std::uint32_t>(samples[order[i]]);
        slot[e] = order[i];
      });
  });
  const float r2 = static_cast<float>(r * r);
  // Each thread keeps its own minima and counts over its share of the points, merged afterwards
  // (min and sum: the same result for any split).
  const std::size_t n = pts.size();
  Tally empty;
  std::fill(std::begin(empty.near), std::end(empty.near), std::numeric_limits<float>::infinity());
  std::fill(std::begin(empty.within), std::end(empty.within), 0u);
  // The point ranges to read: all of them, or the runs that meet a listed cell (a summed-area
  // table of the cells with groups answers each run's box in four reads).
  std::vector<detail::Share> ranges;
  if (!runs) {
    ranges.push_back({0, n});
  } else {
    const std::size_t w = static_cast<std::size_t>(grid.nx) + 1;
    std::vector<std::uint32_t> sat(w * (static_cast<std::size_t>(grid.ny) + 1), 0);
    for (long j = 0; j < grid.ny; ++j)
      for (long i = 0; i < grid.nx; ++i) {
        const std::size_t c = static_cast<std::size_t>(j * grid.nx + i),
                          at = static_cast<std::size_t>(j + 1) * w + static_cast<std::size_t>(i + 1);
        sat[at] = (start[c + 1] > start[c] ? 1u : 0u) + sat[at - 1] + sat[at - w] - sat[at - w - 1];
      }
    for (std::size_t run = 0; run < runs->size(); ++run) {
      const Aabb& b = (*runs)[run];
      const std::size_t i0 = static_cast<std::size_t>(grid.cx(b.min_m.x())),
                        i1 = static_cast<std::size_t>(grid.cx(b.max_m.x())) + 1;
      const std::size_t j0 = static_cast<std::size_t>(grid.cy(b.min_m.y())),
                        j1 = static_cast<std::size_t>(grid.cy(b.max_m.y())) + 1;
      if (sat[j1 * w + i1] + sat[j0 * w + i0] == sat[j0 * w + i1] + sat[j1 * w + i0]) continue;  // no listed cell
      const std::size_t lo = run * PointCloudMap::kRunLength, hi = std::min(n, lo + PointCloudMap::kRunLength);
      if (!ranges.empty() && ranges.back().hi == lo)
        ranges.back().hi = hi;
      else
        ranges.push_back({lo, hi});
    }
  }
  std::size_t reading = 0;
  for (const detail::Share& s : ranges) reading += s.hi - s.lo;
  std::vector<std::vector<Tally>> tallies(threads);
  detail::runThreads(threads, [&](unsigned t) {
    std::vector<Tally>& tally = tallies[t];
    tally.assign(groups, empty);
    const CellGrid g = grid;
    const Group* list = listed.data();
    const std::uint32_t* first = start.data();
    const Vec3f* p = pts.data();
    Tally* sums = tally.data();
    auto visit = visitor(t);
    // Thread t reads its share of the points to read, range by range.
    const detail::Share share = detail::shareOf(reading, t, threads);
    std::size_t before = 0;  // points to read in the ranges before this one
    for (const detail::Share& range : ranges) {
      const std::size_t len = range.hi - range.lo;
      const std::size_t lo = range.lo + std::min(len, share.lo > before ? share.lo - before : 0);
      const std::size_t hi = range.lo + std::min(len, share.hi > before ? share.hi - before : 0);
      before += len;
      for (std::size_t k = lo; k < hi; ++k) {
        const std::size_t c = g.of(p[k]);
        meetGroups(list, first[c], first[c + 1], p[k], static_cast<std::uint32_t>(k), r2, sums);
        visit(p[k]);
      }
    }
  });
  // The threads' tallies into the first one's, entry by entry (each thread over a share of the
  // groups), then the entries into their samples.
  detail::runThreads(threads, [&](unsigned t) {
    const detail::Share share = detail::shareOf(groups, t, threads);
    Tally* into = tallies[0].data();
    for (unsigned u = 1; u < threads; ++u) {
      const Tally* other = tallies[u].data();
      for (std::size_t g = share.lo; g < share.hi; ++g)
        for (std::size_t l = 0; l < kLanes; ++l) {
          into[g].near[l] = std::min(into[g].near[l], other[g].near[l]);
          into[g].within[l] += other[g].within[l];
        }
    }
  });
  SampleStats out;
  out.nn_d2.assign(m, std::numeric_limits<float>::infinity());
  out.count.assign(m, 0);
  const Tally* all = tallies[0].data();
  for (std::size_t e = 0; e < slot.size(); ++e) {
    const std::uint32_t s = slot[e];
    if (s == kNoSample) continue;
    out.nn_d2[s] = std::min(out.nn_d2[s], all[e / kLanes].near[e % kLanes]);
    out.count[s] += all[e / kLanes].within[e % kLanes];
  }
  for (std::size_t s = 0; s < m; ++s)
    if (!(out.nn_d2[s] < r2)) out.nn_d2[s] = std::numeric_limits<float>::infinity();  // not found within r
  return out;
}

/// nearestRankQuantile of the heights at a low and a high q, exactly, in the one pass over the
/// points that they ride along, each thread over its share: visitor(t) keeps, for thread t, the
/// smallest heights up to the low quantile's rank and the largest down to the high one's. A
/// bounded buffer per end does it: a height beyond the end's threshold is appended, and a full
/// buffer (twice the count wanted) is cut back to the count wanted by selection, its threshold
/// then the value at the cut. Each height is appended at most once and each cut halves the
/// buffer, so the cost stays linear for any order of the points; on a scan, the thresholds settle
/// early and almost every height fails one comparison per end. Whichever thread a height falls
/// to, the wanted ranks are among the merged buffers: the same values for any split.
class HeightQuantiles {
  /// One end of one thread: the `want` smallest (low end) or largest heights seen, and more.
  struct End {
    std::vector<float> kept;
    std::size_t want = 1;
    float threshold = 0;  ///< a height is kept if it is below (low end) or above (high end) it
    bool low = true;
    void init(std::size_t n_want, bool is_low) {
      want = n_want;
      low = is_low;
      threshold = (low ? 1.0f : -1.0f) * std::numeric_limits<float>::infinity();
      kept.reserve(2 * want);
    }
    void cut() {
      const auto mid = kept.begin() + static_cast<std::ptrdiff_t>(want - 1);
      if (low)
        std::nth_element(kept.begin(), mid, kept.end());
      else
        std::nth_element(kept.begin(), mid, kept.end(), std::greater<float>());
      threshold = *mid;
      kept.resize(want);
    }
    void add(float z) {
      kept.push_back(z);
      if (kept.size() == 2 * want) cut();
    }
  };
  struct Ends {
    End low, high;
  };

 public:
  /// For the `n` points the visitors will see between them.
  HeightQuantiles(std::size_t n, double q_low, double q_high, unsigned threads) : ends_(threads) {
    const double q[2] = {q_low, q_high};
    for (int w = 0; w < 2; ++w)
      rank_[w] = n == 0 ? 0 : std::min(n - 1, static_cast<std::size_t>(q[w] * double(n - 1) + 0.5));
    for (Ends& e : ends_) {
      e.low.init(rank_[0] + 1, true);                 // ranks 0 .. rank_low
      e.high.init(n == 0 ? 1 : n - rank_[1], false);  // ranks rank_high .. n - 1
    }
  }

  /// The thresholds are copied into the callable, so that they stay in registers between the
  /// stores of the pass it rides along; a cut updates them.
  auto visitor(unsigned t) {
    return [e = &ends_[t], below = ends_[t].low.threshold, above = ends_[t].high.threshold](const Vec3f& p) mutable {
      const float z = p.z();
      if (z < below) {
        e->low.add(z);
        below = e->low.threshold;
      }
      if (z > above) {
        e->high.add(z);
        above = e->high.threshold;
      }
    };
  }

  /// The low and the high quantile.
  std::pair<double, double> values() const {
    std::vector<float> all;
    for (const Ends& e : ends_) all.insert(all.end(), e.low.kept.begin(), e.low.kept.end());
    const std::size_t low_at = rank_[0];
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(low_at), all.end());
    const double low = all[low_at];
    all.clear();
    for (const Ends& e : ends_) all.insert(all.end(), e.high.kept.begin(), e.high.kept.end());
    const std::size_t high_at = ends_.front().high.want - 1;  // from the top
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(high_at), all.end(), std::greater<float>());
    return {low, static_cast<double>(all[high_at])};
  }

 private:
  std::vector<Ends> ends_;  ///< per thread
  std::size_t rank_[2] = {0, 0};
};

}  // namespace torrt::analysis_detail
