#include "smoothing/polyline_certificate.hpp"

#include <algorithm>
#include <functional>

namespace torrt::detail {

Path dropRepeats(const Path& path) {
  Path out;
  for (const Vec3& p : path)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  return out;
}

PolylineCertificate certifyPolyline(const Path& path, const CollisionChecker& checker) {
  PolylineCertificate c;
  if (path.empty()) return c;
  c.refined.push_back(path.front());
  if (path.size() == 1) {
    const PointCheck pc = checker.checkPoint(path.front());
    c.free = pc.free();
    c.min_clearance_m = pc.clearance_m;
    if (!c.free) c.why = "waypoint 0 is " + toString(pc.status);
    return c;
  }
  std::function<SegmentCheck(const Vec3&, const Vec3&, int)> check = [&](const Vec3& a, const Vec3& b, int depth) {
    SegmentCheck sc = checker.checkSegment(a, b);
    if (sc.free) {
      c.refined.push_back(b);
      return sc;
    }
    if (depth == 0 || sc.reason == PointStatus::OutOfRange) return sc;
    const Vec3 mid = 0.5 * (a + b);
    const SegmentCheck lo = check(a, mid, depth - 1);
    if (!lo.free) return lo;
    SegmentCheck hi = check(mid, b, depth - 1);
    hi.min_clearance_m = std::min(hi.min_clearance_m, lo.min_clearance_m);
    return hi;
  };
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const SegmentCheck sc = check(path[i], path[i + 1], 6);
    c.min_clearance_m = std::min(c.min_clearance_m, sc.min_clearance_m);
    if (!sc.free) {
      c.free = false;
      c.why = "segment " + std::to_string(i) + " (" + formatVec(path[i]) + " -> " + formatVec(path[i + 1]) + ") is " +
              toString(sc.reason) + " at " + formatVec(sc.blocked_at);
      return c;
    }
  }
  return c;
}

}  // namespace torrt::detail
