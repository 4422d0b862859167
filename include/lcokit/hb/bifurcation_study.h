// The bifurcation study of an aeroelastic family over a parameter range, as `lco branch` runs
// it and as sweeps and spot checks call it:
//  1. the equilibrium branch with its eigenvalues, Hopf points and static divergence
//     (FollowEquilibria);
//  2. the branch of cycles born at each Hopf point (FollowCyclesFromHopf);
//  3. branches with no Hopf point in the range: `seeds` time-marched releases from the top of
//     the range down, each LCO not already on a found branch seeding a branch followed both
//     ways (FollowCycles);
//  4. optionally, `check_marching` stable points (clear of folds) time-marched from the
//     harmonic-balance orbit until perturbations have fallen by 1e-4, and compared.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "lcokit/coupling/aeroelastic_system.h"
#include "lcokit/hb/branch.h"
#include "lcokit/march/integrator.h"
#include "lcokit/march/lco_analysis.h"

namespace lcokit::hb {

// A branch seed from a time-marched release from rest at (h0, alpha0).
struct ReleaseSeedOptions {
  double h0 = 0.0, alpha0 = 0.2;  // Release, m and rad.
  double t_end = 30.0;            // Record, s.
  // Loose tolerances: a seed only has to land in Newton's basin.
  march::IntegratorOptions integrator = [] {
    march::IntegratorOptions o;
    o.relative_tolerance = 1e-7;
    o.absolute_tolerance = 1e-9;
    return o;
  }();
  // kSettledLco: the last cycle of a record analysed as an LCO (march::AnalyzeLco); no seed
  // unless the verdict is an LCO. kLastPeriod: the last period between upward mean crossings of
  // pitch, for a short record whose unsettled rest Newton corrects (LastPeriodOfTrajectory).
  enum class Period { kSettledLco, kLastPeriod };
  Period period = Period::kSettledLco;
  int samples = 256;  // Per period.
  // A short, loose release and its last period (128 samples, rtol 1e-5, atol 1e-7, 128 Hz):
  // the cheapest seed Newton still converges from on the NATA branch (studies/perf).
  static ReleaseSeedOptions ShortLastPeriod(double t_end);
};

struct ReleaseSeed {
  bool ok = false;     // A seed was found.
  PeriodSamples seed;
  march::LcoAnalysis lco;  // The record's analysis (kSettledLco).
};

ReleaseSeed SeedFromRelease(const coupling::AeroelasticSystem& system,
                            const ReleaseSeedOptions& options);

struct BifurcationStudyOptions {
  double from = 0.0, to = 1.0;  // The parameter range (from < to).
  int harmonics = 0;            // Harmonics kept; 0: adaptive (BranchOptions).
  int time_samples = 0;         // AFT samples per period; 0: adaptive.
  int check_marching = 0;       // Stable branch points checked by time marching.
  int seeds = 3;                // Marched seeds tried for branches without a Hopf point.
  double seed_h0 = 0.0;         // Release of the seed runs from rest: plunge, m,
  double seed_alpha0 = 0.2;     // pitch, rad (large: the LCO's basin is bounded by the
                                // unstable inner cycle),
  double seed_t_end = 30.0;     // and their length, s.
  // Pitch amplitude (rad) beyond which a branch ends: Table-1-like stiffness fits fail beyond.
  double max_amplitude = 0.6;
  // Progress: the fraction of the range reached and the parameter value as text.
  std::function<void(double fraction, const std::string& detail)> progress;
  // Throws InputError naming the option ("--from/--to", "--harmonics", "--samples",
  // "--check-marching", "--seeds", "--seed-t-end").
  void Validate() const;
};

struct MarchingCheck {
  double lambda = 0.0;
  double hb_pitch = 0.0, hb_plunge = 0.0, hb_frequency_hz = 0.0;  // Harmonic balance.
  std::string verdict;  // Of the marched run (march::Verdict as text).
  double march_pitch = 0.0, march_plunge = 0.0, march_frequency_hz = 0.0;
};

struct BifurcationSummary {
  EquilibriumBranch equilibria;
  std::vector<CycleBranch> branches;
  std::vector<std::string> seed_log;  // One line per seed run: what it found.
  std::vector<MarchingCheck> checks;
  bool complete = true;  // No branch lost (and the equilibria followed to the end).
  // Non-empty when a solver failed (the equilibrium could not be solved, non-finite
  // eigenvalues): then nothing after it was computed, and the study has no result.
  std::string failure;
  double seconds_equilibria = 0.0, seconds_cycles = 0.0, seconds_seed_marching = 0.0;
  double seconds_total = 0.0;
  bool equilibrium_stable_everywhere() const;
};

BifurcationSummary RunBifurcationStudy(const coupling::AeroelasticFamily& family,
                                       const BifurcationStudyOptions& options);

// The continuation options the study follows its branches with (over [from, to]).
BranchOptions BranchOptionsOf(const BifurcationStudyOptions& options);

}  // namespace lcokit::hb
