#include "torrt/io/map_io.hpp"

#include "torrt/io/las.hpp"

#include "map_format.hpp"
#include "io/las_detail.hpp"
#include "io/mapped_file.hpp"

#include "torrt/core/text.hpp"

#include "torrt/core/error.hpp"
#include "torrt/io/files.hpp"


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
using map_format::read3dmap;
using map_format::readXyz;
using map_format::printable;
using map_format::PointSink;

using ClassCounts = std::array<std::uint64_t, 256>;

std::string classList(const ClassCounts& counts) {
  std::string s;
  for (int c = 0; c < 256; ++c)
    if (const auto n = counts[static_cast<std::size_t>(c)]) s += (s.empty() ? "" : ", ") + std::to_string(c) + ": " + std::to_string(n);
  return s;
}

std::string factorText(double f) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", f);
  return b;
}

bool sameFactor(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

/// Between a reader and the points' destination: the unit factors, the finite check and the
/// crop, counting what each drops, and the largest finite file coordinate (for the float32 step).
class FileFilter final : public PointSink {
 public:
  FileFilter(PointSink& next, const Aabb& crop) : next_(next), crop_(crop) {}
  void setUnits(double horizontal, double vertical) {
    h_ = horizontal;
    v_ = vertical;
  }
  void begin(std::size_t declared, bool rereadable) override { next_.begin(declared, rereadable); }
  void add(double x, double y, double z) override {
    const double one[3] = {x, y, z};
    addBlock(one, 1);
  }
  void addBlock(const double* xyz, std::size_t n) override {
    buf_.resize(3 * n);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
        ++non_finite;
        continue;
      }
      largest = std::max(largest, std::max(std::abs(x), std::max(std::abs(y), std::abs(z))));
      const Vec3 p(x * h_, y * h_, z * v_);
      if (!crop_.empty() && !crop_.contains(p)) {
        ++crop_dropped;
        continue;
      }
      buf_[3 * m] = p.x(), buf_[3 * m + 1] = p.y(), buf_[3 * m + 2] = p.z();
      ++m;
    }
    kept += m;
    next_.addBlock(buf_.data(), m);
  }
  std::unique_ptr<PointSink> fork() override {
    std::unique_ptr<PointSink> next = next_.fork();
    if (!next) return nullptr;
    auto f = std::make_unique<FileFilter>(*next, crop_);
    f->setUnits(h_, v_);
    f->owned_next_ = std::move(next);
    return f;
  }
  void join(PointSink& forked) override {
    auto& f = static_cast<FileFilter&>(forked);
    non_finite += f.non_finite;
    crop_dropped += f.crop_dropped;
    kept += f.kept;
    largest = std::max(largest, f.largest);
    next_.join(*f.owned_next_);
  }

  std::size_t non_finite = 0, crop_dropped = 0, kept = 0;
  double largest = 0.0;  ///< file units

 private:
  PointSink& next_;
  const Aabb& crop_;
  double h_ = 1.0, v_ = 1.0;
  std::vector<double> buf_;
  std::unique_ptr<PointSink> owned_next_;  ///< a fork's own next sink
};

/// A LAS decoder's points, to a PointSink in blocks, with the kept points counted by class.
class LasBlocks final : public las_detail::LasPointSink {
 public:
  LasBlocks(PointSink& sink, ClassCounts& kept) : sink_(sink), kept_(kept) {}
  void add(const Vec3& p, std::uint8_t c, bool finite) override {
    if (finite) ++kept_[c];
    block_[3 * n_] = p.x(), block_[3 * n_ + 1] = p.y(), block_[3 * n_ + 2] = p.z();
    if (++n_ == kBlock) flush();
  }
  /// Passes on the points held back (call once the decoder is done).
  void flush() {
    if (n_ > 0) sink_.addBlock(block_, n_);
    n_ = 0;
  }

 private:
  static constexpr std::size_t kBlock = 1024;
  PointSink& sink_;
  ClassCounts& kept_;
  double block_[3 * kBlock];
  std::size_t n_ = 0;
};

