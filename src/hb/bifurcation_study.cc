#include "lcokit/hb/bifurcation_study.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "lcokit/core/error.h"
#include "lcokit/march/history.h"
#include "lcokit/march/integrator.h"
#include "lcokit/march/lco_analysis.h"
#include "lcokit/march/simulate.h"

namespace lcokit::hb {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}


// Whether the marched LCO (pitch amplitude `pitch` at `lambda`) lies on a branch found already.
bool OnBranch(const std::vector<CycleBranch>& branches, double lambda, double pitch) {
  for (const auto& b : branches) {
    for (std::size_t i = 1; i < b.points.size(); ++i) {
      const auto& p0 = b.points[i - 1];
      const auto& p1 = b.points[i];
      if ((p0.lambda - lambda) * (p1.lambda - lambda) <= 0.0 && p0.lambda != p1.lambda) {
        const double w = (lambda - p0.lambda) / (p1.lambda - p0.lambda);
        const double a = p0.amplitude[1] + w * (p1.amplitude[1] - p0.amplitude[1]);
        if (std::abs(a - pitch) < 0.01 * pitch) return true;
      }
    }
  }
  return false;
}

MarchingCheck CheckByMarching(const coupling::AeroelasticFamily& family, const CycleBranch& branch,
                              const CyclePoint& p) {
  Options o;
  o.harmonics = branch.harmonics;
  o.time_samples = branch.time_samples;
  HarmonicBalance hbp(family, o);
  const Eigen::VectorXd y0 = hbp.Evaluate(p.x, 1).col(0);
  const coupling::AeroelasticSystem s = family.MemberAt(p.lambda);
  march::IntegratorOptions io;
  io.relative_tolerance = 1e-10;
  io.absolute_tolerance = 1e-12;
  // Long enough for the slowest decaying perturbation to fall by 1e-4 (near a fold the second
  // multiplier approaches 1), between 60 and 2000 periods.
  const double mu = std::clamp(p.floquet.max_modulus, 1e-12, 0.9999);
  const double periods = std::clamp(std::log(1e-4) / std::log(mu), 60.0, 2000.0);
  const march::SimulationResult r = march::Simulate(s, y0, periods * 2.0 * M_PI / p.omega, io);
  return {p.lambda,
          p.amplitude[1],
          p.amplitude[0],
          p.omega / (2 * M_PI),
          march::ToString(r.lco.verdict),
          r.lco.pitch_amplitude,
          r.lco.plunge_amplitude,
          r.lco.frequency_hz};
}

}  // namespace

ReleaseSeedOptions ReleaseSeedOptions::ShortLastPeriod(double t_end) {
  ReleaseSeedOptions o;
  o.t_end = t_end;
  o.integrator.relative_tolerance = 1e-5;
  o.integrator.absolute_tolerance = 1e-7;
  o.integrator.output_interval = 1.0 / 128.0;
  o.period = Period::kLastPeriod;
  o.samples = 128;
  return o;
}

ReleaseSeed SeedFromRelease(const coupling::AeroelasticSystem& s, const ReleaseSeedOptions& o) {
  march::Trajectory tr;
  const march::IntegratorSummary is =
      march::Integrate(s, 0.0, o.t_end, s.ReleaseState(o.h0, o.alpha0), o.integrator, &tr);
  ReleaseSeed out;
  if (o.period == ReleaseSeedOptions::Period::kLastPeriod) {
    try {
      out.seed = LastPeriodOfTrajectory(tr.t, tr.y, 1, o.samples);
      out.ok = true;
    } catch (const std::invalid_argument&) {
      out.ok = false;
    }
    return out;
  }
  out.lco = march::AnalyzeLco(march::MakeHistory(s, tr),
                              is.termination == march::Termination::kDiverged);
  if (out.lco.verdict != march::Verdict::kLco) return out;
  out.seed = PeriodFromTrajectory(tr.t, tr.y, out.lco.cycles.back().t_start,
                                  out.lco.cycles.back().period, o.samples);
  out.ok = true;
  return out;
}

void BifurcationStudyOptions::Validate() const {
  if (!(to > from) || !std::isfinite(from) || !std::isfinite(to))
    throw InputError("--from/--to", fmt::format("{} .. {}: need from < to", from, to));
  if (harmonics < 0 || harmonics > 60)
    throw InputError("--harmonics", fmt::format("{}: must be 0 (adaptive) or 1..60", harmonics));
  // Harmonic balance needs N >= 2 H + 1 samples per period; with adaptive harmonics H is at least
  // BranchOptions::min_harmonics (3) and grows while N allows.
  const int h_min = harmonics > 0 ? harmonics : BranchOptions{}.min_harmonics;
  if (time_samples != 0 && (time_samples < 2 * h_min + 1 || time_samples > 65536))
    throw InputError("--samples",
                     fmt::format("{}: must be 0 (adaptive) or in [2 H + 1, 65536] = [{}, 65536] "
                                 "(H = {} harmonics{})",
                                 time_samples, 2 * h_min + 1, h_min, harmonics > 0 ? "" : ", the adaptive minimum"));
  if (check_marching < 0) throw InputError("--check-marching", "must be >= 0");
  if (seeds < 0 || seeds > 1000) throw InputError("--seeds", fmt::format("{} is not in 0..1000", seeds));
  if (!(seed_t_end > 0.0) || !std::isfinite(seed_t_end))
    throw InputError("--seed-t-end", fmt::format("{} s must be positive", seed_t_end));
}

