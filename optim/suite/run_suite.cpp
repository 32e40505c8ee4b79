// Running the suite's cells: every (task, method, seed) not yet in runs.csv (run_suite()) and
// the fidelity checks of their final robots (run_fidelity()), on parallel workers or through a
// SuiteRunner, resumable, one suite per folder at a time.
#include <unistd.h>
#include <fcntl.h>
#include <sys/file.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#include "adam/evolution_run.hpp"
#include "adam/fidelity.hpp"
#include "adam/parallel.hpp"
#include "adam/progress_line.hpp"
#include "adam/script.hpp"
#include "adam/suite.hpp"
#include "detail/records.hpp"

namespace adam::suite {

using detail::base_options;
using detail::check_settings;
using detail::fidelity_line;
using detail::fidelity_record;
using detail::kFidelityHeader;
using detail::kRunsHeader;
using detail::key;
using detail::record_line;
using detail::save_robot;

namespace {

/// An exclusive lock on a file of the results folder, held while alive; the file goes with it
/// (removed while still held).
class FolderLock {
 public:
  FolderLock(std::string path, const std::string& busy) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (fd_ >= 0) ::close(fd_);
      throw std::runtime_error(busy);
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    ::unlink(path_.c_str());
    ::close(fd_);
  }

 private:
  std::string path_;
  int fd_ = -1;
};

/// Opens a results file to append lines to: a new or empty file gets `header`, and a file whose
/// last line was cut by a kill gets its newline first, so the next line does not join it.
std::ofstream open_lines(const std::string& path, const char* header) {
  bool fresh = true, ends_with_newline = true;
  {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (in && in.tellg() > 0) {
      fresh = false;
      in.seekg(-1, std::ios::end);
      ends_with_newline = in.get() == '\n';
    }
  }
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path);
  if (fresh) out << header << "\n";
  if (!ends_with_newline) out << "\n";
  out << std::flush;
  return out;
}

/// The suite's progress line (adam/progress_line.hpp): drawn over on a terminal, a line per
/// update in a log file of a run with --progress under nohup.
ProgressLine& progress_line() {
  static ProgressLine line;
  return line;
}

/// Runs job(0) .. job(count - 1) on `workers` threads (<= 0: one per core; parallel_for),
/// each index once; no job starts once `stop` is set or a job returned no result (interrupted).
/// Each result goes to record(result) under one lock; then, when `show` is set, the progress
/// line progress(result, finished so far) is printed with the ETA. The first exception, its
/// message prefixed with name(i), is thrown after every thread has ended.
template <typename Result>
void run_parallel(std::size_t count, int workers, const std::atomic<bool>* stop, bool show,
                  const std::function<std::optional<Result>(std::size_t)>& job,
                  const std::function<void(const Result&)>& record,
                  const std::function<std::string(const Result&, int)>& progress,
                  const std::function<std::string(std::size_t)>& name) {
  std::mutex mu;
  int finished = 0;
  std::string first_error;
  const auto t0 = std::chrono::steady_clock::now();
  // Ends taking jobs at Ctrl-C (stop) or once a job says it was interrupted (nullopt).
  std::atomic<bool> halt{false};
  parallel_for(count, workers, [&](std::size_t i) {
    if (stop && stop->load()) {
      halt = true;
      return;
    }
    try {
      const std::optional<Result> r = job(i);
      if (!r) {
        halt = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      record(*r);
      const int n = ++finished;
      if (show) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        char eta[64];
        std::snprintf(eta, sizeof eta, "  ETA %.0f s", el / n * static_cast<double>(count - static_cast<std::size_t>(n)));
        progress_line().update(progress(*r, n) + eta);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      if (first_error.empty()) first_error = name(i) + ": " + e.what();
    }
  }, &halt);
  progress_line().end();
  if (!first_error.empty()) throw std::runtime_error(first_error);
}

}  // namespace

