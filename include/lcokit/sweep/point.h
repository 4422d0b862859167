// A point of a sweep as the store holds it, and the requirements it is judged against: what the
// runner (sweep/sweep.h) writes and the report (sweep/report.h) reads.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lcokit::sweep {

// How a point ended. kDone: the analysis ran and gave its outputs. kFailed: it ran and failed
// (no convergence, a lost branch, a diverging release): the message says why, and it has no
// outputs. kSkipped: its inputs are not a valid case (e.g. a sampled damping below zero): the
// message is the case's error, and nothing ran.
enum class PointStatus { kDone, kFailed, kSkipped };
std::string ToString(PointStatus s);  // "done", "failed", "skipped"
PointStatus PointStatusFromString(const std::string& s);  // Throws std::invalid_argument.

struct PointRow {
  std::int64_t index = 0;
  PointStatus status = PointStatus::kDone;
  // The factor values of the point: {"structure.friction_moment": 2.0, ...} (numbers only).
  nlohmann::json inputs = nlohmann::json::object();
  // The analysis' outputs: names to numbers, or null where the output is empty (no fold in the
  // range). A "branch" point also holds "envelope": {"velocity_m_s": [...],
  // "pitch_amplitude_rad": [...], "plunge_amplitude_m": [...]}, the largest stable LCO amplitude
  // at each velocity of a fixed grid over the range (null where there is no stable LCO).
  nlohmann::json outputs = nlohmann::json::object();
  std::string message;   // Why it failed or was skipped; empty when done.
  double seconds = 0.0;  // Wall time of the analysis.
};

// A requirement of the spec ([[requirement]]): output >= min and/or output <= max. An empty
// output (null: e.g. no fold in the range) passes when pass_when_empty, else fails.
struct Requirement {
  std::string name;
  std::string output;
  std::optional<double> min, max;
  bool pass_when_empty = false;
};

enum class Verdict { kPass, kFail, kNotJudged };  // kNotJudged: the point is not done.
// Throws std::invalid_argument if the point is done but has no output of that name.
Verdict Judge(const Requirement& r, const PointRow& p);

}  // namespace lcokit::sweep
