#include "io/scene_html_data.hpp"

#include "core/bounds.hpp"
#include "core/parallel.hpp"
#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace torrt::scene_html {

namespace {

/// A set of 63-bit keys with open addressing (std::unordered_set allocates per insert, which
/// dominates the decimation of a few million points).
class CellSet {
 public:
  explicit CellSet(std::size_t max_size) {
    std::size_t cap = 16;
    while (cap < 2 * max_size + 2) cap *= 2;
    slots_.assign(cap, 0);
    shift_ = 64;
    for (std::size_t c = cap; c > 1; c /= 2) --shift_;
  }
  /// Inserts key (< 2^63); returns whether it was new.
  bool insert(std::uint64_t key) {
    const std::uint64_t stored = key + 1;  // 0 marks an empty slot
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = static_cast<std::size_t>((stored * 0x9E3779B97F4A7C15ull) >> shift_);; i = (i + 1) & mask) {
      if (slots_[i] == stored) return false;
      if (slots_[i] == 0) {
        slots_[i] = stored;
        ++size_;
        return true;
      }
    }
  }
  std::size_t size() const { return size_; }

 private:
  std::vector<std::uint64_t> slots_;
  int shift_ = 64;
  std::size_t size_ = 0;
};

/// Number of distinct cells of size s among the points, counting stops once it exceeds
/// stop_above (cell indices fit 21 bits per axis). With kept, the first point of each cell is appended to it. For
/// grids too large for a bitmap.
std::size_t cellCountSparse(const std::vector<Vec3f>& pts, const Vec3& lo, double s, std::size_t stop_above,
                            std::vector<Vec3f>* kept) {
  CellSet cells(std::min(pts.size() + 1, stop_above + 1));
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Vec3f& p = pts[k];
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const auto c = static_cast<std::uint64_t>((static_cast<double>(p[a]) - lo[a]) / s);  // >= 0: the floor
      key = (key << 21) | (c & 0x1FFFFF);
    }
    if (!cells.insert(key)) continue;
    if (kept) kept->push_back(p);
    if (cells.size() > stop_above) break;  // this size is too fine: no need to count further
  }
  return cells.size();
}

/// A cubic grid of cell s over the box from lo of extent ext, small enough for a bitmap (a bit
/// a cell), marked by several threads at once: each marks its share of the points in its own
/// bitmap; a union gives the count, and the first point of a cell in input order is the first of
/// the earliest share that marked it.
class DenseCells {
 public:
  static constexpr double kMaxCells = double(std::uint64_t{1} << 28);  // 32 MiB a bitmap
  DenseCells(const Vec3& lo, const Vec3& ext, double s) : lo_(lo), inv_(1.0 / s) {
    for (int a = 0; a < 3; ++a) dims_[a] = static_cast<std::uint64_t>(ext[a] * inv_) + 1;
  }
  static double cells(const Vec3& ext, double s) {
    return (std::floor(ext.x() / s) + 2) * (std::floor(ext.y() / s) + 2) * (std::floor(ext.z() / s) + 2);
  }
  /// Over the points: appends the first point of each cell to kept, in input order, and returns
  /// how many cells they met.
  std::size_t collect(const std::vector<Vec3f>& pts, std::vector<Vec3f>& kept) const {
    const std::size_t words = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2] / 64 + 1);
    const unsigned threads = detail::passThreads(pts.size(), 500000);
    std::vector<std::vector<std::uint64_t>> bits(threads);
    std::vector<std::vector<Vec3f>> firsts(threads);
    const auto work = [&](unsigned t) {
      std::vector<std::uint64_t>& b = bits[t];
      b.assign(words, 0);
      const detail::Share share = detail::shareOf(pts.size(), t, threads);
      for (std::size_t k = share.lo; k < share.hi; ++k) {
        const std::uint64_t c = cell(pts[k]);
        std::uint64_t& w = b[c >> 6];
        const std::uint64_t bit = std::uint64_t{1} << (c & 63);
        if (!(w & bit)) firsts[t].push_back(pts[k]);
        w |= bit;
      }
    };
    detail::runThreads(threads, work);
    std::vector<std::uint64_t>& all = bits[0];
    kept.insert(kept.end(), firsts[0].begin(), firsts[0].end());
    for (unsigned t = 1; t < threads; ++t) {
      for (const Vec3f& p : firsts[t]) {
        const std::uint64_t c = cell(p);
        if (!(all[c >> 6] & (std::uint64_t{1} << (c & 63)))) kept.push_back(p);
      }
      for (std::size_t w = 0; w < words; ++w) all[w] |= bits[t][w];
    }
    std::size_t n = 0;
    for (std::uint64_t w : all) n += static_cast<std::size_t>(__builtin_popcountll(w));
    return n;
  }

 private:
  std::uint64_t cell(const Vec3f& p) const {
    std::uint64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] =
          std::min(static_cast<std::uint64_t>(static_cast<std::int64_t>((static_cast<double>(p[a]) - lo_[a]) * inv_)),
                   dims_[a] - 1);  // >= 0: inside the box
    return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
  }

  Vec3 lo_;
  double inv_;
  std::uint64_t dims_[3];
};

}  // namespace

