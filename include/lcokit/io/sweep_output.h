// The report of a sweep (lco sweep, lco sweep status) and its export (lco sweep export).
//
// WriteSweepReport writes into DIR:
//  - summary.json: sweep::SweepSummary's, atomically;
//  - with `plots` (and gnuplot), each beside its data file (.csv):
//      onset.png: histograms of the fold (LCO onset) and Hopf (flutter) speeds (branch); for
//        simulate and couple, amplitude.png: the histogram of the pitch amplitude;
//      envelope.png: median and 5-95 % band of the pitch and plunge amplitudes against velocity,
//        and the fraction of the points with a stable LCO (branch points with an envelope);
//      sensitivity.png: the Spearman coefficients of the fold speed (or of the first key output
//        with one) per factor;
//  - report.html: one self-contained page (the plots drawn by this call embedded as base64 data
//    URIs, no external link): counts and throughput, the requirements (pass rate, Wilson 95 %
//    interval, failing points), the key outputs' quantiles, the worst points with their inputs,
//    the sensitivity table and the failure messages. Written without images when `plots` is
//    false or gnuplot is missing or fails.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "lcokit/sweep/report.h"

namespace lcokit::io {

// `summary` is sweep::SweepSummary(in).
void WriteSweepReport(const std::filesystem::path& dir, const sweep::ReportInput& in,
                      const nlohmann::json& summary, bool plots);

// One row per point, sorted by index. format "csv": a header index, the factor keys
// (in.factor_keys), every scalar output name seen in any row (first seen, in index order; the
// envelope left out), status, message; numbers as {:.10g}, an empty cell for a null or missing
// value, fields with a comma, quote or line break quoted (RFC 4180). format "json": an array of
// objects {"index", the factors by key, the outputs (envelope left out), "status", "message"}, one
// a line. Another format is an InputError naming --format.
void WriteSweepExport(std::ostream& os, const sweep::ReportInput& in, const std::string& format);

}  // namespace lcokit::io
