#pragma once
// What the fuzz targets share: the readers under test take a path, so each input is written to one scratch
// file per process (in $TMPDIR) and read back. Any std::exception is a clean rejection; a crash, a sanitizer
// report, a leak of time (libFuzzer's -timeout) or of memory (-rss_limit_mb) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace eco::fuzz {

inline const std::string& scratchPath(const char* suffix) {
  static const std::string path = [&] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/ecodrive-fuzz-" + std::to_string(getpid()) + suffix;
  }();
  return path;
}

// Writes size bytes to path (replacing it); a failure to write is the harness's own, so it aborts.
inline void writeFile(const std::string& path, const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  if (std::fclose(f) != 0) std::abort();
}

inline const std::string& writeScratch(const uint8_t* data, size_t size, const char* suffix) {
  const std::string& path = scratchPath(suffix);
  writeFile(path, data, size);
  return path;
}

}  // namespace eco::fuzz
