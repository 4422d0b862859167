#include "lcokit/cfd/time_mean.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "lcokit/core/error.h"
#include "lcokit/core/fftw_lock.h"

namespace lcokit::cfd {

void TimeMeanOptions::Validate() const {
  if (!(time > 0.0) || !std::isfinite(time))
    throw InputError("cfd.unsteady_time", fmt::format("{} is not a positive time (c/U)", time));
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("cfd.unsteady_time_step",
                     fmt::format("{} is not a positive time step (c/U)", dt));
  if (time / dt > 1e7)
    throw InputError("cfd.unsteady_time_step",
                     fmt::format("{} c/U over {} c/U is more than 1e7 steps", dt, time));
  if (!(transient >= 0.0) || !std::isfinite(transient))
    throw InputError("cfd.unsteady_transient",
                     fmt::format("{} is not a time >= 0 (c/U)", transient));
  if ((time - transient) / dt < 16.0)
    throw InputError("cfd.unsteady_transient",
                     fmt::format("{} c/U of {} leaves fewer than 16 steps of {} c/U to average",
                                 transient, time, dt));
  if (max_inner < 1 || max_inner > 100000)
    throw InputError("cfd.max_inner", fmt::format("{} is not in 1..100000", max_inner));
  if (!(inner_drop > 0.0 && inner_drop < 1.0))
    throw InputError("cfd.inner_drop", fmt::format("{} is not in (0, 1)", inner_drop));
  if (!(settle_tolerance > 0.0) || !std::isfinite(settle_tolerance))
    throw InputError("cfd.unsteady_settle_tolerance",
                     fmt::format("{} is not a positive tolerance", settle_tolerance));
}

std::string ToString(TimeMeanSummary::Status status) {
  switch (status) {
    case TimeMeanSummary::Status::kSettled:
      return "settled";
    case TimeMeanSummary::Status::kNotSettled:
      return "not settled";
    case TimeMeanSummary::Status::kDiverged:
      return "diverged";
  }
  return "?";
}

SampleStatistics ComputeSampleStatistics(const std::vector<double>& x, double period) {
  LCOKIT_CHECK_MSG(x.size() >= 2, "ComputeSampleStatistics: fewer than 2 samples");
  SampleStatistics s;
  const size_t n = x.size(), half = n / 2;
  double sum = 0.0, first = 0.0;
  s.min = s.max = x[0];
  for (size_t k = 0; k < n; ++k) {
    sum += x[k];
    if (k < half) first += x[k];
    s.min = std::min(s.min, x[k]);
    s.max = std::max(s.max, x[k]);
  }
  s.mean = sum / n;
  s.first_half_mean = first / half;
  s.second_half_mean = (sum - first) / (n - half);
  double sq = 0.0;
  for (double v : x) sq += (v - s.mean) * (v - s.mean);
  s.rms = std::sqrt(sq / n);
  const double periods = period > 0.0 ? std::floor(0.5 * n / period) : 0.0;
  if (periods >= 1.0) {
    const size_t m = std::min(half, static_cast<size_t>(std::llround(periods * period)));
    double a = 0.0, b = 0.0;
    for (size_t k = 0; k < m; ++k) {
      a += x[k];
      b += x[n - m + k];
    }
    s.first_half_mean = a / m;
    s.second_half_mean = b / m;
  }
  return s;
}

double DominantFrequency(const std::vector<double>& x, double dt) {
  const int n = static_cast<int>(x.size());
  if (n < 16 || !(dt > 0.0)) return 0.0;
  // Remove the least-squares line (a drifting mean is not a low frequency).
  double st = 0.0, sx = 0.0, stt = 0.0, stx = 0.0;
  for (int k = 0; k < n; ++k) {
    st += k;
    sx += x[k];
    stt += static_cast<double>(k) * k;
    stx += k * x[k];
  }
  const double slope = (n * stx - st * sx) / (n * stt - st * st);
  const double intercept = (sx - slope * st) / n;
  std::vector<double> y(n);
  double power = 0.0;
  for (int k = 0; k < n; ++k) {
    y[k] = x[k] - intercept - slope * k;
    power += y[k] * y[k];
  }
  if (std::sqrt(power / n) < 1e-12) return 0.0;
  int m = 1;
  while (m < 16 * n) m *= 2;
  RealForwardFft fft(m);
  const int bins = fft.bins();
  double* in = fft.input();
  for (int k = 0; k < m; ++k) {
    in[k] = k < n ? y[k] * (0.5 - 0.5 * std::cos(2.0 * M_PI * k / n)) : 0.0;
  }
  fft.Execute();
  std::vector<double> density(bins);
  for (int k = 0; k < bins; ++k) density[k] = fft.Power(k);
  // Bin k is the frequency k / (m dt); at least two cycles in the window of n dt.
  const int lowest = std::max(1, static_cast<int>(std::ceil(2.0 * m / n)));
  int best = -1;
  for (int k = lowest; k + 1 < bins; ++k)
    if (best < 0 || density[k] > density[best]) best = k;
  if (best < 0) return 0.0;
  double position = best;
  const double y0 = density[best - 1], y1 = density[best], y2 = density[best + 1];
  if (y0 > 0.0 && y1 > 0.0 && y2 > 0.0) {
    const double l0 = std::log(y0), l1 = std::log(y1), l2 = std::log(y2);
    const double denom = l0 - 2.0 * l1 + l2;
    if (denom < 0.0) {
      const double delta = 0.5 * (l0 - l2) / denom;
      if (std::abs(delta) <= 1.0) position += delta;
    }
  }
  return position / (m * dt);
}

TimeMeanSummary SolveTimeMean(FlowSolver& solver, const TimeMeanOptions& options,
                              const std::function<void(const PhysicalStepRecord&)>& progress) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  TimeMeanSummary s;
  DualTimeOptions dual;
  dual.dt = options.dt;
  dual.max_inner = options.max_inner;
  dual.inner_drop = options.inner_drop;
  dual.extrapolate = options.extrapolate;
  solver.StartUnsteady(dual);
  const StructuredGrid grid = solver.grid();  // At rest: every step "moves" it to itself.
  const SectionMotion rest;
  const Eigen::Vector2d pivot = solver.conditions().moment_reference;
  const int steps = static_cast<int>(std::llround(options.time / options.dt));
  int total_inner = 0;
  for (int n = 1; n <= steps; ++n) {
    PhysicalStepRecord r = solver.Step(grid, rest, pivot);
    if (!r.diverged && std::max({std::abs(r.loads.cl), std::abs(r.loads.cd),
                                 std::abs(r.loads.cm)}) > 1e3) {
      r.diverged = true;
      r.message = fmt::format(
          "diverged at physical step {} (t = {:.6g}): loads blown up (CL {:.4g}, CD {:.4g})", n,
          r.time, r.loads.cl, r.loads.cd);
    }
    s.history.push_back(r);
    s.steps = n;
    total_inner += r.inner_iterations;
    if (!r.inner_converged) ++s.steps_inner_not_converged;
    if (progress) progress(r);
    if (r.diverged) {
      s.status = TimeMeanSummary::Status::kDiverged;
      s.message = r.message;
      break;
    }
  }
  s.inner_iterations_mean = s.steps > 0 ? static_cast<double>(total_inner) / s.steps : 0.0;
  if (s.status != TimeMeanSummary::Status::kDiverged) {
    std::vector<double> cl, cd, cm;
    Loads sum;
    for (const PhysicalStepRecord& r : s.history) {
      if (r.time <= options.transient + 1e-9 * options.dt) continue;
      cl.push_back(r.loads.cl);
      cd.push_back(r.loads.cd);
      cm.push_back(r.loads.cm);
      sum.cl += r.loads.cl;
      sum.cd += r.loads.cd;
      sum.cm += r.loads.cm;
      sum.cd_pressure += r.loads.cd_pressure;
      sum.cd_friction += r.loads.cd_friction;
      sum.cx += r.loads.cx;
      sum.cy += r.loads.cy;
    }
    s.samples = static_cast<int>(cl.size());
    const double w = 1.0 / s.samples;
    s.mean = {sum.cl * w, sum.cd * w, sum.cm * w, sum.cd_pressure * w,
              sum.cd_friction * w, sum.cx * w, sum.cy * w};
    s.window = s.samples * options.dt;
    s.frequency = DominantFrequency(cl, options.dt);
    const double period = s.frequency > 0.0 ? 1.0 / (s.frequency * options.dt) : 0.0;
    s.cl = ComputeSampleStatistics(cl, period);
    s.cd = ComputeSampleStatistics(cd, period);
    s.cm = ComputeSampleStatistics(cm, period);
    const double drift = std::max({std::abs(s.cl.half_difference()),
                                   std::abs(s.cd.half_difference()),
                                   std::abs(s.cm.half_difference())});
    s.status = drift < options.settle_tolerance ? TimeMeanSummary::Status::kSettled
                                                : TimeMeanSummary::Status::kNotSettled;
    s.message = fmt::format(
        "time mean over {:.4g} c/U after {:.4g}: CL {:.4f} ({:.4f}..{:.4f}), CD {:.5f}, CM {:.4f}, "
        "f c/U {:.4f}; half-window means differ by {:.2g} ({} {:g}); {:.1f} inner iterations per "
        "step, {} of {} steps not inner-converged",
        s.window, options.transient, s.cl.mean, s.cl.min, s.cl.max, s.cd.mean, s.cm.mean,
        s.frequency, drift, s.status == TimeMeanSummary::Status::kSettled ? "settled, below" : "NOT settled, tolerance",
        options.settle_tolerance, s.inner_iterations_mean, s.steps_inner_not_converged, s.steps);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace lcokit::cfd
