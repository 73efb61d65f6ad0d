#include "torrt/map/point_cloud_map.hpp"

#include "torrt/core/error.hpp"
#include "core/bounds.hpp"
#include "core/parallel.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <unordered_map>

namespace torrt {

std::string toString(MapKind kind) { return kind == MapKind::Airborne ? "airborne" : "full3d"; }

MapKind parseMapKind(const std::string& text, const std::string& field) {
  if (text == "airborne") return MapKind::Airborne;
  if (text == "full3d") return MapKind::Full3d;
  throw InvalidArgument(field + ": '" + text + "' is not a map kind (expected airborne or full3d)");
}

void CleaningOptions::validate() const {
  if (outlier_neighbours < 1 || outlier_neighbours > 1000)
    throw InvalidArgument("outlier_neighbours: " + std::to_string(outlier_neighbours) + " is outside [1, 1000]");
  if (!(outlier_std_ratio > 0.0) || !std::isfinite(outlier_std_ratio))
    throw InvalidArgument("outlier_std_ratio: " + std::to_string(outlier_std_ratio) + " must be > 0");
  if (!(voxel_size_m >= 0.0) || !std::isfinite(voxel_size_m))
    throw InvalidArgument("voxel_size_m: " + std::to_string(voxel_size_m) + " must be >= 0");
}

struct PointCloudMap::Impl {
  std::vector<Vec3f> points;
  Aabb bounds;
  std::vector<Aabb> run_boxes;
  Vec3 offset{Vec3::Zero()};
  CleaningReport report;
  std::string source;

