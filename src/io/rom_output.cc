#include "lcokit/io/rom_output.h"

#include <fmt/format.h>

#include <complex>
#include <filesystem>
#include <fstream>

#include "lcokit/core/atomic_file.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"
#include "lcokit/rom/excitation.h"

namespace lcokit::io {
namespace {

// "; separation lag X" (of CL) and "; separation lag of cm Y", those there are; `sign` -1 for
// poles.
std::string SeparationLags(const aero::RomParameters& p, double sign) {
  std::string s;
  if (p.has_phi_cl()) s += fmt::format("; separation lag {:.4g}", sign * p.lambda_phi);
  if (p.has_phi_cm()) s += fmt::format("; separation lag of cm {:.4g}", sign * p.lambda_phi_cm);
  return s;
}


namespace fs = std::filesystem;

double Deg(const std::complex<double>& z) { return std::arg(z) * 180.0 / M_PI; }

nlohmann::json ResponseJson(const aero::FrequencyPoint& f) {
  return {{"k", f.k},
          {"cl_pitch_gain_per_rad", std::abs(f.cl_pitch)}, {"cl_pitch_phase_deg", Deg(f.cl_pitch)},
          {"cm_pitch_gain_per_rad", std::abs(f.cm_pitch)}, {"cm_pitch_phase_deg", Deg(f.cm_pitch)},
          {"cl_plunge_gain", std::abs(f.cl_plunge)},       {"cl_plunge_phase_deg", Deg(f.cl_plunge)},
          {"cm_plunge_gain", std::abs(f.cm_plunge)},       {"cm_plunge_phase_deg", Deg(f.cm_plunge)}};
}

// predictions/NAME.csv and plots/NAME.png of one record.
void WritePrediction(const OutputFolder& out, const rom::RomPrediction& p, bool plots) {
  fs::create_directories(out.path() / "predictions");
  std::string csv = "t_s,alpha_rad,h_over_b,cl_data,cl_model,cm_data,cm_model\n";
  for (std::size_t k = 0; k < p.t.size(); ++k)
    csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", p.t[k], p.alpha[k], p.h[k] / p.semichord,
                       p.cl_data[k], p.cl_model[k], p.cm_data[k], p.cm_model[k]);
  WriteFileAtomically(out.path() / "predictions" / (p.name + ".csv"), csv);
  if (!plots) return;
  fs::create_directories(out.path() / "plots");
  std::string g = fmt::format("set output '@plots/{}.png@'\n", p.name);
  g += fmt::format(
      "set multiplot layout 3,1 title '{} at {:g} m/s: NRMSE c_l {:.2f} %, c_m {:.2f} %' noenhanced\n",
      p.name, p.velocity, 100 * p.nrmse_cl, 100 * p.nrmse_cm);
  g += fmt::format("set lmargin 12\nset object 1 rect from {},graph 0 to {},graph 1 fc rgb '#fff0d0' fs solid behind\n",
                   p.worst_t0, p.worst_t1);
  const std::string f = "'predictions/" + p.name + ".csv' skip 1";
  g += "set ylabel '{/Symbol a} (rad), h/b'\nplot " + f + " using 1:2 w l lw 1.5 t '{/Symbol a}', " + f + " using 1:3 w l lw 1.5 t 'h/b'\n";
  g += "set ylabel 'c_l'\nplot " + f + " using 1:4 w l lw 2 lc rgb '#444444' t 'data', " + f +
       " using 1:5 w l lw 1.5 lc rgb '#d62728' t 'ROM'\n";
  g += "set xlabel 't (s); shaded: the worst tenth'\nset ylabel 'c_m (elastic axis)'\nplot " + f +
       " using 1:6 w l lw 2 lc rgb '#444444' t 'data', " + f + " using 1:7 w l lw 1.5 lc rgb '#9467bd' t 'ROM'\n";
  g += "unset multiplot\n";
  RunGnuplot(out.path(), g, {"plots/" + p.name + ".png"});
}

nlohmann::json PredictionJson(const rom::RomPrediction& p, const RomPassMarks& m) {
  return {{"name", p.name},
          {"dir", p.dir},
          {"velocity_m_s", p.velocity},
          {"nrmse_cl", p.nrmse_cl},
          {"nrmse_cm", p.nrmse_cm},
          {"passed", p.nrmse_cl <= m.max_nrmse_cl && p.nrmse_cm <= m.max_nrmse_cm},
          {"worst_segment", {{"t0_s", p.worst_t0}, {"t1_s", p.worst_t1}, {"nrmse_cl", p.worst_nrmse_cl},
                             {"nrmse_cm", p.worst_nrmse_cm}}},
          {"outside_envelope", p.envelope.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.envelope)}};
}

