#pragma once
// Internal to io: the header and body checks that every map reader shares, and the readers of
// the formats with a header (PLY, PCD). file_read.cpp dispatches on the extension.
#include "torrt/io/map_io.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace torrt::map_format {

[[noreturn]] void fail(const std::string& path, const std::string& what);
/// `s` with ASCII letters in lower case (extensions, keywords).
std::string lowerAscii(std::string s);
/// A user value, bounded and printable, for error messages.
std::string printable(const std::string& s);

/// Header lines up to and including the terminator line, and the byte offset of the body.
struct Header {
  std::vector<std::string> lines;
  std::size_t body_offset = 0;
};
/// Reads header lines (within the first MiB) up to the line `is_last` accepts; throws naming
/// `expected` if there is none.
Header readHeader(const std::string& path, std::string_view data, bool (*is_last)(const std::string&),
                  const std::string& expected);
/// Printable ASCII only, and every keyword of `once` at most once.
void requireCanonical(const std::string& path, const Header& h, const std::vector<std::string>& once);
std::vector<std::string> words(const std::string& line);
/// The whitespace-separated tokens of [q, end), as [begin, end) pointer pairs (no copies).
using Tokens = std::vector<std::pair<const char*, const char*>>;
void tokenize(const char* q, const char* end, Tokens& tokens);
bool parseCount(const std::string& s, unsigned long long& out);
/// Non-blank lines from byte `from` on.
std::size_t countDataLines(std::string_view data, std::size_t from);
/// Checks `rows` data lines from `pos` on: each must hold exactly `fields` numbers (nan/inf are
/// numbers here; they are dropped and counted later). Returns the position after the last row.
std::size_t checkAsciiRows(const std::string& path, std::string_view data, std::size_t pos, std::size_t first_line,
                           unsigned long long rows, std::size_t fields, const std::vector<std::string>& names);
/// 1-based line number of byte `pos`.
std::size_t lineOf(std::string_view data, std::size_t pos);

/// Where a reader puts the points it decodes: in file units and frame, finite or not (the caller
/// converts, filters and counts). begin() comes once, before the first point: `declared` is the
/// number of points the header states (a capacity hint), `rereadable` that they are decoded
/// straight from the file's binary body, so that reading the file once more is cheap.
class PointSink {
 public:
  virtual ~PointSink() = default;
  virtual void begin(std::size_t declared, bool rereadable) = 0;
  virtual void add(double x, double y, double z) = 0;
  /// n points at once, x y z after each other (one call instead of n for the binary readers).
  virtual void addBlock(const double* xyz, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) add(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  /// A sink for a later part of the same body, the records from `first_record` on (each record
  /// gives at most one point), decoded on another thread meanwhile: its points come after every
  /// point added here before join(). nullptr (the default): this sink takes its points in one
  /// sequence.
  virtual std::unique_ptr<PointSink> fork(std::size_t /*first_record*/) { return nullptr; }
  /// Appends the points of a sink fork() returned, after this one's own.
  virtual void join(PointSink& /*forked*/) {}
};

/// Records [lo, hi) into `sink` in blocks: get(k, xyz) writes record k's x, y, z to xyz[0..2].
template <class Get>
void addInBlocks(std::size_t lo, std::size_t hi, PointSink& sink, Get&& get) {
  constexpr std::size_t kBlock = 1024;
  double block[3 * kBlock];
  for (std::size_t k0 = lo; k0 < hi; k0 += kBlock) {
    const std::size_t m = std::min(kBlock, hi - k0);
    for (std::size_t k = 0; k < m; ++k) get(k0 + k, block + 3 * k);
    sink.addBlock(block, m);
  }
}

/// Decodes records [0, n) by calling decode(lo, hi, sink) for consecutive ranges: where n is
/// large and the sink forks, the later half on a second thread into the fork, joined after the
/// first; else in one call. The first records always go first on their own, so that a sink that
/// keys on the first point (an origin guessed from it) has seen it before it forks.
template <class Decode>
void decodeRecords(std::size_t n, PointSink& sink, Decode&& decode) {
  constexpr std::size_t kHead = 1024, kParallelFrom = std::size_t{1} << 21;
  const std::size_t head = std::min(n, kHead);
  decode(std::size_t{0}, head, sink);
  const std::size_t mid = head + (n - head) / 2;
  std::unique_ptr<PointSink> later = detail::passThreads(n, kParallelFrom) > 1 ? sink.fork(mid) : nullptr;
  if (!later) return decode(head, n, sink);
  detail::runThreads(2, [&](unsigned t) { t == 0 ? decode(head, mid, sink) : decode(mid, n, *later); });
  sink.join(*later);
}

/// The class filter of a file that carries a per-point classification (a PLY vertex property
/// `classification`): which ASPRS codes are kept, and per class the points kept (finite ones) and
/// dropped, per part of a body decoded on two threads (decodeRecords: 0 the sink given, 1 its fork).
struct ClassFilter {
  std::array<bool, 256> keep{};
  std::array<std::array<std::uint64_t, 256>, 2> kept{}, dropped{};
  bool found = false;    ///< set by the reader: the file carries a classification
  std::string property;  ///< its name in the file (found), or what the file has instead (not found)
};

/// A whole .ply file in memory: validated, then its vertices decoded from the same bytes into
/// `sink`. The RawCloud returned describes the file (format, float32); its points stay empty.
/// A vertex property named `classification` (PDAL) or `scalar_Classification` (CloudCompare), in
/// any case and of any scalar type, holds the class of each point: where `classes` is given, the
/// points of the classes it does not keep are dropped and counted there, and a value that is not
/// a class code 0-255 is an error naming the vertex.
RawCloud readPly(const std::string& path, std::string_view data, PointSink& sink, ClassFilter* classes = nullptr);
/// The same for a .pcd file.
RawCloud readPcd(const std::string& path, std::string_view data, PointSink& sink);
/// A text file of one point a line ("x y z", "x,y,z" or "x;y;z"; '#' comments, one header line).
RawCloud readXyz(const std::string& path, std::string_view data, PointSink& sink);
/// A Warframe .3dmap voxel map: blocked voxel centres, and the declared grid as its bounds.
RawCloud read3dmap(const std::string& path, std::string_view data, PointSink& sink);

}  // namespace torrt::map_format
