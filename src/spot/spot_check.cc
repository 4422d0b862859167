// Spot checks: the branch again, the points, the cycles, the coupled runs started on them.
#include "lcokit/spot/spot_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "lcokit/config/setup.h"
#include "lcokit/core/atomic_file.h"
#include "lcokit/core/error.h"
#include "lcokit/hb/harmonic_balance.h"
#include "lcokit/march/lco_analysis.h"

namespace lcokit::spot {
namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

constexpr int kPlunge = 0, kPitch = 1;
constexpr int kCycleSamples = 256;

// The cycle of harmonic-balance unknowns x (of `harmonics`, `samples`) as a Cycle.
Cycle CycleOf(const coupling::AeroelasticFamily& family, const Eigen::VectorXd& x, int harmonics, int samples) {
  hb::Options o;
  o.harmonics = harmonics;
  o.time_samples = samples;
  const hb::HarmonicBalance h(family, o);
  return Cycle(h.Evaluate(x, kCycleSamples), h.Frequency(x), harmonics);
}

// The cycle at velocity u on the stable segment [i, i + 1] of branch b: Newton at u from the
// nearer point's cycle (the branch's harmonics and samples).
Cycle CycleAt(const coupling::AeroelasticFamily& family, const hb::BifurcationStudyOptions& study,
              const hb::CycleBranch& b, const hb::CyclePoint& near, double u, std::string* failure) {
  hb::Options o;
  o.harmonics = b.harmonics;
  o.time_samples = b.time_samples;
  const hb::HarmonicBalance h(family, o);
  hb::PeriodSamples seed;
  seed.samples = h.Evaluate(near.x, 2 * b.time_samples);
  seed.omega = h.Frequency(near.x);
  hb::BranchOptions bo = hb::BranchOptionsOf(study);
  bo.harmonics = b.harmonics;
  bo.time_samples = b.time_samples;
  const hb::Discretisation d = hb::ChooseDiscretisation(family, seed, u, bo);
  if (!d.converged) {
    *failure = fmt::format("harmonic balance did not converge at {:g} m/s: {}", u, d.message);
    return Cycle();
  }
  return CycleOf(family, d.x, d.harmonics, d.time_samples);
}

// Pitch peaks (local maxima of alpha) of the record from index `from`: their values.
std::vector<double> PitchPeaks(const march::History& h, std::size_t from) {
  std::vector<double> peaks;
  for (std::size_t i = std::max<std::size_t>(from, 1); i + 1 < h.alpha.size(); ++i) {
    if (h.alpha[i] > h.alpha[i - 1] && h.alpha[i] >= h.alpha[i + 1]) peaks.push_back(h.alpha[i]);
  }
  return peaks;
}

// The record from index `from` on, its time from 0.
march::History Tail(const march::History& h, std::size_t from) {
  march::History t;
  const double t0 = h.t[from];
  for (std::size_t i = from; i < h.t.size(); ++i) {
    t.t.push_back(h.t[i] - t0);
    t.h.push_back(h.h[i]);
    t.alpha.push_back(h.alpha[i]);
    t.hdot.push_back(h.hdot[i]);
    t.alphadot.push_back(h.alphadot[i]);
    t.hddot.push_back(h.hddot[i]);
    t.alphaddot.push_back(h.alphaddot[i]);
    t.lift.push_back(h.lift[i]);
    t.moment.push_back(h.moment[i]);
  }
  return t;
}

CheckResult ResultOf(const CheckPoint& p, const nlohmann::json& j) {
  CheckResult r;
  r.point = p;
  r.status = j.at("status");
  r.message = j.at("message");
  r.verdict = j.at("verdict");
  const nlohmann::json& m = j.at("measured");
  r.pitch = m.at("pitch_amplitude_rad");
  r.plunge = m.at("plunge_amplitude_m");
  r.frequency_hz = m.at("frequency_hz");
  r.growth_per_cycle = m.at("growth_per_cycle");
  r.pitch_spread = m.at("pitch_spread_rad");
  r.cycles_after_release = m.at("cycles_after_release");
  const nlohmann::json& e = j.at("relative_error");
  r.pitch_error = e.at("pitch");
  r.plunge_error = e.at("plunge");
  r.frequency_error = e.at("frequency");
  r.seconds = j.at("seconds");
  r.steps = j.at("steps");
  r.lead_in_steps = j.at("lead_in_steps");
  r.from_resume = true;
  return r;
}

CheckResult RunCheck(const BranchRun& branch, const CheckPoint& p, const SpotCheckOptions& o) {
  CheckResult r;
  r.point = p;
  const std::filesystem::path dir = o.out / p.name;
  const std::filesystem::path result_file = dir / "check.json";
  if (o.resume && std::filesystem::exists(result_file)) {
    try {
      return ResultOf(p, nlohmann::json::parse(ReadAll(result_file)));
    } catch (const std::exception& e) {
      throw InputError(result_file.string(), std::string("not a spot check's result: ") + e.what());
    }
  }
  std::filesystem::create_directories(dir);
  std::vector<config::Override> overrides = branch.overrides;
  overrides.push_back(config::Override::Number("flow.velocity", p.velocity, "the spot check " + p.name));
  overrides.push_back(config::CoupledModelOverride(o.model, "--model"));
  const config::Case c = config::ParseCase(branch.case_text, branch.case_source, overrides);
  march::CoupledRunOptions run = config::CoupledRunOptionsOf(c);
  const double dt = run.coupling.dt;
  const Cycle cycle = p.cycle;
  r.lead_in_steps = static_cast<int>(std::lround(o.lead_in_cycles * cycle.period() / dt));
  run.prescribed_steps = r.lead_in_steps;
  run.prescribed = [cycle](double t) { return cycle.At(t); };
  run.steps = r.lead_in_steps + static_cast<int>(std::ceil((o.max_cycles + 0.5) * cycle.period() / dt));
  const coupling::InterfaceMotion m0 = cycle.At(0.0);
  run.y0 = Eigen::Vector4d(m0.h, m0.alpha, m0.hdot, m0.alphadot);
  run.checkpoint = dir / "checkpoint.bin";
  run.fingerprint = config::CaseFingerprint(c)
                        .Add("spot check", p.name)
                        .Add("model", o.model)
                        .Add("lead_in_steps", r.lead_in_steps)
                        .Add("steps", run.steps)
                        .Add("min_cycles", o.min_cycles)
                        .Add("settle_tolerance", o.settle_tolerance)
                        .Add("cycle_pitch", cycle.pitch_amplitude())
                        .Add("cycle_omega", cycle.omega());
  run.resume = o.resume && std::filesystem::exists(run.checkpoint);
  run.stop_after = o.stop_after;
  // Settled (or, for a decay check, decaying) over the last three pitch peaks after the release.
  const std::size_t release = static_cast<std::size_t>(r.lead_in_steps);
  const int min_cycles = o.min_cycles;
  const double tol = o.settle_tolerance;
  const bool decay = p.kind == CheckKind::kDecay;
  run.stop_when = [release, min_cycles, tol, decay](const march::History& h) {
    const std::size_t n = h.alpha.size();
    if (n < release + 3 || !(h.alpha[n - 2] > h.alpha[n - 3] && h.alpha[n - 2] >= h.alpha[n - 1])) return false;
    const std::vector<double> peaks = PitchPeaks(h, release);
    if (static_cast<int>(peaks.size()) < min_cycles) return false;
    const std::size_t k = peaks.size();
    const double g1 = peaks[k - 1] / peaks[k - 2] - 1.0, g2 = peaks[k - 2] / peaks[k - 3] - 1.0;
    if (decay) return g1 < -tol && g2 < -tol;
    return std::abs(g1) < tol && std::abs(g2) < tol;
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    march::CheckResumable(run);
    config::CoupledFlow flow = config::MakeCoupledFlow(c, o.model, dt);
    const march::CoupledRunSummary s = march::RunCoupled(config::MakeStructure(c), std::move(flow.module), run);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.steps = static_cast<int>(s.log.size());
    if (o.on_run) o.on_run(p, c, s);
    if (s.initial_diverged) {
      r.status = "failed";
      r.message = "the flow could not be settled at the start: " + s.initial_message;
    } else if (s.result.integration.termination == march::Termination::kDiverged) {
      r.status = "diverged";
      r.message = s.result.integration.message;
    } else if (s.result.history.size() <= release + 2) {
      r.status = "failed";
      r.message = "the run ended in the lead-in";
    } else {
      march::LcoAnalysisOptions ao;
      ao.settle_cycles = std::max(3, o.min_cycles - 1);
      const march::History tail = Tail(s.result.history, release);
      const march::LcoAnalysis a = march::AnalyzeLco(tail, false, ao);
      r.verdict = march::ToString(a.verdict);
      // The measurement: the last three cycles after the release (their mean amplitudes and
      // period), and the change of the pitch peaks over the last three.
      const std::vector<march::Cycle>& cy = a.cycles;
      const std::size_t k = std::min<std::size_t>(3, cy.size());
      r.cycles_after_release = static_cast<int>(cy.size());
      const std::vector<double> peaks = PitchPeaks(s.result.history, release);
      double g1 = 0.0, g2 = 0.0;
      if (peaks.size() >= 3) {
        g1 = peaks[peaks.size() - 1] / peaks[peaks.size() - 2] - 1.0;
        g2 = peaks[peaks.size() - 2] / peaks[peaks.size() - 3] - 1.0;
      }
      r.growth_per_cycle = 0.5 * (g1 + g2);
      if (k > 0) {
        double lo = HUGE_VAL, hi = -HUGE_VAL, period = 0.0;
        for (std::size_t i = cy.size() - k; i < cy.size(); ++i) {
          r.pitch += cy[i].pitch_amplitude / k;
          r.plunge += cy[i].plunge_amplitude / k;
          period += cy[i].period / k;
          lo = std::min(lo, cy[i].pitch_amplitude);
          hi = std::max(hi, cy[i].pitch_amplitude);
        }
        r.frequency_hz = 1.0 / period;
        r.pitch_spread = 0.5 * (hi - lo);
      }
      const bool settled = peaks.size() >= 3 && std::abs(g1) < tol && std::abs(g2) < tol;
      if (decay) {
        const bool decays = (g1 < -tol && g2 < -tol) || (peaks.size() >= 2 && peaks.back() < 0.5 * peaks.front()) ||
                            r.pitch < ao.rest_pitch;
        r.status = decays ? "pass" : "fail";
        r.message = decays ? "decays from the fold's cycle, as predicted below the fold"
                           : fmt::format("does not decay (pitch peaks {:+.2e} per cycle): the fold is lower than predicted",
                                         r.growth_per_cycle);
      } else {
        r.pitch_error = r.pitch / p.predicted_pitch - 1.0;
        r.plunge_error = r.plunge / p.predicted_plunge - 1.0;
        r.frequency_error = r.frequency_hz / p.predicted_frequency_hz - 1.0;
        const bool close = std::abs(r.pitch_error) <= o.tolerance_amplitude &&
                           std::abs(r.plunge_error) <= o.tolerance_amplitude &&
                           std::abs(r.frequency_error) <= o.tolerance_frequency;
        r.status = settled && close ? "pass" : "fail";
        r.message = !settled ? fmt::format("the cycle did not settle in {} cycles (pitch peaks {:+.2e} per cycle)",
                                           r.cycles_after_release, r.growth_per_cycle)
                    : close  ? "the cycle persists as predicted"
                             : fmt::format("the cycle differs: pitch {:+.2f} %, plunge {:+.2f} %, frequency {:+.2f} %",
                                           100 * r.pitch_error, 100 * r.plunge_error, 100 * r.frequency_error);
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = e.what();
  }
  WriteFileAtomically(result_file, CheckResultJson(r).dump(2) + "\n");
  return r;
}

}  // namespace

nlohmann::json CheckResultJson(const CheckResult& r) {
  const CheckPoint& p = r.point;
  return {{"name", p.name},
          {"label", p.label},
          {"kind", p.kind == CheckKind::kPersist ? "persist" : "decay"},
          {"velocity_m_s", p.velocity},
          {"predicted", {{"pitch_amplitude_rad", p.predicted_pitch},
                         {"plunge_amplitude_m", p.predicted_plunge},
                         {"frequency_hz", p.predicted_frequency_hz}}},
          {"status", r.status},
          {"message", r.message},
          {"verdict", r.verdict},
          {"measured", {{"pitch_amplitude_rad", r.pitch},
                        {"plunge_amplitude_m", r.plunge},
                        {"frequency_hz", r.frequency_hz},
                        {"growth_per_cycle", r.growth_per_cycle},
                        {"pitch_spread_rad", r.pitch_spread},
                        {"cycles_after_release", r.cycles_after_release}}},
          {"relative_error", {{"pitch", r.pitch_error}, {"plunge", r.plunge_error}, {"frequency", r.frequency_error}}},
          {"seconds", r.seconds},
          {"steps", r.steps},
          {"lead_in_steps", r.lead_in_steps}};
}

Cycle::Cycle(const Eigen::MatrixXd& samples, double omega, int harmonics) : omega_(omega) {
  const int m = static_cast<int>(samples.cols());
  cos_ = Eigen::MatrixXd::Zero(2, harmonics);
  sin_ = Eigen::MatrixXd::Zero(2, harmonics);
  for (int s = 0; s < 2; ++s) {
    mean_[s] = samples.row(s).mean();
    for (int k = 1; k <= harmonics; ++k) {
      double a = 0.0, b = 0.0;
      for (int j = 0; j < m; ++j) {
        const double tau = 2.0 * M_PI * j / m;
        a += samples(s, j) * std::cos(k * tau);
        b += samples(s, j) * std::sin(k * tau);
      }
      cos_(s, k - 1) = 2.0 * a / m;
      sin_(s, k - 1) = 2.0 * b / m;
    }
  }
  pitch_amplitude_ = 0.5 * (samples.row(kPitch).maxCoeff() - samples.row(kPitch).minCoeff());
  plunge_amplitude_ = 0.5 * (samples.row(kPlunge).maxCoeff() - samples.row(kPlunge).minCoeff());
}

coupling::InterfaceMotion Cycle::At(double t) const {
  double y[2] = {mean_[0], mean_[1]}, v[2] = {0, 0}, a[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    for (int k = 1; k <= cos_.cols(); ++k) {
      const double w = k * omega_, c = std::cos(w * t), sn = std::sin(w * t);
      y[s] += cos_(s, k - 1) * c + sin_(s, k - 1) * sn;
      v[s] += w * (-cos_(s, k - 1) * sn + sin_(s, k - 1) * c);
      a[s] += -w * w * (cos_(s, k - 1) * c + sin_(s, k - 1) * sn);
    }
  }
  return {y[kPlunge], y[kPitch], v[kPlunge], v[kPitch], a[kPlunge], a[kPitch]};
}

void SpotCheckOptions::Validate() const {
  for (const std::string& p : points) {
    if (p != "fold" && p != "max-amplitude" && p != "ends")
      throw InputError("--points", fmt::format("\"{}\" is not one of fold, max-amplitude, ends", p));
  }
  if (points.empty() && at.empty()) throw InputError("--points/--at", "no point asked: give --points or --at");
  if (!(fold_offset > 0.0)) throw InputError("--fold-offset", fmt::format("{} m/s must be > 0", fold_offset));
  if (!(lead_in_cycles >= 0.5 && lead_in_cycles <= 20))
    throw InputError("--lead-in-cycles", fmt::format("{} is not in [0.5, 20]", lead_in_cycles));
  if (min_cycles < 4 || max_cycles < min_cycles || max_cycles > 1000)
    throw InputError("--cycles", fmt::format("{} is not in [{}, 1000]", max_cycles, std::max(4, min_cycles)));
  if (!(tolerance_amplitude > 0.0)) throw InputError("--tolerance-amplitude", fmt::format("{} must be > 0", tolerance_amplitude));
  if (!(tolerance_frequency > 0.0)) throw InputError("--tolerance-frequency", fmt::format("{} must be > 0", tolerance_frequency));
  if (at_amplitude < 0.0 || !std::isfinite(at_amplitude))
    throw InputError("--at-amplitude", fmt::format("{} rad must be >= 0", at_amplitude));
  if (jobs < 1 || jobs > 64) throw InputError("--jobs", fmt::format("{} is not in [1, 64]", jobs));
  config::CoupledModelOverride(model, "--model");
}

BranchRun LoadBranch(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "branch.json";
  if (!std::filesystem::exists(file))
    throw InputError(dir.string(), "no branch.json: not the --out folder of lco branch");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadAll(file));
  } catch (const std::exception& e) {
    throw InputError(file.string(), std::string("not JSON: ") + e.what());
  }
  if (j.value("parameter", "") != "flow.velocity")
    throw InputError(file.string() + ":parameter",
                     fmt::format("\"{}\": spot checks need a branch in the velocity (flow.velocity)", j.value("parameter", "")));
  if (!j.contains("case_values") || !j.contains("study"))
    throw InputError(file.string(), "has no case_values or study (written by an lcokit before spot checks): run lco branch again");
  BranchRun b;
  b.dir = dir;
  b.case_source = j.at("case").get<std::string>();
  if (!std::filesystem::exists(b.case_source))
    throw InputError(file.string() + ":case", fmt::format("the case file {} is not there (run from the folder lco branch ran in)", b.case_source));
  b.case_text = ReadAll(b.case_source);
  // The branch's flags (--set, --aero, ...): the values that differ from the case file's own.
  std::map<std::string, std::string> base;
  for (const auto& [key, value] : config::ResolvedValues(config::ParseCase(b.case_text, b.case_source))) base[key] = value;
  const nlohmann::json& values = j.at("case_values");
  for (const auto& [key, value] : values.items()) {
    if (base.count(key) && base[key] == value.get<std::string>()) continue;
    // Derived entries (a ROM file's checksum) are not keys: they are checked below.
    if (key.size() > 14 && key.compare(key.size() - 14, 14, ".file_checksum") == 0) continue;
    b.overrides.emplace_back(key + "=" + value.get<std::string>(), file.string() + ":case_values " + key);
  }
  b.c = config::ParseCase(b.case_text, b.case_source, b.overrides);
  for (const auto& [key, value] : config::ResolvedValues(b.c)) {
    if (!values.contains(key) || values[key].get<std::string>() != value)
      throw InputError(file.string() + ":case_values " + key,
                       fmt::format("the case {} now gives {} = {}, the branch was run with {}: the case changed since; "
                                   "run lco branch again",
                                   b.case_source, key, value, values.contains(key) ? values[key].dump() : "no value"));
  }
  const nlohmann::json& s = j.at("study");
  b.study.from = j.at("range")[0];
  b.study.to = j.at("range")[1];
  b.study.harmonics = s.at("harmonics");
  b.study.time_samples = s.at("samples");
  b.study.check_marching = 0;  // Not needed for the cycles.
  b.study.seeds = s.at("seeds");
  b.study.seed_h0 = s.at("seed_h0");
  b.study.seed_alpha0 = s.at("seed_alpha0");
  b.study.seed_t_end = s.at("seed_t_end");
  b.study.max_amplitude = s.at("max_amplitude");
  const coupling::VelocityFamily family(config::MakeSystem(b.c));
  b.summary = hb::RunBifurcationStudy(family, b.study);
  if (!b.summary.failure.empty()) throw InputError(file.string(), "the branch's study fails when run again: " + b.summary.failure);
  std::vector<double> folds, again;
  for (const auto& f : j.at("folds")) folds.push_back(f.at("parameter"));
  for (const auto& br : b.summary.branches)
    for (const auto& sp : br.special)
      if (sp.type == "fold") again.push_back(sp.lambda);
  std::sort(folds.begin(), folds.end());
  std::sort(again.begin(), again.end());
  bool same = folds.size() == again.size();
  for (std::size_t i = 0; same && i < folds.size(); ++i) same = std::abs(folds[i] - again[i]) <= 1e-6 * (1.0 + std::abs(folds[i]));
  if (!same)
    throw InputError(file.string(), fmt::format("its study run again gives {} folds ({}) where the folder has {} ({}): "
                                                "the case or lcokit changed since; run lco branch again",
                                                again.size(), again.empty() ? "" : fmt::format("{:.6g}", again[0]),
                                                folds.size(), folds.empty() ? "" : fmt::format("{:.6g}", folds[0])));
  return b;
}

