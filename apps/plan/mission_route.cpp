#include "plan/mission_route.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/text.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/report_json.hpp"
#include "torrt/smoothing/shortcut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace torrt::cli {
namespace {

constexpr std::size_t kMaxWaypoints = 200;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A shortcut margin no segment can keep: the smoother's shortcut pass then keeps every vertex.
constexpr double kNoShortcutMargin = 1e9;

bool parseRow(const std::string& line, Vec3& out) {
  std::string s = line;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  double v[3];
  if (!(in >> v[0] >> v[1] >> v[2])) return false;
  std::string rest;
  if (in >> rest) return false;
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) return false;
  out = Vec3(v[0], v[1], v[2]);
  return true;
}

// Length of a tour of directed costs: 0 -> order... -> last.
double tourCost(const std::vector<std::vector<double>>& c, const std::vector<std::size_t>& mid, std::size_t last) {
  double sum = 0.0;
  std::size_t at = 0;
  for (const std::size_t k : mid) {
    sum += c[at][k];
    at = k;
  }
  return sum + c[at][last];
}

}  // namespace

std::vector<FlagSpec> routeFlags() {
  return {
      {"waypoints", "FILE",
       "CSV of intermediate waypoints visited in order between start and goal (x_m,y_m,z_m in the "
       "map's frame, or lon,lat,alt with --coords lonlat)"},
      {"order", "KIND", "given (default) or shortest: reorder the waypoints to the shortest mission (exact up to 8)"},
      {"return-home", "", "fly back to the start after the goal (closes the loop)"},
      {"stop-at-waypoints", "", "come to rest at every waypoint (default: fly through them)"},
  };
}

RouteSettings parseRouteSettings(const Args& args) {
  RouteSettings s;
  s.file = args.str("waypoints");
  if (args.has("waypoints") && s.file.empty()) throw UsageError("--waypoints: empty file name");
  const std::string order = args.str("order", "given");
  if (order != "given" && order != "shortest") throw UsageError("--order: '" + order + "' is not given or shortest");
  s.shortest = order == "shortest";
  if (s.shortest && s.file.empty()) throw UsageError("--order shortest: needs --waypoints FILE");
  s.return_home = args.has("return-home");
  s.stops = args.has("stop-at-waypoints");
  if (s.stops && s.file.empty() && !s.return_home)
    throw UsageError("--stop-at-waypoints: needs --waypoints FILE or --return-home");
  return s;
}

std::optional<MissionRoute> MissionRoute::make(const RouteSettings& settings, bool lonlat,
                                               const GeoTransform* transform) {
  if (settings.file.empty() && !settings.return_home) return std::nullopt;
  MissionRoute r;
  r.settings_ = settings;
  if (!settings.file.empty()) {
    std::istringstream in(readTextFile(settings.file, "waypoints"));
    std::string line;
    std::size_t n = 0;
    bool first = true;
    while (std::getline(in, line)) {
      ++n;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::string t = trimText(line);
      if (t.empty() || t[0] == '#') continue;
      Vec3 p;
      if (!parseRow(t, p)) {
        if (first && std::isalpha(static_cast<unsigned char>(t[0]))) {  // one header line
          first = false;
          continue;
        }
        throw IoError(settings.file + ": line " + std::to_string(n) + ": expected " +
                      (lonlat ? "lon,lat,alt" : "x_m,y_m,z_m") + ", got '" + printableExcerpt(t, 40) + "'");
      }
      first = false;
      if (lonlat) {
        if (!(std::fabs(p.x()) <= 180.0) || !(std::fabs(p.y()) <= 90.0))
          throw IoError(settings.file + ": line " + std::to_string(n) + ": " + formatVec(p) +
                        " is not lon,lat,alt (longitude in [-180, 180], latitude in [-90, 90])");
        p = transform->fromLonLat(LonLat{p.x(), p.y()}, p.z());
      }
      r.given_m_.push_back(p);
      if (r.given_m_.size() > kMaxWaypoints)
        throw IoError(settings.file + ": more than " + std::to_string(kMaxWaypoints) + " waypoints");
    }
    if (r.given_m_.empty()) throw IoError(settings.file + ": no waypoints");
  }
  r.order_.resize(r.given_m_.size());
  std::iota(r.order_.begin(), r.order_.end(), std::size_t{0});
  r.order_rule_ = "as given";
  return r;
}