BranchOptions BranchOptionsOf(const BifurcationStudyOptions& o) {
  BranchOptions bo;
  bo.lambda_min = o.from;
  bo.lambda_max = o.to;
  bo.harmonics = o.harmonics;
  bo.time_samples = o.time_samples;
  bo.phase_state = 1;
  bo.max_amplitude = o.max_amplitude;
  const double range = o.to - o.from;
  bo.continuation.initial_step = 0.01 * range;
  bo.continuation.max_step = 0.04 * range;
  bo.continuation.min_step = 1e-7 * range;
  bo.continuation.max_points = 2000;
  return bo;
}

bool BifurcationSummary::equilibrium_stable_everywhere() const {
  return std::all_of(equilibria.points.begin(), equilibria.points.end(),
                     [](const auto& p) { return p.stable; });
}

BifurcationSummary RunBifurcationStudy(const coupling::AeroelasticFamily& family,
                                       const BifurcationStudyOptions& options) {
  options.Validate();
  const auto start = Clock::now();
  BranchOptions bo = BranchOptionsOf(options);
  const double range = options.to - options.from;
  const std::string parameter = family.parameter_name();
  if (options.progress) {
    bo.progress = [&](double lambda) {
      options.progress(std::clamp((lambda - options.from) / range, 0.0, 1.0),
                       fmt::format("{} = {:.4g}", parameter, lambda));
    };
  }
  BifurcationSummary out;

  // 1. Equilibria and Hopf points.
  const auto t_eq = Clock::now();
  out.equilibria = FollowEquilibria(family, Eigen::VectorXd::Zero(family.size()), bo);
  out.seconds_equilibria = Seconds(t_eq);
  // A solver failure is no result (never "the equilibrium loses stability").
  const continuation::Summary& es = out.equilibria.summary;
  if (es.termination == continuation::Termination::kStartFailed) {
    out.failure = fmt::format("the equilibrium at {} = {:g} could not be solved: {}", parameter,
                              options.from, es.message);
  }
  for (const EquilibriumPoint& p : out.equilibria.points) {
    if (out.failure.empty() && !std::isfinite(p.max_real_part))
      out.failure = fmt::format("the eigenvalues of the equilibrium at {} = {:g} are not finite",
                                parameter, p.lambda);
  }
  if (!out.failure.empty()) {
    out.complete = false;
    out.seconds_total = Seconds(start);
    return out;
  }

  // 2. Cycles from each Hopf point.
  const auto t_lco = Clock::now();
  for (const auto& hopf : out.equilibria.hopf)
    out.branches.push_back(FollowCyclesFromHopf(family, hopf, bo));

  // 3. Cycles not born at a Hopf point in the range: seeded from time-marched LCOs.
  for (int k = 0; k < options.seeds; ++k) {
    const double lambda = options.to - range * k / std::max(1, options.seeds);
    const auto t_march = Clock::now();
    ReleaseSeedOptions so;
    so.h0 = options.seed_h0;
    so.alpha0 = options.seed_alpha0;
    so.t_end = options.seed_t_end;
    const ReleaseSeed seed = SeedFromRelease(family.MemberAt(lambda), so);
    const march::LcoAnalysis& lco = seed.lco;
    out.seconds_seed_marching += Seconds(t_march);
    if (!seed.ok) {
      out.seed_log.push_back(fmt::format(
          "{} = {:g}: marched from h0 = {:g} m, alpha0 = {:g} rad: {} ({})", parameter, lambda,
          options.seed_h0, options.seed_alpha0, march::ToString(lco.verdict), lco.message));
      continue;
    }
    const bool covered = OnBranch(out.branches, lambda, lco.pitch_amplitude);
    out.seed_log.push_back(fmt::format("{} = {:g}: marched LCO, pitch {:.4f} rad, {:.3f} Hz{}",
                                       parameter, lambda, lco.pitch_amplitude, lco.frequency_hz,
                                       covered ? " (on a branch already found)" : ": seeds a branch"));
    if (covered) continue;
    out.branches.push_back(FollowCycles(family, seed.seed, lambda, bo));
  }
  out.seconds_cycles = Seconds(t_lco) - out.seconds_seed_marching;

  // 4. Checks by time marching from points on the stable parts of the branches, clear of a
  // fold (where the cycle is only semi-stable and marching from an approximate orbit may fall
  // either way).
  if (options.check_marching > 0) {
    std::vector<std::pair<int, int>> stable;
    for (int b = 0; b < static_cast<int>(out.branches.size()); ++b) {
      for (int i = 0; i < static_cast<int>(out.branches[b].points.size()); ++i) {
        const auto& fl = out.branches[b].points[i].floquet;
        if (fl.stable && fl.max_modulus < 0.98) stable.push_back({b, i});
      }
    }
    const int k_max = options.check_marching;
    for (int k = 0; k < k_max && !stable.empty(); ++k) {
      const auto [b, i] = stable[(stable.size() - 1) * (k_max == 1 ? 0 : k) / std::max(1, k_max - 1)];
      out.checks.push_back(CheckByMarching(family, out.branches[b], out.branches[b].points[i]));
    }
  }
  out.complete = es.termination != continuation::Termination::kStepTooSmall;
  for (const auto& b : out.branches) out.complete = out.complete && b.ok;
  out.seconds_total = Seconds(start);
  return out;
}

}  // namespace lcokit::hb
