#pragma once
// Internal to io: a whole file as one read-only memory mapping, for the readers that decode a
// file's bytes in place (PLY, PCD, LAS, text) instead of copying it into a string first.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace torrt::io_detail {

class MappedFile {
 public:
  /// Throws IoError "<path>: <why>" (no such file, a directory, not a regular file, cannot map).
  /// populate: read the whole file in now (a pass over all of it follows), rather than page by
  /// page on first access. `what` names the kind of file in the errors ("map", "LAS").
  MappedFile(const std::string& path, bool populate, const std::string& what = "map");
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::string_view view() const { return {reinterpret_cast<const char*>(data_), size_}; }
  /// Drops the pages read so far from this process (they stay in the page cache): the mapping
  /// stays valid and faults them back in on a later access.
  void release() const;

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace torrt::io_detail