DecimatedCloud decimate(const std::vector<Vec3f>& points, std::size_t max_points) {
  if (max_points == 0) throw InvalidArgument("decimateScenePoints: max_points is 0");
  // A cloud of more than max_points is thinned to every stride-th point first: the voxels a
  // viewer sees are the same few-cm-apart surfaces either way, for a fraction of the passes.
  // They are gathered (on two threads), so that every pass below reads them in order.
  const std::size_t stride = std::max<std::size_t>(1, points.size() / max_points);
  std::vector<Vec3f> thinned;
  if (stride > 1) {
    thinned.resize((points.size() + stride - 1) / stride);
    const unsigned threads = detail::passThreads(thinned.size(), 500000);
    detail::runThreads(threads, [&](unsigned t) {
      const detail::Share s = detail::shareOf(thinned.size(), t, threads);
      for (std::size_t i = s.lo; i < s.hi; ++i) thinned[i] = points[i * stride];
    });
  }
  const std::vector<Vec3f>& read = stride > 1 ? thinned : points;  // the only points read below
  for (const Vec3f& p : read)
    if (!p.allFinite()) throw InvalidArgument("decimateScenePoints: a map point is not finite");
  const Aabb box = boundsOf(read);
  const Vec3 ext = box.size();
  const double ext_max = std::max(ext.maxCoeff(), 1e-3);
  const double n = static_cast<double>(std::max<std::size_t>(points.size(), 1));
  // Spacing of the points if they covered the xy extent evenly (a surface).
  const double area = std::max(ext.x() * ext.y(), ext_max * ext_max * 1e-6);
  DecimatedCloud out;
  if (points.size() <= max_points) {
    out.points_m = points;
    out.spacing_m = std::sqrt(area / n);
    return out;
  }
  // Cell indices must fit 21 bits per axis: the cell is at least ext_max / 2^20.
  double s = std::max(std::sqrt(area / static_cast<double>(max_points)), ext_max / 1048576.0);
  // Coarser and coarser cells, each size over the first points of the cells of the size before
  // (all of them in input order), until at most max_points cells are met.
  const std::vector<Vec3f>* from = &read;
  std::vector<Vec3f> level;
  while (DenseCells::cells(ext, s) <= DenseCells::kMaxCells) {
    // Exact counts on a bitmap: from a count above the budget, the size grows by what a surface
    // would need (the count falls with its square), and at least 10 %.
    const DenseCells grid(box.min_m, ext, s);
    std::vector<Vec3f> kept;
    const std::size_t c = grid.collect(*from, kept);
    if (c <= max_points) {
      out.points_m = std::move(kept);
      out.spacing_m = s;
      return out;
    }
    level = std::move(kept);
    from = &level;
    s *= std::max(1.1, 1.05 * std::sqrt(double(c) / double(max_points)));
  }
  // A grid too large for a bitmap: a set of the cells met, sizes growing by 10 %.
  while (cellCountSparse(*from, box.min_m, s, max_points, nullptr) > max_points) s *= 1.1;
  out.points_m.reserve(max_points);
  cellCountSparse(*from, box.min_m, s, max_points, &out.points_m);
  out.spacing_m = s;
  return out;
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  out.resize(bytes.size() / 3 * 4);  // whole groups in place, the tail below
  char* o = out.data();
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    for (int k = 18; k >= 0; k -= 6) *o++ = kAlphabet[(v >> k) & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

void appendFloat32(std::vector<std::uint8_t>& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  for (int k = 0; k < 32; k += 8) out.push_back(static_cast<std::uint8_t>(bits >> k));
}

Aabb boundsOf(const std::vector<Vec3f>& points) { return detail::boxOf(points.data(), points.size()); }

QuantisedCloud quantise(const std::vector<Vec3f>& points, const Vec3& origin_m) {
  QuantisedCloud q;
  if (points.empty()) return q;
  // p - origin rounds monotonically in p: the box of the differences is the box's difference.
  const Aabb points_box = boundsOf(points);
  const Aabb box(points_box.min_m - origin_m, points_box.max_m - origin_m);
  q.lo_m = box.min_m;
  for (int a = 0; a < 3; ++a) q.step_m[a] = box.size()[a] > 0.0 ? box.size()[a] / 65535.0 : 1.0;
  std::vector<std::uint8_t> bytes(points.size() * 6);
  std::uint8_t* out = bytes.data();
  for (const Vec3f& p : points) {
    for (int a = 0; a < 3; ++a) {
      // std::round (half away from zero) without its library call: u is within [0, 65535] up to
      // rounding, where the integer and fractional parts are exact.
      const double x = (static_cast<double>(p[a]) - origin_m[a] - q.lo_m[a]) / q.step_m[a];
      // Branch-free: the fractions are random, and a branch on each would miss half the time.
      const double whole = static_cast<double>(static_cast<std::int64_t>(x)), frac = x - whole;
      const double u = whole + static_cast<double>(frac >= 0.5) - static_cast<double>(frac <= -0.5);
      const auto v = static_cast<std::int32_t>(std::clamp(u, 0.0, 65535.0)) - 32768;
      const auto bits = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
      *out++ = static_cast<std::uint8_t>(bits & 0xFF);
      *out++ = static_cast<std::uint8_t>(bits >> 8);
    }
  }
  q.base64_xyz = base64(bytes);
  return q;
}

}  // namespace torrt::scene_html