void WriteFrequencyResponse(const OutputFolder& out, const aero::RomFile& rom,
                            const std::vector<rom::Dataset>& records, bool plots) {
  const double a = rom.section.elastic_axis;
  std::string csv =
      "k,rom_cl_pitch_gain,rom_cl_pitch_phase_deg,rom_cm_pitch_gain,rom_cm_pitch_phase_deg,rom_cl_plunge_gain,"
      "rom_cl_plunge_phase_deg,th_cl_pitch_gain,th_cl_pitch_phase_deg,th_cm_pitch_gain,th_cm_pitch_phase_deg,"
      "th_cl_plunge_gain,th_cl_plunge_phase_deg\n";
  const double k_hi = std::max(0.6, 1.2 * rom.envelope.k_max);
  for (int i = 0; i <= 300; ++i) {
    const double k = 0.005 + (k_hi - 0.005) * i / 300.0;
    const aero::FrequencyPoint r = aero::FrequencyResponse(rom.parameters, a, k);
    const aero::FrequencyPoint t = aero::TheodorsenFrequencyResponse(a, k);
    csv += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", k,
                       std::abs(r.cl_pitch), Deg(r.cl_pitch), std::abs(r.cm_pitch), Deg(r.cm_pitch),
                       std::abs(r.cl_plunge), Deg(r.cl_plunge), std::abs(t.cl_pitch), Deg(t.cl_pitch),
                       std::abs(t.cm_pitch), Deg(t.cm_pitch), std::abs(t.cl_plunge), Deg(t.cl_plunge));
  }
  WriteFileAtomically(out.path() / "frequency_response.csv", csv);
  std::string mp = "record,velocity_m_s,k,cl_pitch_gain,cl_pitch_phase_deg,cm_pitch_gain,cm_pitch_phase_deg\n";
  std::string mh = "record,velocity_m_s,k,cl_plunge_gain,cl_plunge_phase_deg\n";
  for (const rom::Dataset& d : records) {
    bool pitch = false;
    for (const rom::MeasuredResponse& m : rom::MeasuredFrequencyResponse(d, &pitch)) {
      if (pitch)
        mp += fmt::format("{},{:g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", rom::NameOf(d), d.manifest.velocity, m.k,
                          std::abs(m.cl), Deg(m.cl), std::abs(m.cm), Deg(m.cm));
      else
        mh += fmt::format("{},{:g},{:.6g},{:.6g},{:.6g}\n", rom::NameOf(d), d.manifest.velocity, m.k,
                          std::abs(m.cl), Deg(m.cl));
    }
  }
  WriteFileAtomically(out.path() / "measured_response_pitch.csv", mp);
  WriteFileAtomically(out.path() / "measured_response_plunge.csv", mh);
  if (!plots) return;
  std::string g = "set output '@frequency_response.png@'\nset terminal pngcairo size 1200,1100\n";
  g += fmt::format("set multiplot layout 3,2 title 'Frequency response (small amplitude, {} ROM), "
                   "a = {:g}' noenhanced\nset xlabel 'k = {{/Symbol w}} b / U'\n",
                   aero::ToString(rom.parameters.structure), a);
  const char* rows[3][3] = {{"c_l per rad of pitch", "2", "4"}, {"c_m per rad of pitch", "4", "6"},
                            {"c_l per h/b of plunge", "6", "4"}};
  for (int r = 0; r < 3; ++r) {
    const int rom_col = 2 + 2 * r, th_col = 8 + 2 * r;
    const std::string meas = r < 2 ? "'measured_response_pitch.csv'" : "'measured_response_plunge.csv'";
    const int meas_col = r == 1 ? 6 : 4;
    for (int phase = 0; phase < 2; ++phase) {
      g += fmt::format("set ylabel '{} {}'\n", rows[r][0], phase ? "phase (deg)" : "gain");
      g += fmt::format("plot 'frequency_response.csv' skip 1 using 1:{} w l lw 2 lc rgb '#d62728' t 'ROM', "
                       "'' skip 1 using 1:{} w l lw 1.5 dt 2 lc rgb '#444444' t 'Theodorsen', "
                       "{} skip 1 using 3:{} w p pt 7 ps 0.8 lc rgb '#1f77b4' t 'records (multisine lines)'\n",
                       rom_col + phase, th_col + phase, meas, meas_col + phase);
    }
  }
  g += "unset multiplot\n";
  RunGnuplot(out.path(), g, {"frequency_response.png"});
}