  /// The kd-tree, built on first use.
  const pcl::KdTreeFLANN<pcl::PointXYZ>& kdtree() const {
    std::call_once(tree_once, [this] {
      auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      cloud->resize(points.size());
      for (std::size_t i = 0; i < points.size(); ++i)
        (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
      auto t = std::make_unique<pcl::KdTreeFLANN<pcl::PointXYZ>>(false);  // unsorted: enough for k=1 and counts
      t->setInputCloud(cloud);
      tree = std::move(t);
    });
    return *tree;
  }

 private:
  mutable std::once_flag tree_once;
  mutable std::unique_ptr<pcl::KdTreeFLANN<pcl::PointXYZ>> tree;
};

namespace {

// A round offset for clouds in absolute projected coordinates: float keeps ~7 digits, so a
// coordinate of 85 km (RD New) would move by up to 4 mm and a UTM northing by up to 0.25 m.
// Every axis whose coordinates reach beyond 1 km is shifted by its minimum rounded down to the
// kilometre, so local coordinates stay within the map's extent + 1 km (float steps of 0.06 mm
// at 1 km, 0.5 mm at 8 km).
Vec3 offsetOf(const Vec3& lo, const Vec3& hi) {
  Vec3 off = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (std::max(std::abs(lo[a]), std::abs(hi[a])) > 1e3) off[a] = std::floor(lo[a] / 1000.0) * 1000.0;
  }
  return off;
}

/// The finite points of points_file in the local frame; counts the non-finite ones into
/// non_finite_dropped. Throws MapError if none is left or a point is extreme.
std::vector<Vec3f> localPoints(std::vector<Vec3> points_file, const std::string& source,
                               std::size_t& non_finite_dropped, Vec3& offset) {
  const auto finite_end =
      std::remove_if(points_file.begin(), points_file.end(), [](const Vec3& p) { return !p.allFinite(); });
  non_finite_dropped += static_cast<std::size_t>(points_file.end() - finite_end);
  points_file.erase(finite_end, points_file.end());
  if (points_file.empty())
    throw MapError(source + ": no usable points (" + std::to_string(non_finite_dropped) + " non-finite dropped)");
  Aabb box;
  for (const auto& p : points_file) box.extend(p);
  offset = chooseMapOffset(box);
  std::vector<Vec3f> pts;
  pts.reserve(points_file.size());
  for (std::size_t i = 0; i < points_file.size(); ++i) {
    const Vec3 l = points_file[i] - offset;
    if (l.cwiseAbs().maxCoeff() > kMaxLocalCoordinateM)
      throw MapError(source + ": point " + std::to_string(i) + " (" + formatVec(points_file[i]) +
                     ") is more than 1e7 m from the rest of the map (extreme coordinates)");
    pts.push_back(l.cast<float>());
  }
  return pts;
}

/// The coordinates' bits, mixed so that every output bit depends on every input bit (the
/// buckets take the top bits: tiled or gridded coordinates must not crowd a few of them).
std::uint64_t pointHash(const Vec3f& p) {
  std::uint32_t b[3];
  std::memcpy(b, p.data(), 3 * sizeof(float));
  std::uint64_t h = (std::uint64_t{b[0]} << 32 | b[1]) * 0x9E3779B97F4A7C15ULL;
  h ^= (h >> 31) ^ (std::uint64_t{b[2]} * 0xBF58476D1CE4E5B9ULL);
  h = (h ^ (h >> 30)) * 0x94D049BB133111EBULL;  // the splitmix64 finaliser
  return h ^ (h >> 31);
}

bool sameBits(const Vec3f& a, const Vec3f& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(float)) == 0; }

/// Every exact duplicate (bitwise equal coordinates) but the first, by index, ascending
/// (compactRuns drops them, keeping the file order of the rest). Cache-sized work instead of one
/// table as large as the map: the points are partitioned by the top bits of their hash into at
/// most a few hundred buckets of up to 32 Ki points (a tag of other hash bits and the index, 8
/// bytes a point, in file order within each bucket; fewer buckets scatter faster, measured on
/// 13.6 M points), and each bucket is filtered with an open-addressing table of L2 size; a point
/// is compared with another only when their tags match. Two threads share the partitioning (each
/// half of the points into regions of its own) and the buckets. Each thread's region of a bucket
/// holds its expected share plus 8 standard deviations: one pass over the points fills them;
/// should one overflow (many copies of one point hash alike), a counting pass sizes them exactly
/// and the fill runs again. Only the copies dropped are listed.
std::vector<std::uint32_t> exactDuplicates(const std::vector<Vec3f>& pts) {
  const std::size_t n = pts.size();
  if (n < 2) return {};
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw MapError("map has " + std::to_string(n) + " points, more than the duplicate filter indexes");
  int bits = 0;
  while ((n >> bits) > 32768 && bits < 16) ++bits;
  const std::size_t buckets = std::size_t{1} << bits;
  const auto bucketOf = [bits](std::uint64_t h) {
    return bits ? static_cast<std::size_t>(h >> (64 - bits)) : std::size_t{0};
  };
  const unsigned threads = detail::passThreads(n, 1000000);
  const auto parallel = [threads](auto&& f) { detail::runThreads(threads, f); };
  struct Entry {
    std::uint32_t tag, index;
  };
  // Thread t's entries of bucket b: [first[t][b], end[t][b]), filled up to fill[t][b]; thread t's
  // region of a bucket precedes thread t + 1's, so a bucket's entries are in file order.
  std::vector<std::vector<std::size_t>> first(threads, std::vector<std::size_t>(buckets)), end = first, fill = first;
  std::unique_ptr<Entry[]> entries;  // every entry read below is written first: no zeroing pass
  const auto bounded = [&] {
    const double mean = double(n) / double(threads) / double(buckets);
    const std::size_t cap = static_cast<std::size_t>(mean + 8.0 * std::sqrt(mean) + 64.0);
    for (std::size_t b = 0, at = 0; b < buckets; ++b)
      for (unsigned t = 0; t < threads; ++t, at += cap) first[t][b] = at, end[t][b] = at + cap;
    entries.reset(new Entry[cap * buckets * threads]);
  };
  const auto exact = [&] {
    std::vector<std::vector<std::uint32_t>> count(threads, std::vector<std::uint32_t>(buckets, 0));
    parallel([&](unsigned t) {
      const detail::Share s = detail::shareOf(n, t, threads);
      for (std::size_t i = s.lo; i < s.hi; ++i) ++count[t][bucketOf(pointHash(pts[i]))];
    });
    for (std::size_t b = 0, at = 0; b < buckets; ++b)
      for (unsigned t = 0; t < threads; ++t) first[t][b] = at, at += count[t][b], end[t][b] = at;
    entries.reset();
    entries.reset(new Entry[n]);
  };
  std::vector<char> overflowed(threads, 0);
  const auto scatter = [&] {
    parallel([&](unsigned t) {
      std::vector<std::size_t>& f = fill[t];
      const std::vector<std::size_t>& e = end[t];
      f = first[t];
      Entry* out = entries.get();
      const detail::Share s = detail::shareOf(n, t, threads);
      for (std::size_t i = s.lo; i < s.hi; ++i) {
        const std::uint64_t h = pointHash(pts[i]);
        const std::size_t b = bucketOf(h);
        if (f[b] == e[b]) {
          overflowed[t] = 1;
          return;
        }
        out[f[b]++] = {static_cast<std::uint32_t>(h >> 16), static_cast<std::uint32_t>(i)};
      }
    });
    return std::find(overflowed.begin(), overflowed.end(), 1) == overflowed.end();
  };
  bounded();
  if (!scatter()) {
    exact();
    std::fill(overflowed.begin(), overflowed.end(), 0);
    scatter();  // exact regions: none overflows
  }
  std::vector<std::vector<std::uint32_t>> duplicates(threads);  // per thread: the later copies' indices
  parallel([&](unsigned t) {
    std::vector<std::size_t> slot;  // 0 = empty, else 1 + the entry's position
    const Entry* all = entries.get();
    const detail::Share s = detail::shareOf(buckets, t, threads);
    for (std::size_t b = s.lo; b < s.hi; ++b) {
      std::size_t m = 0;
      for (unsigned r = 0; r < threads; ++r) m += fill[r][b] - first[r][b];
      std::size_t cap = 16;
      while (cap < 2 * m) cap <<= 1;
      const std::size_t mask = cap - 1;
      slot.assign(cap, 0);
      for (unsigned r = 0; r < threads; ++r)  // thread 0's region first: file order
        for (std::size_t j = first[r][b]; j < fill[r][b]; ++j) {
          const Entry& e = all[j];
          std::size_t k = e.tag & mask;
          bool dup = false;
          for (; slot[k] != 0; k = (k + 1) & mask) {
            const Entry& o = all[slot[k] - 1];
            if (o.tag == e.tag && sameBits(pts[o.index], pts[e.index])) {
              dup = true;
              break;
            }
          }
          if (dup)
            duplicates[t].push_back(e.index);
          else
            slot[k] = j + 1;
        }
    }
  });
  std::vector<std::uint32_t> drop;
  for (const auto& d : duplicates) drop.insert(drop.end(), d.begin(), d.end());
  std::sort(drop.begin(), drop.end());
  return drop;
}

std::vector<Vec3f> voxelDownsample(const std::vector<Vec3f>& pts, double voxel) {
  struct Acc {
    Eigen::Vector3d sum{Eigen::Vector3d::Zero()};
    std::size_t n = 0;
    std::size_t order = 0;
  };
  std::unordered_map<std::uint64_t, Acc> cells;
  cells.reserve(pts.size());
  for (const auto& p : pts) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / voxel)) & 0x1FFFFF;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / voxel)) & 0x1FFFFF;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() / voxel)) & 0x1FFFFF;
    const std::uint64_t key = (static_cast<std::uint64_t>(ix) << 42) | (static_cast<std::uint64_t>(iy) << 21) |
                              static_cast<std::uint64_t>(iz);
    auto [it, inserted] = cells.try_emplace(key);
    if (inserted) it->second.order = cells.size();
    it->second.sum += p.cast<double>();
    ++it->second.n;
  }
  // Deterministic output order: first appearance of each voxel.
  std::vector<std::pair<std::size_t, Vec3f>> out;
  out.reserve(cells.size());
  for (const auto& [k, a] : cells) out.emplace_back(a.order, (a.sum / double(a.n)).cast<float>());
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec3f> res;
  res.reserve(out.size());
  for (const auto& o : out) res.push_back(o.second);
  return res;
}

