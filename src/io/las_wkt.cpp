// OGC WKT (WKT1 as LAS 1.4 writers emit it, and WKT2), parsed only as far as the LAS reader needs:
// the linear units of the horizontal and vertical CRS, the EPSG code, and whether it is geographic.
#include "las_detail.hpp"

#include "torrt/core/text.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

namespace torrt::las_detail {
namespace {

/// KEYWORD[arg, arg, ...]: an argument is a quoted string, a bare number/word, or a child node.
struct Node {
  std::string keyword;              ///< upper-case
  std::vector<std::string> values;  ///< the non-node arguments, in order
  std::vector<std::unique_ptr<Node>> children;
};

class Parser {
 public:
  Parser(const std::string& path, const std::string& text) : path_(path), s_(text) {}

  std::unique_ptr<Node> document() {
    skipSpace();
    auto n = node(0);
    skipSpace();
    if (i_ != s_.size()) error("text after the closing bracket");
    return n;
  }

 private:
  static constexpr int kMaxDepth = 32;

  [[noreturn]] void error(const std::string& what) const {
    fail(path_, "WKT record: " + what + " at character " + std::to_string(i_) + " (near '" +
                    printableExcerpt(s_.substr(i_ < 10 ? 0 : i_ - 10, 20), 20) + "')");
  }
  void skipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  static bool isWordChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' || c == '+';
  }
  std::string word() {
    const std::size_t start = i_;
    while (i_ < s_.size() && isWordChar(s_[i_])) ++i_;
    if (i_ == start) error("expected a keyword, number or string");
    return s_.substr(start, i_ - start);
  }
  std::string quoted() {
    std::string out;
    ++i_;  // opening quote
    for (;;) {
      if (i_ >= s_.size()) error("unterminated string");
      if (s_[i_] == '"') {
        if (i_ + 1 < s_.size() && s_[i_ + 1] == '"') {  // "" is an escaped quote
          out += '"';
          i_ += 2;
          continue;
        }
        ++i_;
        return out;
      }
      out += s_[i_++];
    }
  }
  static bool isOpen(char c) { return c == '[' || c == '('; }

  std::unique_ptr<Node> node(int depth) {
    if (depth > kMaxDepth) error("nesting deeper than " + std::to_string(kMaxDepth));
    auto n = std::make_unique<Node>();
    n->keyword = word();
    for (auto& c : n->keyword) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    skipSpace();
    if (i_ >= s_.size() || !isOpen(s_[i_])) error("expected '[' after " + n->keyword);
    const char close = s_[i_] == '[' ? ']' : ')';
    ++i_;
    for (;;) {
      skipSpace();
      if (i_ >= s_.size()) error("missing '" + std::string(1, close) + "'");
      if (s_[i_] == '"') {
        n->values.push_back(quoted());
      } else {
        const std::size_t start = i_;
        std::string w = word();
        skipSpace();
        if (i_ < s_.size() && isOpen(s_[i_])) {
          i_ = start;
          n->children.push_back(node(depth + 1));
        } else {
          n->values.push_back(std::move(w));
        }
      }
      skipSpace();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == close) {
        ++i_;
        return n;
      }
      error("expected ',' or '" + std::string(1, close) + "'");
    }
  }

  const std::string& path_;
  const std::string& s_;
  std::size_t i_ = 0;
};

bool isAny(const std::string& k, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (k == n) return true;
  return false;
}

const Node* child(const Node& n, std::initializer_list<const char*> names) {
  for (const auto& c : n.children)
    if (isAny(c->keyword, names)) return c.get();
  return nullptr;
}

/// The factor of a UNIT/LENGTHUNIT node: its second argument, metres per unit.
double unitFactor(const std::string& path, const Node& unit) {
  const std::string v = unit.values.size() >= 2 ? unit.values[1] : "";
  char* end = nullptr;
  const double f = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(f) || f <= 0)
    fail(path, "WKT record: " + unit.keyword + " '" + printableExcerpt(unit.values.empty() ? "" : unit.values[0]) +
                   "' has conversion factor '" + printableExcerpt(v) + "' (expected a positive number)");
  return f;
}

/// The linear unit of a CRS node: a direct UNIT/LENGTHUNIT child (WKT1, WKT2 CS-wide), else the
/// first axis's LENGTHUNIT (WKT2). 0 if none.
double linearUnit(const std::string& path, const Node& crs) {
  if (const Node* u = child(crs, {"UNIT", "LENGTHUNIT"})) return unitFactor(path, *u);
  for (const auto& c : crs.children)
    if (c->keyword == "AXIS")
      if (const Node* u = child(*c, {"UNIT", "LENGTHUNIT"})) return unitFactor(path, *u);
  return 0;
}

int epsgOf(const Node& crs) {
  const Node* id = child(crs, {"AUTHORITY", "ID"});
  if (!id || id->values.size() < 2 || id->values[0] != "EPSG") return 0;
  const long code = std::strtol(id->values[1].c_str(), nullptr, 10);
  return code > 0 && code < 1000000 ? static_cast<int>(code) : 0;
}

const auto kProjected = {"PROJCS", "PROJCRS", "PROJECTEDCRS"};
const auto kGeographic = {"GEOGCS", "GEOGCRS", "GEOGRAPHICCRS", "GEODCRS", "GEODETICCRS"};
const auto kVertical = {"VERT_CS", "VERTCRS", "VERTICALCRS"};

}  // namespace

WktUnits parseWktUnits(const std::string& path, const std::string& wkt) {
  WktUnits out;
  const std::unique_ptr<Node> top = Parser(path, wkt).document();
  const Node* horizontal = top.get();
  const Node* vertical = nullptr;
  if (isAny(top->keyword, {"COMPD_CS", "COMPOUNDCRS"})) {
    horizontal = child(*top, kProjected);
    if (!horizontal) horizontal = child(*top, kGeographic);
    vertical = child(*top, kVertical);
  } else if (isAny(top->keyword, kVertical)) {
    horizontal = nullptr;
    vertical = top.get();
  }
  if (horizontal) {
    if (isAny(horizontal->keyword, kProjected)) {
      out.horizontal_unit_to_m = linearUnit(path, *horizontal);
    } else if (isAny(horizontal->keyword, kGeographic)) {
      out.geographic = true;
    }
    out.epsg = epsgOf(*horizontal);
  }
  if (out.epsg == 0) out.epsg = epsgOf(*top);
  if (vertical) out.vertical_unit_to_m = linearUnit(path, *vertical);
  return out;
}

}  // namespace torrt::las_detail