void WriteResidualSpectra(const OutputFolder& out, const std::vector<rom::RomPrediction>& preds,
                          const std::vector<rom::Dataset>& records, bool plots) {
  std::string csv = "record,k,cl_residual,cm_residual\n";
  for (std::size_t i = 0; i < preds.size(); ++i) {
    const rom::RomPrediction& p = preds[i];
    std::vector<double> rcl(p.t.size()), rcm(p.t.size());
    for (std::size_t k = 0; k < p.t.size(); ++k) rcl[k] = p.cl_data[k] - p.cl_model[k], rcm[k] = p.cm_data[k] - p.cm_model[k];
    const double dt = records[i].manifest.time_step, scale = 2.0 * M_PI * records[i].manifest.semichord / p.velocity;
    const rom::Spectrum a = rom::AmplitudeSpectrum(rcl, dt), b = rom::AmplitudeSpectrum(rcm, dt);
    for (std::size_t k = 1; k < a.frequency_hz.size(); ++k)
      csv += fmt::format("{},{:.6g},{:.6g},{:.6g}\n", i, a.frequency_hz[k] * scale, a.amplitude[k], b.amplitude[k]);
    csv += "\n\n";
  }
  WriteFileAtomically(out.path() / "residual_spectra.csv", csv);
  if (!plots || preds.empty()) return;
  std::string g = "set output '@residual_spectra.png@'\nset multiplot layout 2,1 title 'Amplitude spectra of the "
                  "residuals (data - ROM), training records'\nset logscale y\nset xrange [0:1.5]\nset key off\n";
  g += "set ylabel 'c_l residual'\nplot for [i=0:" + std::to_string(preds.size() - 1) +
       "] 'residual_spectra.csv' index i skip 1 using 2:3 w l\n";
  g += "set xlabel 'k = {/Symbol w} b / U'\nset ylabel 'c_m residual'\nplot for [i=0:" +
       std::to_string(preds.size() - 1) + "] 'residual_spectra.csv' index i skip 1 using 2:4 w l\nunset multiplot\n";
  RunGnuplot(out.path(), g, {"residual_spectra.png"});
}

std::string Percent(double x) { return x < 0.0 ? "-" : fmt::format("{:.3g} %", 100.0 * x); }

}  // namespace