/// Drops the points at the ascending indices `drop` in place, keeping the order of the rest, and
/// returns the box of each run of PointCloudMap::kRunLength points kept, each boxed as soon as
/// it is written. Two threads on large maps, each making a share of the runs. The second one's
/// first source lies `j` drops beyond its first place, so it overwrites the first thread's last
/// j sources: those are copied aside before either starts.
std::vector<Aabb> compactRuns(std::vector<Vec3f>& pts, const std::vector<std::uint32_t>& drop) {
  constexpr std::size_t kRun = PointCloudMap::kRunLength;
  const std::size_t n = pts.size(), kept = n - drop.size(), runs = (kept + kRun - 1) / kRun;
  std::vector<Aabb> boxes(runs);
  const unsigned threads = detail::passThreads(kept, 1000000);
  // Thread t makes the places [place[t], place[t + 1]), whole runs, from the sources on from
  // source[t]; `skip[t]` drops lie before source[t].
  std::vector<std::size_t> place(threads + 1), source(threads), skip(threads);
  for (unsigned t = 0; t < threads; ++t) place[t] = detail::shareOf(runs, t, threads).lo * kRun;
  place[threads] = kept;
  for (unsigned t = 0; t < threads; ++t) {
    // The source of a place o is o + j, j the number of drops d_i with d_i - i <= o (d_i - i
    // never decreases).
    std::size_t j = 0;
    while (j < drop.size() && drop[j] - j <= place[t]) ++j;
    skip[t] = j;
    source[t] = place[t] + j;
  }
  std::vector<std::vector<Vec3f>> aside(threads);  // aside[t]: sources [place[t + 1], source[t + 1])
  for (unsigned t = 0; t + 1 < threads; ++t)
    aside[t].assign(pts.begin() + static_cast<std::ptrdiff_t>(place[t + 1]),
                    pts.begin() + static_cast<std::ptrdiff_t>(source[t + 1]));
  Vec3f* data = pts.data();
  detail::runThreads(threads, [&](unsigned t) {
    const std::size_t limit = t + 1 < threads ? place[t + 1] : n;  // sources from here on are aside
    std::size_t o = place[t], s = source[t], j = skip[t];
    for (std::size_t r = place[t] / kRun; o < place[t + 1]; ++r) {
      const std::size_t run_end = std::min(place[t + 1], (r + 1) * kRun);
      while (o < run_end) {
        // The sources up to the next drop, or as many as the run still needs.
        const std::size_t to = std::min(j < drop.size() ? std::size_t{drop[j]} : n, s + (run_end - o));
        for (std::size_t from = s; from < to;) {  // from the array, or from aside past `limit`
          const std::size_t upto = from < limit ? std::min(to, limit) : to;
          if (from < limit)
            std::copy(data + from, data + upto, data + o);
          else
            std::copy(aside[t].begin() + static_cast<std::ptrdiff_t>(from - limit),
                      aside[t].begin() + static_cast<std::ptrdiff_t>(upto - limit), data + o);
          o += upto - from;
          from = upto;
        }
        s = to;
        if (j < drop.size() && s == drop[j]) ++s, ++j;
      }
      boxes[r] = detail::boxOf(data + r * kRun, run_end - r * kRun);
    }
  });
  pts.resize(kept);
  return boxes;
}

