#include "io/file_read.hpp"

#include "io/las_detail.hpp"
#include "io/mapped_file.hpp"
#include "torrt/core/text.hpp"
#include "torrt/io/las.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace fs = std::filesystem;

namespace torrt::file_read {
namespace {

using map_format::fail;
using map_format::lowerAscii;
using map_format::PointSink;
using map_format::printable;

}  // namespace

std::string classList(const ClassCounts& counts) {
  std::string s;
  for (int c = 0; c < 256; ++c)
    if (const auto n = counts[static_cast<std::size_t>(c)])
      s += (s.empty() ? "" : ", ") + std::to_string(c) + ": " + std::to_string(n);
  return s;
}

std::string factorText(double f) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", f);
  return b;
}

bool sameFactor(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

namespace {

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
  std::unique_ptr<PointSink> fork(std::size_t first_record) override {
    std::unique_ptr<PointSink> next = next_.fork(first_record);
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
                     factorText(options.unit_to_m) +
                     " m (the file's unit is used; drop the unit option or fix the file)");
    if (!crs.horizontal_unit_stated) {
      h = options.unit_to_m;
      out.units_note += "; horizontal unit given: " + factorText(h) + " m";
      if (!crs.vertical_unit_stated && options.vertical_unit_to_m <= 0) v = h;
    }
  }
  if (options.vertical_unit_to_m > 0) {
    if (crs.vertical_unit_stated && !sameFactor(v, options.vertical_unit_to_m))
      fail(path, "the file states " + factorText(v) + " m per vertical unit, the given vertical unit is " +
                     factorText(options.vertical_unit_to_m) +
                     " m (the file's unit is used; drop the option or fix the file)");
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
  map_format::decodeRecords(
      static_cast<std::size_t>(info.header.point_count), filter, [&](std::size_t lo, std::size_t hi, PointSink& part) {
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

}  // namespace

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
    // PLY may carry a classification: filtered as LAS classes are.
    map_format::ClassFilter classes;
    classes.keep.fill(options.keep_classes.empty());
    for (std::uint8_t c : options.keep_classes) classes.keep[c] = true;
    for (std::uint8_t c : options.drop_classes) classes.keep[c] = false;
    RawCloud read;
    if (ext == ".ply")
      read = map_format::readPly(path, data, filter, &classes);
    else if (ext == ".pcd")
      read = map_format::readPcd(path, data, filter);
    else if (ext == ".3dmap")
      read = read3dmap(path, data, filter);
    else
      read = readXyz(path, data.substr(data.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0), filter);  // without a BOM
    read.unit_to_m = out.unit_to_m;
    read.vertical_unit_to_m = out.vertical_unit_to_m;
    out = std::move(read);
    if (classes.found) {
      for (std::size_t c = 0; c < 256; ++c) {
        kept[c] += classes.kept[0][c] + classes.kept[1][c];
        dropped[c] += classes.dropped[0][c] + classes.dropped[1][c];
        out.class_dropped += classes.dropped[0][c] + classes.dropped[1][c];
      }
      out.classes_note = "PLY";  // replaced by the totals in readPointCloudFiles
    } else if (options.classes_requested && ext == ".ply") {
      fail(path, "a class filter was requested, but this PLY file has no vertex property 'classification' (" +
                     printableExcerpt(classes.property, 200) + ")");
    } else if (options.classes_requested) {
      fail(path, "a class filter was requested, but " + out.format +
                     " files carry no classification (only .las and .ply with a 'classification' property do)");
    }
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

}  // namespace torrt::file_read
