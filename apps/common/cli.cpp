#include "common/cli.hpp"

#include "common/outputs.hpp"

#include "torrt/core/text.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/files.hpp"

#include <charconv>
#include <limits>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <iostream>
#include <new>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace torrt::cli {

namespace {
std::string trim(const std::string& s) { return trimText(s); }
std::string shown(const std::string& s) { return printableExcerpt(s, 60); }

/// Where a config line's comment starts (npos if none): '#' at the start of the line or after a
/// space or tab, outside quotes, as in YAML; "run#1" is part of a value.
std::size_t commentAt(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    const bool after_blank = i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t';
    if (quote) {
      if (c == quote) quote = 0;
    } else if ((c == '"' || c == '\'') && (after_blank || line[i - 1] == ':')) {
      quote = c;
    } else if (c == '#' && after_blank) {
      return i;
    }
  }
  return std::string::npos;
}
}  // namespace

int runMain(const char* program, int (*body)(int, char**), int argc, char** argv) {
#if defined(__GLIBC__)
  // A run allocates and frees buffers of tens to hundreds of MB in turn (the points, the
  // duplicate filter, the analysis' lists, the rasters). glibc would map each afresh and unmap it
  // on free, and every page of the next one is then faulted in and zeroed again; kept in the
  // heap, a freed buffer's pages serve the next (13.6 M points: ~0.1 s of 1.4). The peak
  // footprint is what it was.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
  auto say = [&](const std::string& kind, const char* what) {
    std::cerr << program << ": " << kind << ": " << what << "\n";
  };
  try {
    return body(argc, argv);
  } catch (const UsageError& e) {
    say("error", e.what());
    return kExitUsage;
  } catch (const InvalidArgument& e) {
    say("error", e.what());
    return kExitUsage;
  } catch (const IoError& e) {
    say("error", e.what());
    return kExitFile;
  } catch (const MapError& e) {
    say("error", e.what());
    return kExitFile;
  } catch (const std::bad_alloc&) {
    say("error", "out of memory");
    return kExitOutOfMemory;
  } catch (const std::length_error& e) {
    // A container asked for more elements than it can hold: memory exhaustion too.
    say("error", (std::string("out of memory (") + e.what() + ")").c_str());
    return kExitOutOfMemory;
  } catch (const std::exception& e) {
    say("internal error", e.what());
    return kExitInternal;
  }
}

std::string helpText(const std::string& usage, const Args& args) {
  return usage + args.help() + "\n" + outputsHelp(args.program()) + "\n" + exitCodesHelp();
}

Json givenJson(const Args& args) {
  Json given = Json::object();
  for (const auto& [k, v] : args.given()) given.set(k, v);
  return given;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double parseNumber(const std::string& flag, const std::string& text) {
  const std::string t = trim(text);
  double v = 0;
  const char* b = t.data();
  if (!t.empty() && t[0] == '+') ++b;
  auto r = std::from_chars(b, t.data() + t.size(), v);
  // Whole text read as a number: inf, nan or beyond double's range (1e999) is not finite. Else
  // (hex "0x10", "12abc", "1,5", "") it is no decimal number at all.
  const bool whole =
      !t.empty() && r.ptr == t.data() + t.size() && (r.ec == std::errc() || r.ec == std::errc::result_out_of_range);
  if (!whole)
    throw UsageError("--" + flag + ": '" + shown(text) + "' is not a decimal number (e.g. 12, -0.5 or 2.5e3)");
  if (r.ec == std::errc::result_out_of_range && std::abs(std::strtod(t.c_str(), nullptr)) < 1.0)
    throw UsageError("--" + flag + ": '" + shown(text) + "' is too close to 0 for a double (write 0)");
  if (r.ec != std::errc() || !std::isfinite(v))
    throw UsageError("--" + flag + ": '" + shown(text) + "' is not a finite number");
  return v;
}

Vec3 parseVec3(const std::string& flag, const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : text) {
    if (c == ',') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  if (parts.size() != 3)
    throw UsageError("--" + flag + ": '" + shown(text) + "' is not X,Y,Z (three comma-separated numbers)");
  return Vec3(parseNumber(flag, parts[0]), parseNumber(flag, parts[1]), parseNumber(flag, parts[2]));
}

Aabb parseBox(const std::string& flag, const std::string& text) {
  std::vector<double> v;
  std::string cur;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ',') {
      v.push_back(parseNumber(flag, cur));
      cur.clear();
    } else {
      cur += text[i];
    }
  }
  if (v.size() != 6)
    throw UsageError("--" + flag + ": '" + shown(text) +
                     "' is not XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (six comma-separated numbers)");
  const Aabb b(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
  if (!(b.min_m.array() < b.max_m.array()).all())
    throw UsageError("--" + flag + ": '" + shown(text) + "' has a minimum that is not below its maximum");
  return b;
}

Args::Args(std::string program, std::vector<FlagSpec> specs) : program_(std::move(program)), specs_(std::move(specs)) {}