/// The box of each run of PointCloudMap::kRunLength points (two threads on large maps).
std::vector<Aabb> runBoxesOf(const std::vector<Vec3f>& points) {
  constexpr std::size_t kRun = PointCloudMap::kRunLength;
  std::vector<Aabb> boxes((points.size() + kRun - 1) / kRun);
  const unsigned threads = detail::passThreads(points.size(), 1000000);
  detail::runThreads(threads, [&](unsigned t) {
    const detail::Share share = detail::shareOf(boxes.size(), t, threads);
    for (std::size_t r = share.lo; r < share.hi; ++r)
      boxes[r] = detail::boxOf(points.data() + r * kRun, std::min(points.size(), (r + 1) * kRun) - r * kRun);
  });
  return boxes;
}

/// Statistical outlier removal, the rule PCL's StatisticalOutlierRemoval applies: each point's
/// mean distance to its k nearest other points (the first of k + 1 neighbours is the point
/// itself), and a point is dropped when that mean exceeds mean + std_ratio x the sample standard
/// deviation over all points. The kept points stay in order; returns how many were dropped. The
/// searches split between threads on large maps; the sums run in one order, so the result does
/// not depend on the split.
std::size_t removeStatisticalOutliers(std::vector<Vec3f>& pts, int k, double std_ratio) {
  const std::size_t n = pts.size();
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(n);
  for (std::size_t i = 0; i < n; ++i) (*cloud)[i] = pcl::PointXYZ(pts[i].x(), pts[i].y(), pts[i].z());
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;  // sorted results: the point itself first
  tree.setInputCloud(cloud);
  std::vector<float> mean_d(n, 0.0f);
  const unsigned threads = detail::passThreads(n, 100000);
  detail::runThreads(threads, [&](unsigned t) {
    pcl::Indices idx(static_cast<std::size_t>(k) + 1);
    std::vector<float> d2(static_cast<std::size_t>(k) + 1);
    const detail::Share s = detail::shareOf(n, t, threads);
    for (std::size_t i = s.lo; i < s.hi; ++i) {
      const int found = tree.nearestKSearch(static_cast<pcl::index_t>(i), k + 1, idx, d2);
      double sum = 0.0;
      for (int j = 1; j < found; ++j) sum += std::sqrt(d2[static_cast<std::size_t>(j)]);
      mean_d[i] = static_cast<float>(sum / k);
    }
  });
  double sum = 0.0, sq_sum = 0.0;
  for (const float d : mean_d) {
    sum += d;
    sq_sum += d * d;
  }
  const double mean = sum / double(n);
  const double stddev = std::sqrt((sq_sum - sum * sum / double(n)) / (double(n) - 1.0));
  const double threshold = mean + std_ratio * stddev;
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!(mean_d[i] > threshold)) pts[w++] = pts[i];
  const std::size_t dropped = n - w;
  pts.resize(w);
  return dropped;
}

}  // namespace

