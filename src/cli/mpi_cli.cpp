#include "cli/mpi_cli.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>


namespace adam::cli {
namespace {

// The SIGTERM note: written by the handler with write(2), so it is composed beforehand.
char g_note[2048] = {};
std::size_t g_note_len = 0;
struct sigaction g_previous_term {};

extern "C" void on_mpi_sigterm(int sig) {
  [[maybe_unused]] ssize_t w = ::write(2, g_note, g_note_len);
  if (g_previous_term.sa_handler != SIG_DFL && g_previous_term.sa_handler != SIG_IGN &&
      !(g_previous_term.sa_flags & SA_SIGINFO)) {
    g_previous_term.sa_handler(sig);
    return;
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

}  // namespace

MpiCommand::MpiCommand(const std::string& command, double timeout_s, int threads)
    : m_command(command), m_timeout_s(timeout_s), m_threads(threads) {
  if (!(timeout_s > 0)) throw std::invalid_argument("--mpi-timeout: expected > 0 s, got " + std::to_string(timeout_s));
  const bool launched = mpi::Session::launched_by_mpi();  // before MPI_Init, which sets such variables
  m_session = std::make_unique<mpi::Session>(nullptr, nullptr);
  if (m_session->rank() == 0 && !launched) {
    std::cerr << "adam " << command << " --mpi: not started by mpirun, so this is one rank (the local farm).\n"
              << "  More ranks: mpirun -np N adam " << command << " --mpi ... (see docs/mpi.md)";
    if (::geteuid() == 0)
      std::cerr << "; as root, Open MPI's mpirun refuses to start unless allowed: add --allow-run-as-root, or set\n"
                << "  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1, or use scripts/adam-mpirun";
    std::cerr << "\n";
  }
}

MpiCommand::~MpiCommand() {
  try {
    finish(0);  // e.g. rank 0 threw: the workers must still be told to stop
  } catch (...) {
  }
}

int MpiCommand::serve(mpi::Handlers extra) {
  extra[mpi::kEvaluateKind] = mpi::evaluation_handler(m_threads);
  // A worker waits for rank 0 between jobs; if rank 0 is silent for much longer than any
  // deadline it gave, rank 0 is gone (e.g. killed with --enable-recovery): stop.
  const double idle = std::max(600.0, 10.0 * m_timeout_s);
  const int rc = mpi::serve(*m_session, extra, idle, std::min(1.0, m_timeout_s / 4));
  m_finished = true;
  return m_session->finish(rc);
}

mpi::Farm& MpiCommand::farm(mpi::Handlers extra) {
  if (!m_farm) {
    mpi::FarmOptions o;
    o.timeout_s = m_timeout_s;
    o.local_threads = m_threads;
    const std::string cmd = m_command;
    o.on_event = [cmd](const std::string& text) { std::cerr << "\nadam " << cmd << " --mpi: " << text << "\n"; };
    m_farm = std::make_unique<mpi::Farm>(*m_session, std::move(extra), o);
  }
  return *m_farm;
}

void MpiCommand::note_on_sigterm(const std::string& note) {
  const std::string text = "\n" + note + "\n";
  g_note_len = std::min(text.size(), sizeof g_note);
  std::memcpy(g_note, text.data(), g_note_len);
  struct sigaction sa {};
  sa.sa_handler = on_mpi_sigterm;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, &g_previous_term);
}

int MpiCommand::finish(int exit_code) {
  if (m_finished) return exit_code;
  m_finished = true;
  bool clean = true;
  if (!worker() && !m_farm) farm();
  if (m_farm) {
    clean = m_farm->shutdown();
    const mpi::FarmStats& st = m_farm->stats();
    if (!m_farm->lost().empty()) {
      std::cerr << "adam " << m_command << " --mpi: the run went on without " << m_farm->lost().size()
                << (m_farm->lost().size() == 1 ? " rank" : " ranks") << " (" << st.jobs_resent
                << " jobs moved, " << st.jobs_local << " done by rank 0); results are unaffected.\n";
      for (const std::string& l : m_farm->lost()) std::cerr << "  lost: " << l << "\n";
    }
    if (!clean) {
      std::cerr << "adam " << m_command << " --mpi: every output is written; ending the job with MPI_Abort because a "
                << "lost rank did not answer the stop (MPI_Finalize would wait for it forever)\n";
      std::signal(SIGTERM, SIG_IGN);  // mpirun's reaction to what follows is expected now
      m_farm->signal_silent_local_ranks(SIGCONT);
      if (const int k = mpi::Session::recovery_enabled() ? m_farm->signal_silent_local_ranks(SIGKILL) : 0; k > 0)
        std::cerr << "adam " << m_command << " --mpi: killed " << k << " silent rank" << (k == 1 ? "" : "s")
                  << " on this host\n";
    }
    m_farm.reset();
  }
  return m_session->finish(exit_code, !clean);
}

void MpiOptions::add_to(CLI::App& app, const std::string& mpi_help, const std::string& lost_moves) {
  app.add_flag("--mpi", enabled, mpi_help + " (start with mpirun; docs/mpi.md)");
  app.add_option("--mpi-timeout", timeout_s, "with --mpi: a rank silent this long (s, at least) is lost, " + lost_moves)
      ->check(CLI::PositiveNumber)->capture_default_str();
}

bool MpiOptions::refuse_without_flag(const std::string& command) const {
  if (enabled) return false;
  const int size = env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1));
  if (size <= 1) return false;
  if (env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0)) == 0)  // only rank 0 explains
    std::cerr << "adam " << command << ": started by mpirun with " << size
              << " ranks but without --mpi: every rank would run the whole command. Add --mpi (docs/mpi.md).\n";
  return true;
}

}  // namespace adam::cli
