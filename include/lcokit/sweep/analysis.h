// One point of a sweep: its case (the base case with the spec's and the factors' overrides), the
// analysis run on it, and its outputs (sweep/point.h).
//  branch: hb::RunBifurcationStudy over [from, to] in the velocity: fold_velocity_m_s (the
//    lowest fold of any LCO branch; null when none: no LCO persists below the Hopf point or the
//    range has none), hopf_velocity_m_s (the lowest Hopf point of the equilibrium; null when
//    none), max_pitch_amplitude_rad and max_plunge_amplitude_m (the largest stable LCO in the
//    range; null when none), stable_lco_min_velocity_m_s (the lowest velocity with a stable LCO
//    point), fold_count, equilibrium_stable (1 or 0), and the envelope.
//  simulate: march::Simulate of the case's release: verdict (text), lco (1 for an LCO, 0 for a
//    decaying response, null when unsettled), the LCO measurement (as summary.json names it;
//    null unless an LCO), pitch_peak_rad and plunge_peak_m (the largest excursions of the record).
//  couple: march::RunCoupled of the case's release with the flow model (lco couple's run, without
//    its checkpoints: a killed sweep recomputes the points in flight): the outputs of simulate.
// A point whose case is invalid is skipped (the case's one-line error); one whose analysis fails
// (the study's failure, a lost branch, a failed or diverging integration) is failed with the
// reason. Never throws for either.
#pragma once

#include <cstdint>

#include "lcokit/sweep/point.h"
#include "lcokit/sweep/spec.h"

namespace lcokit::sweep {

PointRow RunPoint(const SweepSpec& spec, std::int64_t index);

// The branch outputs of a bifurcation study over [from, to] (exposed for tests and spot checks).
nlohmann::json BranchOutputs(const hb::BifurcationSummary& s, double from, double to, int envelope_points);

}  // namespace lcokit::sweep