Vec3 chooseMapOffset(const Aabb& bounds_file) { return offsetOf(bounds_file.min_m, bounds_file.max_m); }

PointCloudMap::PointCloudMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PointCloudMap::~PointCloudMap() = default;

MapPtr PointCloudMap::fromPoints(const std::vector<Vec3f>& points_file, const CleaningOptions& options,
                                 std::string source_name) {
  std::vector<Vec3> pts;
  pts.reserve(points_file.size());
  for (const auto& p : points_file) pts.push_back(p.cast<double>());
  return fromPoints(std::move(pts), options, std::move(source_name), 0);
}

MapPtr PointCloudMap::fromPoints(std::vector<Vec3> points_file, const CleaningOptions& options, std::string source_name,
                                 std::size_t non_finite_dropped) {
  options.validate();
  Vec3 offset;
  std::vector<Vec3f> pts = localPoints(std::move(points_file), source_name, non_finite_dropped, offset);
  return fromLocalPoints(std::move(pts), offset, options, std::move(source_name), non_finite_dropped);
}

MapPtr PointCloudMap::fromLocalPoints(std::vector<Vec3f> pts, const Vec3& offset, const CleaningOptions& options,
                                      std::string source_name, std::size_t non_finite_dropped) {
  options.validate();
  auto impl = std::make_unique<Impl>();
  impl->source = std::move(source_name);
  impl->offset = offset;
  CleaningReport& rep = impl->report;
  rep.non_finite_dropped = non_finite_dropped;
  rep.points_read = pts.size() + non_finite_dropped;
  if (pts.empty())
    throw MapError(impl->source + ": no usable points (" + std::to_string(non_finite_dropped) + " non-finite dropped)");
  // The duplicates go in the pass that boxes the runs, unless more cleaning follows.
  const bool more = options.voxel_size_m > 0.0 || options.remove_outliers;
  if (options.drop_duplicates) {
    const std::vector<std::uint32_t> drop = exactDuplicates(pts);
    rep.duplicates_dropped = drop.size();
    impl->run_boxes = compactRuns(pts, drop);
  }
  if (options.voxel_size_m > 0.0) {
    const std::size_t before = pts.size();
    pts = voxelDownsample(pts, options.voxel_size_m);
    rep.voxel_merged = before - pts.size();
  }
  if (options.remove_outliers && pts.size() > static_cast<std::size_t>(options.outlier_neighbours) + 1)
    rep.outliers_dropped = removeStatisticalOutliers(pts, options.outlier_neighbours, options.outlier_std_ratio);
  if (pts.empty()) throw MapError(impl->source + ": no usable points left after cleaning");

  rep.points_kept = pts.size();
  if (!options.drop_duplicates || more) impl->run_boxes = runBoxesOf(pts);
  for (const Aabb& b : impl->run_boxes) impl->bounds.extend(b);
  impl->points = std::move(pts);
  return MapPtr(new PointCloudMap(std::move(impl)));
}

MapViews makeMapViews(std::vector<Vec3> points_file, const CleaningOptions& options, std::string source_name,
                      std::size_t non_finite_dropped) {
  options.validate();
  Vec3 offset;
  std::vector<Vec3f> pts = localPoints(std::move(points_file), source_name, non_finite_dropped, offset);
  return makeMapViews(std::move(pts), offset, options, std::move(source_name), non_finite_dropped);
}

