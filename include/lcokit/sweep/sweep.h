// Running a sweep: the points without a row in the store, computed in threads (`jobs`) or across
// MPI ranks, each committed to the store as it finishes. The results do not depend on the number
// of threads or ranks or on the order of completion (a point's inputs are fixed by its index).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "lcokit/sweep/point.h"
#include "lcokit/sweep/spec.h"
#include "lcokit/sweep/store.h"

namespace lcokit::sweep {

struct SweepOptions {
  int jobs = 1;  // Compute threads (per MPI rank).
  // After each stored point: the point, how many of this run's are finished, and of how many.
  std::function<void(const PointRow& row, std::int64_t finished, std::int64_t to_run)> on_point;
  // Testing: after this many stored points, end the process abruptly (as if killed: exit 137,
  // nothing flushed), to test resuming. 0: never.
  std::int64_t die_after = 0;
};

struct SweepRunSummary {
  std::int64_t already = 0;  // Points the store held before this run.
  std::int64_t computed = 0, done = 0, failed = 0, skipped = 0;  // This run's.
  double wall_seconds = 0.0;
  int workers = 0;  // Compute threads over all ranks.
};

// Threads on this machine; the store is written from the calling thread's process.
SweepRunSummary RunSweep(const SweepSpec& spec, SweepStore& store, const SweepOptions& options);

// MPI (when lcokit was built with it and the program was started by mpirun with more than one
// rank): rank 0 owns the store and hands out the points, computing with its own threads too;
// the other ranks compute. Call MpiRanks() first: on rank 0 call RunSweepMpiRoot, on the others
// RunSweepMpiWorker (which needs only the spec).
struct MpiRanks {
  int rank = 0, size = 1;
};
bool BuiltWithMpi();
// Whether the process was started by mpirun/mpiexec with more than one rank (from the launcher's
// environment), without initialising MPI.
bool LaunchedUnderMpi();
// Initialises MPI (once; finalised at exit). Throws std::runtime_error if lcokit has no MPI.
MpiRanks InitMpi();
SweepRunSummary RunSweepMpiRoot(const SweepSpec& spec, SweepStore& store, const SweepOptions& options);
void RunSweepMpiWorker(const SweepSpec& spec, const SweepOptions& options);
// Ends every rank (rank 0's bad input or failure, so that workers do not wait for work).
[[noreturn]] void AbortMpi(int code);

}  // namespace lcokit::sweep
