#pragma once
// Filesystem helpers shared by every writer: outputs are staged and only appear when complete.
#include <memory>
#include <string>
#include <vector>

namespace torrt {

/// Collects output files and publishes them all at once with commit(): each file is written to
/// a temporary name in the target directory, then renamed into place. If anything throws before
/// commit(), no output file is created or changed. A large file's temporary is written on a
/// thread of its own as soon as it is added, while the caller goes on (commit() waits for it);
/// for it the directory is made then, and removed again, with any parent made for it, if the set
/// is dropped without a commit() and they are still empty.
class OutputSet {
 public:
  explicit OutputSet(std::string directory);
  /// Waits for the temporaries being written; removes them if commit() did not publish them
  /// (and the directories made for them, if empty).
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  void add(const std::string& filename, std::string content);
  /// Creates the directory if needed, writes every file, renames them into place.
  /// Throws IoError naming the file on failure (and removes the temporaries).
  void commit();
  const std::string& directory() const { return dir_; }
  /// The file names added since the last commit(), in order.
  std::vector<std::string> names() const;

 private:
  struct File;
  std::string dir_;
  std::vector<std::unique_ptr<File>> files_;
  std::vector<std::string> made_;  ///< directories made before commit(), innermost first
};

/// Reads a whole file; throws IoError naming the file if missing, a directory or unreadable.
std::string readTextFile(const std::string& path, const std::string& what = "file");

}  // namespace torrt
