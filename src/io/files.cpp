#include "torrt/io/files.hpp"

#include "torrt/core/error.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace torrt {

OutputSet::OutputSet(std::string directory) : dir_(std::move(directory)) {}

void OutputSet::add(const std::string& filename, std::string content) {
  files_.emplace_back(filename, std::move(content));
}

std::vector<std::string> OutputSet::names() const {
  std::vector<std::string> n;
  for (const auto& f : files_) n.push_back(f.first);
  return n;
}

void OutputSet::commit() {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw IoError("cannot create output directory '" + dir_ + "': " + ec.message());
  std::vector<fs::path> temps;
  auto cleanup = [&] {
    for (const auto& t : temps) fs::remove(t, ec);
  };
  for (const auto& [name, content] : files_) {
    fs::path tmp = fs::path(dir_) / ("." + name + ".tmp");
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      cleanup();
      throw IoError("cannot write '" + tmp.string() + "': " + std::strerror(errno));
    }
    temps.push_back(tmp);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      cleanup();
      throw IoError("cannot write '" + tmp.string() + "' (disk full?)");
    }
  }
  for (std::size_t i = 0; i < files_.size(); ++i) {
    fs::rename(temps[i], fs::path(dir_) / files_[i].first, ec);
    if (ec) {
      cleanup();
      throw IoError("cannot rename into '" + (fs::path(dir_) / files_[i].first).string() + "': " + ec.message());
    }
  }
  files_.clear();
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
