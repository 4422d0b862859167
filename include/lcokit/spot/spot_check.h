// High-fidelity spot checks of a bifurcation diagram (lco spot-check): coupled runs started on
// the predicted cycle at the branch points that matter, instead of a release transient at each.
//
//  1. The branch folder of `lco branch` is read (branch.json: the case file, every value of the
//     case as run, the study's options) and its study is run again (seconds); a study that does
//     not give the folder's folds again is refused (the case or lcokit changed since).
//  2. The points: the folds (with, for each, a hysteresis pair: fold - offset, where the cycle
//     must decay, and fold + offset, where it must persist), the largest stable amplitude in the
//     range, the ends of the stable branch, or given velocities (the stable cycle there). An
//     unstable cycle cannot be confirmed by marching (it repels): asking for one is an InputError.
//  3. At each point, the cycle by harmonic balance at that velocity (Newton from the nearest
//     branch point); the coupled run (march::RunCoupled, the flow model as lco couple's --model)
//     first *prescribes* the cycle's motion for `lead_in_cycles` periods from the settled flow
//     at its phase 0, so that the flow is brought onto the periodic motion, then releases the
//     structure from the cycle's state into the strongly coupled run, and runs until the cycle
//     has settled (the pitch peaks of the last three cycles change by less than
//     `settle_tolerance` per cycle, after at least `min_cycles`) or decays (a decay check), or
//     `max_cycles` after the release. It is measured as
//     lco couple measures (march::AnalyzeLco) over the record after the release.
//  4. Each check passes when its pitch and plunge amplitudes are within `tolerance_amplitude`
//     (relative) and its frequency within `tolerance_frequency` of the prediction; a decay check
//     when the motion decays (growth per cycle below -settle_tolerance, or verdict decaying).
// Each check is independent (its own folder, checkpoint and result): a failed one does not stop
// the others; with `resume` a check with a result is not run again, and one with a checkpoint
// continues from it bit for bit.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lcokit/config/case.h"
#include "lcokit/coupling/partitioned.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/march/coupled_run.h"

namespace lcokit::spot {

// A branch folder's study, run again.
struct BranchRun {
  std::filesystem::path dir;
  config::Case c;                          // The case as the branch ran it.
  std::string case_text, case_source;      // Its file, as read.
  std::vector<config::Override> overrides;  // Every value of branch.json's case_values.
  hb::BifurcationStudyOptions study;
  hb::BifurcationSummary summary;
};
// InputError (one line, naming DIR/branch.json) for a folder without branch.json, a branch not in
// flow.velocity, a branch.json of an lcokit before spot checks (no case_values), or a study that
// does not reproduce the folder's folds.
BranchRun LoadBranch(const std::filesystem::path& dir);

// One period of a cycle of the structure: h, alpha (and their rates and accelerations) at any t
// from a Fourier series (the harmonic-balance cycle's own harmonics), t = 0 at the pitch peak.
class Cycle {
 public:
  Cycle() = default;
  // From n x M equispaced samples over one period of the system's states (the first two: h,
  // alpha), keeping `harmonics` harmonics.
  Cycle(const Eigen::MatrixXd& samples, double omega, int harmonics);
  coupling::InterfaceMotion At(double t) const;
  double omega() const { return omega_; }
  double period() const { return 2.0 * M_PI / omega_; }
  double pitch_amplitude() const { return pitch_amplitude_; }
  double plunge_amplitude() const { return plunge_amplitude_; }

 private:
  double omega_ = 0.0;
  Eigen::Vector2d mean_ = Eigen::Vector2d::Zero();
  Eigen::MatrixXd cos_, sin_;  // 2 x H.
  double pitch_amplitude_ = 0.0, plunge_amplitude_ = 0.0;
};

enum class CheckKind {
  kPersist,  // The cycle must persist and match the prediction.
  kDecay,    // Below a fold: started on the fold's cycle, the motion must decay.
};

struct CheckPoint {
  std::string name;   // "fold-1", "fold-1-below", "fold-1-above", "max-amplitude", "end-10", "at-18"
  std::string label;  // For the report: "fold (16.447 m/s)", ...
  double velocity = 0.0;
  CheckKind kind = CheckKind::kPersist;
  Cycle cycle;        // The start (and for kPersist the prediction).
  double predicted_pitch = 0.0, predicted_plunge = 0.0, predicted_frequency_hz = 0.0;
};

struct SpotCheckOptions {
  std::vector<std::string> points;  // fold, max-amplitude, ends.
  std::vector<double> at;           // Velocities (m/s) on the stable branch.
  // With `at`: the cycle there whose pitch amplitude is nearest this (rad) instead of the largest
  // stable one; 0: not used. An unstable one is an InputError: marching cannot confirm it.
  double at_amplitude = 0.0;
  double fold_offset = 0.5;         // m/s, the hysteresis pair of a fold.
  std::string model = "sa";         // lco couple's --model.
  double lead_in_cycles = 2.0;
  // Cycles after the release: at least min_cycles (the LCO analysis needs min_cycles - 1 settled
  // ones), at most max_cycles.
  int min_cycles = 5, max_cycles = 16;
  double settle_tolerance = 2e-3;       // Relative change of the pitch peak per cycle.
  double tolerance_amplitude = 0.02, tolerance_frequency = 0.01;
  int jobs = 1;
  bool resume = false;
  std::filesystem::path out;  // Each check in out/NAME/.
  int stop_after = 0;         // Testing: end the process abruptly after this step of a check.
  std::function<void(const std::string& line)> log;
  // Progress over all checks: the fraction and a detail.
  std::function<void(double fraction, const std::string& detail)> progress;
  // After each check's run, its folder's files (the coupled run's history, summary, plots).
  std::function<void(const CheckPoint& point, const config::Case& c, const march::CoupledRunSummary& run)> on_run;
  void Validate() const;  // InputError naming the flag.
};

// The points asked for, with their cycles. InputError for a velocity outside the branch's range
// or without a stable cycle (an unstable one cannot be confirmed by marching: a decay check below
// a fold is what tests it), for a fold asked of a branch without one.
std::vector<CheckPoint> PickPoints(const BranchRun& branch, const SpotCheckOptions& options);

struct CheckResult {
  CheckPoint point;
  std::string status;   // "pass", "fail", "failed" (the run failed: message), "diverged".
  std::string message;
  std::string verdict;  // Of the record after the release (march::Verdict as text).
  double pitch = 0.0, plunge = 0.0, frequency_hz = 0.0, growth_per_cycle = 0.0;
  double pitch_spread = 0.0;  // Half the range of the last three cycles' pitch amplitudes.
  int cycles_after_release = 0;
  double pitch_error = 0.0, plunge_error = 0.0, frequency_error = 0.0;  // Relative, kPersist.
  double seconds = 0.0;  // Wall time of the run.
  int steps = 0, lead_in_steps = 0;
  bool from_resume = false;  // Read from the check's result file (--resume).
};

// A check's result as its check.json holds it (and spot_checks.json lists it): name, label, kind,
// velocity, predicted, status, message, verdict, measured, relative_error, seconds, steps,
// lead_in_steps.
nlohmann::json CheckResultJson(const CheckResult& r);

// Runs every check (`jobs` at a time). Never throws for a check that fails; throws InputError only
// for what the options' Validate and a check's checkpoint (resume) reject.
std::vector<CheckResult> RunSpotChecks(const BranchRun& branch, const std::vector<CheckPoint>& points,
                                       const SpotCheckOptions& options);

}  // namespace lcokit::spot
