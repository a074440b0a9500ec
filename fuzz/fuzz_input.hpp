// Helpers shared by the fuzz targets (fuzz/fuzz_*.cpp) and the regression test that replays
// their corpora and crashes (tests/io/fuzz_regressions_test.cpp): what one input did, a
// scratch folder for the readers that take a path, and a cursor that turns the first bytes of
// an input into bounded parameters.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::fuzz {

/// What one input did: accepted by the reader, or rejected with a harmex::Error.
struct Outcome {
  bool accepted = false;
  std::string error;  ///< the harmex::Error's what() when rejected
};

/// Runs a reader on one input: a harmex::Error is a rejection (the contract); anything else
/// thrown escapes, which libFuzzer reports as a crash and GoogleTest as a failure.
template <class Read>
Outcome run_reader(Read&& read) {
  try {
    read();
    return {true, {}};
  } catch (const Error& e) {
    return {false, e.what()};
  }
}

/// A property an accepted input must have; a violation aborts, naming it.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::cerr << "fuzz: contract violated: " << what << "\n";
    std::abort();
  }
}

/// One folder per fuzzing process under $TMPDIR (or /tmp), removed when the process exits,
/// so that a reader that resolves relative paths (a world's mesh: and octomap: files) stays
/// inside it.
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = (tmp != nullptr && *tmp != '\0') ? tmp : "/tmp";
    pattern += "/harmex-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Writes the bytes to `name` inside the folder (replacing it) and returns its path.
  std::string write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    require(static_cast<bool>(out),
            "could not write the scratch file");  // the disk, not the reader
    return p.string();
  }
  std::string write(const std::string& name, const std::string& text) const {
    return write(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  }

 private:
  std::filesystem::path path_;
};

/// The process's scratch folder, made on first use.
inline const ScratchDir& scratch() {
  static const ScratchDir dir;
  return dir;
}

/// Takes bytes off the front of an input; past the end every value reads as 0.
class ByteCursor {
 public:
  ByteCursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  /// A value in [lo, hi] (lo <= hi, hi - lo < 65536).
  int in_range(int lo, int hi) { return lo + static_cast<int>(u16() % (hi - lo + 1)); }

  const std::uint8_t* rest() const { return data_ + pos_; }
  std::size_t rest_size() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace harmex::fuzz
