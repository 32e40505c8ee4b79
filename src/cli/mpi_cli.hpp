// `--mpi` for the subcommands (adam evolve, adam bench suite, adam optimize; docs/mpi.md).
//
// Every rank runs the same command line. The constructor starts MPI; rank 0 goes on with the
// command and gets a Farm, ranks >= 1 call serve() and answer jobs until rank 0 says stop.
// finish() ends the run on rank 0: it stops the workers, reports lost ranks, and ends MPI
// (MPI_Abort instead of MPI_Finalize when a lost rank did not say goodbye: a hung rank would
// keep MPI_Finalize waiting forever; by then every output file is complete).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "adam/mpi_farm.hpp"

namespace adam::cli {

/// The default --mpi-timeout (s): the floor of a worker's deadline.
inline constexpr double kDefaultMpiTimeoutS = 60.0;

class MpiCommand {
 public:
  /// Starts MPI for `command` ("evolve"). `threads`: evaluation threads of each rank
  /// (<= 0: all cores). Throws std::invalid_argument for a timeout <= 0.
  MpiCommand(const std::string& command, double timeout_s, int threads);
  ~MpiCommand();
  MpiCommand(const MpiCommand&) = delete;
  MpiCommand& operator=(const MpiCommand&) = delete;

  /// True on ranks >= 1.
  bool worker() const { return m_session->rank() > 0; }
  int ranks() const { return m_session->size(); }
  /// Ranks >= 1: answers evaluation jobs and `extra` job kinds until told to stop; returns
  /// the exit code after ending MPI.
  int serve(mpi::Handlers extra = {});
  /// Rank 0's farm (created on first use; `extra` handlers only count on the first call).
  mpi::Farm& farm(mpi::Handlers extra = {});
  /// Rank 0: on SIGTERM (mpirun ends the job when a rank dies, or on Ctrl-C) print `note`
  /// at once, then run the handler that was installed before (install after it).
  void note_on_sigterm(const std::string& note);
  /// Rank 0: stops the workers, says what was lost, ends MPI. Returns exit_code.
  int finish(int exit_code);

 private:
  std::string m_command;
  double m_timeout_s;
  int m_threads;
  std::unique_ptr<mpi::Session> m_session;
  std::unique_ptr<mpi::Farm> m_farm;
  bool m_finished = false;
};

/// --mpi and --mpi-timeout of a subcommand.
struct MpiOptions {
  bool enabled = false;
  double timeout_s = kDefaultMpiTimeoutS;

  /// Adds both options to `app`: `mpi_help` says what the other ranks do, `lost_moves` what
  /// a lost rank's share is ("its work moves").
  void add_to(CLI::App& app, const std::string& mpi_help, const std::string& lost_moves);
  /// True when the process was started by mpirun with more than one rank but without --mpi:
  /// every rank would run the whole command. Rank 0 then says so on stderr; the command
  /// must exit with kExitUsage.
  bool refuse_without_flag(const std::string& command) const;
};

}  // namespace adam::cli
