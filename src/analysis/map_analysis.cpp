// Algorithm 3 of the paper, with our definitions of SA and CSA (docs/analysis.md).
#include "torrt/analysis/map_analysis.hpp"

#include "core/parallel.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/core/stats.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <tuple>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace torrt {

std::string toString(DensityClass c) {
  switch (c) {
    case DensityClass::TooSparse: return "too_sparse";
    case DensityClass::Sparse: return "sparse";
    case DensityClass::Low: return "low";
    case DensityClass::Medium: return "medium";
    case DensityClass::High: return "high";
    case DensityClass::ExtremelyDense: return "extremely_dense";
  }
  return "unknown";
}

DensityClass classifyDensity(double d, double lower_bound) {
  if (!(d > lower_bound)) return DensityClass::TooSparse;  // the paper: delta <= bound -> FAIL
  if (d < 1.0) return DensityClass::Sparse;  // also (bound, 0.5): sparser than the paper's table
  if (d < 2.0) return DensityClass::Low;
  if (d < 5.0) return DensityClass::Medium;
  if (d < 10.0) return DensityClass::High;
  return DensityClass::ExtremelyDense;
}

namespace {
[[noreturn]] void bad(const std::string& field, double v, const std::string& why) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  throw InvalidArgument(field + ": " + buf + " " + why);
}

/// The first m indices of a seeded partial Fisher-Yates shuffle of 0 .. n-1. For the usual 1 %
/// without the n-long array: only the positions a swap touched are stored.
std::vector<std::size_t> sampleIndices(std::size_t n, std::size_t m, std::uint64_t seed) {
  if (m > n / 16) {  // a large share: the array itself is the smaller (and the same draw)
    std::vector<std::size_t> idx(n);
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    Rng rng(seed);
    for (std::size_t i = 0; i < m; ++i) std::swap(idx[i], idx[i + static_cast<std::size_t>(rng.below(n - i))]);
    idx.resize(m);
    return idx;
  }
  // Position -> the index now there, for the positions a swap moved: open addressing, linear
  // probing, at most half full (std::unordered_map allocates a node per insert).
  constexpr std::size_t kEmpty = std::numeric_limits<std::size_t>::max();
  int bits = 4;
  while ((std::size_t{1} << bits) < 4 * m) ++bits;
  const std::size_t mask = (std::size_t{1} << bits) - 1;
  std::vector<std::size_t> keys(mask + 1, kEmpty), values(mask + 1);
  const auto slot = [&](std::size_t i) {
    std::size_t k = static_cast<std::size_t>((std::uint64_t{i} * 0x9E3779B97F4A7C15ULL) >> (64 - bits));
    while (keys[k] != kEmpty && keys[k] != i) k = (k + 1) & mask;
    return k;
  };
  const auto at = [&](std::size_t i) {
    const std::size_t k = slot(i);
    return keys[k] == kEmpty ? i : values[k];
  };
  Rng rng(seed);
  std::vector<std::size_t> out(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.below(n - i));
    const std::size_t vi = at(i), vj = at(j);
    const std::size_t k = slot(j);
    keys[k] = j;
    values[k] = vi;
    out[i] = vj;  // position i is never read again
  }
  return out;
}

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
    const __m128 self = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(e.point)), vk));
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

/// A horizontal grid of square cells over the map's footprint. Any non-decreasing map from a
/// coordinate to its cell lists every point near a sample: the integer part, clamped (below x0 it
/// is 0 either way). A value type, copied into each pass so that its fields stay in registers.
struct CellGrid {
  double x0, y0, cell, inv;
  long nx, ny;
  long cx(double x) const { return std::clamp(static_cast<long>((x - x0) * inv), 0L, nx - 1); }
  long cy(double y) const { return std::clamp(static_cast<long>((y - y0) * inv), 0L, ny - 1); }
  std::size_t of(const Vec3f& p) const { return static_cast<std::size_t>(cy(p.y()) * nx + cx(p.x())); }
};

