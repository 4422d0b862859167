// A coupled run: the structure and a flow module (the embedded RANS solver, or an analytic
// model) advanced together every physical step, strongly coupled (coupling/partitioned.h), from
// a release at rest in the running tunnel, as `lco couple` runs it and as spot checks call it.
// The record is analysed as a marched response (lco simulate's LCO analysis).
//
// Checkpoints (core/checkpoint_file.h) hold the coupling's state and the record so far; a run
// resumed from one continues bit for bit.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lcokit/core/checkpoint_file.h"
#include "lcokit/coupling/partitioned.h"
#include "lcokit/march/history.h"
#include "lcokit/march/simulate.h"

namespace lcokit::march {

// Per coupled step (coupling.csv): sub-iterations, the predictor's and the accepted interface
// residual, whether the step converged, inner flow iterations, the accepted loads' coefficients.
struct CouplingLog {
  std::vector<std::int32_t> subiterations, inner_iterations, converged, inner_converged;
  std::vector<double> first_residual, residual, cl, cd, cm;
  void Add(const coupling::CoupledStepRecord& r);
  std::size_t size() const { return residual.size(); }
};

struct CoupledRunOptions {
  coupling::CouplingOptions coupling;  // Its dt is the physical step.
  int steps = 0;                       // Physical steps.
  Eigen::Vector4d y0 = Eigen::Vector4d::Zero();  // Release (h, alpha, h', alpha').
  // Checkpoints as ForcedRunOptions (cfd/forced_run.h).
  std::filesystem::path checkpoint;
  checkpoint::Fingerprint fingerprint;
  bool resume = false;
  int checkpoint_every = 50;
  std::function<void(double fraction, const std::string& detail)> progress;
  std::function<void(const std::string& line)> log;
  // At each checkpoint, before it is written: the record so far (e.g. to rewrite the files).
  std::function<void(const History& history, const CouplingLog& log)> on_checkpoint;
  int stop_after = 0;  // Testing: std::_Exit(3) after this step, as a kill would.
  // A lead-in (spot checks): for the first `prescribed_steps` steps the section follows
  // `prescribed(t)` (h, alpha, their rates and accelerations at t) and the flow is advanced with
  // it; then the structure is released from where the motion left it. y0 should be
  // prescribed(0) at rest in the settled flow: the release state of the flow's initial solve.
  std::function<coupling::InterfaceMotion(double t)> prescribed;
  int prescribed_steps = 0;
  // Ends the run early (after the step it is called for) when it returns true: given the record
  // so far (e.g. a spot check whose cycle has settled). The analysis then covers what was run.
  std::function<bool(const History& history)> stop_when;
};

struct CoupledRunSummary {
  SimulationResult result;  // History, LCO analysis, and the integration's counters.
  CouplingLog log;
  bool initial_diverged = false;  // The flow could not be settled at the release.
  std::string initial_message;    // The settled flow's message.
  int resumed_at_step = 0;        // 0: not resumed.
  bool already_finished = false;  // Resumed from the checkpoint of a finished run.
  double flow_seconds = 0.0, grid_seconds = 0.0, structure_seconds = 0.0, wall_seconds = 0.0;
  // Over the steps: sub-iterations (total, max), steps not converged to the tolerance, inner
  // iterations (total) and steps whose inner iterations did not converge, the largest residual.
  int subiterations_total = 0, subiterations_max = 0, steps_not_converged = 0;
  int inner_total = 0, steps_inner_not_converged = 0;
  double residual_max = 0.0;
};

CoupledRunSummary RunCoupled(const structure::NataStructure& structure,
                             std::unique_ptr<coupling::FlowModule> flow,
                             const CoupledRunOptions& options);
// With options.resume: the InputError RunCoupled would throw for the checkpoint (missing, of
// another run, corrupted), before any work; nothing otherwise.
void CheckResumable(const CoupledRunOptions& options);

}  // namespace lcokit::march
