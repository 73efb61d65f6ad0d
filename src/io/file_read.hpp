#pragma once
// Internal to io: one map file's points into a PointSink (map_format.hpp), in metres, finite and
// cropped, with what was dropped counted; map_io.cpp reads tiles and maps with it.
#include "map_format.hpp"

#include "torrt/io/map_io.hpp"

#include <array>
#include <cstdint>
#include <string>

namespace torrt::file_read {

using ClassCounts = std::array<std::uint64_t, 256>;

/// "2: 10, 6: 3": the classes with a count, and their counts.
std::string classList(const ClassCounts& counts);
/// A unit factor as text, to 12 significant digits ("0.3048").
std::string factorText(double f);
/// Two unit factors equal within 1e-12 relative.
bool sameFactor(double a, double b);

/// One file's points into `sink` (metres, finite, cropped); returns what the file says about
/// itself and what was dropped (its points stay empty). LAS class counts add to kept / dropped.
RawCloud readOne(const std::string& path, const MapReadOptions& options, ClassCounts& kept, ClassCounts& dropped,
                 map_format::PointSink& sink);

}  // namespace torrt::file_read
