#include "torrt/core/text.hpp"

namespace torrt {

std::string trimText(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string printableExcerpt(const std::string& s, std::size_t max_len) {
  static const std::string kBom = "\xEF\xBB\xBF";
  std::string out;
  const std::string head = s.substr(0, max_len);
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head.compare(i, 3, kBom) == 0) {
      out += "<UTF-8 BOM>";
      i += 2;
      continue;
    }
    const auto c = static_cast<unsigned char>(head[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > max_len) out += "...";
  return out;
}

std::string withoutBom(std::string text) {
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  return text;
}

}  // namespace torrt