PlanResult MissionRoute::solve(Planner& planner, const CollisionChecker& checker, const PointCloudMap& map,
                               const Vec3& start, const Vec3& goal, const ShortcutOptions& shortcut) {
  const std::size_t n = given_m_.size();
  // Nodes: 0 start, 1..n waypoints (file order), n + 1 goal.
  std::vector<Vec3> node{start};
  for (const Vec3& p : given_m_) node.push_back(map.toLocal(p));
  node.push_back(goal);
  for (std::size_t i = 1; i <= n; ++i) {
    const std::string where =
        "--waypoints " + settings_.file + ": waypoint " + std::to_string(i) + " " + formatVec(given_m_[i - 1]) + ": ";
    // A zone that blocks it is named (the map's clearance would say nothing of it).
    const ZoneProximity zp = zoneProximity(checker.zones(), node[i]);
    if (zp.zone >= 0 && zp.clearance_m < checker.safeDistance()) {
      const PrismZone& z = checker.zones()[static_cast<std::size_t>(zp.zone)];
      const std::string zone = std::string(z.inclusion ? "inclusion" : "exclusion") + " zone " +
                               std::to_string(zp.zone) + (z.name.empty() ? "" : " '" + z.name + "'");
      if (zp.inside && z.inclusion) throw UsageError(where + "outside every inclusion zone");
      if (zp.inside) throw UsageError(where + "inside " + zone);
      throw UsageError(where + formatNumber(zp.clearance_m) + " m from " + (z.inclusion ? "the edge of " : "") + zone +
                       ", closer than S + margin = " + formatNumber(checker.safeDistance()) + " m");
    }
    const std::string why = describeEndpointProblem(checker, node[i], "waypoint", map.offset());
    if (!why.empty()) throw UsageError(where + why);
  }
  struct Leg {
    PlanResult res;
    Path path;  // shortcut
    double length = kInf;
  };
  std::map<std::pair<std::size_t, std::size_t>, Leg> planned;
  auto leg = [&](std::size_t a, std::size_t b) -> const Leg& {
    auto it = planned.find({a, b});
    if (it != planned.end()) return it->second;
    Leg l;
    if ((node[a] - node[b]).norm() < 1e-9) {  // a repeated waypoint: no leg, the stops merge
      l.res.status = PlanStatus::Solved;
      l.res.path = {node[a]};
      l.path = {node[a]};
      l.length = 0.0;
      return planned.emplace(std::make_pair(a, b), std::move(l)).first->second;
    }
    l.res = planner.solve(node[a], node[b]);
    if (l.res.solved()) {
      l.path = shortcutPath(l.res.path, checker, shortcut).path;
      l.length = pathLength(l.path);
    }
    return planned.emplace(std::make_pair(a, b), std::move(l)).first->second;
  };

  if (settings_.shortest && n >= 2) {
    std::vector<std::vector<double>> c(n + 2, std::vector<double>(n + 2, kInf));
    for (std::size_t a = 0; a <= n; ++a)
      for (std::size_t b = 1; b <= n + 1; ++b)
        if (a != b && !(a == 0 && b == n + 1)) c[a][b] = leg(a, b).length;
    std::vector<std::size_t> mid(n);
    std::iota(mid.begin(), mid.end(), std::size_t{1});
    std::vector<std::size_t> best = mid;
    double best_cost = tourCost(c, mid, n + 1);
    if (n <= kExactOrderMax) {
      while (std::next_permutation(mid.begin(), mid.end())) {
        const double cost = tourCost(c, mid, n + 1);
        if (cost < best_cost) {
          best_cost = cost;
          best = mid;
        }
      }
      order_rule_ = "shortest: exact, every order of the " + std::to_string(n) +
                    " waypoints by the lengths of the shortcut legs planned between every pair";
    } else {
      // Nearest neighbour from the start, then 2-opt (segment reversals) until no reversal helps.
      std::vector<std::size_t> tour;
      std::vector<bool> used(n + 2, false);
      std::size_t at = 0;
      for (std::size_t k = 0; k < n; ++k) {
        std::size_t next = 0;
        double d = kInf;
        for (std::size_t j = 1; j <= n; ++j)
          if (!used[j] && (next == 0 || c[at][j] < d)) {
            next = j;
            d = c[at][j];
          }
        used[next] = true;
        tour.push_back(next);
        at = next;
      }
      double cost = tourCost(c, tour, n + 1);
      for (bool improved = true; improved;) {
        improved = false;
        for (std::size_t i = 0; i + 1 < n; ++i)
          for (std::size_t j = i + 1; j < n; ++j) {
            std::vector<std::size_t> t = tour;
            std::reverse(t.begin() + static_cast<std::ptrdiff_t>(i), t.begin() + static_cast<std::ptrdiff_t>(j) + 1);
            const double tc = tourCost(c, t, n + 1);
            if (tc < cost - 1e-9) {
              tour = t;
              cost = tc;
              improved = true;
            }
          }
      }
      if (cost < best_cost) {
        best = tour;
        best_cost = cost;
      }
      order_rule_ = "shortest: heuristic above " + std::to_string(kExactOrderMax) +
                    " waypoints (nearest neighbour, then 2-opt reversals, or the given order if shorter) by "
                    "the lengths of the shortcut legs planned between every pair";
    }
    for (std::size_t k = 0; k < n; ++k) order_[k] = best[k] - 1;
  } else if (settings_.shortest) {
    order_rule_ = "shortest: a single waypoint has one order";
  }

  std::vector<std::size_t> seq{0};
  for (const std::size_t k : order_) seq.push_back(k + 1);
  seq.push_back(n + 1);
  if (settings_.return_home) seq.push_back(0);
  PlanResult all;
  all.status = PlanStatus::Solved;
  all.seed = 0;
  stops_.clear();
  merged_ = 0;
  legs_.clear();
  leg_lengths_m_.clear();
  legs_path_.clear();
  leg_paths_.clear();
  for (std::size_t k = 0; k + 1 < seq.size(); ++k) {
    const Leg& l = leg(seq[k], seq[k + 1]);
    const PlanResult& r = l.res;
    all.iterations += r.iterations;
    all.tree_size += r.tree_size;
    all.collision_queries += r.collision_queries;
    all.planning_time_s += r.planning_time_s;
    all.seed = r.seed;
    if (!r.solved()) {
      all.status = r.status;
      all.path.clear();
      all.message = "leg " + std::to_string(k) + " (stop " + std::to_string(k) + " to stop " + std::to_string(k + 1) +
                    "): " + r.message;
      return all;
    }
    if (l.path.size() < 2) {  // a point repeated in a row (waypoint = start, or twice): merged
      ++merged_;
      continue;
    }
    legs_.push_back(r);
    leg_lengths_m_.push_back(l.length);
    leg_paths_.push_back(l.path);
    stops_.push_back(node[seq[k]]);
    const std::size_t skip = all.path.empty() ? 0 : 1;  // the joint is the previous leg's end
    all.path.insert(all.path.end(), r.path.begin() + static_cast<std::ptrdiff_t>(skip), r.path.end());
    legs_path_.insert(legs_path_.end(), l.path.begin() + static_cast<std::ptrdiff_t>(legs_path_.empty() ? 0 : 1),
                      l.path.end());
  }
  stops_.push_back(node[seq.back()]);
  all.length_m = pathLength(all.path);
  all.message = std::to_string(legs_.size()) + " legs";
  return all;
}