/// The pass splits the points between `threads`; visitor(t) gives thread t a callable that sees
/// every point of its share, for other statistics that ride along the same pass.
template <class Visitor>
SampleStats sampleStats(const std::vector<Vec3f>& pts, const Aabb& bounds, const std::vector<std::size_t>& samples, double r,
                        unsigned threads, Visitor&& visitor) {
  const std::size_t m = samples.size();
  // Cells of r (a point then meets ~5 sample discs on a surface, and the lists stay small enough
  // for the caches), coarser where there would be over ~4 M.
  const Vec3 ext = bounds.size();
  CellGrid grid;
  grid.cell = std::max({1.0 * r, std::sqrt(ext.x() * ext.y() / 4e6), 1e-9});
  grid.nx = static_cast<long>(std::floor(ext.x() / grid.cell)) + 1;
  grid.ny = static_cast<long>(std::floor(ext.y() / grid.cell)) + 1;
  grid.x0 = bounds.min_m.x();
  grid.y0 = bounds.min_m.y();
  grid.inv = 1.0 / grid.cell;
  const double x0 = grid.x0, y0 = grid.y0, cell = grid.cell;
  const long nx = grid.nx, ny = grid.ny;
  const auto cx = [&](double x) { return grid.cx(x); };
  const auto cy = [&](double y) { return grid.cy(y); };
  // A margin beyond r: a point whose float distance rounds below r^2 is never outside the cells listed.
  const double reach = r * (1.0 + 1e-4) + 1e-6;
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx * ny) + 1, 0);
  // The cells whose square meets the disc of radius `reach` around p.
  const auto forCells = [&](const Vec3f& p, auto&& f) {
    const double px = p.x(), py = p.y(), reach2 = reach * reach;
    for (long j = cy(py - reach); j <= cy(py + reach); ++j) {
      const double ylo = y0 + double(j) * cell, yhi = ylo + cell;
      const double dy = py < ylo ? ylo - py : (py > yhi ? py - yhi : 0.0);
      for (long i = cx(px - reach); i <= cx(px + reach); ++i) {
        const double xlo = x0 + double(i) * cell, xhi = xlo + cell;
        const double dx = px < xlo ? xlo - px : (px > xhi ? px - xhi : 0.0);
        // Edge cells reach on to the grid's border (points there are clamped into them).
        const bool edge = i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
        if (edge || dx * dx + dy * dy <= reach2) f(static_cast<std::size_t>(j * nx + i));
      }
    }
  };
  // The samples' coordinates, gathered in the order of the points: on a large map each random
  // read costs a cache and TLB miss, ascending ones share pages (3x faster listing on AHN3 x 16).
  std::vector<std::uint32_t> order(m);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return samples[a] < samples[b]; });
  std::vector<Vec3f> q(m);
  for (std::size_t i = 0; i < m; ++i) q[i] = pts[samples[order[i]]];
  for (std::size_t i = 0; i < m; ++i) forCells(q[i], [&](std::size_t c) { ++start[c + 1]; });
  // start[] counts groups: each cell's samples side by side, padded to whole groups. The minima
  // and counts are kept per entry and summed per sample at the end (a point lies in one cell,
  // so it meets each sample through one entry at most).
  for (std::size_t c = 1; c < start.size(); ++c) start[c] = (start[c] + kLanes - 1) / kLanes + start[c - 1];
  const std::size_t groups = start.back();
  Group padding;
  std::fill(std::begin(padding.x), std::end(padding.x), std::numeric_limits<float>::infinity());
  std::fill(std::begin(padding.y), std::end(padding.y), std::numeric_limits<float>::infinity());
  std::fill(std::begin(padding.z), std::end(padding.z), std::numeric_limits<float>::infinity());
  std::fill(std::begin(padding.point), std::end(padding.point), kNoSample);
  std::vector<Group> listed(groups, padding);
  std::vector<std::uint32_t> slot(groups * kLanes, kNoSample);  // entry -> sample
  {
    std::vector<std::uint32_t> fill(start.size() - 1);
    for (std::size_t c = 0; c + 1 < start.size(); ++c) fill[c] = start[c] * kLanes;
    for (std::size_t i = 0; i < m; ++i)
      forCells(q[i], [&](std::size_t c) {
        const std::uint32_t e = fill[c]++;
        Group& g = listed[e / kLanes];
        const std::size_t l = e % kLanes;
        g.x[l] = q[i].x();
        g.y[l] = q[i].y();
        g.z[l] = q[i].z();
        g.point[l] = static_cast<std::uint32_t>(samples[order[i]]);
        slot[e] = order[i];
      });
  }
  const float r2 = static_cast<float>(r * r);
  // Each thread keeps its own minima and counts over its share of the points, merged afterwards
  // (min and sum: the same result for any split).
  const std::size_t n = pts.size();
  Tally empty;
  std::fill(std::begin(empty.near), std::end(empty.near), std::numeric_limits<float>::infinity());
  std::fill(std::begin(empty.within), std::end(empty.within), 0u);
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
    const detail::Share share = detail::shareOf(n, t, threads);
    for (std::size_t k = share.lo; k < share.hi; ++k) {
      const std::size_t c = g.of(p[k]);
      meetGroups(list, first[c], first[c + 1], p[k], static_cast<std::uint32_t>(k), r2, sums);
      visit(p[k]);
    }
  });
  SampleStats out;
  out.nn_d2.assign(m, std::numeric_limits<float>::infinity());
  out.count.assign(m, 0);
  for (unsigned t = 0; t < threads; ++t)
    for (std::size_t e = 0; e < slot.size(); ++e) {
      const std::uint32_t s = slot[e];
      if (s == kNoSample) continue;
      const Tally& y = tallies[t][e / kLanes];
      out.nn_d2[s] = std::min(out.nn_d2[s], y.near[e % kLanes]);
      out.count[s] += y.within[e % kLanes];
    }
  for (std::size_t s = 0; s < m; ++s)
    if (!(out.nn_d2[s] < r2)) out.nn_d2[s] = std::numeric_limits<float>::infinity();  // not found within r
  return out;
}

