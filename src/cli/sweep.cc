// lco sweep: certification-style batch sweeps (grids and Monte Carlo over case keys) into a
// transactional store, with threads or MPI; lco sweep export | status.
#include <fmt/format.h>

#include <iostream>
#include <thread>

#include "cli_internal.h"
#include "lcokit/core/atomic_file.h"
#include "lcokit/io/output_folder.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/sweep_output.h"
#include "lcokit/sweep/sweep.h"

namespace lcokit::cli {
namespace {

struct SweepFlags {
  std::string spec, out;
  int jobs = 1;
  bool resume = false, no_plots = false;
  long long die_after = 0;  // Testing: end abruptly after N stored points.
};

sweep::ReportInput ReportInputOf(const sweep::SweepStore& store) {
  sweep::ReportInput in;
  const sweep::StoreInfo& info = store.info();
  in.name = info.name;
  in.analysis = info.analysis;
  in.factor_keys = info.input_names;
  in.requirements = info.requirements;
  in.total_points = info.total_points;
  in.rows = store.Rows();
  return in;
}

void Report(const std::filesystem::path& dir, sweep::ReportInput in, const sweep::SweepRunSummary* run, bool plots) {
  if (run != nullptr) {
    in.wall_seconds = run->wall_seconds;
    in.points_this_run = run->computed;
    in.workers = run->workers;
  }
  const nlohmann::json summary = sweep::SweepSummary(in);
  io::WriteSweepReport(dir, in, summary, plots);
}

// "N done, N failed, N skipped, N remaining of N" from the store's rows.
std::string Counts(const sweep::ReportInput& in) {
  std::int64_t n[3] = {0, 0, 0};
  for (const sweep::PointRow& r : in.rows) ++n[static_cast<int>(r.status)];
  return fmt::format("{} done, {} failed, {} skipped, {} remaining of {} points", n[0], n[1], n[2],
                     in.total_points - static_cast<std::int64_t>(in.rows.size()), in.total_points);
}

sweep::SweepOptions OptionsOf(const SweepFlags& f, io::Progress* progress, std::int64_t* failures) {
  sweep::SweepOptions o;
  o.jobs = f.jobs;
  o.die_after = f.die_after;
  o.on_point = [progress, failures](const sweep::PointRow& row, std::int64_t finished, std::int64_t to_run) {
    if (row.status != sweep::PointStatus::kDone) ++*failures;
    progress->Update(static_cast<double>(finished) / std::max<std::int64_t>(1, to_run),
                     fmt::format("{}/{} points, {} failed or skipped", finished, to_run, *failures));
  };
  return o;
}

int CommandSweep(const SweepFlags& f) {
  if (f.jobs < 1 || f.jobs > 1024) throw InputError("--jobs", fmt::format("{} is not in [1, 1024]", f.jobs));
  const bool mpi = sweep::LaunchedUnderMpi();
  if (mpi && !sweep::BuiltWithMpi())
    throw InputError("mpirun", "this lco was built without MPI (install libopenmpi-dev and rebuild); run it without mpirun");
  sweep::MpiRanks ranks;
  if (mpi) ranks = sweep::InitMpi();
  std::optional<sweep::SweepSpec> spec;
  try {
    spec = sweep::ReadSweepSpec(f.spec);
  } catch (const InputError&) {
    if (ranks.rank == 0) throw;  // The one line, from rank 0; the other ranks end without a word.
    return 2;
  }
  io::Progress progress(fmt::format("sweep {}", spec->name));
  std::int64_t failures = 0;
  const sweep::SweepOptions options = OptionsOf(f, &progress, &failures);
  if (ranks.rank != 0) {
    sweep::RunSweepMpiWorker(*spec, options);
    return 0;
  }
  try {
    const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
    const bool existed = std::filesystem::exists(sweep::StorePath(out.path()));
    sweep::SweepStore store = sweep::SweepStore::OpenForSpec(out.path(), *spec);
    if (existed && !f.resume)
      std::cerr << fmt::format("lco sweep: {} holds {} points of this spec: resuming\n", f.out, store.Count());
    const sweep::SweepRunSummary run =
        mpi ? sweep::RunSweepMpiRoot(*spec, store, options) : sweep::RunSweep(*spec, store, options);
    progress.Done(fmt::format("{} points in {:.1f} s ({:.3g} points/s, {} workers)", run.computed, run.wall_seconds,
                              run.wall_seconds > 0 ? run.computed / run.wall_seconds : 0.0, run.workers));
    const sweep::ReportInput in = ReportInputOf(store);
    Report(out.path(), in, &run, !f.no_plots);
    std::cout << fmt::format("lco sweep {}: {}\n", spec->name, Counts(in));
    std::cout << "  results in " << f.out << "/ (sweep.db, summary.json, report.html)\n";
    return run.failed + run.skipped > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    if (!mpi) throw;
    std::cerr << "lco: " << e.what() << "\n";  // Then every rank ends (the workers wait for work).
    sweep::AbortMpi(2);
  }
}

int CommandStatus(const std::string& dir) {
  const sweep::SweepStore store = sweep::SweepStore::OpenExisting(dir);
  const sweep::ReportInput in = ReportInputOf(store);
  std::cout << fmt::format("sweep {} ({}): {}\n", in.name, in.analysis, Counts(in));
  return 0;
}

int CommandExport(const std::string& dir, const std::string& format, const std::string& output) {
  if (format != "csv" && format != "json") throw InputError("--format", fmt::format("\"{}\" is not csv or json", format));
  const sweep::SweepStore store = sweep::SweepStore::OpenExisting(dir);
  const sweep::ReportInput in = ReportInputOf(store);
  if (output.empty()) {
    io::WriteSweepExport(std::cout, in, format);
    return 0;
  }
  AtomicOutputFile file(output);
  io::WriteSweepExport(file.stream(), in, format);
  file.Commit();
  return 0;
}

}  // namespace

void AddSweepCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<SweepFlags>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Batch sweep of a case over parameter grids and Monte Carlo samples (SPEC.toml) into a "
               "transactional store, threads or MPI: sweep.db, summary.json, report.html");
  cmd->add_option("spec", f->spec, "Sweep spec (TOML with [sweep])");
  cmd->add_option("--jobs", f->jobs, "Compute threads (per MPI rank; default 1)");
  cmd->add_flag("--resume", f->resume, "Continue a sweep in --out (rerunning the same command does too)");
  cmd->add_flag("--no-plots", f->no_plots, "Skip the PNG plots of the report");
  cmd->add_option("--out", f->out, "Output folder (the store and the report)");
  cmd->add_option("--die-after-points", f->die_after, "Testing: end abruptly after N stored points")->group("");
  auto dir = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("csv");
  auto output = std::make_shared<std::string>();
  CLI::App* exp = cmd->add_subcommand("export", "One row per point of a sweep's store: index, factors, outputs, status");
  exp->add_option("dir", *dir, "The sweep's --out folder")->required();
  exp->add_option("--format", *format, "csv | json (default csv)");
  exp->add_option("--output", *output, "Write to this file (default: standard output)");
  exp->callback([=]() { *exit_code = CommandExport(*dir, *format, *output); });
  CLI::App* st = cmd->add_subcommand("status", "Points done, failed, skipped and remaining of a sweep's store");
  st->add_option("dir", *dir, "The sweep's --out folder")->required();
  st->callback([=]() { *exit_code = CommandStatus(*dir); });
  cmd->callback([f, cmd, exit_code]() {
    if (!cmd->get_subcommands().empty()) return;
    if (f->spec.empty()) throw InputError("lco sweep", "expected SPEC.toml (or export DIR, status DIR)");
    if (f->out.empty()) throw InputError("--out", "required: the output folder of the sweep");
    *exit_code = CommandSweep(*f);
  });
}

}  // namespace lcokit::cli
