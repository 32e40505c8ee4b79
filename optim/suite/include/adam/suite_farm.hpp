// `adam bench suite --mpi`: the suite's runs on the MPI farm (docs/mpi.md). A job is one whole
// (task, method, seed) run (mpi::kSuiteRunKind); its record comes back to rank 0, which
// appends it to runs.csv as run_suite() does for a local run.
#pragma once

#include <atomic>

#include "adam/mpi_farm.hpp"
#include "adam/suite.hpp"
#include "adam/wire_format.hpp"

namespace adam::suite {

/// The message of one job.
wire::Bytes encode_job(const SuiteJob& job);
/// Runs the job of a message (run_one()) and returns its record's message; `stop` ends it
/// within an evaluation (on a worker rank: mpi::job_stop(), set when rank 0 stops and cancels
/// its jobs; the record is then kInterrupted and dropped).
wire::Bytes run_encoded_job(const wire::Bytes& in, const std::atomic<bool>* stop);
/// The record of a job's answer. Throws wire::FormatError for a message that is not one.
RunRecord decode_record(const wire::Bytes& in);

/// A SuiteRunner that sends every job to `farm` (kSuiteRunKind, weighted by its budget) and
/// hands each record to `done` as it arrives; `stop` cancels the jobs still running.
SuiteRunner farm_runner(mpi::Farm& farm, const std::atomic<bool>* stop);

}  // namespace adam::suite