/// nearestRankQuantile of the heights at a low and a high q, exactly, without a copy of them,
/// in two passes that ride along other passes over the points, each thread over the same share
/// in both: counter(t) fills thread t's histogram of 2^16 bins over [z_lo, z_hi], rank() finds
/// the bin of each quantile's rank, keeper(t) keeps thread t's heights in those two bins (as
/// many as it counted there), and values() selects within them. Counts add; a bin's heights are
/// the same set in any order, and the selection does not depend on the order.
class HeightQuantiles {
  static constexpr std::size_t kBins = 1 << 16;
  /// Non-decreasing in z, so bins hold consecutive ranks.
  struct Bins {
    double z_lo, inv;
    std::size_t of(float z) const {
      const double u = (double(z) - z_lo) * inv;
      return u > 0.0 ? std::min(kBins - 1, static_cast<std::size_t>(u)) : std::size_t{0};
    }
  };

 public:
  HeightQuantiles(double z_lo, double z_hi, double q_low, double q_high, unsigned threads)
      : bins_{z_lo, z_hi > z_lo ? double(kBins) / (z_hi - z_lo) : 0.0},
        q_{q_low, q_high},
        counts_(threads, std::vector<std::uint32_t>(kBins, 0)),
        kept_(threads) {}

  auto counter(unsigned t) {
    return [b = bins_, c = counts_[t].data()](const Vec3f& p) { ++c[b.of(p.z())]; };
  }

  void rank() {
    std::vector<std::size_t> count(kBins, 0);
    for (const auto& c : counts_)
      for (std::size_t b = 0; b < kBins; ++b) count[b] += c[b];
    const std::size_t n = std::accumulate(count.begin(), count.end(), std::size_t{0});
    for (int w = 0; w < 2; ++w) {
      const std::size_t k = std::min(n - 1, static_cast<std::size_t>(q_[w] * double(n - 1) + 0.5));
      std::size_t below = 0, b = 0;
      while (below + count[b] <= k) below += count[b++];
      bin_[w] = b;
      rank_[w] = k - below;
    }
    for (std::size_t t = 0; t < kept_.size(); ++t)
      for (int w = 0; w < 2; ++w) kept_[t][w].resize(counts_[t][bin_[w]]);
  }

  auto keeper(unsigned t) {
    return [b = bins_, lo = bin_[0], hi = bin_[1], out_lo = kept_[t][0].data(), out_hi = kept_[t][1].data(),
            n_lo = std::size_t{0}, n_hi = std::size_t{0}](const Vec3f& p) mutable {
      const std::size_t bin = b.of(p.z());
      if (bin == lo) out_lo[n_lo++] = p.z();
      if (bin == hi) out_hi[n_hi++] = p.z();
    };
  }

