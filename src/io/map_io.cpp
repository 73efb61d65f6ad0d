#include "torrt/io/map_io.hpp"

#include "io/file_read.hpp"
#include "io/mapped_file.hpp"
#include "map_format.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/text.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/las.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>

#include <unistd.h>

namespace fs = std::filesystem;

namespace torrt {
namespace {

using map_format::fail;
using map_format::lowerAscii;
using map_format::PointSink;
using map_format::printable;

using file_read::ClassCounts;
using file_read::classList;
using file_read::factorText;
using file_read::readOne;
using file_read::sameFactor;

bool isMapExtension(const std::string& ext) {
  for (const char* e : {".ply", ".pcd", ".xyz", ".txt", ".csv", ".3dmap", ".las", ".laz"})
    if (ext == e) return true;
  return false;
}

/// A text map file of a directory (.xyz .txt .csv: a readme.txt, notes.csv would pass for one)
/// must hold a point: read up to its first line of numbers x y z; none is an error naming it, and
/// so is a line before it that is neither a point, a comment nor the one header line.
void requireTextPoint(const std::string& path) {
  const std::string ext = lowerAscii(fs::path(path).extension().string());
  if (ext != ".xyz" && ext != ".txt" && ext != ".csv") return;
  const std::string why = "not a map file? remove it from the directory or give the tiles one by one";
  const io_detail::MappedFile file(path, false);
  if (file.size() == 0) fail(path, "empty file in a map directory: " + why);
  struct Found {};
  struct FirstPoint final : PointSink {
    void begin(std::size_t, bool) override {}
    void add(double, double, double) override { throw Found{}; }
  } first;
  std::string_view data = file.view();
  if (data.rfind("\xEF\xBB\xBF", 0) == 0) data.remove_prefix(3);  // a BOM
  try {
    map_format::readXyz(path, data, first);
  } catch (const Found&) {
    return;
  } catch (const IoError& e) {  // a line before the first point is no point line
    throw IoError(std::string(e.what()) + " (a text file in a map directory: " + why + ")");
  }
  fail(path, "holds no point (no line of numbers x y z): " + why);
}

}  // namespace

std::vector<std::uint8_t> noiseClasses() { return LasReadOptions{}.drop_classes; }

double parseUnitToM(const std::string& text, const std::string& what) {
  const std::string t = lowerAscii(trimText(text));
  if (t == "m") return 1.0;
  if (t == "ft") return 0.3048;
  if (t == "us-ft") return 1200.0 / 3937.0;
  double v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v) || v <= 0 || v > 1e7)
    throw InvalidArgument(what + ": '" + printable(text) +
                          "' is not m, ft, us-ft or a positive number of metres per unit");
  return v;
}

std::vector<std::uint8_t> parseClassList(const std::string& text, const std::string& what) {
  std::vector<std::uint8_t> out;
  const std::string t = trimText(text);
  if (lowerAscii(t) == "none") return out;
  std::size_t pos = 0;
  while (pos <= t.size()) {
    std::size_t comma = t.find(',', pos);
    if (comma == std::string::npos) comma = t.size();
    const std::string item = trimText(t.substr(pos, comma - pos));
    unsigned v = 0;
    const auto r = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size() || v > 255)
      throw InvalidArgument(what + ": '" + printable(item) + "' in '" + printable(text) +
                            "' is not a class code 0-255 (give a list like 2,6,9 or none)");
    out.push_back(static_cast<std::uint8_t>(v));
    pos = comma + 1;
  }
  return out;
}

std::vector<std::string> expandMapPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) {
    std::error_code ec;
    if (!fs::is_directory(p, ec)) {
      out.push_back(p);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_regular_file(ec) && isMapExtension(lowerAscii(e.path().extension().string())))
        found.push_back(e.path().string());
    if (ec) fail(p, "cannot list the directory: " + ec.message());
    if (found.empty()) fail(p, "directory holds no map file (.ply .pcd .xyz .txt .csv .3dmap .las)");
    std::sort(found.begin(), found.end());
    for (const auto& f : found) requireTextPoint(f);
    out.insert(out.end(), found.begin(), found.end());
  }
  if (out.empty()) throw IoError("no map file given");
  return out;
}

Aabb cropPlanningBox(const Aabb& crop, double keep_m) {
  Aabb box = crop;
  box.min_m.x() += keep_m;
  box.min_m.y() += keep_m;
  box.max_m.x() -= keep_m;
  box.max_m.y() -= keep_m;
  return box;
}

