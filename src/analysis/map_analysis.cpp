// Algorithm 3 of the paper, with our definitions of SA and CSA (docs/analysis.md).
#include "torrt/analysis/map_analysis.hpp"

#include "analysis/point_passes.hpp"
#include "core/parallel.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/core/stats.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <tuple>

namespace torrt {

std::string toString(DensityClass c) {
  switch (c) {
    case DensityClass::TooSparse:
      return "too_sparse";
    case DensityClass::Sparse:
      return "sparse";
    case DensityClass::Low:
      return "low";
    case DensityClass::Medium:
      return "medium";
    case DensityClass::High:
      return "high";
    case DensityClass::ExtremelyDense:
      return "extremely_dense";
  }
  return "unknown";
}

DensityClass classifyDensity(double d, double lower_bound) {
  if (!(d > lower_bound)) return DensityClass::TooSparse;  // the paper: delta <= bound -> FAIL
  if (d < 1.0) return DensityClass::Sparse;                // also (bound, 0.5): sparser than the paper's table
  if (d < 2.0) return DensityClass::Low;
  if (d < 5.0) return DensityClass::Medium;
  if (d < 10.0) return DensityClass::High;
  return DensityClass::ExtremelyDense;
}

using analysis_detail::HeightQuantiles;
using analysis_detail::SampleStats;
using analysis_detail::sampleStats;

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

}  // namespace

void AnalysisOptions::validate() const {
  if (!(sample_fraction > 0.0 && sample_fraction <= 1.0)) bad("sample_fraction", sample_fraction, "must be in (0, 1]");
  if (k_neighbours < 1 || k_neighbours > 256) bad("k_neighbours", k_neighbours, "must be in [1, 256]");
  if (!std::isfinite(density_radius_m) || !(density_radius_m > 0.0))
    bad("density_radius_m", density_radius_m, "must be > 0");
  if (!std::isfinite(min_density_ptsm2) || min_density_ptsm2 < 0.0)
    bad("min_density_ptsm2", min_density_ptsm2, "must be >= 0");
  if (!(safe_ratio >= 0.5 && safe_ratio <= 0.8)) bad("safe_ratio", safe_ratio, "must be in [0.5, 0.8] (paper eq. 1)");
  if (step_size_m && (!std::isfinite(*step_size_m) || !(*step_size_m > 0.0)))
    bad("step_size_m", *step_size_m, "must be > 0");
  if (safe_distance_m && (!std::isfinite(*safe_distance_m) || !(*safe_distance_m > 0.0)))
    bad("safe_distance_m", *safe_distance_m, "must be > 0");
  if (ceiling_m && !std::isfinite(*ceiling_m)) bad("ceiling_m", *ceiling_m, "must be finite");
  if (!std::isfinite(coordinate_step_m) || coordinate_step_m < 0.0)
    bad("coordinate_step_m", coordinate_step_m, "must be >= 0");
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

MapRelativeProblem mapRelativeProblem(const PointCloudMap& map, const AnalysisOptions& opt) {
  using Field = MapRelativeProblem::Field;
  const double diag = map.bounds().size().norm();
  if (opt.step_size_m && *opt.step_size_m > diag)
    return {Field::StepSize,
            "m is larger than the map (diagonal " + std::to_string(static_cast<long>(std::ceil(diag))) + " m)"};
  if (opt.safe_distance_m && *opt.safe_distance_m > 0.5 * diag)
    return {Field::SafeDistance, "m is more than half the map's diagonal"};
  if (opt.ceiling_m && *opt.ceiling_m > map.toFile(map.bounds().max_m).z() + 1000.0)
    return {Field::Ceiling, "m is more than 1000 m above the highest point of the map"};
  return {};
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
  // and keeps the heights for their quantiles on the way.
  const unsigned threads = detail::passThreads(n, 200000);
  HeightQuantiles heights(n, 0.001, 0.9999, threads);
  const SampleStats st = sampleStats(pts, map.bounds(), idx, opt.density_radius_m, threads,
                                     [&](unsigned t) { return heights.visitor(t); });
  const auto nothing = [](unsigned) { return [](const Vec3f&) {}; };
  std::vector<double> nn_d, dens;
  nn_d.reserve(m);
  dens.reserve(m);
  // Samples with no other point within r: passes with a reach 4 times longer, for them alone
  // (reading only the runs of points near them).
  std::vector<float> nn_d2 = st.nn_d2;
  const double diag = map.bounds().size().norm();
  for (double reach = 4.0 * opt.density_radius_m;; reach *= 4.0) {
    std::vector<std::size_t> left, where;
    for (std::size_t j = 0; j < m; ++j)
      if (!std::isfinite(nn_d2[j])) left.push_back(idx[j]), where.push_back(j);
    if (left.empty() || n < 2) break;
    const SampleStats far = sampleStats(pts, map.bounds(), left, reach, threads, nothing, &map.runBoxes());
    for (std::size_t e = 0; e < left.size(); ++e) nn_d2[where[e]] = far.nn_d2[e];
    if (reach > 2.0 * diag + 1.0) break;  // every point was within reach
  }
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
  a.cspace.max_m =
      Vec3(b.max_m.x(), b.max_m.y(),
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
    std::snprintf(
        why, sizeof why,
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