void WriteRomFit(const OutputFolder& out, const rom::RomFitSummary& s, const std::vector<rom::Dataset>& training,
                 const std::vector<rom::Dataset>& holdout, const RomPassMarks& marks, bool plots, bool* passed) {
  std::vector<rom::RomPrediction> train_p, hold_p;
  for (const rom::Dataset& d : training) train_p.push_back(rom::PredictRecord(s.rom, d));
  for (const rom::Dataset& d : holdout) hold_p.push_back(rom::PredictRecord(s.rom, d));
  *passed = true;
  for (const auto& p : hold_p) *passed = *passed && p.nrmse_cl <= marks.max_nrmse_cl && p.nrmse_cm <= marks.max_nrmse_cm;
  aero::RomFile rom = s.rom;
  rom.metrics["validation"] = {{"held_out_records", hold_p.size()}, {"passed", *passed},
                               {"max_nrmse_cl", marks.max_nrmse_cl}, {"max_nrmse_cm", marks.max_nrmse_cm}};
  aero::WriteRom(out / "model.rom.json", rom);
  nlohmann::json cands = nlohmann::json::array();
  for (const rom::RomCandidate& c : s.candidates)
    cands.push_back({{"order", c.order}, {"terms", c.terms}, {"parameters", c.parameters}, {"cost", c.cost},
                     {"bic", c.bic}, {"train_nrmse_cl", c.train_nrmse_cl}, {"train_nrmse_cm", c.train_nrmse_cm},
                     {"holdout_nrmse_cl", c.holdout_nrmse_cl < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.holdout_nrmse_cl)},
                     {"holdout_nrmse_cm", c.holdout_nrmse_cm < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.holdout_nrmse_cm)},
                     {"converged", c.converged}, {"chosen", c.chosen}});
  nlohmann::json records = nlohmann::json::array();
  for (const auto& p : train_p) records.push_back(PredictionJson(p, marks)), records.back()["role"] = "training";
  for (const auto& p : hold_p) records.push_back(PredictionJson(p, marks)), records.back()["role"] = "holdout";
  const aero::RomParameters& par = rom.parameters;
  nlohmann::json params;
  params["names"] = par.PackedNames();
  params["values"] = par.Pack();
  const std::vector<double> se = aero::StandardErrors(rom);
  params["standard_errors"] = se.empty() ? nlohmann::json(nullptr) : nlohmann::json(se);
  WriteJson(out / "fit.json",
            {{"command", CommandLine()},
             {"date", UtcNow()},
             {"structure", aero::ToString(par.structure)},
             {"order", par.order()},
             {"terms", rom.metrics.value("terms", "")},
             {"selection", s.selection},
             {"converged", s.converged},
             {"ceres", s.message},
             {"iterations", s.iterations},
             {"seconds", s.seconds},
             {"static_lift_slope_per_rad", aero::StaticLiftSlope(par)},
             {"poles_reduced", par.lambda},
             {"lambda_phi", par.has_phi_cl() ? nlohmann::json(par.lambda_phi) : nlohmann::json(nullptr)},
             {"lambda_phi_cm", par.has_phi_cm() ? nlohmann::json(par.lambda_phi_cm) : nlohmann::json(nullptr)},
             {"parameters", params},
             {"candidates", cands},
             {"records", records},
             {"envelope", aero::EnvelopeJson(rom.envelope)},
             {"validation", rom.metrics["validation"]}});
  for (const auto& p : train_p) WritePrediction(out, p, plots);
  for (const auto& p : hold_p) WritePrediction(out, p, plots);
  std::vector<rom::Dataset> all = training;
  all.insert(all.end(), holdout.begin(), holdout.end());
  WriteFrequencyResponse(out, rom, all, plots);
  WriteResidualSpectra(out, train_p, training, plots);
}