int run_suite(const SuiteOptions& opt) {
  namespace fs = std::filesystem;
  fs::create_directories(opt.out_dir);
  // One suite per folder at a time: a second one would run the same jobs twice.
  const FolderLock lock(opt.out_dir + "/.lock", "another adam bench suite is running on " + opt.out_dir);
  const std::string runs_path = opt.out_dir + "/runs.csv";
  // The physics of the runs already here must be the physics of the runs to come: one table
  // of runs made with two settings would compare nothing.
  const std::string settings_path = opt.out_dir + "/settings.json";
  if (fs::exists(settings_path)) {
    check_settings(settings_path, opt);
  } else {
    if (!read_runs(runs_path).empty())
      std::fprintf(stderr,
                   "adam bench suite: warning: %s has runs but no settings.json (a suite from before the simulation "
                   "options were recorded): its runs cannot be checked against these options; they are recorded now\n",
                   opt.out_dir.c_str());
    write_file_atomically(settings_path, settings_json(opt.simulation));
  }
  std::set<std::string> done;
  const std::vector<RunRecord> before = read_runs(runs_path);  // throws for a file from before held-out scores
  for (const RunRecord& r : before)
    if (static_cast<int>(r.best.size()) >= opt.budget) done.insert(key(r.task, r.method, r.seed));
  struct Job {
    const Task* task;
    std::string method;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  for (const Task& t : opt.tasks) {
    if (!fs::exists(t.script)) throw std::invalid_argument("task " + t.name + ": no script " + t.script);
    for (const std::string& m : opt.methods)
      for (int s = 1; s <= opt.seeds; ++s)  // every seed: its trials differ, deterministic methods too
        if (!done.count(key(t.name, m, static_cast<std::uint64_t>(s)))) jobs.push_back({&t, m, static_cast<std::uint64_t>(s)});
  }
  std::ofstream out = open_lines(runs_path, kRunsHeader);
  int finished = 0;
  auto save = [&](const RunRecord& r) {
    save_robot(opt.out_dir, r);
    out << record_line(r) << "\n" << std::flush;
    ++finished;
  };
  if (opt.runner) {
    // Elsewhere (MPI ranks): the same jobs, the same records, appended as they arrive.
    std::vector<SuiteJob> remote;
    for (const Job& j : jobs) remote.push_back({*j.task, j.method, j.seed, opt.budget, opt.simulation});
    opt.runner(remote, [&](std::size_t, const RunRecord& r) {
      if (r.status == kInterrupted) return;  // a run cancelled by the stop: not a result
      save(r);
      if (opt.progress) {
        char line[256];
        std::snprintf(line, sizeof line, "suite: %d/%zu runs  last %s/%s/%llu best %.3f", finished, jobs.size(),
                      r.task.c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed), r.best.back());
        progress_line().update(line);
      }
    });
    progress_line().end();
  } else {
    run_parallel<RunRecord>(
        jobs.size(), opt.workers, opt.stop, opt.progress,
        [&](std::size_t i) -> std::optional<RunRecord> {
          RunRecord r = run_one(*jobs[i].task, jobs[i].method, jobs[i].seed, opt.budget, opt.simulation, opt.stop);
          if (r.status == kInterrupted) return std::nullopt;
          return r;
        },
        save,
        [&](const RunRecord& r, int n) {
          char line[256];
          std::snprintf(line, sizeof line, "suite: %d/%zu runs  last %s/%s/%llu best %.3f", n, jobs.size(), r.task.c_str(),
                        r.method.c_str(), static_cast<unsigned long long>(r.seed), r.best.back());
          return std::string(line);
        },
        [&](std::size_t i) { return jobs[i].task->name + "/" + jobs[i].method; });
  }
  out.close();
  write_report(opt);
  return finished;
}

int run_fidelity(const SuiteOptions& opt) {
  namespace fs = std::filesystem;
  const std::string settings_path = opt.out_dir + "/settings.json";
  if (!fs::exists(settings_path))
    throw std::invalid_argument(opt.out_dir + ": no settings.json, so no suite to check (run adam bench suite first)");
  const FolderLock lock(opt.out_dir + "/.fidelity.lock", "another fidelity check is running on " + opt.out_dir);
  // The checks re-run each robot on its run's trials: the same physics as its runs.
  check_settings(settings_path, opt);
  const std::string path = opt.out_dir + "/fidelity.csv";
  std::set<std::string> done;
  for (const FidelityRecord& f : read_fidelity(path)) done.insert(key(f.task, f.method, f.seed));
  const std::vector<RunRecord> runs = read_runs(opt.out_dir + "/runs.csv");
  struct Job {
    const Task* task;
    const RunRecord* run;
    std::string robot;
  };
  std::map<std::string, const Task*> tasks;
  for (const Task& t : opt.tasks) tasks[t.name] = &t;
  const std::set<std::string> methods(opt.methods.begin(), opt.methods.end());
  std::vector<Job> jobs;
  std::set<std::string> queued;
  int missing = 0;
  for (const RunRecord& r : runs) {
    const auto t = tasks.find(r.task);
    if (t == tasks.end() || !methods.count(r.method) || r.seed < 1 || r.seed > static_cast<std::uint64_t>(opt.seeds) ||
        static_cast<int>(r.best.size()) < opt.budget)
      continue;
    const std::string k = key(r.task, r.method, r.seed);
    if (done.count(k) || !queued.insert(k).second) continue;  // the first line of a run counts, as in the table
    const std::string robot = opt.out_dir + "/robots/" + r.task + "_" + r.method + "_" + std::to_string(r.seed) + ".adam";
    if (!fs::exists(robot)) {
      ++missing;
      continue;
    }
    jobs.push_back({t->second, &r, robot});
  }
  if (missing > 0)
    std::fprintf(stderr, "adam bench suite: warning: %d run%s in %s/runs.csv ha%s no robot in robots/ (a suite from before "
                         "robots were kept): not checked\n",
                 missing, missing == 1 ? "" : "s", opt.out_dir.c_str(), missing == 1 ? "s" : "ve");
  std::ofstream out = open_lines(path, kFidelityHeader);
  int finished = 0;
  run_parallel<FidelityRecord>(
      jobs.size(), opt.workers, opt.stop, opt.progress,
      [&](std::size_t i) -> std::optional<FidelityRecord> {
        const RobotSpec robot = load_robot(jobs[i].robot);
        const RefineOptions o = base_options(*jobs[i].task, jobs[i].run->seed, opt.simulation);
        return fidelity_record(*jobs[i].run, check_fidelity(robot, o.simulation, kHeldOutTrials, 1));
      },
      [&](const FidelityRecord& f) {
        out << fidelity_line(f) << "\n" << std::flush;
        ++finished;
      },
      [&](const FidelityRecord& f, int n) {
        char line[256];
        std::snprintf(line, sizeof line, "fidelity: %d/%zu robots  last %s/%s/%llu %s", n, jobs.size(), f.task.c_str(),
                      f.method.c_str(), static_cast<unsigned long long>(f.seed),
                      f.trustworthy ? "trustworthy" : "NOT trustworthy");
        return std::string(line);
      },
      [&](std::size_t i) { return jobs[i].robot; });
  out.close();
  write_report(opt);
  return finished;
}

}  // namespace adam::suite
