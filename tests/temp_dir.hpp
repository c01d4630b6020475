// A fresh folder under the system's temporary folder for one test, removed
// (with everything in it) at scope exit. Shared by the unit tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace catlas_test {

struct TempDir {
  std::filesystem::path path;

  /// `prefix` names the folder, with the process id and a counter after it.
  explicit TempDir(const std::string& prefix = "catlas-test") {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           (prefix + "-" + std::to_string(::getpid()) + "-" +
            std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const {
    return (path / name).string();
  }
};

}  // namespace catlas_test