SmoothingResult MissionRoute::smooth(const CollisionChecker& checker, const SmoothingOptions& options) const {
  SmoothingOptions o = options;
  o.shortcut.margin_m = kNoShortcutMargin;  // the legs are shortcut already; a stop stays a vertex
  o.minsnap.corner_cut_m = 0.0;
  if (!settings_.stops) return smoothPath(legs_path_, checker, o);
  SmoothingResult all;
  all.status = SmoothingStatus::Ok;
  all.kind = o.kind;
  all.certified = true;
  all.min_clearance_m = kInf;
  all.seed = o.shortcut.seed;
  std::vector<PolyPiece> pieces;
  for (std::size_t k = 0; k < leg_paths_.size(); ++k) {
    SmoothingResult r = smoothPath(leg_paths_[k], checker, o);
    if (r.trajectory.empty()) {
      r.message = "leg " + std::to_string(k) + ": " + r.message;
      return r;
    }
    if (all.status == SmoothingStatus::Ok) all.status = r.status;
    all.waypoints.insert(all.waypoints.end(), r.waypoints.begin() + (all.waypoints.empty() ? 0 : 1), r.waypoints.end());
    pieces.insert(pieces.end(), r.trajectory.pieces().begin(), r.trajectory.pieces().end());
    all.fallback_used = all.fallback_used || r.fallback_used;
    all.certified = all.certified && r.certified;
    all.length_before_m += r.length_before_m;
    all.length_after_m += r.length_after_m;
    all.duration_s += r.duration_s;
    all.trajectory_length_m += r.trajectory_length_m;
    all.max_speed_mps = std::max(all.max_speed_mps, r.max_speed_mps);
    all.max_accel_mps2 = std::max(all.max_accel_mps2, r.max_accel_mps2);
    all.max_vertical_speed_mps = std::max(all.max_vertical_speed_mps, r.max_vertical_speed_mps);
    all.max_vertical_accel_mps2 = std::max(all.max_vertical_accel_mps2, r.max_vertical_accel_mps2);
    all.min_clearance_m = std::min(all.min_clearance_m, r.min_clearance_m);
    all.solver_iterations += r.solver_iterations;
    all.solver_converged = all.solver_converged && r.solver_converged;
    all.repairs += r.repairs;
    all.greedy_shortcuts += r.greedy_shortcuts;
    all.random_shortcuts += r.random_shortcuts;
    all.clearance_queries += r.clearance_queries;
    all.smoothing_time_s += r.smoothing_time_s;
  }
  // Each leg's trajectory starts and ends at rest at its stops, so the joined curve is continuous
  // in every derivative the legs share (all zero at the joints).
  all.trajectory = Trajectory(std::move(pieces), o.yaw_mode, o.fixed_yaw_rad);
  all.message = std::to_string(leg_paths_.size()) + " legs smoothed on their own, at rest at every stop";
  return all;
}

