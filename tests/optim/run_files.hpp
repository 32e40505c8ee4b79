// Helpers for tests that look at an evolution run's output folder (tests/optim, tests/crash).
#pragma once

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace adam::test {

/// An empty folder TempDir()/adam_<name> (removed first if a previous run left it).
inline std::filesystem::path fresh_dir(const std::string& name) {
  // The process id keeps two test runs on one machine (two build folders) out of each other's
  // folders: with the name alone, one run's remove_all emptied the other's run mid-test.
  const std::filesystem::path p =
      std::filesystem::path(testing::TempDir()) / ("adam_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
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
