#include "lcokit/io/spot_output.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "lcokit/core/atomic_file.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"

namespace lcokit::io {
namespace {

const char* KindText(spot::CheckKind k) { return k == spot::CheckKind::kPersist ? "persist" : "decay"; }

}  // namespace

void WriteSpotChecks(const OutputFolder& out, const spot::BranchRun& branch, const spot::SpotCheckOptions& o,
                     const std::vector<spot::CheckResult>& results) {
  nlohmann::json checks = nlohmann::json::array();
  AtomicOutputFile csv(out / "spot_checks.csv");
  auto& os = csv.stream();
  os << "name,kind,velocity_m_s,status,predicted_pitch_rad,predicted_plunge_m,predicted_frequency_hz,"
        "pitch_rad,plunge_m,frequency_hz,pitch_error,plunge_error,frequency_error,growth_per_cycle,"
        "cycles_after_release,verdict,seconds,steps,lead_in_steps,message\n";
  int failing = 0;
  for (const spot::CheckResult& r : results) {
    const spot::CheckPoint& p = r.point;
    failing += r.status == "pass" ? 0 : 1;
    nlohmann::json check = spot::CheckResultJson(r);
    check["from_resume"] = r.from_resume;
    checks.push_back(check);
    std::string message = r.message;
    for (char& ch : message)
      if (ch == ',' || ch == '"' || ch == '\n') ch = ' ';
    os << fmt::format("{},{},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.4g},{},{},{}\n",
                      p.name, KindText(p.kind), p.velocity, r.status, p.predicted_pitch, p.predicted_plunge,
                      p.predicted_frequency_hz, r.pitch, r.plunge, r.frequency_hz, r.pitch_error, r.plunge_error,
                      r.frequency_error, r.growth_per_cycle, r.cycles_after_release, r.verdict, r.seconds, r.steps,
                      r.lead_in_steps, message);
  }
  csv.Commit();
  WriteJson(out / "spot_checks.json",
            {{"branch", branch.dir.string()},
             {"case", branch.case_source},
             {"model", o.model},
             {"tolerance_amplitude", o.tolerance_amplitude},
             {"tolerance_frequency", o.tolerance_frequency},
             {"settle_tolerance", o.settle_tolerance},
             {"lead_in_cycles", o.lead_in_cycles},
             {"checks", checks},
             {"failing", failing}});
}

void PlotSpotChecks(const OutputFolder& out, const spot::BranchRun& branch, const std::vector<spot::CheckResult>& results) {
  const std::filesystem::path& dir = out.path();
  {
    AtomicOutputFile data(dir / "spot_branch.dat");
    auto& os = data.stream();
    os << "# velocity pitch_amplitude stable\n";
    for (const auto& b : branch.summary.branches) {
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        const auto& p = b.points[i];
        if (i > 0 && p.floquet.stable != b.points[i - 1].floquet.stable)
          os << fmt::format("{} {} {}\n\n", p.lambda, p.amplitude[1], b.points[i - 1].floquet.stable ? 1 : 0);
        os << fmt::format("{} {} {}\n", p.lambda, p.amplitude[1], p.floquet.stable ? 1 : 0);
      }
      os << "\n\n";
    }
    data.Commit();
    AtomicOutputFile checks(dir / "spot_points.dat");
    checks.stream() << "# velocity measured_pitch spread predicted_pitch kind(1 persist, 0 decay) pass\n";
    for (const auto& r : results)
      checks.stream() << fmt::format("{} {} {} {} {} {}\n", r.point.velocity, r.pitch, r.pitch_spread,
                                     r.point.predicted_pitch, r.point.kind == spot::CheckKind::kPersist ? 1 : 0,
                                     r.status == "pass" ? 1 : 0);
    checks.Commit();
  }
  const std::string script = fmt::format(
      "set datafile separator whitespace\nset output '@spot_checks.png@'\n"
      "set title \"spot checks of {} ({} aero): coupled runs started on the predicted cycles\" noenhanced\n"
      "set xlabel 'velocity (m/s)'\nset ylabel 'pitch amplitude (rad)'\nset key top left\n"
      "plot 'spot_branch.dat' using 1:($3 == 1 ? $2 : 1/0) with lines lw 2 lc rgb '#1f77b4' title 'stable cycles',"
      " '' using 1:($3 == 0 ? $2 : 1/0) with lines lw 1 dt 2 lc rgb '#1f77b4' title 'unstable cycles',"
      " 'spot_points.dat' using 1:($5 == 1 ? $2 : 1/0):3 with yerrorbars pt 7 ps 1.3 lc rgb '#d62728' title 'coupled run (persist check)',"
      " '' using 1:($5 == 1 ? $4 : 1/0) with points pt 6 ps 2 lc rgb '#2ca02c' title 'prediction',"
      " '' using 1:($5 == 0 ? $4 : 1/0) with points pt 2 ps 2 lw 2 lc rgb '#9467bd' title 'decay check (start)'\n",
      branch.dir.string(), config::AeroModelLabel(branch.c));
  RunGnuplot(dir, script, {"spot_checks.png"});
}

void ReportSpotChecks(std::ostream& os, const std::vector<spot::CheckResult>& results) {
  int failing = 0;
  for (const auto& r : results) {
    failing += r.status == "pass" ? 0 : 1;
    if (r.point.kind == spot::CheckKind::kPersist && r.pitch > 0.0)
      os << fmt::format("  {:<14} U {:7.3f} m/s  {:<6} pitch {:.4f} rad ({:+.2f} %), plunge {:.5f} m ({:+.2f} %), "
                        "{:.4f} Hz ({:+.2f} %), {} cycles, {:.1f} s\n",
                        r.point.name, r.point.velocity, r.status == "pass" ? "ok" : "DIFFERS", r.pitch,
                        100 * r.pitch_error, r.plunge, 100 * r.plunge_error, r.frequency_hz, 100 * r.frequency_error,
                        r.cycles_after_release, r.seconds);
    else
      os << fmt::format("  {:<14} U {:7.3f} m/s  {:<6} {}; {:.1f} s\n", r.point.name, r.point.velocity,
                        r.status == "pass" ? "ok" : "DIFFERS", r.message, r.seconds);
  }
  os << fmt::format("  {} of {} checks agree with the prediction{}\n", results.size() - failing, results.size(),
                    failing ? fmt::format("; {} do not", failing) : "");
}

}  // namespace lcokit::io
