#pragma once
// PointCloudMap: the cleaned points of a scan, their bounds, and a kd-tree over them.
//
// Coordinates. Scans in absolute projected coordinates (UTM: ~5e6 m, RD New: ~1e5 m) lose
// precision in float, so on every axis whose coordinates exceed 1 km in magnitude the map is
// shifted by a round offset on construction (the axis' minimum rounded down to the kilometre):
// every point, bound and query of the library is then in the map's *local* frame,
// p_local = p_file - offset(), kept in float within the map's extent + 1 km of the origin.
// toLocal()/toFile() convert; maps within 1 km of their origin have a zero offset, and both
// frames coincide.
//
// Thread safety: a constructed map is immutable; all queries are const and may run concurrently.
#include "torrt/core/types.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace torrt {

/// How the scan samples space (see docs/collision.md).
enum class MapKind {
  Airborne,  ///< 2.5D scan from above: everything below a sampled point is solid (the default)
  Full3d,    ///< only the points themselves are obstacles (indoor scans, voxel maps, overhangs)
};
std::string toString(MapKind kind);
/// Parses "airborne" / "full3d"; throws InvalidArgument naming `field` otherwise.
MapKind parseMapKind(const std::string& text, const std::string& field = "map-kind");

/// Map cleaning. On by default: non-finite points (always) and exact duplicates only. Nothing
/// that may be a real obstacle (isolated points above ground can be wires or poles) is dropped
/// unless asked for.
struct CleaningOptions {
  bool drop_duplicates = true;     ///< remove exact (bitwise equal after float conversion) duplicates
  bool remove_outliers = false;    ///< statistical outlier removal (opt-in)
  int outlier_neighbours = 8;      ///< k for the outlier statistics
  double outlier_std_ratio = 3.0;  ///< drop points whose mean k-NN distance > mean + ratio * std
  double voxel_size_m = 0.0;       ///< > 0: voxel-grid downsampling (centroid per voxel), opt-in
  void validate() const;           ///< throws InvalidArgument naming the bad field
};

/// What cleaning did, in counts.
struct CleaningReport {
  std::size_t points_read = 0;         ///< points handed to the map (after the loader dropped non-finite)
  std::size_t non_finite_dropped = 0;  ///< NaN / Inf points (counted by the loader)
  std::size_t duplicates_dropped = 0;
  std::size_t outliers_dropped = 0;
  std::size_t voxel_merged = 0;
  std::size_t points_kept = 0;
};

/// How far from the local origin a map point may lie [m]: float keeps such points, and their
/// distances, to a few tenths of a metre at worst (farther points are extreme coordinates, not a map).
inline constexpr double kMaxLocalCoordinateM = 1e7;

/// The map offset (file frame minus local frame) of points whose file-frame bounding box is
/// `bounds_file`: on each axis reaching beyond 1 km, the minimum rounded down to the kilometre;
/// 0 on the others.
Vec3 chooseMapOffset(const Aabb& bounds_file);

class PointCloudMap {
 public:
  /// Builds a map from points in file coordinates. `non_finite_dropped` is what the loader
  /// dropped already (reported, not re-done); non-finite points still in `points_file` are dropped
  /// and counted here. Throws MapError if no usable point remains.
  static std::shared_ptr<const PointCloudMap> fromPoints(std::vector<Vec3> points_file, const CleaningOptions& options,
                                                         std::string source_name, std::size_t non_finite_dropped = 0);
  /// Builds a map from points already in its local frame: p_file = points_local[i] + offset, with
  /// `offset` from chooseMapOffset over the file points, each finite and within
  /// kMaxLocalCoordinateM of the origin. For loaders that convert while they read, so that no
  /// double copy of a large cloud is held. Throws MapError if no point is left.
  static std::shared_ptr<const PointCloudMap> fromLocalPoints(std::vector<Vec3f> points_local, const Vec3& offset,
                                                              const CleaningOptions& options, std::string source_name,
                                                              std::size_t non_finite_dropped = 0);
  /// Same, from float points (convenience for generators and tests).
  static std::shared_ptr<const PointCloudMap> fromPoints(const std::vector<Vec3f>& points_file,
                                                         const CleaningOptions& options, std::string source_name);

