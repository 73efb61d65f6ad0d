#include "torrt/io/files.hpp"

#include "torrt/core/error.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>

namespace fs = std::filesystem;

namespace torrt {

namespace {
/// Writes content to path; "" on success, else what went wrong.
std::string writeFile(const fs::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return "cannot write '" + path.string() + "': " + std::strerror(errno);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) return "cannot write '" + path.string() + "' (disk full?)";
  return "";
}
/// Files from this size on are written on a thread of their own.
constexpr std::size_t kBackgroundBytes = std::size_t{1} << 20;
}  // namespace

struct OutputSet::File {
  std::string name;
  fs::path tmp;
  std::string content;               ///< until it is written
  std::future<std::string> written;  ///< a background write's outcome
  bool started = false;              ///< whether a write to tmp began (tmp may exist)
};

OutputSet::OutputSet(std::string directory) : dir_(std::move(directory)) {}

OutputSet::~OutputSet() {
  std::error_code ec;
  for (const auto& f : files_) {
    if (f->written.valid()) f->written.wait();
    if (f->started) fs::remove(f->tmp, ec);
  }
  for (const std::string& d : made_) fs::remove(d, ec);  // only if empty: fails otherwise
}

void OutputSet::add(const std::string& filename, std::string content) {
  auto f = std::make_unique<File>();
  f->name = filename;
  f->tmp = fs::path(dir_) / ("." + filename + ".tmp");
  f->content = std::move(content);
  std::error_code ec;
  if (f->content.size() >= kBackgroundBytes && !fs::is_directory(dir_, ec)) {
    // The directory for the temporary, and the parents it lacks, innermost first.
    std::vector<std::string> missing;
    for (fs::path d = dir_; !d.empty() && !fs::exists(d, ec); d = d.parent_path()) {
      missing.push_back(d.string());
      if (d == d.parent_path()) break;
    }
    if (fs::create_directories(dir_, ec) && !ec) made_.insert(made_.end(), missing.begin(), missing.end());
  }
  if (f->content.size() >= kBackgroundBytes && fs::is_directory(dir_, ec)) {
    f->started = true;
    File* file = f.get();
    f->written = std::async(std::launch::async, [file] {
      std::string error = writeFile(file->tmp, file->content);
      std::string().swap(file->content);  // its memory back as soon as it is on disk
      return error;
    });
  }
  files_.push_back(std::move(f));
}

std::vector<std::string> OutputSet::names() const {
  std::vector<std::string> n;
  for (const auto& f : files_) n.push_back(f->name);
  return n;
}

void OutputSet::commit() {
  std::error_code ec;
  // Every background write ends (and its outcome is known) before anything is renamed.
  std::string failure;
  for (const auto& f : files_)
    if (f->written.valid()) {
      const std::string e = f->written.get();
      if (failure.empty()) failure = e;
    }
  const auto fail = [&](const std::string& what) {
    for (const auto& f : files_)
      if (f->started) fs::remove(f->tmp, ec);
    files_.clear();
    throw IoError(what);
  };
  if (!failure.empty()) fail(failure);
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) fail("cannot create output directory '" + dir_ + "': " + ec.message());
  for (const auto& f : files_)
    if (!f->started) {
      f->started = true;
      const std::string e = writeFile(f->tmp, f->content);
      if (!e.empty()) fail(e);
    }
  for (const auto& f : files_) {
    fs::rename(f->tmp, fs::path(dir_) / f->name, ec);
    if (ec) fail("cannot rename into '" + (fs::path(dir_) / f->name).string() + "': " + ec.message());
    f->started = false;  // published: no temporary left to remove
  }
  files_.clear();
  made_.clear();  // they hold the outputs now
}

std::string readTextFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(what + " '" + path + "': no such file");
  if (fs::is_directory(path, ec)) throw IoError(what + " '" + path + "': is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(what + " '" + path + "': cannot open: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(what + " '" + path + "': read error");
  return ss.str();
}

}  // namespace torrt