const FlagSpec* Args::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

void Args::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0)
      throw UsageError("unexpected argument '" + shown(a) + "' (flags start with --; see --help)");
    a = a.substr(2);
    std::string value;
    bool inline_value = false;
    if (auto eq = a.find('='); eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      inline_value = true;
    }
    const FlagSpec* spec = find(a);
    if (!spec) throw UsageError("unknown flag '--" + shown(a) + "' (see --help)");
    if (values_.count(a) && !spec->repeatable) throw UsageError("--" + a + " given twice");
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError("--" + a + " takes no value");
      values_[a] = "true";
    } else {
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError("--" + a + " needs a value " + spec->value_name);
        value = argv[++i];
        // "--seed --out X": the next word is a flag, not the value the user forgot.
        if (value.rfind("--", 0) == 0 &&
            find(value.substr(2, value.find('=') == std::string::npos ? std::string::npos : value.find('=') - 2)))
          throw UsageError("--" + a + " needs a value " + spec->value_name + " (got the flag " + shown(value) + ")");
      }
      if (spec->repeatable && value.find('\n') != std::string::npos)
        throw UsageError("--" + a + ": value holds a newline");
      values_[a] = values_.count(a) ? values_[a] + "\n" + value : value;
    }
  }
}

void Args::mergeConfigFile(const std::string& path) {
  std::string text;
  try {
    text = readTextFile(path, "config");
  } catch (const IoError& e) {
    throw;  // mapped to the file exit code by main
  }
  text = withoutBom(std::move(text));  // editors on Windows start UTF-8 files with one
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::map<std::string, std::string> from_file, from_line;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find('\0') != std::string::npos)
      throw IoError(path + ": line " + std::to_string(line_no) + ": binary data");
    const auto hash = commentAt(line);
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty() || line == "---") continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw IoError(path + ": line " + std::to_string(line_no) + ": expected 'key: value', got '" + shown(line) + "'");
    std::string key = trim(line.substr(0, colon));
    std::string value = trim(line.substr(colon + 1));
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front())
      value = value.substr(1, value.size() - 2);
    for (auto& c : key)
      if (c == '_') c = '-';
    const FlagSpec* spec = find(key);
    if (!spec || key == "config" || key == "help")
      throw IoError(path + ": line " + std::to_string(line_no) + ": unknown key '" + shown(key) + "'");
    if (from_file.count(key) && !spec->repeatable)
      throw IoError(path + ": line " + std::to_string(line_no) + ": key '" + key + "' repeated");
    if (spec->value_name.empty()) {
      if (value != "true" && value != "false")
        throw IoError(path + ": line " + std::to_string(line_no) + ": " + key + ": '" + shown(value) +
                      "' is not true/false");
      if (value == "false") {
        from_file[key] = "";
        continue;
      }
      value = "true";
    }
    from_file[key] = from_file.count(key) ? from_file[key] + "\n" + value : value;
    from_line[key] = path + " line " + std::to_string(line_no);
  }
  for (const auto& [k, v] : from_file)
    if (!values_.count(k) && !v.empty()) {  // the command line wins
      values_[k] = v;
      origin_[k] = from_line[k];
    }
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::originNote(const std::string& name) const {
  const auto it = origin_.find(name);
  if (it == origin_.end()) return "";
  return " (--" + name + " from config " + it->second + "; a relative path is relative to the working directory)";
}

std::string Args::str(const std::string& name, const std::string& def) const {
  auto it = values_.find(name);
  return it == values_.end() ? def : it->second;
}

double Args::num(const std::string& name, double def) const {
  auto it = values_.find(name);
  return it == values_.end() ? def : parseNumber(name, it->second);
}

std::optional<double> Args::optNum(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return parseNumber(name, it->second);
}

std::uint64_t Args::u64(const std::string& name, std::uint64_t def) const {
  auto it = values_.find(name);
  if (it == values_.end()) return def;
  const std::string t = trim(it->second);
  std::uint64_t v = 0;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw UsageError("--" + name + ": '" + shown(it->second) + "' is not a non-negative integer");
  return v;
}

std::vector<std::string> Args::all(const std::string& name) const {
  std::vector<std::string> out;
  auto it = values_.find(name);
  if (it == values_.end()) return out;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t nl = it->second.find('\n', pos);
    out.push_back(it->second.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
    if (nl == std::string::npos) return out;
    pos = nl + 1;
  }
}

Vec3 Args::vec3(const std::string& name) const { return parseVec3(name, str(name)); }

std::string Args::help() const {
  std::string out;
  for (const auto& s : specs_) {
    std::string left = "  --" + s.name + (s.value_name.empty() ? "" : " " + s.value_name);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "\n" + std::string(28, ' ');
    out += left + s.help + "\n";
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> Args::given() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : specs_) {
    auto it = values_.find(s.name);
    if (it != values_.end()) out.emplace_back(s.name, it->second);
  }
  return out;
}

}  // namespace torrt::cli
