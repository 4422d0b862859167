// The result files, plots and reports of the ROM commands (lco rom fit | validate | info).
//
// rom fit  -> model.rom.json, fit.json, predictions/NAME.csv, plots/NAME.png (prediction against
//             data per record), frequency_response.png/.csv (gain and phase of CL and CM against
//             k, beside Theodorsen and the RANS harmonic points of the one-channel multisines),
//             residual_spectra.png/.csv.
// rom validate -> validation.json, predictions/NAME.csv, plots/NAME.png.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "lcokit/io/output_folder.h"
#include "lcokit/rom/rom_fit.h"

namespace lcokit::io {

// The pass marks of a validation (the issue's: CL 2 %, CM 5 %).
struct RomPassMarks {
  double max_nrmse_cl = 0.02, max_nrmse_cm = 0.05;
};

// Writes everything of a fit; `training`, `holdout` are the records it was fitted and checked on.
// `passed` (out): every held-out record within the pass marks (true if there are none).
void WriteRomFit(const OutputFolder& out, const rom::RomFitSummary& s,
                 const std::vector<rom::Dataset>& training, const std::vector<rom::Dataset>& holdout,
                 const RomPassMarks& marks, bool plots, bool* passed);
void ReportRomFit(std::ostream& os, const rom::RomFitSummary& s, const std::string& out_name, bool passed,
                  const RomPassMarks& marks);

// Writes validation.json, the predictions and the overlays; returns whether all passed.
bool WriteRomValidation(const OutputFolder& out, const std::string& model_file,
                        const std::vector<rom::RomPrediction>& p, const RomPassMarks& marks, bool plots);
void ReportRomValidation(std::ostream& os, const std::vector<rom::RomPrediction>& p,
                         const RomPassMarks& marks, const std::string& out_name);

// lco rom info: poles, static lift slope, envelope, the frequency response at `ks`.
nlohmann::json RomInfoJson(const aero::RomFile& rom, const std::vector<double>& ks);
void ReportRomInfo(std::ostream& os, const std::string& file, const aero::RomFile& rom,
                   const std::vector<double>& ks);

}  // namespace lcokit::io
