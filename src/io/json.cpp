#include "torrt/io/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace torrt {

Json Json::array(const std::vector<double>& values) {
  Json j = array();
  for (double v : values) j.push(v);
  return j;
}

Json& Json::set(const std::string& key, Json value) {
  (*this)[key] = std::move(value);
  return *this;
}

Json& Json::operator[](const std::string& key) {
  if (type_ == Type::Null) type_ = Type::Object;
  for (auto& m : members_)
    if (m.first == key) return m.second;
  members_.emplace_back(key, Json());
  return members_.back().second;
}

Json& Json::push(Json value) {
  if (type_ == Type::Null) type_ = Type::Array;
  items_.push_back(std::move(value));
  return *this;
}

bool Json::erase(const std::string& key) {
  for (auto it = members_.begin(); it != members_.end(); ++it)
    if (it->first == key) {
      members_.erase(it);
      return true;
    }
  return false;
}

bool Json::contains(const std::string& key) const {
  for (const auto& m : members_)
    if (m.first == key) return true;
  return false;
}

std::string jsonEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out;
}

std::string formatNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string Json::dump() const {
  std::string out;
  dumpTo(out, 0);
  out += '\n';
  return out;
}

void Json::dumpTo(std::string& out, int indent) const {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  const std::string close_pad(static_cast<std::size_t>(indent), ' ');
  switch (type_) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += b_ ? "true" : "false"; break;
    case Type::Int: out += std::to_string(i_); break;
    case Type::UInt: out += std::to_string(u_); break;
    case Type::Double: out += formatNumber(d_); break;
    case Type::String: out += '"' + jsonEscape(s_) + '"'; break;
    case Type::Array: {
      if (items_.empty()) { out += "[]"; break; }
      bool scalars = true;
      for (const auto& it : items_)
        if (it.type_ == Type::Array || it.type_ == Type::Object) scalars = false;
      if (scalars) {  // short arrays of numbers stay on one line: [x, y, z]
        out += '[';
        for (std::size_t i = 0; i < items_.size(); ++i) {
          if (i) out += ", ";
          items_[i].dumpTo(out, indent);
        }
        out += ']';
        break;
      }
      out += "[\n";
      for (std::size_t i = 0; i < items_.size(); ++i) {
        out += pad;
        items_[i].dumpTo(out, indent + 2);
        out += i + 1 < items_.size() ? ",\n" : "\n";
      }
      out += close_pad + ']';
      break;
    }
    case Type::Object: {
      if (members_.empty()) { out += "{}"; break; }
      out += "{\n";
      for (std::size_t i = 0; i < members_.size(); ++i) {
        out += pad + '"' + jsonEscape(members_[i].first) + "\": ";
        members_[i].second.dumpTo(out, indent + 2);
        out += i + 1 < members_.size() ? ",\n" : "\n";
      }
      out += close_pad + '}';
      break;
    }
  }
}

}  // namespace torrt