  ~PointCloudMap();
  PointCloudMap(const PointCloudMap&) = delete;
  PointCloudMap& operator=(const PointCloudMap&) = delete;

  std::size_t size() const;
  const std::vector<Vec3f>& points() const;  ///< cleaned points, local frame
  const Aabb& bounds() const;                ///< tight bounds of the cleaned points, local frame
  const Vec3& offset() const;                ///< file frame minus local frame
  Vec3 toLocal(const Vec3& p_file) const { return p_file - offset(); }
  Vec3 toFile(const Vec3& p_local) const { return p_local + offset(); }
  const CleaningReport& cleaning() const;
  const std::string& source() const;

  /// Consecutive points per run (runBoxes).
  static constexpr std::size_t kRunLength = 4096;
  /// The bounding box (local frame) of each run of kRunLength consecutive points, run i holding
  /// points [i kRunLength, (i + 1) kRunLength): a scan's order keeps a run local (a stretch of
  /// scan lines), so a pass over a region needs to read only the runs whose box meets it. Made
  /// with the map (in the pass that finds its bounds).
  const std::vector<Aabb>& runBoxes() const;

  /// The queries below use a kd-tree over the points, built on the first query (once, thread-safe):
  /// a map that is never asked (an airborne plan, which answers from its height pyramid) never
  /// pays for it.
  /// Distance to the nearest map point [m] (exact, kd-tree). `index` receives its index if given.
  double nearestDistance(const Vec3& p, std::size_t* index = nullptr) const;
  /// The k nearest points: indices and *squared* distances, nearest first.
  void knn(const Vec3& p, int k, std::vector<int>& indices, std::vector<float>& sq_dists) const;
  /// Number of points within radius r of p (p itself counts if it is a map point).
  std::size_t radiusCount(const Vec3& p, double radius_m) const;

 private:
  struct Impl;
  explicit PointCloudMap(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

using MapPtr = std::shared_ptr<const PointCloudMap>;

/// One scan seen three ways, so that cleaning never weakens a certificate (docs/collision.md,
/// "Cleaning and the certificate"). All three share the file frame offset.
struct MapViews {
  /// The points as read: non-finite points dropped, and exact duplicates unless kept (neither
  /// moves an obstacle). Every clearance a report states is measured against it.
  MapPtr as_read;
  /// What the collision checker certifies against: as_read, voxel-downsampled if asked, with the
  /// safe distance raised by inflation_m. Outlier removal never applies here: a removed point
  /// cannot be proven to be noise, so it still counts as an obstacle.
  MapPtr certified;
  /// Fully cleaned (voxels, outliers): the analysis, the C-space, scene.ply and --export-map.
  MapPtr cleaned;
  /// The farthest a point of as_read can be from the nearest point of `certified`: a voxel's
  /// full diagonal sqrt(3) v (the kept centroid stands for every point of its voxel) plus float
  /// rounding; 0 without voxel downsampling. A path at least S + inflation_m from `certified` is
  /// at least S from as_read (for the airborne columns too: a column moves with its point).
  double inflation_m = 0.0;
};

/// Builds the three views of one scan (each shares the others' storage when cleaning leaves it
/// unchanged: without voxels and outlier removal all three are one map).
MapViews makeMapViews(std::vector<Vec3> points_file, const CleaningOptions& options, std::string source_name,
                      std::size_t non_finite_dropped = 0);
/// The same from points already in the local frame (PointCloudMap::fromLocalPoints).
MapViews makeMapViews(std::vector<Vec3f> points_local, const Vec3& offset, const CleaningOptions& options,
                      std::string source_name, std::size_t non_finite_dropped = 0);

}  // namespace torrt
