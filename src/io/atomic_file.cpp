#include "harmex/io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <system_error>

#include "harmex/core/error.hpp"

namespace harmex::io {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  std::string name = ".";
  name += target_.stem().string();
  name += ".tmp-";
  name += std::to_string(getpid());
  name += target_.extension().string();
  temp_ = target_.parent_path() / name;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw IoError(target_.string() + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);  // nothing to report from a destructor; the target is untouched
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    if (!out_) throw IoError(target_.string() + ": write failed");
    out_.close();
    if (out_.fail()) throw IoError(target_.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw IoError(target_.string() + ": cannot replace the file: " + ec.message());
  committed_ = true;
}

void write_file_atomically(const fs::path& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace harmex::io