void MissionRoute::requireStopsOn(const Path& waypoints) const {
  std::size_t seg = 0;  // stops are found in order along the path
  for (std::size_t s = 0; s < stops_.size(); ++s) {
    bool found = false;
    for (; seg < waypoints.size(); ++seg) {
      const Vec3& a = waypoints[seg];
      const Vec3& b = waypoints[std::min(seg + 1, waypoints.size() - 1)];
      const Vec3 ab = b - a;
      const double t = ab.squaredNorm() > 0 ? std::clamp((stops_[s] - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((a + t * ab - stops_[s]).norm() <= 1e-6) {
        found = true;
        break;
      }
    }
    if (!found)
      throw std::runtime_error("route stop " + std::to_string(s) + " " + formatVec(stops_[s]) +
                               " is not on the smoothed waypoint path");
  }
}

Json MissionRoute::json(const PointCloudMap& map) const {
  Json j = Json::object();
  if (!settings_.file.empty()) j.set("file", settings_.file);
  j.set("order", settings_.shortest ? "shortest" : "given");
  j.set("order_rule", order_rule_);
  j.set("return_home", settings_.return_home);
  Json order = Json::array();
  for (const std::size_t k : order_) order.push(k + 1);
  j.set("waypoint_order", order);  // 1-based file rows of the waypoints, in flight order
  Json stops = Json::array();
  for (const Vec3& p : stops_) stops.push(vecJson(map.toFile(p)));
  j.set("stops_m", stops);
  Json legs = Json::array();
  for (std::size_t k = 0; k < legs_.size(); ++k) {
    Json l = Json::object();
    l.set("from_m", vecJson(map.toFile(stops_[k])));
    l.set("to_m", vecJson(map.toFile(stops_[k + 1])));
    l.set("rrt_length_m", legs_[k].length_m);
    l.set("shortcut_length_m", leg_lengths_m_[k]);
    l.set("iterations", legs_[k].iterations);
    l.set("tree_size", legs_[k].tree_size);
    l.set("collision_queries", legs_[k].collision_queries);
    legs.push(l);
  }
  j.set("legs", legs);
  j.set("merged_repeated_stops", merged_);
  j.set("smoothing", settings_.stops ? "each leg smoothed on its own, at rest at every stop (--stop-at-waypoints)"
                                     : "one trajectory through every stop: no shortcut across a stop, no corner "
                                       "cut (pass-through)");
  return j;
}

}  // namespace torrt::cli
