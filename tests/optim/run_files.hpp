// Helpers for tests that look at an evolution run's output folder (tests/optim, tests/crash).
#pragma once

#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace adam::test {

/// The folders fresh_dir() made, removed when the test program exits (so runs of the suite do
/// not pile up folders in /tmp); ADAM_KEEP_TEST_DIRS=1 keeps them for a look after a failure.
class FreshDirs {
 public:
  void add(const std::filesystem::path& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(p);
  }
  ~FreshDirs() {
    const char* keep = std::getenv("ADAM_KEEP_TEST_DIRS");
    if (keep && *keep && std::string(keep) != "0") return;
    std::error_code ec;  // best effort: a folder another process holds stays
    for (const auto& p : dirs_) std::filesystem::remove_all(p, ec);
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

inline FreshDirs& fresh_dirs() {
  static FreshDirs dirs;
  return dirs;
}

/// An empty folder TempDir()/adam_<name> (removed first if a previous run left it, and again
/// when the test program exits).
inline std::filesystem::path fresh_dir(const std::string& name) {
  // The process id keeps two test runs on one machine (two build folders) out of each other's
  // folders: with the name alone, one run's remove_all emptied the other's run mid-test.
  const std::filesystem::path p =
      std::filesystem::path(testing::TempDir()) / ("adam_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  fresh_dirs().add(p);
  return p;
}

/// The whole file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// log.csv without its two wall-clock columns (the only ones that may differ between an
/// interrupted and an uninterrupted run).
inline std::string log_without_wall_time(const std::filesystem::path& dir) {
  std::istringstream in(read_text(dir / "log.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

}  // namespace adam::test
