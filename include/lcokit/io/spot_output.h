// The result files of spot checks (lco spot-check):
//  spot_checks.json  per check: the point (name, kind, velocity), the prediction, the coupled
//                    run's measurement after the release, the relative differences, pass or
//                    fail against the tolerances, the cost (wall seconds, steps);
//  spot_checks.csv   the same, a row per check;
//  spot_checks.png   the bifurcation diagram (pitch amplitude against velocity, stable solid,
//                    unstable dashed) with the checks' measured amplitudes and their spread as
//                    error bars (decay checks as crosses at their start amplitude);
//  NAME/             each check's coupled run: history.csv, coupling.csv, summary.json and the
//                    plots of lco couple, check.json (its result), checkpoint.bin.
#pragma once

#include <ostream>
#include <vector>

#include "lcokit/io/output_folder.h"
#include "lcokit/spot/spot_check.h"

namespace lcokit::io {

void WriteSpotChecks(const OutputFolder& out, const spot::BranchRun& branch, const spot::SpotCheckOptions& o,
                     const std::vector<spot::CheckResult>& results);
void PlotSpotChecks(const OutputFolder& out, const spot::BranchRun& branch, const std::vector<spot::CheckResult>& results);
// One line per check, the disagreeing ones marked.
void ReportSpotChecks(std::ostream& os, const std::vector<spot::CheckResult>& results);

}  // namespace lcokit::io
