// adam_fuzz_replay TARGET PATH...: runs one fuzz target's function on every file given, and on
// every file of every folder given, in sorted order. This is how the inputs the fuzzers found
// (fuzz/regressions/<target>/) and the seed corpus stay tests of the ordinary build: a
// violated property aborts, and an input slower than --max-seconds (default 10) fails.
//
// --expect-failure runs each input in a child process and passes only when every child
// fails: fuzz/pending/<target>/ holds inputs of bugs found but not fixed yet, so that the
// test turns red the day a fix lands and the input must move to fuzz/regressions/.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "fuzz_targets.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: adam_fuzz_replay parse|roundtrip|validate [--max-seconds S] PATH...\n");
    return 2;
  }
  const adam::fuzz::TargetFn target = adam::fuzz::find_target(argv[1]);
  if (!target) {
    std::fprintf(stderr, "adam_fuzz_replay: unknown target '%s'\n", argv[1]);
    return 2;
  }
  double max_seconds = 10.0;
  bool expect_failure = false;
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-seconds" && i + 1 < argc) {
      max_seconds = std::atof(argv[++i]);
      continue;
    }
    if (arg == "--expect-failure") {
      expect_failure = true;
      continue;
    }
    const fs::path p(arg);
    if (fs::is_directory(p)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.' && e.path().filename() != "README.md")
          in_dir.push_back(e.path());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "adam_fuzz_replay: no such file or folder: %s\n", arg.c_str());
      return 2;
    }
  }
  double slowest = 0.0;
  std::string slowest_file;
  int slow = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "replay %s %s (%zu bytes)\n", argv[1], f.string().c_str(), bytes.size());
    if (expect_failure) {
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid == 0) {
        target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        _exit(0);
      }
      int status = 0;
      waitpid(pid, &status, 0);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        std::fprintf(stderr, "adam_fuzz_replay: %s no longer fails: the bug is fixed, move the input to "
                     "fuzz/regressions/%s/\n", f.string().c_str(), argv[1]);
        ++slow;
      }
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > slowest) {
      slowest = s;
      slowest_file = f.string();
    }
    if (s > max_seconds) {
      std::fprintf(stderr, "adam_fuzz_replay: %s took %.2f s, more than %.2f s\n", f.string().c_str(), s, max_seconds);
      ++slow;
    }
  }
  if (expect_failure) {
    std::printf("%s: %zu pending inputs replayed, %d no longer fail\n", argv[1], files.size(), slow);
    return slow ? 1 : 0;
  }
  std::printf("%s: %zu inputs replayed, slowest %.3f s (%s)\n", argv[1], files.size(), slowest, slowest_file.c_str());
  return slow ? 1 : 0;
}
