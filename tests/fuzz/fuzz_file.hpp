// A temporary file of the fuzz process, for the readers that take a path.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace catlas::fuzz {

/// Writes `text` to this process's temporary file and returns its path.
inline const std::string& temp_file(const std::string& text) {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string p = std::string(dir && *dir ? dir : "/tmp") + "/catlas-fuzz-" +
                    std::to_string(::getpid()) + ".json";
    return p;
  }();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (!text.empty() &&
      std::fwrite(text.data(), 1, text.size(), f) != text.size())
    std::abort();
  std::fclose(f);
  return path;
}

}  // namespace catlas::fuzz
