#pragma once
// Reads the pixels of a browser screenshot (8-bit RGB or RGBA PNG, not interlaced) with zlib, and
// counts them by colour, for the browser test's checks of what was actually shown on screen.
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace torrt::test {

struct Rgb {
  int r = 0, g = 0, b = 0;
};

struct PngImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes a pixel, rows top to bottom
  std::string error;              ///< non-empty if the file could not be read
};

inline std::uint32_t pngU32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

inline PngImage decodePng(const std::string& file) {
  PngImage img;
  if (file.size() < 8 || file.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
    img.error = "not a PNG";
    return img;
  }
  std::string idat;
  int channels = 0;
  for (std::size_t p = 8; p + 8 <= file.size();) {
    const std::uint32_t len = pngU32(file, p);
    const std::string type = file.substr(p + 4, 4);
    if (p + 12 + len > file.size()) {
      img.error = "truncated chunk " + type;
      return img;
    }
    if (type == "IHDR") {
      img.width = static_cast<int>(pngU32(file, p + 8));
      img.height = static_cast<int>(pngU32(file, p + 12));
      const int depth = std::uint8_t(file[p + 16]), color = std::uint8_t(file[p + 17]),
                interlace = std::uint8_t(file[p + 20]);
      channels = color == 2 ? 3 : color == 6 ? 4 : 0;
      if (depth != 8 || channels == 0 || interlace != 0) {
        img.error = "unsupported PNG: depth " + std::to_string(depth) + ", colour type " + std::to_string(color) +
                    ", interlace " + std::to_string(interlace);
        return img;
      }
    } else if (type == "IDAT") {
      idat.append(file, p + 8, len);
    } else if (type == "IEND") {
      break;
    }
    p += 12 + len;
  }
  if (channels == 0 || img.width <= 0 || img.height <= 0) {
    img.error = "no IHDR";
    return img;
  }
  const std::size_t stride = static_cast<std::size_t>(img.width) * channels;
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(img.height));
  uLongf raw_len = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(idat.data()), static_cast<uLong>(idat.size())) !=
          Z_OK ||
      raw_len != raw.size()) {
    img.error = "IDAT does not inflate to " + std::to_string(raw.size()) + " bytes";
    return img;
  }
  // Undo the per-row filters (None, Sub, Up, Average, Paeth).
  std::vector<std::uint8_t> cur(stride), prev(stride, 0);
  img.rgb.reserve(static_cast<std::size_t>(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* row = raw.data() + static_cast<std::size_t>(y) * (stride + 1);
    const int filter = row[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? cur[i - channels] : 0, b = prev[i];
      const int c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
      int pred = 0;
      switch (filter) {
        case 0:
          pred = 0;
          break;
        case 1:
          pred = a;
          break;
        case 2:
          pred = b;
          break;
        case 3:
          pred = (a + b) / 2;
          break;
        case 4: {
          const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
          pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default:
          img.error = "bad filter " + std::to_string(filter);
          return img;
      }
      cur[i] = static_cast<std::uint8_t>(row[1 + i] + pred);
    }
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k) img.rgb.push_back(cur[static_cast<std::size_t>(x) * channels + k]);
    std::swap(cur, prev);
  }
  return img;
}

/// A set of colours: any pixel within `tolerance` per channel of one of `samples` belongs to it.
struct ColorClass {
  std::vector<Rgb> samples;
  int tolerance = 10;
};

/// The samples of a piecewise-linear ramp through `stops` (129 evenly spaced).
inline std::vector<Rgb> rampSamples(const std::vector<Rgb>& stops) {
  std::vector<Rgb> out;
  for (int i = 0; i <= 128; ++i) {
    const double x = i / 128.0 * static_cast<double>(stops.size() - 1);
    const std::size_t k = std::min(static_cast<std::size_t>(x), stops.size() - 2);
    const double f = x - static_cast<double>(k);
    const Rgb& a = stops[k];
    const Rgb& b = stops[k + 1];
    out.push_back({static_cast<int>(a.r + (b.r - a.r) * f + 0.5), static_cast<int>(a.g + (b.g - a.g) * f + 0.5),
                   static_cast<int>(a.b + (b.b - a.b) * f + 0.5)});
  }
  return out;
}

/// The number of pixels in each class (a pixel counts for the first class it belongs to).
inline std::vector<long> countPixels(const PngImage& img, const std::vector<ColorClass>& classes) {
  std::vector<long> n(classes.size(), 0);
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    for (std::size_t c = 0; c < classes.size(); ++c) {
      bool hit = false;
      for (const Rgb& s : classes[c].samples)
        if (std::abs(img.rgb[i] - s.r) <= classes[c].tolerance &&
            std::abs(img.rgb[i + 1] - s.g) <= classes[c].tolerance &&
            std::abs(img.rgb[i + 2] - s.b) <= classes[c].tolerance) {
          hit = true;
          break;
        }
      if (hit) {
        ++n[c];
        break;
      }
    }
  return n;
}

}  // namespace torrt::test
