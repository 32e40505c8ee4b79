// The progress line of a long command (evolve, optimize, bench suite) on stderr. On a terminal
// each update is drawn over the last one; anywhere else (a log file under nohup, a pipe) each
// update is a line of its own, so a log holds one readable line per update instead of one
// line joined by carriage returns. docs/cli.md states the rule.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

namespace adam {

class ProgressLine {
 public:
  /// `tty`: whether stderr is a terminal (the default asks isatty).
  explicit ProgressLine(bool tty = ::isatty(STDERR_FILENO) != 0) : tty_(tty) {}

  bool tty() const { return tty_; }

  /// One update. Callers that update from several threads hold their own lock.
  void update(const std::string& text) {
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", text.c_str());
      open_ = true;
    } else {
      std::fprintf(stderr, "%s\n", text.c_str());
    }
    std::fflush(stderr);
  }

  /// Ends a line drawn on the terminal, before other output or at the end of the command;
  /// does nothing when nothing is drawn (and never on a file, whose lines are complete).
  void end() {
    if (!open_) return;
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
    open_ = false;
  }

 private:
  bool tty_;
  bool open_ = false;
};

}  // namespace adam
