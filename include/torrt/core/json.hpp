#pragma once
// A small ordered JSON value for the result files torrt writes (plan.json, flight.json, ...).
// Keys keep insertion order and numbers print in their shortest round-trip form, so the same
// result gives the same bytes. Non-finite numbers are written as null.
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace torrt {

class Json {
 public:
  enum class Type { Null, Bool, Int, UInt, Double, String, Array, Object };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), b_(b) {}
  Json(int v) : type_(Type::Int), i_(v) {}
  Json(long v) : type_(Type::Int), i_(v) {}
  Json(long long v) : type_(Type::Int), i_(v) {}
  // Unsigned values keep their full range (a 64-bit seed >= 2^63 is written as it is).
  Json(unsigned v) : type_(Type::UInt), u_(v) {}
  Json(unsigned long v) : type_(Type::UInt), u_(v) {}
  Json(unsigned long long v) : type_(Type::UInt), u_(v) {}
  Json(double v) : type_(Type::Double), d_(v) {}
  Json(const char* s) : type_(Type::String), s_(s) {}
  Json(std::string s) : type_(Type::String), s_(std::move(s)) {}

  static Json array() {
    Json j;
    j.type_ = Type::Array;
    return j;
  }
  static Json object() {
    Json j;
    j.type_ = Type::Object;
    return j;
  }
  static Json array(const std::vector<double>& values);

  /// Object: sets (or replaces) key, returns *this for chaining.
  Json& set(const std::string& key, Json value);
  /// Object: the value at key, inserted as null if absent.
  Json& operator[](const std::string& key);
  /// Object: removes key if present; returns whether it was.
  bool erase(const std::string& key);
  /// Array: appends.
  Json& push(Json value);

  Type type() const { return type_; }
  bool contains(const std::string& key) const;
  std::size_t size() const { return type_ == Type::Array ? items_.size() : members_.size(); }

  /// Pretty-printed with 2-space indentation, and a trailing newline at top level.
  std::string dump() const;

 private:
  void dumpTo(std::string& out, int indent) const;
  Type type_ = Type::Null;
  bool b_ = false;
  long long i_ = 0;
  unsigned long long u_ = 0;
  double d_ = 0.0;
  std::string s_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

/// Escapes a string for JSON (without the quotes). Well-formed UTF-8 passes through; any other
/// byte b is written as \u00bb (its Latin-1 reading), so the output is always valid JSON.
std::string jsonEscape(const std::string& s);
/// Shortest round-trip decimal form of a double ("null" for NaN/Inf).
std::string formatNumber(double v);

}  // namespace torrt
