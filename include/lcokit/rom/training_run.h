// One training record: the case's section in a prescribed motion at the case's velocity, with a
// flow model, as a dataset (dataset.h):
//  - the embedded RANS solver (sa, sst, ke, laminar, euler): a forced-motion run
//    (cfd/forced_run.h) on the case's grid, checkpointed and resumable;
//  - an analytic model (theodorsen, quasi-steady): its internal states integrated under the
//    motion by CVODE (tolerances 1e-10), the loads with their added-mass part from the motion's
//    accelerations: the ground truth a ROM fit is tested on.
// The record's time step is `dt`; the loads as the flow gives them at every step.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "lcokit/cfd/prescribed_motion.h"
#include "lcokit/config/case.h"
#include "lcokit/core/checkpoint_file.h"
#include "lcokit/march/coupled_run.h"
#include "lcokit/rom/dataset.h"

namespace lcokit::rom {

// sa | sst | ke | laminar | euler (the flow solver) or theodorsen | quasi-steady (analytic).
bool IsAnalyticModel(const std::string& model);
// InputError(where, ...) for a name that is neither.
void CheckModelName(const std::string& model, const std::string& where);

struct TrainingRunOptions {
  std::string model = "sa";  // See above.
  std::shared_ptr<const cfd::PrescribedMotion> motion;
  double duration = 0.0;     // s.
  double dt = 0.0;           // s: the record's and the flow solver's time step.
  nlohmann::json signal;     // The motion's description for the manifest.
  // Checkpoints of a RANS record (empty: none); with `resume` the run continues from it.
  std::filesystem::path checkpoint;
  checkpoint::Fingerprint fingerprint;
  bool resume = false;
  int threads = 0;  // Flow-solver threads; 0: the case's (SolverOptions::threads).
  std::function<void(double fraction, const std::string& detail)> progress;
  std::function<void(const std::string& line)> log;
  int stop_after = 0;  // Testing: std::_Exit(3) after this step (RANS), as a kill would.
  void Validate() const;  // InputError naming the field.
};

struct TrainingRunSummary {
  enum class Status { kComplete, kDiverged };
  Status status = Status::kComplete;
  std::string message;  // A divergence: where.
  DatasetManifest manifest;
  DatasetRecord record;
  double seconds = 0.0;  // Wall time of this process.
};

TrainingRunSummary RunTrainingRecord(const config::Case& c, const TrainingRunOptions& options);

// A coupled run's record (lco spot-check --add-to-training) as a dataset: the motion and loads of
// every step (the structure free; the loads of each step's accepted flow solve; cl and cm from
// them, cd from the coupling log), the manifest of `model` (lco couple's --model). For a fit
// with the evidence that contradicted a model.
Dataset CoupledRunDataset(const config::Case& c, const std::string& model, const march::CoupledRunSummary& s,
                          const nlohmann::json& signal);

// A coupled run's folder read back (lco couple --out, or a point folder of lco spot-check) as the
// dataset CoupledRunDataset makes of it in memory: history.csv (motion, accelerations, loads),
// coupling.csv (cd), summary.json (velocity, time step, flow). `c` is the run's case (its
// section, flow and grid; the velocity is taken from summary.json). The times are i dt of the
// summary's step (history.csv prints them to the microsecond). InputError naming the file and
// the column, row or key.
Dataset ReadCoupledRunDataset(const std::filesystem::path& run, config::Case c);
// The case file summary.json names (what ReadCoupledRunDataset needs when no other is given).
std::filesystem::path CoupledRunCaseFile(const std::filesystem::path& run);

}  // namespace lcokit::rom