  /// The low and the high quantile.
  std::pair<double, double> values() const {
    double v[2];
    for (int w = 0; w < 2; ++w) {
      std::vector<float> all;
      for (const auto& kept : kept_) all.insert(all.end(), kept[w].begin(), kept[w].end());
      std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(rank_[w]), all.end());
      v[w] = static_cast<double>(all[rank_[w]]);
    }
    return {v[0], v[1]};
  }

 private:
  Bins bins_;
  double q_[2];
  std::vector<std::vector<std::uint32_t>> counts_;     ///< [thread][bin]
  std::size_t bin_[2] = {0, 0}, rank_[2] = {0, 0};     ///< per quantile: its bin, its rank within it
  std::vector<std::array<std::vector<float>, 2>> kept_;  ///< [thread][quantile]: the heights in its bin
};

}  // namespace

void AnalysisOptions::validate() const {
  if (!(sample_fraction > 0.0 && sample_fraction <= 1.0)) bad("sample_fraction", sample_fraction, "must be in (0, 1]");
  if (k_neighbours < 1 || k_neighbours > 256) bad("k_neighbours", k_neighbours, "must be in [1, 256]");
  if (!std::isfinite(density_radius_m) || !(density_radius_m > 0.0)) bad("density_radius_m", density_radius_m, "must be > 0");
  if (!std::isfinite(min_density_ptsm2) || min_density_ptsm2 < 0.0) bad("min_density_ptsm2", min_density_ptsm2, "must be >= 0");
  if (!(safe_ratio >= 0.5 && safe_ratio <= 0.8)) bad("safe_ratio", safe_ratio, "must be in [0.5, 0.8] (paper eq. 1)");
  if (step_size_m && (!std::isfinite(*step_size_m) || !(*step_size_m > 0.0))) bad("step_size_m", *step_size_m, "must be > 0");
  if (safe_distance_m && (!std::isfinite(*safe_distance_m) || !(*safe_distance_m > 0.0)))
    bad("safe_distance_m", *safe_distance_m, "must be > 0");
  if (ceiling_m && !std::isfinite(*ceiling_m)) bad("ceiling_m", *ceiling_m, "must be finite");
  if (!std::isfinite(coordinate_step_m) || coordinate_step_m < 0.0) bad("coordinate_step_m", coordinate_step_m, "must be >= 0");
  if (bounds_m && (!bounds_m->min_m.allFinite() || !bounds_m->max_m.allFinite() ||
                   (bounds_m->min_m.array() > bounds_m->max_m.array()).any()))
    throw InvalidArgument("bounds_m: must be finite with min <= max on every axis");
}

namespace {
std::string boxText(const Aabb& b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f] x [%.3f, %.3f] x [%.3f, %.3f]", b.min_m.x(), b.max_m.x(), b.min_m.y(),
                b.max_m.y(), b.min_m.z(), b.max_m.z());
  return buf;
}
}  // namespace

std::string boundsProblem(const PointCloudMap& map, const Aabb& bounds_m, bool known_space, const std::string& flag) {
  if (known_space) return "";
  const Aabb fp(map.toFile(map.bounds().min_m), map.toFile(map.bounds().max_m));
  constexpr double kTol = 1e-6;
  const bool inside = bounds_m.min_m.x() >= fp.min_m.x() - kTol && bounds_m.min_m.y() >= fp.min_m.y() - kTol &&
                      bounds_m.max_m.x() <= fp.max_m.x() + kTol && bounds_m.max_m.y() <= fp.max_m.y() + kTol;
  if (inside) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f] x [%.3f, %.3f]", fp.min_m.x(), fp.max_m.x(), fp.min_m.y(), fp.max_m.y());
  return flag + ": the box " + boxText(bounds_m) + " extends past the scanned footprint " + buf +
         " in x or y; beyond it the map is unknown, not free (the top may rise freely)";
}