void ReportRomFit(std::ostream& os, const rom::RomFitSummary& s, const std::string& out_name, bool passed,
                  const RomPassMarks& marks) {
  const aero::RomParameters& p = s.rom.parameters;
  os << fmt::format("{} ROM of order {} ({}), chosen by {}; {} in {} iterations, {:.1f} s\n",
                    aero::ToString(p.structure), p.order(), s.rom.metrics.value("terms", ""), s.selection,
                    s.converged ? "converged" : "NOT CONVERGED", s.iterations, s.seconds);
  os << "  candidates (order, terms, parameters, BIC, NRMSE cl / cm training, held out):\n";
  for (const rom::RomCandidate& c : s.candidates)
    os << fmt::format("  {} {} {:<34} {:3d}  {:12.5g}  {} / {}  {} / {}\n", c.chosen ? "*" : " ", c.order, c.terms,
                      c.parameters, c.bic, Percent(c.train_nrmse_cl), Percent(c.train_nrmse_cm),
                      Percent(c.holdout_nrmse_cl), Percent(c.holdout_nrmse_cm));
  std::string poles;
  for (double l : p.lambda) poles += fmt::format(" {:.4g}", l);
  os << fmt::format("  lag poles (reduced):{}{}; static lift slope {:.4g} /rad\n", poles, SeparationLags(p, 1.0),
                    aero::StaticLiftSlope(p));
  for (const rom::RecordError& e : s.records)
    os << fmt::format("  {:<9} {:<32} {:5.1f} m/s  NRMSE cl {:7.3f} %  cm {:7.3f} %\n", e.role, e.name, e.velocity,
                      100 * e.nrmse_cl, 100 * e.nrmse_cm);
  if (s.records.end() != std::find_if(s.records.begin(), s.records.end(), [](const auto& e) { return e.role == "holdout"; }))
    os << fmt::format("  held-out records {} (pass marks: NRMSE cl {:g} %, cm {:g} %)\n", passed ? "PASS" : "FAIL",
                      100 * marks.max_nrmse_cl, 100 * marks.max_nrmse_cm);
  os << "  model in " << out_name << "/model.rom.json (fit.json, predictions/, plots/, frequency_response.png)\n";
}

bool WriteRomValidation(const OutputFolder& out, const std::string& model_file, const std::vector<rom::RomPrediction>& ps,
                        const RomPassMarks& marks, bool plots) {
  bool passed = true;
  nlohmann::json records = nlohmann::json::array();
  for (const auto& p : ps) {
    records.push_back(PredictionJson(p, marks));
    passed = passed && records.back()["passed"].get<bool>();
    WritePrediction(out, p, plots);
  }
  WriteJson(out / "validation.json", {{"command", CommandLine()},
                                      {"date", UtcNow()},
                                      {"model", model_file},
                                      {"max_nrmse_cl", marks.max_nrmse_cl},
                                      {"max_nrmse_cm", marks.max_nrmse_cm},
                                      {"passed", passed},
                                      {"records", records}});
  return passed;
}

void ReportRomValidation(std::ostream& os, const std::vector<rom::RomPrediction>& ps, const RomPassMarks& marks,
                         const std::string& out_name) {
  bool passed = true;
  for (const auto& p : ps) {
    const bool ok = p.nrmse_cl <= marks.max_nrmse_cl && p.nrmse_cm <= marks.max_nrmse_cm;
    passed = passed && ok;
    os << fmt::format("{} {:<32} {:5.1f} m/s  NRMSE cl {:7.3f} %  cm {:7.3f} %  worst {:.3g}-{:.3g} s: cl {:.3f} %, cm {:.3f} %{}\n",
                      ok ? "pass" : "FAIL", p.name, p.velocity, 100 * p.nrmse_cl, 100 * p.nrmse_cm, p.worst_t0, p.worst_t1,
                      100 * p.worst_nrmse_cl, 100 * p.worst_nrmse_cm,
                      p.envelope.empty() ? "" : "  (outside the envelope: " + p.envelope + ")");
  }
  os << fmt::format("{} of {} records within NRMSE cl {:g} %, cm {:g} %: {}; results in {}\n",
                    std::count_if(ps.begin(), ps.end(), [&](const auto& p) {
                      return p.nrmse_cl <= marks.max_nrmse_cl && p.nrmse_cm <= marks.max_nrmse_cm;
                    }),
                    ps.size(), 100 * marks.max_nrmse_cl, 100 * marks.max_nrmse_cm, passed ? "PASS" : "FAIL", out_name);
}