/// A LAS file: the unit factors are the file's where it states them, the options' where it does
/// not; its points go through `filter` (which applies them).
RawCloud readLasCloud(const std::string& path, const io_detail::MappedFile& file, const MapReadOptions& options,
                      ClassCounts& kept, ClassCounts& dropped, FileFilter& filter) {
  LasReadOptions lopt;
  lopt.keep_classes = options.keep_classes;
  lopt.drop_classes = options.drop_classes;
  LasInfo info = las_detail::parseLasStructure(path, file.data(), file.size());
  info.crs = las_detail::parseLasCrs(path, file.data(), info);
  RawCloud out;
  const LasCrs& crs = info.crs;
  out.format = info.format;
  out.crs = crs.epsg > 0 ? "EPSG:" + std::to_string(crs.epsg) : crs.wkt;
  out.units_note = crs.units_note;
  double h = crs.horizontal_unit_to_m, v = crs.vertical_unit_to_m;
  if (options.unit_to_m > 0) {
    if (crs.geographic)
      fail(path, "horizontal coordinates are geographic (angles, " + out.crs + "): a horizontal unit factor (" +
                     factorText(options.unit_to_m) + " m) does not apply");
    if (crs.horizontal_unit_stated && !sameFactor(h, options.unit_to_m))
      fail(path, "the file states " + factorText(h) + " m per horizontal unit, the given unit is " +
                     factorText(options.unit_to_m) + " m (the file's unit is used; drop the unit option or fix the file)");
    if (!crs.horizontal_unit_stated) {
      h = options.unit_to_m;
      out.units_note += "; horizontal unit given: " + factorText(h) + " m";
      if (!crs.vertical_unit_stated && options.vertical_unit_to_m <= 0) v = h;
    }
  }
  if (options.vertical_unit_to_m > 0) {
    if (crs.vertical_unit_stated && !sameFactor(v, options.vertical_unit_to_m))
      fail(path, "the file states " + factorText(v) + " m per vertical unit, the given vertical unit is " +
                     factorText(options.vertical_unit_to_m) + " m (the file's unit is used; drop the option or fix the file)");
    if (!crs.vertical_unit_stated) {
      v = options.vertical_unit_to_m;
      out.units_note += "; vertical unit given: " + factorText(v) + " m";
    }
  }
  out.unit_to_m = crs.geographic ? 1.0 : h;
  out.vertical_unit_to_m = v;
  filter.setUnits(out.unit_to_m, out.vertical_unit_to_m);
  filter.begin(static_cast<std::size_t>(info.header.point_count), true);
  // The decoded points go to the filter in blocks, each part of the body (decodeRecords: two on a
  // large file) with class counts of its own.
  ClassCounts kept_part[2] = {}, dropped_part[2] = {};
  map_format::decodeRecords(static_cast<std::size_t>(info.header.point_count), filter,
                            [&](std::size_t lo, std::size_t hi, PointSink& part) {
                              const int k = &part == &filter ? 0 : 1;  // the first part, or the fork's
                              LasBlocks blocks(part, kept_part[k]);
                              las_detail::decodeLasPoints(file.data(), info.header, lopt, dropped_part[k], blocks, lo, hi);
                              blocks.flush();
                            });
  for (std::size_t c = 0; c < 256; ++c) {
    kept[c] += kept_part[0][c] + kept_part[1][c];
    dropped[c] += dropped_part[0][c] + dropped_part[1][c];
    out.class_dropped += dropped_part[0][c] + dropped_part[1][c];
  }
  out.classes_note = "LAS";  // replaced by the totals in readPointCloudFiles
  return out;
}