MapViews makeMapViews(std::vector<Vec3f> pts, const Vec3& offset, const CleaningOptions& options,
                      std::string source_name, std::size_t non_finite_dropped) {
  options.validate();
  CleaningOptions as_read;
  as_read.drop_duplicates = options.drop_duplicates;
  CleaningOptions certified = as_read;
  certified.voxel_size_m = options.voxel_size_m;
  const bool voxels = options.voxel_size_m > 0.0, outliers = options.remove_outliers;
  MapViews v;
  const auto make = [&](std::vector<Vec3f> p, const CleaningOptions& o) {
    return PointCloudMap::fromLocalPoints(std::move(p), offset, o, source_name, non_finite_dropped);
  };
  if (!voxels && !outliers) {
    v.as_read = make(std::move(pts), options);
    v.certified = v.cleaned = v.as_read;
    return v;
  }
  v.as_read = make(pts, as_read);
  if (voxels && outliers) {
    v.certified = make(pts, certified);
    v.cleaned = make(std::move(pts), options);
  } else if (voxels) {
    v.certified = v.cleaned = make(std::move(pts), options);
  } else {
    v.certified = v.as_read;
    v.cleaned = make(std::move(pts), options);
  }
  if (voxels) {
    // A point and its voxel's centroid lie in the same voxel: at most its diagonal apart. The
    // centroid is rounded to float once more (half an ulp per coordinate): a few ulps of the
    // largest local coordinate cover it.
    const Aabb& b = v.as_read->bounds();
    const double largest = std::max(b.min_m.cwiseAbs().maxCoeff(), b.max_m.cwiseAbs().maxCoeff());
    v.inflation_m =
        std::sqrt(3.0) * (options.voxel_size_m + 4.0 * double(std::numeric_limits<float>::epsilon()) * largest);
  }
  return v;
}

std::size_t PointCloudMap::size() const { return impl_->points.size(); }
const std::vector<Vec3f>& PointCloudMap::points() const { return impl_->points; }
const Aabb& PointCloudMap::bounds() const { return impl_->bounds; }
const Vec3& PointCloudMap::offset() const { return impl_->offset; }
const CleaningReport& PointCloudMap::cleaning() const { return impl_->report; }
const std::string& PointCloudMap::source() const { return impl_->source; }
const std::vector<Aabb>& PointCloudMap::runBoxes() const { return impl_->run_boxes; }

namespace {
// PCL asserts on non-finite queries: refuse them (and absurd ones) with a clear error instead.
void checkQuery(const Vec3& p) {
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e15)
    throw InvalidArgument("map query point (" + formatVec(p) + ") is not finite or out of range");
}
}  // namespace

double PointCloudMap::nearestDistance(const Vec3& p, std::size_t* index) const {
  checkQuery(p);
  pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  if (impl_->kdtree().nearestKSearch(q, 1, idx, d2) < 1) return std::numeric_limits<double>::infinity();
  if (index) *index = static_cast<std::size_t>(idx[0]);
  // Recompute in double: FLANN's float distance is only used to find the point.
  return (impl_->points[static_cast<std::size_t>(idx[0])].cast<double>() - p).norm();
}

void PointCloudMap::knn(const Vec3& p, int k, std::vector<int>& indices, std::vector<float>& sq_dists) const {
  checkQuery(p);
  if (k < 1) throw InvalidArgument("knn: k = " + std::to_string(k) + " must be >= 1");
  pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  const pcl::KdTreeFLANN<pcl::PointXYZ>& tree = impl_->kdtree();
  pcl::Indices idx;
  tree.nearestKSearch(q, k, idx, sq_dists);
  indices.assign(idx.begin(), idx.end());
  // nearestKSearch on an unsorted tree may return unsorted results: sort nearest first.
  std::vector<std::size_t> order(indices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return sq_dists[a] < sq_dists[b]; });
  std::vector<int> i2(indices.size());
  std::vector<float> d2(indices.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    i2[i] = indices[order[i]];
    d2[i] = sq_dists[order[i]];
  }
  indices.swap(i2);
  sq_dists.swap(d2);
}

std::size_t PointCloudMap::radiusCount(const Vec3& p, double radius_m) const {
  checkQuery(p);
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) throw InvalidArgument("radiusCount: radius_m must be > 0");
  pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  pcl::Indices idx;
  std::vector<float> d2;
  return static_cast<std::size_t>(impl_->kdtree().radiusSearch(q, radius_m, idx, d2));
}

}  // namespace torrt
