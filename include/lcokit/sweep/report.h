// The statistics of a sweep (summary.json): the distribution of the LCO onset (fold) and flutter
// (Hopf) speeds, the amplitude envelope against velocity (median and 5-95 % bands), each
// requirement's pass rate with a confidence interval, the worst points with their inputs, and
// the sensitivity of the key outputs to each factor (Spearman rank correlation over the points).
// io/sweep_output.h writes it with report.html and the plots.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lcokit/sweep/point.h"

namespace lcokit::sweep {

struct ReportInput {
  std::string name;                      // The sweep's name (the spec file's stem).
  std::string analysis;                  // "branch", "simulate" or "couple".
  std::vector<std::string> factor_keys;  // The inputs' keys, in the spec's order.
  std::vector<Requirement> requirements;
  std::vector<PointRow> rows;            // The finished points (done, failed, skipped), any order.
  std::int64_t total_points = 0;         // The spec's.
  // This run's throughput (0: not measured, e.g. `lco sweep status`).
  double wall_seconds = 0.0;
  std::int64_t points_this_run = 0;
  int workers = 0;
};

// The key outputs of an analysis, whose distributions, worst points and sensitivities are
// reported: branch: fold_velocity_m_s, hopf_velocity_m_s, max_pitch_amplitude_rad,
// max_plunge_amplitude_m; simulate and couple: pitch_amplitude_rad, plunge_amplitude_m,
// frequency_hz.
std::vector<std::string> KeyOutputs(const std::string& analysis);

// summary.json. Only done points enter a statistic (failed and skipped points are counted and
// their messages listed, never used as numbers); an output that is null in a done point is
// counted as empty. Its members:
//  - "counts": total, done, failed, skipped, remaining (= total - rows);
//  - "throughput": wall_seconds, points, workers, points_per_second of this run (null when
//    wall_seconds is 0);
//  - "outputs": per key output present in a done point: n (finite numbers), empty (nulls),
//    mean, std (sample, n - 1; null below 2), min, max, q05, q50, q95 (Quantile), and
//    "histogram": {"edges": [k + 1], "counts": [k]} of k = ceil(sqrt(n)) (at most 50)
//    equal bins over [min, max], the last bin closed;
//  - "envelope" (null unless done points carry outputs.envelope): on the velocity grid of the
//    first such point (points on another grid are counted in points_off_grid), per velocity
//    the number and fraction of the points with a stable LCO there (a pitch amplitude that is
//    not null) and q05, q50, q95 of the pitch and plunge amplitudes over them (null where none);
//  - "requirements": per requirement in the spec's order: judged, pass, fail, empty (judged
//    points whose output was empty), pass_rate and "interval_95" (WilsonInterval) over the
//    judged points (null when none), failing_points (the first 20 indices);
//  - "worst_points": {"output", "order", "points": the 10 lowest fold_velocity_m_s (branch) or
//    the 10 largest pitch_amplitude_rad (simulate, couple), each {index, value, inputs,
//    outputs: the key outputs}};
//  - "sensitivity": {OUTPUT: [{factor, rho (SpearmanRho, null when undefined), n}] in the
//    factors' order} over the done points that have both the output and the factor;
//  - "failures": {failed, skipped, distinct, "messages": the first 10 distinct (status,
//    message) in index order, each with its count and first index}.
// Throws std::invalid_argument for an unknown analysis, and (from Judge) for a done point
// without a required output.
nlohmann::json SweepSummary(const ReportInput& input);

// The p-quantile (0 <= p <= 1) of sorted values by linear interpolation between order
// statistics (Hyndman & Fan type 7, R's default): h = (n - 1) p, x[floor h] + (h - floor h)
// (x[floor h + 1] - x[floor h]). `sorted` must be non-empty and ascending.
double Quantile(const std::vector<double>& sorted, double p);

// The Wilson score interval (Wilson 1927; Agresti & Coull 1998) for a proportion of
// `successes` in `n` trials: (p + z^2/2n -+ z sqrt(p(1 - p)/n + z^2/4n^2)) / (1 + z^2/n),
// p = successes / n; z = 1.96 for 95 %. n must be > 0.
struct Interval {
  double lower = 0.0, upper = 0.0;
};
Interval WilsonInterval(std::int64_t successes, std::int64_t n, double z = 1.959963984540054);

// Ranks 1..n of `v`, ties given the average of the ranks they span.
std::vector<double> AverageRanks(const std::vector<double>& v);

// Spearman's rank correlation of paired samples: Pearson's correlation of their average ranks
// (exact with ties). Empty when there are fewer than 2 pairs or either sample does not vary.
std::optional<double> SpearmanRho(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace lcokit::sweep
