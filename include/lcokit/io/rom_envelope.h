// Whether a run stayed where the case's ROM was trained (aero.model = rom:FILE). The envelope is
// the ROM file's (aero::RomEnvelope: the largest |alpha| and |h|/b of its training records, their
// band of reduced frequencies k = omega b / U, their velocities). A run outside it is not wrong,
// but its loads are the ROM's extrapolation, so the outputs say so: summary.json "rom_envelope"
// (lco simulate, scan, couple), branch.json "outside_envelope" per cycle point and hollow points on
// the bifurcation plots (lco branch), and one line on stderr.
//
// What is compared: the largest |alpha| and |h|/b of the motion, taken as |mean| + half
// peak-to-peak (exact for a symmetric cycle), its reduced frequency, and the velocity.
#pragma once

#include <string>
#include <vector>

#include "lcokit/config/case.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/march/simulate.h"

namespace lcokit::io {

// A time-marched response: with a settled LCO, its amplitudes and k at its frequency; otherwise
// the largest |alpha| and |h|/b of the whole history (the release included: LcoAnalysis's
// pitch_peak, plunge_peak) and k at the measured frequency if there is one (else k is not
// judged); the case's velocity. Empty when the
// case uses no ROM or the run stayed inside; else the reason (aero::RomEnvelope::Outside).
std::string RomEnvelopeReason(const config::Case& c, const march::SimulationResult& r);

// A cycle of a bifurcation study over the case key `parameter`: its amplitudes and k; the velocity
// is the parameter's value when `parameter` is flow.velocity, else the case's. Empty as above.
std::string RomEnvelopeReason(const config::Case& c, const std::string& parameter,
                              const hb::CyclePoint& p);

// Every cycle point of a study: reasons[branch][point] (all empty without a ROM).
std::vector<std::vector<std::string>> RomEnvelopeReasons(const config::Case& c,
                                                         const std::string& parameter,
                                                         const hb::BifurcationSummary& s);

// One line for stderr (without "lco: warning: "), or empty when everything stayed inside:
//  a response: "the run left the envelope of the ROM rom:F: pitch amplitude 0.31 rad above ...";
//  a study: "7 of 40 cycle points are outside the envelope of the ROM rom:F (marked in
//            branch.json), the first at flow.velocity = 21: ...";
//  a scan: "3 of 9 velocities left the envelope of the ROM rom:F (summary in scan.json), the
//           first at U = 20 m/s: ...".
std::string RomEnvelopeNote(const config::Case& c, const march::SimulationResult& r);
std::string RomEnvelopeNote(const config::Case& c, const std::string& parameter,
                            const hb::BifurcationSummary& s);
std::string RomEnvelopeNote(const std::vector<config::Case>& cases,
                            const std::vector<march::SimulationResult>& results);

}  // namespace lcokit::io
