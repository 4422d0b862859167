#include "lcokit/sweep/point.h"

#include <fmt/format.h>

#include <stdexcept>

namespace lcokit::sweep {

std::string ToString(PointStatus s) {
  switch (s) {
    case PointStatus::kDone:
      return "done";
    case PointStatus::kFailed:
      return "failed";
    case PointStatus::kSkipped:
      return "skipped";
  }
  return "?";
}

PointStatus PointStatusFromString(const std::string& s) {
  for (PointStatus p : {PointStatus::kDone, PointStatus::kFailed, PointStatus::kSkipped}) {
    if (ToString(p) == s) return p;
  }
  throw std::invalid_argument(
      fmt::format("point status \"{}\" is not one of done, failed, skipped", s));
}

Verdict Judge(const Requirement& r, const PointRow& p) {
  if (p.status != PointStatus::kDone) return Verdict::kNotJudged;
  const bool has = p.outputs.is_object() && p.outputs.contains(r.output);
  const nlohmann::json& v = has ? p.outputs[r.output] : p.outputs;
  if (!has || !(v.is_number() || v.is_null())) {
    throw std::invalid_argument(
        has ? fmt::format("requirement \"{}\": output \"{}\" of point {} is a {}, not a number",
                          r.name, r.output, p.index, v.type_name())
            : fmt::format("requirement \"{}\": point {} has no output \"{}\"", r.name, p.index,
                          r.output));
  }
  if (v.is_null()) return r.pass_when_empty ? Verdict::kPass : Verdict::kFail;
  const double x = v.get<double>();
  // Written as !(x >= min) so that a NaN fails.
  if (r.min && !(x >= *r.min)) return Verdict::kFail;
  if (r.max && !(x <= *r.max)) return Verdict::kFail;
  return Verdict::kPass;
}

}  // namespace lcokit::sweep
