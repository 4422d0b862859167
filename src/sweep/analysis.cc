// One point of a sweep: the case, the analysis, the outputs.
#include "lcokit/sweep/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "lcokit/config/setup.h"
#include "lcokit/core/error.h"
#include "lcokit/march/coupled_run.h"
#include "lcokit/march/simulate.h"

namespace lcokit::sweep {
namespace {

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

constexpr int kPlunge = 0, kPitch = 1;  // The structure's states (h, alpha, h', alpha').

nlohmann::json SimulateOutputs(const march::SimulationResult& r, std::string* failure) {
  if (r.failed()) {
    *failure = "the integrator failed: " + r.integration.message;
    return {};
  }
  const march::LcoAnalysis& a = r.lco;
  if (a.verdict == march::Verdict::kDiverging) {
    *failure = "the release diverged: " + (a.message.empty() ? r.integration.message : a.message);
    return {};
  }
  const bool lco = a.verdict == march::Verdict::kLco;
  auto measured = [&](double v) { return lco ? NumberOrNull(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["verdict"] = march::ToString(a.verdict);
  j["lco"] = a.verdict == march::Verdict::kUnsettled ? nlohmann::json(nullptr) : nlohmann::json(lco ? 1 : 0);
  j["pitch_amplitude_rad"] = measured(a.pitch_amplitude);
  j["plunge_amplitude_m"] = measured(a.plunge_amplitude);
  j["pitch_rate_amplitude_rad_s"] = measured(a.pitch_rate_amplitude);
  j["plunge_rate_amplitude_m_s"] = measured(a.plunge_rate_amplitude);
  j["pitch_mean_rad"] = measured(a.pitch_mean);
  j["plunge_mean_m"] = measured(a.plunge_mean);
  j["frequency_hz"] = measured(a.frequency_hz);
  j["frequency_psd_hz"] = measured(a.frequency_psd_hz);
  j["second_harmonic_ratio"] = measured(a.second_harmonic_ratio);
  j["third_harmonic_ratio"] = measured(a.third_harmonic_ratio);
  j["growth_per_cycle"] = NumberOrNull(a.growth_per_cycle);
  j["pitch_peak_rad"] = NumberOrNull(a.pitch_peak);
  j["plunge_peak_m"] = NumberOrNull(a.plunge_peak);
  return j;
}

}  // namespace

nlohmann::json BranchOutputs(const hb::BifurcationSummary& s, double from, double to, int envelope_points) {
  double fold = HUGE_VAL, hopf = HUGE_VAL, stable_min = HUGE_VAL;
  double max_pitch = -1.0, max_plunge = -1.0;
  int folds = 0;
  for (const hb::HopfPoint& h : s.equilibria.hopf) hopf = std::min(hopf, h.lambda);
  std::vector<double> v(envelope_points), pitch(envelope_points, -1.0), plunge(envelope_points, -1.0);
  for (int k = 0; k < envelope_points; ++k) v[k] = from + (to - from) * k / (envelope_points - 1.0);
  for (const hb::CycleBranch& b : s.branches) {
    for (const hb::SpecialPoint& sp : b.special) {
      if (sp.type != "fold") continue;
      ++folds;
      fold = std::min(fold, sp.lambda);
    }
    const auto& p = b.points;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p[i].floquet.stable) continue;
      stable_min = std::min(stable_min, p[i].lambda);
      max_pitch = std::max(max_pitch, p[i].amplitude[kPitch]);
      max_plunge = std::max(max_plunge, p[i].amplitude[kPlunge]);
      // The envelope: the stable segment [i, i + 1] interpolated at the grid's velocities.
      if (i + 1 >= p.size() || !p[i + 1].floquet.stable) continue;
      const double a = std::min(p[i].lambda, p[i + 1].lambda), c = std::max(p[i].lambda, p[i + 1].lambda);
      for (int k = 0; k < envelope_points; ++k) {
        if (v[k] < a || v[k] > c) continue;
        const double w = c > a ? (v[k] - p[i].lambda) / (p[i + 1].lambda - p[i].lambda) : 0.0;
        pitch[k] = std::max(pitch[k], (1 - w) * p[i].amplitude[kPitch] + w * p[i + 1].amplitude[kPitch]);
        plunge[k] = std::max(plunge[k], (1 - w) * p[i].amplitude[kPlunge] + w * p[i + 1].amplitude[kPlunge]);
      }
    }
  }
  auto finite_or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  auto positive_or_null = [](double x) { return x >= 0.0 ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["fold_velocity_m_s"] = finite_or_null(fold);
  j["hopf_velocity_m_s"] = finite_or_null(hopf);
  j["max_pitch_amplitude_rad"] = positive_or_null(max_pitch);
  j["max_plunge_amplitude_m"] = positive_or_null(max_plunge);
  j["stable_lco_min_velocity_m_s"] = finite_or_null(stable_min);
  j["fold_count"] = folds;
  j["equilibrium_stable"] = s.equilibrium_stable_everywhere() ? 1 : 0;
  nlohmann::json e;
  e["velocity_m_s"] = v;
  e["pitch_amplitude_rad"] = nlohmann::json::array();
  e["plunge_amplitude_m"] = nlohmann::json::array();
  for (int k = 0; k < envelope_points; ++k) {
    e["pitch_amplitude_rad"].push_back(positive_or_null(pitch[k]));
    e["plunge_amplitude_m"].push_back(positive_or_null(plunge[k]));
  }
  j["envelope"] = e;
  return j;
}

PointRow RunPoint(const SweepSpec& spec, std::int64_t index) {
  const auto start = std::chrono::steady_clock::now();
  PointRow row;
  row.index = index;
  const PointInputs in = InputsOf(spec, index);
  row.inputs = in.values;
  auto finish = [&](PointStatus status, std::string message) {
    row.status = status;
    row.message = std::move(message);
    if (status != PointStatus::kDone) row.outputs = nlohmann::json::object();
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row;
  };
  config::Case c;
  try {
    c = config::ParseCase(spec.case_text, spec.case_path.string(), in.overrides);
  } catch (const InputError& e) {
    return finish(PointStatus::kSkipped, e.what());
  }
  try {
    std::string failure;
    if (spec.analysis == Analysis::kBranch) {
      const coupling::VelocityFamily family(config::MakeSystem(c));
      const hb::BifurcationSummary s = hb::RunBifurcationStudy(family, spec.branch);
      if (!s.failure.empty()) return finish(PointStatus::kFailed, s.failure);
      if (!s.complete) {
        std::string why = "a branch was lost";
        for (const hb::CycleBranch& b : s.branches) {
          if (!b.ok && !b.messages.empty()) why += ": " + b.messages.back();
        }
        return finish(PointStatus::kFailed, why);
      }
      row.outputs = BranchOutputs(s, spec.branch.from, spec.branch.to, spec.envelope_points);
    } else if (spec.analysis == Analysis::kCouple) {
      config::RequirePositiveVelocity(c, "a coupled run");
      const march::CoupledRunOptions o = config::CoupledRunOptionsOf(c);
      config::CoupledFlow flow = config::MakeCoupledFlow(c, spec.couple_model, o.coupling.dt);
      const march::CoupledRunSummary r = march::RunCoupled(config::MakeStructure(c), std::move(flow.module), o);
      if (r.initial_diverged) return finish(PointStatus::kFailed, "the flow could not be settled at the release");
      row.outputs = SimulateOutputs(r.result, &failure);
      if (!failure.empty()) return finish(PointStatus::kFailed, failure);
    } else {
      const coupling::AeroelasticSystem system = config::MakeSystem(c);
      const march::SimulationResult r = march::Simulate(system, config::ReleaseStateOf(c, system), c.simulation.t_end,
                                                        config::IntegratorOptionsOf(c));
      row.outputs = SimulateOutputs(r, &failure);
      if (!failure.empty()) return finish(PointStatus::kFailed, failure);
    }
  } catch (const InputError& e) {
    return finish(PointStatus::kSkipped, e.what());
  } catch (const std::exception& e) {
    return finish(PointStatus::kFailed, e.what());
  }
  return finish(PointStatus::kDone, "");
}

}  // namespace lcokit::sweep
