#include "map_format.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <sstream>

namespace torrt::map_format {

std::string lowerAscii(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void fail(const std::string& path, const std::string& what) { throw IoError(path + ": " + what); }

std::string printable(const std::string& s) { return printableExcerpt(s, 40); }

Header readHeader(const std::string& path, std::string_view data, bool (*is_last)(const std::string&),
                  const std::string& expected) {
  Header h;
  std::size_t pos = 0;
  const std::size_t limit = std::min<std::size_t>(data.size(), 1 << 20);
  while (pos < limit) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos || nl > limit) break;
    std::string line(data.substr(pos, nl - pos));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    h.lines.push_back(line);
    pos = nl + 1;
    if (is_last(line)) {
      h.body_offset = pos;
      return h;
    }
  }
  fail(path, "header: no '" + expected + "' line found (truncated or not this format)");
}

/// Only canonical headers reach PCL's own header parsers (fuzzing crashed them otherwise):
/// printable ASCII, and every keyword at most once.
void requireCanonical(const std::string& path, const Header& h, const std::vector<std::string>& once) {
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < h.lines.size(); ++i) {
    for (unsigned char c : h.lines[i])
      if (!(c == '\t' || (c >= 0x20 && c < 0x7f)))
        fail(path, "header line " + std::to_string(i + 1) + ": non-text byte " + std::to_string(static_cast<int>(c)));
    const auto sp = h.lines[i].find_first_of(" \t");
    const std::string key = h.lines[i].substr(0, sp);
    if (std::find(once.begin(), once.end(), key) == once.end()) continue;
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      fail(path, "header line " + std::to_string(i + 1) + ": keyword " + key + " repeated");
    seen.push_back(key);
  }
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> w;
  std::string t;
  while (ss >> t) w.push_back(t);
  return w;
}

bool parseCount(const std::string& s, unsigned long long& out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::size_t countDataLines(std::string_view data, std::size_t from) {
  std::size_t n = 0;
  bool content = false;
  for (std::size_t i = from; i < data.size(); ++i) {
    const char c = data[i];
    if (c == '\n') {
      n += content;
      content = false;
    } else if (!std::isspace(static_cast<unsigned char>(c))) {
      content = true;
    }
  }
  return n + content;
}

std::size_t checkAsciiRows(const std::string& path, std::string_view data, std::size_t pos, std::size_t first_line,
                           unsigned long long rows, std::size_t fields, const std::vector<std::string>& names) {
  std::size_t line_no = first_line;
  for (unsigned long long r = 0; r < rows && pos < data.size(); ++line_no) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    const char* p = data.data() + pos;
    const char* end = data.data() + nl;
    pos = nl + 1;
    const char* q = p;
    while (q < end && std::isspace(static_cast<unsigned char>(*q))) ++q;
    if (q == end) continue;  // blank lines are not rows
    std::size_t n = 0;
    while (q < end) {
      const char* tok = q;
      while (q < end && !std::isspace(static_cast<unsigned char>(*q))) ++q;
      double v;
      const char* b = tok;
      if (*b == '+') ++b;
      auto res = std::from_chars(b, q, v);
      const bool numeric = (res.ec == std::errc() || res.ec == std::errc::result_out_of_range) && res.ptr == q;
      if (!numeric)
        fail(path, "line " + std::to_string(line_no) + ": '" + printable(std::string(tok, q)) + "' is not a number (" +
                       (n < names.size() ? "field " + names[n] : "extra field") + ")");
      ++n;
      while (q < end && std::isspace(static_cast<unsigned char>(*q))) ++q;
    }
    if (n != fields)
      fail(path, "line " + std::to_string(line_no) + ": " + std::to_string(n) + " values, header declares " +
                     std::to_string(fields));
    ++r;
  }
  return pos;
}

std::size_t lineOf(std::string_view data, std::size_t pos) {
  return static_cast<std::size_t>(std::count(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(pos), '\n')) + 1;
}

/// The whitespace-separated tokens of [q, end).
void tokenize(const char* q, const char* end, Tokens& tokens) {
  tokens.clear();
  while (q < end) {
    while (q < end && std::isspace(static_cast<unsigned char>(*q))) ++q;
    const char* t = q;
    while (q < end && !std::isspace(static_cast<unsigned char>(*q))) ++q;
    if (q > t) tokens.emplace_back(t, q);
  }
}

}  // namespace torrt::map_format