std::vector<CheckPoint> PickPoints(const BranchRun& b, const SpotCheckOptions& o) {
  o.Validate();
  const coupling::VelocityFamily family(config::MakeSystem(b.c));
  std::vector<CheckPoint> out;
  auto add_point = [&](const std::string& name, const std::string& label, const hb::CycleBranch& br,
                       const hb::CyclePoint& pt) {
    CheckPoint p;
    p.name = name;
    p.label = label;
    p.velocity = pt.lambda;
    p.cycle = CycleOf(family, pt.x, br.harmonics, br.time_samples);
    p.predicted_pitch = pt.amplitude[kPitch];
    p.predicted_plunge = pt.amplitude[kPlunge];
    p.predicted_frequency_hz = pt.omega / (2.0 * M_PI);
    out.push_back(p);
  };
  // The stable cycle at u with the largest pitch amplitude (or, with `amplitude` > 0, the cycle
  // whose pitch amplitude is nearest it, which must be stable): its branch and segment.
  auto stable_at = [&](double u, const std::string& name, const std::string& label, double amplitude_asked = 0.0) -> bool {
    const hb::CycleBranch* best = nullptr;
    const hb::CyclePoint* near = nullptr;
    double best_score = -HUGE_VAL;
    bool best_stable = true;
    for (const auto& br : b.summary.branches) {
      for (std::size_t i = 0; i + 1 < br.points.size(); ++i) {
        const auto &p0 = br.points[i], &p1 = br.points[i + 1];
        const bool stable = p0.floquet.stable && p1.floquet.stable;
        if (!stable && amplitude_asked <= 0.0) continue;
        if (u < std::min(p0.lambda, p1.lambda) || u > std::max(p0.lambda, p1.lambda)) continue;
        const double w = p1.lambda != p0.lambda ? (u - p0.lambda) / (p1.lambda - p0.lambda) : 0.0;
        const double amplitude = (1 - w) * p0.amplitude[kPitch] + w * p1.amplitude[kPitch];
        const double score = amplitude_asked > 0.0 ? -std::abs(amplitude - amplitude_asked) : amplitude;
        if (score > best_score) {
          best_score = score;
          best = &br;
          best_stable = stable;
          near = std::abs(p0.lambda - u) <= std::abs(p1.lambda - u) ? &p0 : &p1;
        }
      }
    }
    if (best == nullptr) return false;
    if (!best_stable)
      throw InputError("--at-amplitude",
                       fmt::format("the cycle of pitch amplitude {:.4f} rad at {:g} m/s is unstable: marching cannot "
                                   "confirm an unstable cycle (it repels every start, to the stable cycle or to rest); "
                                   "what checks it instead is the decay below the fold (--points fold) and the stable "
                                   "cycle at {:g} m/s (without --at-amplitude)",
                                   near->amplitude[kPitch], u, u));
    std::string failure;
    CheckPoint p;
    p.name = name;
    p.label = label;
    p.velocity = u;
    p.cycle = CycleAt(family, b.study, *best, *near, u, &failure);
    if (!failure.empty()) throw InputError(name, failure);
    p.predicted_pitch = p.cycle.pitch_amplitude();
    p.predicted_plunge = p.cycle.plunge_amplitude();
    p.predicted_frequency_hz = p.cycle.omega() / (2.0 * M_PI);
    out.push_back(p);
    return true;
  };
  for (const std::string& what : o.points) {
    if (what == "fold") {
      int k = 0;
      for (const auto& br : b.summary.branches) {
        for (const auto& sp : br.special) {
          if (sp.type != "fold") continue;
          ++k;
          // The fold's cycle: the branch point nearest it.
          const hb::CyclePoint* near = &br.points.front();
          for (const auto& pt : br.points)
            if (std::abs(pt.lambda - sp.lambda) < std::abs(near->lambda - sp.lambda)) near = &pt;
          CheckPoint below;
          below.name = fmt::format("fold-{}-below", k);
          below.label = fmt::format("below fold {} ({:.3f} - {:g} m/s): must decay", k, sp.lambda, o.fold_offset);
          below.velocity = sp.lambda - o.fold_offset;
          below.kind = CheckKind::kDecay;
          below.cycle = CycleOf(family, near->x, br.harmonics, br.time_samples);
          below.predicted_pitch = near->amplitude[kPitch];
          below.predicted_plunge = near->amplitude[kPlunge];
          below.predicted_frequency_hz = near->omega / (2.0 * M_PI);
          if (below.velocity > 0.0) out.push_back(below);
          const double above = sp.lambda + o.fold_offset;
          if (!stable_at(above, fmt::format("fold-{}-above", k),
                         fmt::format("above fold {} ({:.3f} + {:g} m/s): must persist", k, sp.lambda, o.fold_offset)))
            throw InputError("--points fold", fmt::format("no stable cycle at {:.3f} m/s, {:g} m/s above the fold at {:.3f}: "
                                                          "use a smaller --fold-offset", above, o.fold_offset, sp.lambda));
        }
      }
      if (k == 0) throw InputError("--points fold", "the branch has no fold in its range");
    } else {
      std::vector<std::pair<const hb::CycleBranch*, const hb::CyclePoint*>> stable;
      for (const auto& br : b.summary.branches)
        for (const auto& pt : br.points)
          if (pt.floquet.stable) stable.emplace_back(&br, &pt);
      if (stable.empty()) throw InputError("--points " + what, "the branch has no stable cycle");
      if (what == "max-amplitude") {
        auto m = std::max_element(stable.begin(), stable.end(), [](const auto& a, const auto& c) {
          return a.second->amplitude[kPitch] < c.second->amplitude[kPitch];
        });
        add_point("max-amplitude", fmt::format("largest stable amplitude ({:.3f} m/s)", m->second->lambda), *m->first,
                  *m->second);
      } else {
        auto lo = std::min_element(stable.begin(), stable.end(),
                                   [](const auto& a, const auto& c) { return a.second->lambda < c.second->lambda; });
        auto hi = std::max_element(stable.begin(), stable.end(),
                                   [](const auto& a, const auto& c) { return a.second->lambda < c.second->lambda; });
        add_point("end-low", fmt::format("lowest stable point ({:.3f} m/s)", lo->second->lambda), *lo->first, *lo->second);
        add_point("end-high", fmt::format("highest stable point ({:.3f} m/s)", hi->second->lambda), *hi->first, *hi->second);
      }
    }
  }
  for (double u : o.at) {
    if (!(u >= b.study.from && u <= b.study.to))
      throw InputError("--at", fmt::format("{:g} m/s is outside the branch's range [{:g}, {:g}]", u, b.study.from, b.study.to));
    if (!stable_at(u, fmt::format("at-{:g}", u), fmt::format("at {:g} m/s", u), o.at_amplitude)) {
      bool unstable = false;
      for (const auto& br : b.summary.branches)
        for (std::size_t i = 0; i + 1 < br.points.size(); ++i)
          unstable = unstable || (u >= std::min(br.points[i].lambda, br.points[i + 1].lambda) &&
                                  u <= std::max(br.points[i].lambda, br.points[i + 1].lambda));
      throw InputError("--at", unstable ? fmt::format("{:g} m/s has only an unstable cycle, which marching cannot confirm "
                                                      "(it repels any start); --points fold checks it through the "
                                                      "decay below the fold",
                                                      u)
                                        : fmt::format("{:g} m/s has no cycle on the branch", u));
    }
  }
  return out;
}

std::vector<CheckResult> RunSpotChecks(const BranchRun& branch, const std::vector<CheckPoint>& points,
                                       const SpotCheckOptions& o) {
  o.Validate();
  std::vector<CheckResult> results(points.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto work = [&] {
    while (true) {
      const std::size_t i = next++;
      if (i >= points.size()) return;
      try {
        results[i] = RunCheck(branch, points[i], o);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        continue;
      }
      const int done = ++finished;
      std::lock_guard<std::mutex> lock(mutex);
      if (o.progress)
        o.progress(static_cast<double>(done) / points.size(),
                   fmt::format("{}: {} ({})", points[i].name, results[i].status, results[i].message));
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::min<int>(o.jobs, static_cast<int>(points.size())); ++t) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace lcokit::spot
