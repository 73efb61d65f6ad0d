#include "io/scene_html_data.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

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

/// Which cells of a grid hold a point: a dense bitmap where the grid is small enough (a bit a
/// cell), else the open-addressing set.
class CellMarks {
 public:
  CellMarks(const std::uint64_t dims[3], std::size_t max_size) {
    const double cells = double(dims[0]) * double(dims[1]) * double(dims[2]);
    if (cells <= double(kMaxBitmapCells)) {
      bits_.assign(static_cast<std::size_t>(cells / 64.0) + 1, 0);
      dims_[0] = dims[0];
      dims_[1] = dims[1];
    } else {
      set_.emplace(max_size);
    }
  }
  /// Marks cell (i, j, k); returns whether it was new.
  bool insert(std::uint64_t i, std::uint64_t j, std::uint64_t k) {
    if (set_) return set_->insert((((i << 21) | (j & 0x1FFFFF)) << 21) | (k & 0x1FFFFF));
    const std::uint64_t c = (k * dims_[1] + j) * dims_[0] + i;
    std::uint64_t& word = bits_[c >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (c & 63);
    if (word & bit) return false;
    word |= bit;
    ++size_;
    return true;
  }
  std::size_t size() const { return set_ ? set_->size() : size_; }

 private:
  static constexpr std::uint64_t kMaxBitmapCells = std::uint64_t{1} << 28;  // 32 MiB
  std::vector<std::uint64_t> bits_;
  std::uint64_t dims_[2] = {1, 1};
  std::size_t size_ = 0;
  std::optional<CellSet> set_;
};

/// Number of distinct cells of size s among every `stride`-th point of pts, counting stops once it
/// exceeds stop_above (cell indices fit 21 bits per axis). With kept, the first point of each cell
/// is appended to it. Every point lies in the box from lo of extent ext, so (p - lo) / s >= 0 and
/// its integer part is its floor.
std::size_t cellCount(const std::vector<Vec3f>& pts, const Vec3& lo, const Vec3& ext, double s, std::size_t stop_above,
                      std::size_t stride, std::vector<Vec3f>* kept) {
  std::uint64_t dims[3];
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<std::uint64_t>(ext[a] / s) + 1;
  CellMarks cells(dims, std::min(pts.size() / stride + 1, stop_above + 1));
  for (std::size_t n = 0; n < pts.size(); n += stride) {
    const Vec3f& p = pts[n];
    std::uint64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::min(static_cast<std::uint64_t>((static_cast<double>(p[a]) - lo[a]) / s), dims[a] - 1);
    if (!cells.insert(c[0], c[1], c[2])) continue;
    if (kept) kept->push_back(p);
    if (cells.size() > stop_above) break;  // this size is too fine: no need to count further
  }
  return cells.size();
}

}  // namespace

DecimatedCloud decimate(const std::vector<Vec3f>& points, std::size_t max_points) {
  if (max_points == 0) throw InvalidArgument("decimateScenePoints: max_points is 0");
  Aabb box;
  for (const Vec3f& p : points) {
    if (!p.allFinite()) throw InvalidArgument("decimateScenePoints: a map point is not finite");
    box.extend(p.cast<double>());
  }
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
  // A size at which a subset (every stride-th point) has too many cells is too fine for all of
  // them: the subset skips those sizes cheaply, the whole cloud checks the rest.
  const std::size_t stride = std::max<std::size_t>(1, points.size() / (4 * max_points));
  if (stride > 1)
    while (cellCount(points, box.min_m, ext, s, max_points, stride, nullptr) > max_points) s *= 1.1;
  while (cellCount(points, box.min_m, ext, s, max_points, 1, nullptr) > max_points) s *= 1.1;
  out.points_m.reserve(max_points);
  cellCount(points, box.min_m, ext, s, max_points, 1, &out.points_m);
  out.spacing_m = s;
  return out;
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    for (int k = 18; k >= 0; k -= 6) out += kAlphabet[(v >> k) & 63];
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

QuantisedCloud quantise(const std::vector<Vec3f>& points, const Vec3& origin_m) {
  QuantisedCloud q;
  if (points.empty()) return q;
  Aabb box;
  for (const Vec3f& p : points) box.extend(p.cast<double>() - origin_m);
  q.lo_m = box.min_m;
  for (int a = 0; a < 3; ++a) q.step_m[a] = box.size()[a] > 0.0 ? box.size()[a] / 65535.0 : 1.0;
  std::vector<std::uint8_t> bytes;
  bytes.reserve(points.size() * 6);
  for (const Vec3f& p : points) {
    for (int a = 0; a < 3; ++a) {
      const double u = std::round((static_cast<double>(p[a]) - origin_m[a] - q.lo_m[a]) / q.step_m[a]);
      const auto v = static_cast<std::int32_t>(std::clamp(u, 0.0, 65535.0)) - 32768;
      const auto bits = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
      bytes.push_back(static_cast<std::uint8_t>(bits & 0xFF));
      bytes.push_back(static_cast<std::uint8_t>(bits >> 8));
    }
  }
  q.base64_xyz = base64(bytes);
  return q;
}

}  // namespace torrt::scene_html
