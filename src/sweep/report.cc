#include "lcokit/sweep/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "lcokit/core/error.h"

namespace lcokit::sweep {
namespace {

using nlohmann::json;

constexpr std::size_t kFailingIndices = 20;  // Failing points listed per requirement.
constexpr std::size_t kWorstPoints = 10;
constexpr std::size_t kFailureMessages = 10;  // Distinct failure messages listed.
constexpr int kMaxBins = 50;

// `obj[key]` when it is a finite number.
std::optional<double> FiniteNumber(const json& obj, const std::string& key) {
  if (!obj.is_object()) return std::nullopt;
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<double> FiniteNumber(const json& v) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) return std::nullopt;
  return v.get<double>();
}

json OrNull(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json Histogram(const std::vector<double>& sorted) {
  const double lo = sorted.front(), hi = sorted.back();
  const int n = static_cast<int>(sorted.size());
  const int k = hi > lo ? std::clamp(static_cast<int>(std::ceil(std::sqrt(n))), 1, kMaxBins) : 1;
  std::vector<double> edges(k + 1);
  for (int i = 0; i <= k; ++i) edges[i] = i == k ? hi : lo + (hi - lo) * i / k;
  std::vector<std::int64_t> counts(k, 0);
  for (double v : sorted) {
    const int b = hi > lo ? static_cast<int>(std::floor((v - lo) * k / (hi - lo))) : 0;
    ++counts[std::clamp(b, 0, k - 1)];
  }
  return {{"edges", edges}, {"counts", counts}};
}

// n, mean, std, quantiles and histogram of finite values (any order); `empty` nulls beside.
json Distribution(std::vector<double> v, std::int64_t empty) {
  std::sort(v.begin(), v.end());
  json j = {{"n", v.size()}, {"empty", empty}};
  if (v.empty()) {
    for (const char* k : {"mean", "std", "min", "max", "q05", "q50", "q95", "histogram"})
      j[k] = nullptr;
    return j;
  }
  const double n = static_cast<double>(v.size());
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  j["mean"] = mean;
  j["std"] = v.size() >= 2 ? json(std::sqrt(ss / (n - 1))) : json(nullptr);
  j["min"] = v.front();
  j["max"] = v.back();
  j["q05"] = Quantile(v, 0.05);
  j["q50"] = Quantile(v, 0.50);
  j["q95"] = Quantile(v, 0.95);
  j["histogram"] = Histogram(v);
  return j;
}

// The distribution of `name` over the done points, or null if no done point has it.
json OutputDistribution(const std::vector<const PointRow*>& done, const std::string& name) {
  std::vector<double> values;
  std::int64_t empty = 0;
  bool present = false;
  for (const PointRow* p : done) {
    if (!p->outputs.is_object() || !p->outputs.contains(name)) continue;
    present = true;
    if (const auto v = FiniteNumber(p->outputs, name)) {
      values.push_back(*v);
    } else if (p->outputs[name].is_null()) {
      ++empty;
    }
  }
  return present ? Distribution(std::move(values), empty) : json(nullptr);
}

// The q05, q50, q95 of `values` per velocity (null where empty).
json Bands(std::vector<std::vector<double>> values) {
  json q05 = json::array(), q50 = json::array(), q95 = json::array();
  for (auto& v : values) {
    std::sort(v.begin(), v.end());
    q05.push_back(v.empty() ? json(nullptr) : json(Quantile(v, 0.05)));
    q50.push_back(v.empty() ? json(nullptr) : json(Quantile(v, 0.50)));
    q95.push_back(v.empty() ? json(nullptr) : json(Quantile(v, 0.95)));
  }
  return {{"q05", q05}, {"q50", q50}, {"q95", q95}};
}

// The velocity grid of an envelope, empty if it is not one (arrays of equal length).
std::vector<double> EnvelopeGrid(const json& e) {
  if (!e.is_object()) return {};
  const auto vel = e.find("velocity_m_s"), pitch = e.find("pitch_amplitude_rad"),
             plunge = e.find("plunge_amplitude_m");
  if (vel == e.end() || pitch == e.end() || plunge == e.end() || !vel->is_array() ||
      !pitch->is_array() || !plunge->is_array() || pitch->size() != vel->size() ||
      plunge->size() != vel->size())
    return {};
  std::vector<double> grid;
  for (const auto& v : *vel) {
    const auto x = FiniteNumber(v);
    if (!x) return {};
    grid.push_back(*x);
  }
  return grid;
}

bool SameGrid(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > 1e-9 * std::max(1.0, std::abs(a[i]))) return false;
  }
  return true;
}

