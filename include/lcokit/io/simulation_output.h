// The result files and plots of a time-marched response (lco simulate, lco couple, lco scan):
//  history.csv   t_s, h_m, alpha_rad, hdot_m_s, alphadot_rad_s, hddot_m_s2, alphaddot_rad_s2,
//                lift_N, moment_Nm;
//  psd.csv       Welch PSDs of pitch, plunge and their accelerations over the settled window;
//  summary.json  the verdict and the LCO measurement, the case and the integrator's statistics,
//                "rom_envelope": null, or why the run left the envelope of the case's ROM
//                (io/rom_envelope.h);
//  time_history.png, phase_portrait.png, psd_displacement.png, psd_acceleration.png (the seed
//  paper's Figs. 5-6, 8, 9-10).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "lcokit/config/case.h"
#include "lcokit/march/history.h"
#include "lcokit/march/simulate.h"

namespace lcokit::io {

void WriteHistoryCsv(const std::filesystem::path& path, const march::History& history);
void WritePsdCsv(const std::filesystem::path& path, const march::LcoAnalysis& lco);
// `aero_label` names the flow in place of the case's aero.model (lco couple: "RANS sa").
nlohmann::json SimulationSummaryJson(const config::Case& c, const march::SimulationResult& r,
                                     const std::string& aero_label = "");
// history.csv, psd.csv (when the record has a settled window) and summary.json.
void WriteSimulation(const std::filesystem::path& dir, const config::Case& c,
                     const march::SimulationResult& r);
bool PlotSimulation(const std::filesystem::path& dir, const config::Case& c,
                    const march::SimulationResult& r, const std::string& aero_label = "");
// The verdict as text, or "failed" when the integrator failed (not a physical verdict).
std::string VerdictText(const march::SimulationResult& r);
// The verdict and, for an LCO, its amplitudes and frequency (lco simulate's report).
void ReportSimulation(std::ostream& os, const config::Case& c, const march::SimulationResult& r);

}  // namespace lcokit::io