MapAnalysis analyzeMap(const PointCloudMap& map, const AnalysisOptions& opt) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  MapAnalysis a;
  a.seed = opt.seed;
  a.map_kind = opt.map_kind;
  a.points = map.size();
  const auto& pts = map.points();
  const std::size_t n = pts.size();

  // Seeded 1 % subsample (partial Fisher-Yates), at least min_samples.
  std::size_t m = static_cast<std::size_t>(std::ceil(opt.sample_fraction * double(n)));
  m = std::min(n, std::max(m, opt.min_samples));
  const std::vector<std::size_t> idx = sampleIndices(n, m, opt.seed);
  a.samples = m;

  // FINDNN -> the smallest distance to another point; FINDNR -> count within r. One pass over
  // the points answers both for every sample within r (no kd-tree: the map never builds one),
  // and counts the heights for their quantiles on the way.
  const unsigned threads = detail::passThreads(n, 200000);
  HeightQuantiles heights(map.bounds().min_m.z(), map.bounds().max_m.z(), 0.001, 0.9999, threads);
  const SampleStats st = sampleStats(pts, map.bounds(), idx, opt.density_radius_m, threads,
                                     [&](unsigned t) { return heights.counter(t); });
  heights.rank();
  const auto keepHeights = [&](unsigned t) { return heights.keeper(t); };
  const auto nothing = [](unsigned) { return [](const Vec3f&) {}; };
  bool kept = false;  // whether a pass has kept the heights of the quantiles' bins
  std::vector<double> nn_d, dens;
  nn_d.reserve(m);
  dens.reserve(m);
  // Samples with no other point within r: passes with a reach 4 times longer, for them alone
  // (the first one keeps the heights too).
  std::vector<float> nn_d2 = st.nn_d2;
  const double diag = map.bounds().size().norm();
  for (double reach = 4.0 * opt.density_radius_m;; reach *= 4.0) {
    std::vector<std::size_t> left, where;
    for (std::size_t j = 0; j < m; ++j)
      if (!std::isfinite(nn_d2[j])) left.push_back(idx[j]), where.push_back(j);
    if (left.empty() || n < 2) break;
    const SampleStats far = kept ? sampleStats(pts, map.bounds(), left, reach, threads, nothing)
                                 : sampleStats(pts, map.bounds(), left, reach, threads, keepHeights);
    kept = true;
    for (std::size_t e = 0; e < left.size(); ++e) nn_d2[where[e]] = far.nn_d2[e];
    if (reach > 2.0 * diag + 1.0) break;  // every point was within reach
  }
  if (!kept)
    detail::runThreads(threads, [&](unsigned t) {
      const detail::Share s = detail::shareOf(n, t, threads);
      auto keep = heights.keeper(t);
      for (std::size_t k = s.lo; k < s.hi; ++k) keep(pts[k]);
    });
  const double area = M_PI * opt.density_radius_m * opt.density_radius_m;
  for (std::size_t j = 0; j < m; ++j) {
    const double dmin = std::sqrt(double(nn_d2[j]));
    if (std::isfinite(dmin)) nn_d.push_back(dmin);
    // The sample itself is in the count; (count - 1) / (pi r^2) is unbiased for a surface.
    const std::size_t c = st.count[j];
    dens.push_back(double(c > 0 ? c - 1 : 0) / area);
  }
  double mean = 0, var = 0;
  for (double d : dens) mean += d;
  mean /= double(dens.size());
  for (double d : dens) var += (d - mean) * (d - mean);
  a.density_ptsm2 = mean;
  a.density_std_ptsm2 = dens.size() > 1 ? std::sqrt(var / double(dens.size() - 1)) : 0.0;
  const Vec3 ext = map.bounds().size();
  a.bbox_density_ptsm2 = ext.x() * ext.y() > 0 ? double(n) / (ext.x() * ext.y()) : 0.0;
  a.density_class = classifyDensity(a.density_ptsm2, opt.min_density_ptsm2);

  if (!nn_d.empty()) {
    a.spacing.min_m = *std::min_element(nn_d.begin(), nn_d.end());
    a.spacing.max_m = *std::max_element(nn_d.begin(), nn_d.end());
    a.spacing.mean_m = std::accumulate(nn_d.begin(), nn_d.end(), 0.0) / double(nn_d.size());
    a.spacing.median_m = nearestRankQuantile(nn_d, 0.5);
    a.spacing.p90_m = nearestRankQuantile(nn_d, 0.9);
    a.spacing.p99_m = nearestRankQuantile(nn_d, 0.99);
  }

  // SA: StepSize from the spacing. A ball of radius S can slip through a sampled surface whose
  // gaps exceed ~sqrt(2) S, so S >= 1.5 x p99 spacing keeps roofs and walls closed. S is never
  // below a floor: outdoors (airborne) the paper's 3 m (GNSS error + arm span + tracking error);
  // indoors / voxel maps (full3d) 0.5 m. StepSize = S / ratio (eq. 1: S = 0.6 x StepSize).
  const double floor_m = opt.map_kind == MapKind::Airborne ? 3.0 : 0.5;
  constexpr double kMaxSafeM = 30.0;
  const double s_from_spacing = std::clamp(1.5 * a.spacing.p99_m, floor_m, kMaxSafeM);
  if (opt.step_size_m) {
    a.step_size_m = *opt.step_size_m;
    a.safe_distance_m = opt.safe_distance_m ? *opt.safe_distance_m : opt.safe_ratio * a.step_size_m;
  } else if (opt.safe_distance_m) {
    a.safe_distance_m = *opt.safe_distance_m;
    a.step_size_m = a.safe_distance_m / opt.safe_ratio;
  } else {
    a.safe_distance_m = s_from_spacing;
    a.step_size_m = s_from_spacing / opt.safe_ratio;
  }

  // CSA: the C-space. x, y: the map's footprint. z: from the robust ground (0.1 % quantile of z,
  // ignoring gross low outliers) to, on airborne maps, a ceiling over the tallest structure (the
  // 99.99 % quantile, ignoring isolated high outliers) plus S and one StepSize of room;
  // on full-3D maps, the map's own z extent.
  std::tie(a.ground_z_m, a.top_z_m) = heights.values();
  const Aabb& b = map.bounds();
  // On airborne maps nothing within S of the ground is free: the floor starts there.
  a.cspace.min_m = Vec3(b.min_m.x(), b.min_m.y(),
                        opt.map_kind == MapKind::Airborne ? a.ground_z_m + a.safe_distance_m : b.min_m.z());
  a.cspace.max_m = Vec3(b.max_m.x(), b.max_m.y(),
                        opt.map_kind == MapKind::Airborne ? a.top_z_m + a.safe_distance_m + a.step_size_m : b.max_m.z());
  if (opt.bounds_m) {
    // A given box; on airborne maps the floor stays at least S over the ground.
    const Aabb local(map.toLocal(opt.bounds_m->min_m), map.toLocal(opt.bounds_m->max_m));
    const double floor_z = a.cspace.min_m.z();
    a.cspace.min_m = local.min_m;
    if (opt.map_kind == MapKind::Airborne) a.cspace.min_m.z() = std::max(local.min_m.z(), floor_z);
    a.cspace.max_m = local.max_m;
  }
  if (opt.ceiling_m) a.cspace.max_m.z() = *opt.ceiling_m - map.offset().z();

  a.ok = a.density_class != DensityClass::TooSparse;
  // Lost float precision and implausible extents come first: they explain a density of 0.
  const double step = opt.coordinate_step_m, s_m = a.safe_distance_m;
  const double largest_extent = ext.maxCoeff();
  char why[320];
  if (step > kPrecisionErrorFraction * s_m) {
    std::snprintf(why, sizeof why,
                  "the file's float32 coordinates are %.3g m apart at its largest coordinate, more than %.2f x S = %.3g m "
                  "(lost float precision: a wrong byte order, or coordinates too large for float32?)",
                  step, kPrecisionErrorFraction, kPrecisionErrorFraction * s_m);
    a.ok = false;
    a.failure = why;
  } else if (n >= 2 && largest_extent < kMinPlausibleExtentM) {
    std::snprintf(why, sizeof why,
                  "the map's extent %.3g x %.3g x %.3g m is implausible: all %zu points lie within %.0f mm "
                  "(a wrong byte order or unit?)",
                  ext.x(), ext.y(), ext.z(), n, kMinPlausibleExtentM * 1e3);
    a.ok = false;
    a.failure = why;
  }
  if (step > kPrecisionWarningFraction * s_m && step <= kPrecisionErrorFraction * s_m) {
    std::snprintf(why, sizeof why,
                  "lost float precision: the file's float32 coordinates are %.3g m apart at its largest coordinate "
                  "(%.3f x S; an error above %.2f x S)",
                  step, step / s_m, kPrecisionErrorFraction);
    a.warnings.push_back(why);
  }
  if (a.failure.empty() && !a.ok) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "surface density %.3f pts/m^2 is at or below the lower bound %.3f pts/m^2",
                  a.density_ptsm2, opt.min_density_ptsm2);
    a.failure = buf;
  } else if (a.failure.empty() && a.cspace.max_m.z() <= a.cspace.min_m.z()) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "ceiling %.3f m is not above the C-space floor %.3f m",
                  a.cspace.max_m.z() + map.offset().z(), a.cspace.min_m.z() + map.offset().z());
    a.ok = false;
    a.failure = buf;
  }
  a.analysis_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

}  // namespace torrt
