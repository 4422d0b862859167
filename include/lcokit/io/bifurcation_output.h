// The result files, plots and terminal report of a bifurcation study (lco branch):
//  branch.csv     one row per cycle point: branch, parameter, frequency, amplitudes, means,
//                 stability, largest Floquet modulus, truncation, harmonic amplitudes;
//  equilibria.csv parameter, stable, max real part of the eigenvalues;
//  branch.json    the same with the multipliers, Hopf points, folds, other bifurcations, seeds,
//                 each branch's discretisation and how each leg ended, marching checks, timings;
//                 with a ROM (aero.model = rom:FILE) each point's "outside_envelope" (null, or
//                 why it is outside the ROM's envelope: io/rom_envelope.h) and a "rom" summary;
//  bifurcation.png, frequency.png (stable solid, unstable dashed, special points marked, points
//                 outside the ROM's envelope circled, hollow).
#pragma once

#include <ostream>
#include <string>

#include "lcokit/config/case.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/io/output_folder.h"

namespace lcokit::io {

struct BifurcationLabels {
  std::string parameter;  // The continuation parameter's case key.
  double from = 0.0, to = 0.0;
  // The study's options, written to branch.json ("study") with the case's every value
  // ("case_values"), so that the study can be run again as it was (spot checks).
  hb::BifurcationStudyOptions study;
};

void WriteBifurcation(const OutputFolder& out, const config::Case& c, const BifurcationLabels& l,
                      const hb::BifurcationSummary& s);
void PlotBifurcation(const OutputFolder& out, const config::Case& c, const BifurcationLabels& l,
                     const hb::BifurcationSummary& s);
void ReportBifurcation(std::ostream& os, const config::Case& c, const BifurcationLabels& l,
                       const hb::BifurcationSummary& s);

}  // namespace lcokit::io
