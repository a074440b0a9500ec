// Files that are whole or absent: written under a temporary name in the same folder, then
// renamed over the target (rename(2) is atomic within a file system). A process killed at
// any moment leaves the previous complete file or the new complete one, never half of one,
// so a bench that reads a run folder can trust every file it finds.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace harmex::io {

class AtomicFile {
 public:
  /// Opens the temporary file beside `target` (named ".<stem>.tmp-<pid><ext>", so its
  /// extension stays the target's). Throws IoError naming the target if it cannot.
  explicit AtomicFile(std::filesystem::path target);
  /// Removes the temporary file if commit() was not reached (an exception on the way).
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// The temporary file's path, for a writer that takes a path (OctoMap's save). Close
  /// stream() first if using this; commit() renames whatever is there.
  const std::filesystem::path& temp_path() const { return temp_; }

  /// Flushes, checks every write, and renames the file over the target. Throws IoError
  /// naming the target on any failure (the target is then left as it was).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// The whole of `content` to `path`, atomically.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace harmex::io
