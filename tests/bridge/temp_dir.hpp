// Test support: a fresh directory under the system's temporary directory, removed with
// everything in it when the test ends (the bridge's tests write SQLite logs there).
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>

namespace recoat::bridge::test {

class TempDir {
 public:
  explicit TempDir(const std::string& name = "recoat_bridge_test") {
    static int counter = 0;
    dir_ = std::filesystem::temp_directory_path() /
           (name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

}  // namespace recoat::bridge::test