Aabb cropBoxAround(const std::vector<Vec3>& points, double margin_m) {
  Aabb box;
  for (const Vec3& p : points) box.extend(p);
  if (box.empty()) return box;
  const double inf = std::numeric_limits<double>::infinity();
  box.min_m = Vec3(box.min_m.x() - margin_m, box.min_m.y() - margin_m, -inf);
  box.max_m = Vec3(box.max_m.x() + margin_m, box.max_m.y() + margin_m, inf);
  return box;
}

RawCloud readPointCloudFile(const std::string& path) { return readPointCloudFile(path, MapReadOptions{}); }

RawCloud readPointCloudFile(const std::string& path, const MapReadOptions& options) {
  return readPointCloudFiles({path}, options);
}

namespace {

/// Every file of `paths` into `sink`, in order; what they say about themselves, merged (tiles
/// must agree on CRS and units), with the points left empty.
RawCloud readInto(const std::vector<std::string>& paths, const MapReadOptions& options, PointSink& sink) {
  if (paths.empty()) throw IoError("no map file given");
  ClassCounts kept{}, dropped{};
  RawCloud all;
  bool any_classes = false;      // a file carried a classification (LAS, PLY with the property)
  std::size_t unclassified = 0;  // files that carry none
  const bool show = options.progress && isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  bool shown = false;
  std::size_t points = 0;
  struct Counting final : PointSink {
    explicit Counting(PointSink& n) : next(n) {}
    void begin(std::size_t declared, bool rereadable) override { next.begin(declared, rereadable); }
    void add(double x, double y, double z) override {
      ++count;
      next.add(x, y, z);
    }
    void addBlock(const double* xyz, std::size_t n) override {
      count += n;
      next.addBlock(xyz, n);
    }
    std::unique_ptr<PointSink> fork(std::size_t first_record) override {
      std::unique_ptr<PointSink> n = next.fork(first_record);
      if (!n) return nullptr;
      auto c = std::make_unique<Counting>(*n);
      c->owned = std::move(n);
      return c;
    }
    void join(PointSink& forked) override {
      auto& c = static_cast<Counting&>(forked);
      count += c.count;
      next.join(*c.owned);
    }
    PointSink& next;
    std::size_t count = 0;
    std::unique_ptr<PointSink> owned;
  } counting(sink);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    RawCloud one;
    try {
      one = readOne(paths[i], options, kept, dropped, counting);
    } catch (...) {
      if (shown) std::fprintf(stderr, "\n");  // the error goes on a line of its own
      throw;
    }
    points = counting.count;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (show && s > 1.0) {
      std::fprintf(stderr, "\rreading map: %zu/%zu files, %.1f M points, %.1f s ", i + 1, paths.size(), points / 1e6,
                   s);
      std::fflush(stderr);
      shown = true;
    }
    if (shown && i + 1 == paths.size()) std::fprintf(stderr, "\n");
    any_classes = any_classes || !one.classes_note.empty();
    if (one.classes_note.empty()) ++unclassified;
    if (i == 0) {
      all = std::move(one);
      continue;
    }
    const std::string& first = paths[0];
    if (!one.crs.empty() && !all.crs.empty() && one.crs != all.crs)
      fail(paths[i], "CRS " + printable(one.crs) + " differs from " + printable(all.crs) + " of " + first +
                         " (tiles must share one CRS)");
    if (!sameFactor(one.unit_to_m, all.unit_to_m) || !sameFactor(one.vertical_unit_to_m, all.vertical_unit_to_m))
      fail(paths[i], "units " + factorText(one.unit_to_m) + " / " + factorText(one.vertical_unit_to_m) +
                         " m (horizontal / vertical) differ from " + factorText(all.unit_to_m) + " / " +
                         factorText(all.vertical_unit_to_m) + " m of " + first + " (tiles must share their units)");
    if (all.crs.empty()) all.crs = one.crs;
    if (one.format != all.format) all.format = "mixed";
    if (all.units_note.empty()) all.units_note = one.units_note;
    all.non_finite_dropped += one.non_finite_dropped;
    all.class_dropped += one.class_dropped;
    all.crop_dropped += one.crop_dropped;
    all.float32_coordinates = all.float32_coordinates || one.float32_coordinates;
    all.coordinate_step_m = std::max(all.coordinate_step_m, one.coordinate_step_m);
    all.files.push_back(paths[i]);
  }
  all.classes_requested = options.classes_requested;
  if (any_classes) {
    all.classes_note = "kept classes {" + classList(kept) + "}, dropped {" + classList(dropped) + "} (" +
                       (options.classes_requested ? std::string("class filter as requested")
                                                  : std::string("noise, 7 and 18, is dropped by default")) +
                       "); clearances are measured against the kept classes only";
    if (unclassified > 0)
      all.classes_note += "; " + std::to_string(unclassified) + " of " + std::to_string(paths.size()) +
                          " files carry no classification: all their points are kept";
  }
  return all;
}

