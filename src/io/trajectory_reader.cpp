#include "torrt/io/trajectory_reader.hpp"

#include "torrt/core/text.hpp"

#include "torrt/core/error.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/trajectory_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

namespace torrt {

namespace {

std::string trim(const std::string& s) { return trimText(s); }
std::string shown(const std::string& s) { return printableExcerpt(s, 40); }

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

constexpr int kColumns = static_cast<int>(kTrajectoryCsvColumnCount);
constexpr int kRequired = static_cast<int>(kTrajectoryCsvRequiredColumns);

// "t_s,...,az_mps2[,yaw_rad,yaw_rate_radps]": the required columns, then the optional ones.
std::string expectedHeader() {
  const auto& names = trajectoryCsvColumns();
  std::string h;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c == kTrajectoryCsvRequiredColumns) h += '[';
    h += (c ? "," : "") + names[c];
  }
  return h + "]";
}

}  // namespace

std::vector<FlatState> parseTrajectoryCsv(const std::string& text, const std::string& source) {
  const auto& names = trajectoryCsvColumns();
  std::istringstream in(withoutBom(text));
  std::string line;
  int line_no = 0;
  bool have_header = false;
  std::size_t n_fields = 0;
  std::array<int, kColumns> index{};
  index.fill(-1);
  std::vector<FlatState> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find('\0') != std::string::npos)
      throw IoError(source + ": line " + std::to_string(line_no) + ": binary data, not a CSV file");
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = splitCommas(t);
    if (!have_header) {
      have_header = true;
      n_fields = fields.size();
      for (std::size_t f = 0; f < fields.size(); ++f)
        for (int c = 0; c < kColumns; ++c)
          if (fields[f] == names[static_cast<std::size_t>(c)]) {
            if (index[static_cast<std::size_t>(c)] >= 0)
              throw IoError(source + ": line " + std::to_string(line_no) + ": column '" + fields[f] +
                            "' appears twice");
            index[static_cast<std::size_t>(c)] = static_cast<int>(f);
          }
      for (int c = 0; c < kRequired; ++c)
        if (index[static_cast<std::size_t>(c)] < 0)
          throw IoError(source + ": line " + std::to_string(line_no) + ": missing column '" +
                        names[static_cast<std::size_t>(c)] + "' (header must name " + expectedHeader() + ")");
      continue;
    }
    if (fields.size() != n_fields)
      throw IoError(source + ": line " + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                    " fields, the header has " + std::to_string(n_fields));
    FlatState smp;  // an optional column that is absent stays 0
    for (int c = 0; c < kColumns; ++c) {
      const int f = index[static_cast<std::size_t>(c)];
      if (f < 0) continue;
      const std::string& s = fields[static_cast<std::size_t>(f)];
      const char* b = s.data();
      const char* e = s.data() + s.size();
      if (b != e && *b == '+') ++b;
      double x = 0.0;
      const auto r = std::from_chars(b, e, x);
      if (s.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(x))
        throw IoError(source + ": line " + std::to_string(line_no) + ", column " + names[static_cast<std::size_t>(c)] +
                      ": '" + shown(s) + "' is not a finite number");
      trajectoryCsvField(smp, static_cast<std::size_t>(c)) = x;
    }
    if (!out.empty() && !(smp.t_s > out.back().t_s)) {
      std::ostringstream os;
      os.precision(17);
      os << source << ": line " << line_no << ", column t_s: time " << smp.t_s
         << " is not greater than the previous time " << out.back().t_s;
      throw IoError(os.str());
    }
    out.push_back(smp);
  }
  if (!have_header) throw IoError(source + ": empty file (no header line)");
  if (out.empty()) throw IoError(source + ": no data rows after the header");
  return out;
}

std::vector<FlatState> readTrajectoryCsv(const std::string& path) {
  return parseTrajectoryCsv(readTextFile(path, "trajectory"), path);
}

}  // namespace torrt
