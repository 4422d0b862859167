// Running a sweep: threads, and MPI ranks when built with it.
#include "lcokit/sweep/sweep.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "lcokit/sweep/analysis.h"

#ifdef LCOKIT_HAVE_MPI
#include <mpi.h>
#endif

namespace lcokit::sweep {
namespace {

using Clock = std::chrono::steady_clock;

// The points still to hand out, in index order.
class Dispenser {
 public:
  explicit Dispenser(std::vector<std::int64_t> pending) : pending_(pending.begin(), pending.end()) {}
  std::optional<std::int64_t> Next() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.empty()) return std::nullopt;
    const std::int64_t i = pending_.front();
    pending_.pop_front();
    return i;
  }

 private:
  std::mutex mutex_;
  std::deque<std::int64_t> pending_;
};

// Finished points on their way to the store (written by one thread).
class Results {
 public:
  void Push(PointRow row) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      rows_.push_back(std::move(row));
    }
    ready_.notify_one();
  }
  // The next finished point, waiting at most `wait`.
  std::optional<PointRow> Pop(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, wait, [this] { return !rows_.empty(); })) return std::nullopt;
    PointRow r = std::move(rows_.front());
    rows_.pop_front();
    return r;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<PointRow> rows_;
};

// Compute threads taking points from the dispenser until it is empty.
class Pool {
 public:
  Pool(const SweepSpec& spec, Dispenser& dispenser, Results& results, int jobs) {
    for (int t = 0; t < jobs; ++t) {
      threads_.emplace_back([&spec, &dispenser, &results] {
        while (const std::optional<std::int64_t> i = dispenser.Next()) results.Push(RunPoint(spec, *i));
      });
    }
  }
  ~Pool() {
    for (std::thread& t : threads_) t.join();
  }

 private:
  std::vector<std::thread> threads_;
};

// Stores a finished point and counts it.
class Recorder {
 public:
  Recorder(SweepStore& store, const SweepOptions& options, std::int64_t to_run, SweepRunSummary* s)
      : store_(store), options_(options), to_run_(to_run), s_(s) {}
  void Record(const PointRow& row, const std::string& worker) {
    store_.Insert(row, worker);
    ++s_->computed;
    if (row.status == PointStatus::kDone) ++s_->done;
    if (row.status == PointStatus::kFailed) ++s_->failed;
    if (row.status == PointStatus::kSkipped) ++s_->skipped;
    if (options_.on_point) options_.on_point(row, s_->computed, to_run_);
    if (options_.die_after > 0 && s_->computed >= options_.die_after) std::_Exit(137);
  }
  bool finished() const { return s_->computed >= to_run_; }

 private:
  SweepStore& store_;
  const SweepOptions& options_;
  std::int64_t to_run_;
  SweepRunSummary* s_;
};

std::string ThreadWorker() { return fmt::format("pid {}", getpid()); }

}  // namespace

SweepRunSummary RunSweep(const SweepSpec& spec, SweepStore& store, const SweepOptions& options) {
  const auto start = Clock::now();
  const std::vector<std::int64_t> missing = store.Missing();
  SweepRunSummary s;
  s.already = spec.total_points() - static_cast<std::int64_t>(missing.size());
  s.workers = std::max(1, options.jobs);
  Recorder recorder(store, options, static_cast<std::int64_t>(missing.size()), &s);
  Dispenser dispenser(missing);
  Results results;
  {
    Pool pool(spec, dispenser, results, s.workers);
    while (!recorder.finished()) {
      if (std::optional<PointRow> row = results.Pop(std::chrono::milliseconds(200))) recorder.Record(*row, ThreadWorker());
    }
  }
  s.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return s;
}

bool LaunchedUnderMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* v = std::getenv(name)) {
      if (std::atoi(v) > 1) return true;
    }
  }
  return false;
}

#ifdef LCOKIT_HAVE_MPI

namespace {

constexpr int kTagResult = 1;  // Worker -> root: a finished point as JSON ("" when asking first).
constexpr int kTagWork = 2;    // Root -> worker: an index, or -1 (no more work).

std::string RowJson(const PointRow& r) {
  return nlohmann::json{{"index", r.index},     {"status", ToString(r.status)}, {"inputs", r.inputs},
                        {"outputs", r.outputs}, {"message", r.message},         {"seconds", r.seconds}}
      .dump();
}

PointRow RowOf(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  PointRow r;
  r.index = j.at("index");
  r.status = PointStatusFromString(j.at("status"));
  r.inputs = j.at("inputs");
  r.outputs = j.at("outputs");
  r.message = j.at("message");
  r.seconds = j.at("seconds");
  return r;
}

void Finalize() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

}  // namespace

bool BuiltWithMpi() { return true; }

MpiRanks InitMpi() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit(Finalize);
  }
  MpiRanks r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &r.size);
  return r;
}

void AbortMpi(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

SweepRunSummary RunSweepMpiRoot(const SweepSpec& spec, SweepStore& store, const SweepOptions& options) {
  const auto start = Clock::now();
  const MpiRanks ranks = InitMpi();
  const std::vector<std::int64_t> missing = store.Missing();
  SweepRunSummary s;
  s.already = spec.total_points() - static_cast<std::int64_t>(missing.size());
  const int local = std::max(1, options.jobs);
  s.workers = local * ranks.size;
  Recorder recorder(store, options, static_cast<std::int64_t>(missing.size()), &s);
  Dispenser dispenser(missing);
  Results results;
  int active = ranks.size - 1;  // Workers not yet told to stop.
  {
    Pool pool(spec, dispenser, results, local);
    // The root's own threads push to `results`; the workers' points arrive as messages. Both are
    // stored from here, the only thread that writes the store or calls MPI.
    while (active > 0 || !recorder.finished()) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        int length = 0;
        MPI_Get_count(&status, MPI_CHAR, &length);
        std::string text(length, '\0');
        MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (!text.empty()) recorder.Record(RowOf(text), fmt::format("rank {}", status.MPI_SOURCE));
        const std::optional<std::int64_t> next = dispenser.Next();
        const long long index = next ? *next : -1;
        if (!next) --active;
        MPI_Send(&index, 1, MPI_LONG_LONG, status.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
        continue;
      }
      if (std::optional<PointRow> row = results.Pop(std::chrono::milliseconds(2))) recorder.Record(*row, "rank 0");
    }
  }
  s.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return s;
}

void RunSweepMpiWorker(const SweepSpec& spec, const SweepOptions&) {
  InitMpi();
  std::string result;  // Empty: the first request.
  while (true) {
    MPI_Send(result.data(), static_cast<int>(result.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    long long index = -1;
    MPI_Recv(&index, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) break;
    result = RowJson(RunPoint(spec, index));
  }
}

#else

bool BuiltWithMpi() { return false; }
MpiRanks InitMpi() { throw std::runtime_error("lcokit was built without MPI (install libopenmpi-dev and rebuild)"); }
void AbortMpi(int code) { std::_Exit(code); }
SweepRunSummary RunSweepMpiRoot(const SweepSpec&, SweepStore&, const SweepOptions&) { return InitMpi(), SweepRunSummary{}; }
void RunSweepMpiWorker(const SweepSpec&, const SweepOptions&) { InitMpi(); }

#endif

}  // namespace lcokit::sweep