/// One file's points into `sink` (metres, finite, cropped); returns what the file says about
/// itself and what was dropped (its points stay empty).
RawCloud readOne(const std::string& path, const MapReadOptions& options, ClassCounts& kept, ClassCounts& dropped,
                 PointSink& sink) {
  const std::string ext = lowerAscii(fs::path(path).extension().string());
  // The one opening of the file: a missing file, a directory or any other non-regular file is
  // named here. A LAS body is read in whole at once (its decoder passes over all of it).
  const io_detail::MappedFile file(path, ext == ".las");
  if (file.size() == 0) fail(path, "empty file");
  RawCloud out;
  FileFilter filter(sink, options.crop);
  if (ext == ".las") {
    out = readLasCloud(path, file, options, kept, dropped, filter);
  } else {
    if (ext == ".laz")
      fail(path, "LAZ (compressed LAS) is not read: decompress it first, e.g. `laszip -i " + printable(path) +
                     " -o out.las` or `pdal translate " + printable(path) + " out.las`");
    if (ext != ".ply" && ext != ".pcd" && ext != ".xyz" && ext != ".txt" && ext != ".csv" && ext != ".3dmap")
      fail(path, "unknown extension '" + printable(ext) + "' (expected .ply, .pcd, .xyz, .txt, .csv, .3dmap or .las)");
    if (options.unit_to_m > 0 || options.vertical_unit_to_m > 0) {
      out.unit_to_m = options.unit_to_m > 0 ? options.unit_to_m : 1.0;
      out.vertical_unit_to_m = options.vertical_unit_to_m > 0 ? options.vertical_unit_to_m : out.unit_to_m;
    }
    filter.setUnits(out.unit_to_m, out.vertical_unit_to_m);
    const std::string_view data = file.view();
    RawCloud read;
    if (ext == ".ply") read = map_format::readPly(path, data, filter);
    else if (ext == ".pcd") read = map_format::readPcd(path, data, filter);
    else if (ext == ".3dmap") read = read3dmap(path, data, filter);
    else read = readXyz(path, data.substr(data.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0), filter);  // without a BOM
    read.unit_to_m = out.unit_to_m;
    read.vertical_unit_to_m = out.vertical_unit_to_m;
    out = std::move(read);
    if (options.classes_requested)
      fail(path, "a class filter was requested, but " + out.format + " files carry no classification (only .las does)");
    if (options.unit_to_m > 0 || options.vertical_unit_to_m > 0)
      out.units_note = "the file states no unit; given: " + factorText(out.unit_to_m) + " m per horizontal unit, " +
                       factorText(out.vertical_unit_to_m) + " m per vertical unit";
  }
  out.non_finite_dropped = filter.non_finite;
  out.crop_dropped = filter.crop_dropped;
  if (out.float32_coordinates) {
    // The spacing of float32 values at the largest file coordinate, in metres.
    int e = 0;
    std::frexp(filter.largest, &e);  // largest = m 2^e, m in [0.5, 1): float32 steps there are 2^(e - 24)
    out.coordinate_step_m =
        filter.largest > 0.0 ? std::ldexp(1.0, e - 24) * std::max(out.unit_to_m, out.vertical_unit_to_m) : 0.0;
  }
  out.files = {path};
  return out;
}