/// Into a vector of double points.
class VectorSink final : public PointSink {
 public:
  explicit VectorSink(std::vector<Vec3>& out) : out_(out) {}
  void begin(std::size_t declared, bool) override { out_.reserve(out_.size() + declared); }
  void add(double x, double y, double z) override { out_.emplace_back(x, y, z); }

 private:
  std::vector<Vec3>& out_;
};

/// p less `origin` as a float point; false when p lies beyond float's reach of the origin
/// (kMaxLocalCoordinateM on any axis).
bool toLocal(double x, double y, double z, const Vec3& origin, Vec3f& out) {
  const Vec3 l = Vec3(x, y, z) - origin;
  out = l.cast<float>();
  return l.cwiseAbs().maxCoeff() <= kMaxLocalCoordinateM;
}

/// The first pass over a map's files: the bounds of the points, file by file. A file whose
/// points come from a text body is kept here as read (parsing it again would cost more than the
/// copy). A binary body is converted at once to local float points with an offset guessed from the
/// first point; when the bounds give that very offset (every map within a kilometre of its origin,
/// and most others), no second pass is needed, else the body is decoded again.
class BoundsPass final : public PointSink {
 public:
  struct File {
    bool reread = false;
    std::vector<Vec3f> local;  ///< the binary files' points less `guess`: `used` of them so far
    std::size_t used = 0;
    bool local_ok = true;      ///< no point beyond float's reach of `guess`
    std::vector<Vec3> points;  ///< the text files' points
  };
  void begin(std::size_t declared, bool rereadable) override {
    files.emplace_back();
    File& f = files.back();
    f.reread = rereadable;
    if (rereadable) {
      f.local.resize(declared);  // Eigen's vectors stay uninitialised: no page is touched here
      out_ = f.local.data();
      room_ = declared;
    } else {
      f.points.reserve(declared);
    }
  }
  void add(double x, double y, double z) override {
    const Vec3 p(x, y, z);
    bounds.extend(p);
    File& f = files.back();
    if (!f.reread) {
      f.points.push_back(p);
      return;
    }
    if (!guessed) {
      guess = chooseMapOffset(Aabb(p, p));
      guessed = true;
    }
    if (f.used == room_) throw MapError("a binary body gave more points than its header declares");
    if (!toLocal(x, y, z, guess, out_[f.used])) f.local_ok = false;  // decoded again with the map's offset
    ++f.used;
  }
  void addBlock(const double* xyz, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) add(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);  // BoundsPass::add, inlined
  }
  /// A binary body's later part, converted with the same guess (so, once a point has set it),
  /// into the same array from its first record's place on.
  std::unique_ptr<PointSink> fork(std::size_t first_record) override {
    if (files.empty() || !files.back().reread || !guessed || first_record > room_) return nullptr;
    auto b = std::make_unique<BoundsPass>();
    b->files.emplace_back();
    b->files.back().reread = true;
    b->out_ = out_ + first_record;
    b->room_ = room_ - first_record;
    b->guess = guess;
    b->guessed = true;
    return b;
  }
  /// The fork's points follow this part's: moved down if this part dropped any of its records.
  void join(PointSink& forked) override {
    auto& b = static_cast<BoundsPass&>(forked);
    bounds.extend(b.bounds);
    File& f = files.back();
    const File& g = b.files.back();
    if (b.out_ != out_ + f.used) std::copy(b.out_, b.out_ + g.used, out_ + f.used);
    f.used += g.used;
    f.local_ok = f.local_ok && g.local_ok;
  }
  /// Each binary file's array cut to the points it holds.
  void finish() {
    for (File& f : files)
      if (f.reread) f.local.resize(f.used);
  }
  Aabb bounds;
  std::vector<File> files;
  Vec3 guess{Vec3::Zero()};
  bool guessed = false;

 private:
  Vec3f* out_ = nullptr;  ///< where the current binary body's points go
  std::size_t room_ = 0;  ///< how many fit there
};

/// The second pass: local float points (p_file - offset), each checked to lie within float's
/// reach of the origin.
class LocalPass final : public PointSink {
 public:
  LocalPass(std::vector<Vec3f>& out, const Vec3& offset, const std::string& source)
      : out_(out), offset_(offset), source_(source) {}
  void begin(std::size_t declared, bool) override { out_.reserve(out_.size() + declared); }
  void add(double x, double y, double z) override {
    Vec3f l;
    if (!toLocal(x, y, z, offset_, l))
      throw MapError(source_ + ": point " + std::to_string(out_.size()) + " (" + formatVec(Vec3(x, y, z)) +
                     ") is more than 1e7 m from the rest of the map (extreme coordinates)");
    out_.push_back(l);
  }
  void addBlock(const double* xyz, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) add(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);  // LocalPass::add, inlined
  }

 private:
  std::vector<Vec3f>& out_;
  const Vec3& offset_;
  const std::string& source_;
};

