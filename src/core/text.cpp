#include "torrt/core/text.hpp"

namespace torrt {

std::string trimText(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string printableExcerpt(const std::string& s, std::size_t max_len) {
  std::string out;
  for (unsigned char c : s.substr(0, max_len)) out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  if (s.size() > max_len) out += "...";
  return out;
}

}  // namespace torrt