json EnvelopeSummary(const std::vector<const PointRow*>& done) {
  std::vector<double> grid;
  std::int64_t points = 0, off_grid = 0;
  std::vector<std::vector<double>> pitch, plunge;
  for (const PointRow* p : done) {
    if (!p->outputs.is_object() || !p->outputs.contains("envelope")) continue;
    const json& e = p->outputs["envelope"];
    const std::vector<double> g = EnvelopeGrid(e);
    if (grid.empty() && !g.empty()) {
      grid = g;
      pitch.resize(grid.size());
      plunge.resize(grid.size());
    }
    if (g.empty() || !SameGrid(grid, g)) {
      ++off_grid;
      continue;
    }
    ++points;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (const auto a = FiniteNumber(e["pitch_amplitude_rad"][i])) pitch[i].push_back(*a);
      if (const auto h = FiniteNumber(e["plunge_amplitude_m"][i])) plunge[i].push_back(*h);
    }
  }
  if (points == 0 && off_grid == 0) return nullptr;
  json count = json::array(), fraction = json::array();
  for (const auto& v : pitch) {
    count.push_back(v.size());
    fraction.push_back(static_cast<double>(v.size()) / static_cast<double>(points));
  }
  return {{"velocity_m_s", grid},
          {"points", points},
          {"points_off_grid", off_grid},
          {"stable_lco_points", count},
          {"stable_lco_fraction", fraction},
          {"pitch_amplitude_rad", Bands(std::move(pitch))},
          {"plunge_amplitude_m", Bands(std::move(plunge))}};
}

json RequirementSummary(const Requirement& r, const std::vector<const PointRow*>& rows) {
  std::int64_t pass = 0, fail = 0, empty = 0;
  std::vector<std::int64_t> failing;
  for (const PointRow* p : rows) {
    const Verdict v = Judge(r, *p);
    if (v == Verdict::kNotJudged) continue;
    if (p->outputs.at(r.output).is_null()) ++empty;
    if (v == Verdict::kPass) {
      ++pass;
    } else {
      ++fail;
      if (failing.size() < kFailingIndices) failing.push_back(p->index);
    }
  }
  const std::int64_t judged = pass + fail;
  json interval = nullptr;
  if (judged > 0) {
    const Interval w = WilsonInterval(pass, judged);
    interval = {w.lower, w.upper};
  }
  return {{"name", r.name},
          {"output", r.output},
          {"min", OrNull(r.min)},
          {"max", OrNull(r.max)},
          {"pass_when_empty", r.pass_when_empty},
          {"judged", judged},
          {"pass", pass},
          {"fail", fail},
          {"empty", empty},
          {"pass_rate", judged > 0 ? json(static_cast<double>(pass) / judged) : json(nullptr)},
          {"interval_95", interval},
          {"failing_points", failing}};
}

json KeyOutputValues(const PointRow& p, const std::vector<std::string>& keys) {
  json j = json::object();
  for (const auto& k : keys) j[k] = OrNull(FiniteNumber(p.outputs, k));
  return j;
}

json WorstPoints(const std::string& analysis, const std::vector<const PointRow*>& done) {
  const bool branch = analysis == "branch";
  const std::string output = branch ? "fold_velocity_m_s" : "pitch_amplitude_rad";
  std::vector<std::pair<double, const PointRow*>> ranked;
  for (const PointRow* p : done) {
    if (const auto v = FiniteNumber(p->outputs, output)) ranked.emplace_back(*v, p);
  }
  std::sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return branch ? a.first < b.first : a.first > b.first;
    return a.second->index < b.second->index;
  });
  const std::vector<std::string> keys = KeyOutputs(analysis);
  json points = json::array();
  for (std::size_t i = 0; i < std::min(kWorstPoints, ranked.size()); ++i) {
    const PointRow& p = *ranked[i].second;
    points.push_back({{"index", p.index},
                      {"value", ranked[i].first},
                      {"inputs", p.inputs},
                      {"outputs", KeyOutputValues(p, keys)}});
  }
  return {{"output", output}, {"order", branch ? "lowest" : "largest"}, {"points", points}};
}

json Sensitivity(const std::vector<const PointRow*>& done, const std::vector<std::string>& factors,
                 const std::vector<std::string>& outputs) {
  json j = json::object();
  for (const auto& out : outputs) {
    json per_factor = json::array();
    for (const auto& f : factors) {
      std::vector<double> x, y;
      for (const PointRow* p : done) {
        const auto xv = FiniteNumber(p->inputs, f);
        const auto yv = FiniteNumber(p->outputs, out);
        if (xv && yv) {
          x.push_back(*xv);
          y.push_back(*yv);
        }
      }
      per_factor.push_back({{"factor", f}, {"rho", OrNull(SpearmanRho(x, y))}, {"n", x.size()}});
    }
    j[out] = per_factor;
  }
  return j;
}