nlohmann::json RomInfoJson(const aero::RomFile& rom, const std::vector<double>& ks) {
  const aero::RomParameters& p = rom.parameters;
  nlohmann::json poles = nlohmann::json::array();
  for (double l : p.lambda) poles.push_back({{"reduced", -l}, {"kind", "lag"}});
  if (p.has_phi_cl()) poles.push_back({{"reduced", -p.lambda_phi}, {"kind", "separation lag"}});
  if (p.has_phi_cm()) poles.push_back({{"reduced", -p.lambda_phi_cm}, {"kind", "separation lag of cm"}});
  nlohmann::json fr = nlohmann::json::array();
  for (double k : ks) fr.push_back(ResponseJson(aero::FrequencyResponse(p, rom.section.elastic_axis, k)));
  nlohmann::json terms = nlohmann::json::object();
  if (p.structure == aero::RomStructure::kNonlinear)
    for (std::size_t q = 0; q < aero::kRomPowers.size(); ++q) {
      if (p.cl_used[q]) terms[fmt::format("cl phi^{}", aero::kRomPowers[q])] = p.cl_poly[q];
      if (p.cm_used[q]) terms[fmt::format("cm phi^{}", aero::kRomPowers[q])] = p.cm_poly[q];
    }
  return {{"structure", aero::ToString(p.structure)},
          {"order", p.order()},
          {"states", p.num_states()},
          {"poles", poles},
          {"pole_units", "reduced: per unit s = U t / b (multiply by U / b for 1/s)"},
          {"static_lift_slope_per_rad", aero::StaticLiftSlope(p)},
          {"nonlinear_terms", terms},
          {"section", {{"semichord_m", rom.section.semichord}, {"elastic_axis", rom.section.elastic_axis},
                       {"flow_model", rom.section.flow_model}}},
          {"envelope", aero::EnvelopeJson(rom.envelope)},
          {"frequency_response", fr},
          {"metrics", rom.metrics}};
}

void ReportRomInfo(std::ostream& os, const std::string& file, const aero::RomFile& rom, const std::vector<double>& ks) {
  const aero::RomParameters& p = rom.parameters;
  const aero::RomEnvelope& e = rom.envelope;
  os << fmt::format("{}: {} ROM of order {} ({} states), fitted on {} records of {} (b = {:g} m, a = {:g})\n", file,
                    aero::ToString(p.structure), p.order(), p.num_states(), rom.datasets.size(), rom.section.flow_model,
                    rom.section.semichord, rom.section.elastic_axis);
  std::string poles;
  for (double l : p.lambda) poles += fmt::format(" {:.4g}", -l);
  os << "  poles (reduced, per s = U t / b):" << poles
     << SeparationLags(p, -1.0) << "\n";
  os << fmt::format("  static lift slope {:.4g} /rad\n", aero::StaticLiftSlope(p));
  os << fmt::format("  envelope: |alpha| <= {:.4g} rad, |h| <= {:.4g} b, k {:.4g}-{:.4g}, U {:.4g}-{:.4g} m/s, Re {:.4g}-{:.4g}\n",
                    e.max_alpha, e.max_plunge, e.k_min, e.k_max, e.velocity_min, e.velocity_max, e.reynolds_min, e.reynolds_max);
  os << "  k       cl/alpha gain  phase   cm/alpha gain  phase   cl/(h/b) gain  phase   (Theodorsen cl/alpha)\n";
  for (double k : ks) {
    const aero::FrequencyPoint f = aero::FrequencyResponse(p, rom.section.elastic_axis, k);
    const aero::FrequencyPoint t = aero::TheodorsenFrequencyResponse(rom.section.elastic_axis, k);
    os << fmt::format("  {:<7.4g} {:8.4f} {:9.2f}   {:8.4f} {:9.2f}   {:8.4f} {:9.2f}   ({:.4f} {:.2f})\n", k,
                      std::abs(f.cl_pitch), Deg(f.cl_pitch), std::abs(f.cm_pitch), Deg(f.cm_pitch),
                      std::abs(f.cl_plunge), Deg(f.cl_plunge), std::abs(t.cl_pitch), Deg(t.cl_pitch));
  }
}

}  // namespace lcokit::io