std::string sourceName(const std::vector<std::string>& files) {
  std::string source;
  for (const auto& p : files) source += (source.empty() ? "" : ", ") + p;
  return source;
}

/// A map's points in its local frame, read so that no double copy of a binary file's points is
/// ever held (BoundsPass, then LocalPass where needed); throws MapError if no point is left.
struct LocalCloud {
  std::vector<Vec3f> points;
  Vec3 offset{Vec3::Zero()};
  RawCloud info;  ///< the file's own description, points empty
  std::string source;
};

LocalCloud readLocal(const std::vector<std::string>& paths, const MapReadOptions& options) {
  LocalCloud c;
  BoundsPass bounds;
  c.info = readInto(paths, options, bounds);
  bounds.finish();
  c.source = sourceName(c.info.files);
  if (bounds.bounds.empty())
    throw MapError(
        c.source + ": no usable points (" + std::to_string(c.info.non_finite_dropped) + " non-finite dropped" +
        (c.info.crop_dropped ? ", " + std::to_string(c.info.crop_dropped) + " outside the crop box" : std::string()) +
        (c.info.class_dropped ? ", " + std::to_string(c.info.class_dropped) + " by class" : std::string()) + ")");
  c.offset = chooseMapOffset(bounds.bounds);
  LocalPass local(c.points, c.offset, c.source);
  MapReadOptions quiet = options;
  quiet.progress = false;
  for (std::size_t i = 0; i < bounds.files.size(); ++i) {
    BoundsPass::File& f = bounds.files[i];
    if (f.reread && f.local_ok && bounds.guess == c.offset) {  // converted already, exactly so
      if (c.points.empty())
        c.points = std::move(f.local);
      else
        c.points.insert(c.points.end(), f.local.begin(), f.local.end());
      std::vector<Vec3f>().swap(f.local);
      continue;
    }
    std::vector<Vec3f>().swap(f.local);
    if (f.reread) {
      ClassCounts kept{}, dropped{};
      readOne(paths[i], quiet, kept, dropped, local);
      continue;
    }
    local.begin(f.points.size(), false);
    for (const Vec3& p : f.points) local.add(p.x(), p.y(), p.z());
    std::vector<Vec3>().swap(f.points);
  }
  return c;
}

}  // namespace

RawCloud readPointCloudFiles(const std::vector<std::string>& paths, const MapReadOptions& options) {
  std::vector<Vec3> points;
  VectorSink sink(points);
  RawCloud all = readInto(paths, options, sink);
  all.points = std::move(points);
  return all;
}

MapPtr loadMap(const std::string& path, const CleaningOptions& cleaning, RawCloud* file_info) {
  return loadMap(std::vector<std::string>{path}, cleaning, MapReadOptions{}, file_info);
}

MapPtr loadMap(const std::vector<std::string>& paths, const CleaningOptions& cleaning, const MapReadOptions& options,
               RawCloud* file_info) {
  cleaning.validate();
  LocalCloud c = readLocal(paths, options);
  if (file_info) *file_info = c.info;
  return PointCloudMap::fromLocalPoints(std::move(c.points), c.offset, cleaning, c.source, c.info.non_finite_dropped);
}

MapViews loadMapViews(const std::string& path, const CleaningOptions& cleaning, RawCloud* file_info) {
  return loadMapViews(std::vector<std::string>{path}, cleaning, MapReadOptions{}, file_info);
}

MapViews loadMapViews(const std::vector<std::string>& paths, const CleaningOptions& cleaning,
                      const MapReadOptions& options, RawCloud* file_info) {
  cleaning.validate();
  LocalCloud c = readLocal(paths, options);
  if (file_info) *file_info = c.info;
  return makeMapViews(std::move(c.points), c.offset, cleaning, c.source, c.info.non_finite_dropped);
}

void applyMapBounds(AnalysisOptions& options, const RawCloud& file_info, const PointCloudMap& map,
                    const std::string& flag) {
  if (!options.bounds_m && file_info.declared_bounds) {
    options.bounds_m = file_info.declared_bounds;
    options.bounds_known_space = true;
  }
  if (!options.bounds_m) return;
  const std::string why = boundsProblem(map, *options.bounds_m, options.bounds_known_space, flag);
  if (!why.empty()) throw InvalidArgument(why);
}

}  // namespace torrt