json Failures(const std::vector<const PointRow*>& rows) {
  struct Group {
    PointStatus status;
    std::string message;
    std::int64_t count, first_index;
  };
  std::vector<Group> groups;  // In the order of their first point.
  std::map<std::pair<PointStatus, std::string>, std::size_t> position;
  std::int64_t failed = 0, skipped = 0;
  for (const PointRow* p : rows) {
    if (p->status == PointStatus::kDone) continue;
    ++(p->status == PointStatus::kFailed ? failed : skipped);
    const auto [it, added] = position.emplace(std::make_pair(p->status, p->message), groups.size());
    if (added) {
      groups.push_back({p->status, p->message, 1, p->index});
    } else {
      ++groups[it->second].count;
    }
  }
  json messages = json::array();
  for (std::size_t i = 0; i < std::min(kFailureMessages, groups.size()); ++i) {
    messages.push_back({{"status", ToString(groups[i].status)},
                        {"message", groups[i].message},
                        {"count", groups[i].count},
                        {"first_index", groups[i].first_index}});
  }
  return {{"failed", failed},
          {"skipped", skipped},
          {"distinct", groups.size()},
          {"messages", messages}};
}

}  // namespace

std::vector<std::string> KeyOutputs(const std::string& analysis) {
  if (analysis == "branch")
    return {"fold_velocity_m_s", "hopf_velocity_m_s", "max_pitch_amplitude_rad",
            "max_plunge_amplitude_m"};
  if (analysis == "simulate" || analysis == "couple")
    return {"pitch_amplitude_rad", "plunge_amplitude_m", "frequency_hz"};
  throw std::invalid_argument(
      fmt::format("analysis \"{}\" is not one of branch, simulate, couple", analysis));
}

double Quantile(const std::vector<double>& sorted, double p) {
  LCOKIT_CHECK(!sorted.empty() && p >= 0.0 && p <= 1.0);
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

Interval WilsonInterval(std::int64_t successes, std::int64_t n, double z) {
  LCOKIT_CHECK(n > 0 && successes >= 0 && successes <= n);
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double center = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  // The bounds are 0 and 1 exactly at 0 and n successes (rounding would leave 1e-19).
  return {successes == 0 ? 0.0 : std::max(0.0, center - half),
          successes == n ? 1.0 : std::min(1.0, center + half)};
}

std::vector<double> AverageRanks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> ranks(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;  // Average of ranks i+1..j+1.
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

std::optional<double> SpearmanRho(const std::vector<double>& x, const std::vector<double>& y) {
  LCOKIT_CHECK(x.size() == y.size());
  if (x.size() < 2) return std::nullopt;
  const std::vector<double> rx = AverageRanks(x), ry = AverageRanks(y);
  // Both rank vectors have the mean (n + 1) / 2.
  const double mean = 0.5 * (static_cast<double>(x.size()) + 1.0);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx == 0.0 || syy == 0.0) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

json SweepSummary(const ReportInput& in) {
  const std::vector<std::string> keys = KeyOutputs(in.analysis);
  std::vector<const PointRow*> rows;
  for (const auto& r : in.rows) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const PointRow* a, const PointRow* b) { return a->index < b->index; });
  std::vector<const PointRow*> done;
  for (const PointRow* p : rows) {
    if (p->status == PointStatus::kDone) done.push_back(p);
  }
  const std::int64_t n_rows = static_cast<std::int64_t>(rows.size());
  const std::int64_t n_done = static_cast<std::int64_t>(done.size());
  const std::int64_t n_failed = std::count_if(rows.begin(), rows.end(), [](const PointRow* p) {
    return p->status == PointStatus::kFailed;
  });
  json counts = {{"total", in.total_points},
                 {"done", n_done},
                 {"failed", n_failed},
                 {"skipped", n_rows - n_done - n_failed},
                 {"remaining", in.total_points - n_rows}};
  json throughput = nullptr;
  if (in.wall_seconds > 0.0) {
    throughput = {{"wall_seconds", in.wall_seconds},
                  {"points", in.points_this_run},
                  {"workers", in.workers},
                  {"points_per_second", static_cast<double>(in.points_this_run) / in.wall_seconds}};
  }
  json outputs = json::object();
  std::vector<std::string> present;
  for (const auto& k : keys) {
    json d = OutputDistribution(done, k);
    if (d.is_null()) continue;
    outputs[k] = std::move(d);
    present.push_back(k);
  }
  json requirements = json::array();
  for (const auto& r : in.requirements) requirements.push_back(RequirementSummary(r, rows));
  return {{"name", in.name},
          {"analysis", in.analysis},
          {"factors", in.factor_keys},
          {"counts", counts},
          {"throughput", throughput},
          {"outputs", outputs},
          {"envelope", EnvelopeSummary(done)},
          {"requirements", requirements},
          {"worst_points", WorstPoints(in.analysis, done)},
          {"sensitivity", Sensitivity(done, in.factor_keys, present)},
          {"failures", Failures(rows)}};
}

}  // namespace lcokit::sweep