bool isMapExtension(const std::string& ext) {
  for (const char* e : {".ply", ".pcd", ".xyz", ".txt", ".csv", ".3dmap", ".las", ".laz"})
    if (ext == e) return true;
  return false;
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
    throw InvalidArgument(what + ": '" + printable(text) + "' is not m, ft, us-ft or a positive number of metres per unit");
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
      if (e.is_regular_file(ec) && isMapExtension(lowerAscii(e.path().extension().string()))) found.push_back(e.path().string());
    if (ec) fail(p, "cannot list the directory: " + ec.message());
    if (found.empty()) fail(p, "directory holds no map file (.ply .pcd .xyz .txt .csv .3dmap .las)");
    std::sort(found.begin(), found.end());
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
  bool any_las = false;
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
    std::unique_ptr<PointSink> fork() override {
      std::unique_ptr<PointSink> n = next.fork();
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
      std::fprintf(stderr, "\rreading map: %zu/%zu files, %.1f M points, %.1f s ", i + 1, paths.size(), points / 1e6, s);
      std::fflush(stderr);
      shown = true;
    }
    if (shown && i + 1 == paths.size()) std::fprintf(stderr, "\n");
    any_las = any_las || !one.classes_note.empty();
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
  if (any_las) {
    all.classes_note = "kept classes {" + classList(kept) + "}, dropped {" + classList(dropped) + "} (" +
                       (options.classes_requested ? std::string("class filter as requested")
                                                  : std::string("noise, 7 and 18, is dropped by default")) +
                       "); clearances are measured against the kept classes only";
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
    std::vector<Vec3> points;   ///< the text files' points
    std::vector<Vec3f> local;   ///< the binary files' points less `guess`
    bool local_ok = true;       ///< no point beyond float's reach of `guess`
  };
  void begin(std::size_t declared, bool rereadable) override {
    files.emplace_back();
    files.back().reread = rereadable;
    if (rereadable) files.back().local.reserve(declared);
    else files.back().points.reserve(declared);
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
    Vec3f l;
    if (!toLocal(x, y, z, guess, l)) f.local_ok = false;  // decoded again with the map's offset
    f.local.push_back(l);
  }
  void addBlock(const double* xyz, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) add(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);  // BoundsPass::add, inlined
  }
  /// A binary body's later part, converted with the same guess (so, once a point has set it).
  std::unique_ptr<PointSink> fork() override {
    if (files.empty() || !files.back().reread || !guessed) return nullptr;
    auto b = std::make_unique<BoundsPass>();
    b->files.emplace_back();
    b->files.back().reread = true;
    const std::vector<Vec3f>& mine = files.back().local;
    b->files.back().local.reserve((mine.capacity() - mine.size()) / 2 + 1);
    b->guess = guess;
    b->guessed = true;
    return b;
  }
  void join(PointSink& forked) override {
    auto& b = static_cast<BoundsPass&>(forked);
    if (!b.bounds.empty()) bounds.extend(b.bounds.min_m), bounds.extend(b.bounds.max_m);
    File& f = files.back();
    const File& g = b.files.back();
    f.local.insert(f.local.end(), g.local.begin(), g.local.end());
    f.local_ok = f.local_ok && g.local_ok;
  }
  Aabb bounds;
  std::vector<File> files;
  Vec3 guess{Vec3::Zero()};
  bool guessed = false;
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
  c.source = sourceName(c.info.files);
  if (bounds.bounds.empty())
    throw MapError(c.source + ": no usable points (" + std::to_string(c.info.non_finite_dropped) + " non-finite dropped" +
                   (c.info.crop_dropped ? ", " + std::to_string(c.info.crop_dropped) + " outside the crop box" : std::string()) +
                   (c.info.class_dropped ? ", " + std::to_string(c.info.class_dropped) + " by class" : std::string()) + ")");
  c.offset = chooseMapOffset(bounds.bounds);
  LocalPass local(c.points, c.offset, c.source);
  MapReadOptions quiet = options;
  quiet.progress = false;
  for (std::size_t i = 0; i < bounds.files.size(); ++i) {
    BoundsPass::File& f = bounds.files[i];
    if (f.reread && f.local_ok && bounds.guess == c.offset) {  // converted already, exactly so
      if (c.points.empty()) c.points = std::move(f.local);
      else c.points.insert(c.points.end(), f.local.begin(), f.local.end());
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

MapViews loadMapViews(const std::vector<std::string>& paths, const CleaningOptions& cleaning, const MapReadOptions& options,
                      RawCloud* file_info) {
  cleaning.validate();
  LocalCloud c = readLocal(paths, options);
  if (file_info) *file_info = c.info;
  return makeMapViews(std::move(c.points), c.offset, cleaning, c.source, c.info.non_finite_dropped);
}

void applyMapBounds(AnalysisOptions& options, const RawCloud& file_info, const PointCloudMap& map, const std::string& flag) {
  if (!options.bounds_m && file_info.declared_bounds) {
    options.bounds_m = file_info.declared_bounds;
    options.bounds_known_space = true;
  }
  if (!options.bounds_m) return;
  const std::string why = boundsProblem(map, *options.bounds_m, options.bounds_known_space, flag);
  if (!why.empty()) throw InvalidArgument(why);
}

}  // namespace torrt
