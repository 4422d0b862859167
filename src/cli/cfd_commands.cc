// lco cfd ...: registered here (see issue "The embedded flow module, part 1").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_internal.h"
#include "lcokit/cfd/flow_io.h"
#include "lcokit/cfd/grid.h"
#include "lcokit/cfd/grid_io.h"
#include "lcokit/cfd/solver.h"
#include "lcokit/cfd/time_mean.h"
#include "lcokit/cfd/turbulence.h"
#include "lcokit/core/atomic_file.h"

namespace lcokit::cli {
namespace {

struct GridFlags {
  std::string case_path, out;
  std::optional<int> ni, nj, airfoil_cells;
  std::optional<double> farfield, wall_spacing;
};

nlohmann::json QualityJson(const cfd::GridQuality& q) {
  return {{"wall_orthogonality_deg", q.wall_orthogonality},
          {"first_line_orthogonality_deg", q.first_line_orthogonality},
          {"max_skew_deg", q.max_skew},
          {"max_aspect_ratio", q.max_aspect_ratio},
          {"max_stretching_i", q.max_stretching_i},
          {"max_stretching_j", q.max_stretching_j},
          {"min_area_m2", q.min_area},
          {"total_area_m2", q.total_area},
          {"wall_spacing_min_m", q.wall_spacing_min},
          {"wall_spacing_max_m", q.wall_spacing_max},
          {"cut_height_ratio", q.cut_height_ratio}};
}

int CommandCfdGrid(const GridFlags& f) {
  const config::Case c = config::LoadCase(f.case_path);
  cfd::GridOptions o;
  o.chord = 2.0 * c.structure.semichord;
  if (f.ni) o.ni = *f.ni;
  if (f.nj) o.nj = *f.nj;
  if (f.airfoil_cells) o.airfoil_cells = *f.airfoil_cells;
  if (f.farfield) o.farfield = *f.farfield;
  if (f.wall_spacing) o.wall_spacing = *f.wall_spacing;
  try {
    o.Validate();
  } catch (const InputError& e) {
    std::string flag = e.where();
    std::replace(flag.begin(), flag.end(), '_', '-');
    throw InputError("--" + flag, e.complaint());
  }
  const cfd::Naca4 section = cfd::Naca4::Parse(c.cfd.airfoil, c.source + ":cfd.airfoil");
  PrepareOutputDirectory(f.out);  // All input is valid from here on.
  const std::filesystem::path dir(f.out);

  cfd::GridSummary summary;
  const cfd::StructuredGrid grid = cfd::GenerateCGrid(section, o, &summary);
  {
    AtomicOutputFile xyz(dir / "grid.xyz");
    cfd::WritePlot3d(xyz.stream(), grid);
    xyz.Commit();
    AtomicOutputFile vtk(dir / "grid.vtk");
    cfd::WriteVtk(vtk.stream(), grid);
    vtk.Commit();
    AtomicOutputFile lines(dir / "grid_lines.csv");
    cfd::WriteGridLines(lines.stream(), grid);
    lines.Commit();
  }
  // First-cell y+ estimate from the flat-plate law Cf = 0.026 Re^(-1/7) (White), Re = U c / nu.
  const double re = c.flow.velocity * o.chord / c.flow.kinematic_viscosity;
  const double y_plus =
      re > 0.0 ? o.wall_spacing * re * std::sqrt(0.5 * 0.026 * std::pow(re, -1.0 / 7.0)) : 0.0;
  nlohmann::json j = {{"case", c.source},
                      {"airfoil", "NACA " + section.code},
                      {"options",
                       {{"ni", o.ni},
                        {"nj", o.nj},
                        {"airfoil_cells", o.airfoil_cells},
                        {"wake_cells", o.wake_cells()},
                        {"farfield_chords", o.farfield},
                        {"wall_spacing_chords", o.wall_spacing},
                        {"chord_m", o.chord},
                        {"smoothing_iterations", o.smoothing_iterations},
                        {"smoothing_tolerance", o.smoothing_tolerance},
                        {"relaxation", o.relaxation},
                        {"orthogonal_layers", o.orthogonal_layers}}},
                      {"smoothing",
                       {{"status", cfd::ToString(summary.status)},
                        {"message", summary.message},
                        {"iterations", summary.iterations},
                        {"initial_update", summary.initial_update},
                        {"final_update", summary.final_update}}},
                      {"quality", QualityJson(summary.smoothed)},
                      {"quality_algebraic", QualityJson(summary.algebraic)},
                      {"reynolds", re},
                      {"y_plus_estimate", y_plus},
                      {"seconds", summary.seconds}};
  WriteJson(dir / "grid.json", j);

  const double ch = o.chord, r = o.farfield * ch;
  const std::string script = fmt::format(
      "set output '@grid.png@'\nset terminal pngcairo size 1600,750 enhanced font 'DejaVu "
      "Sans,11'\n"
      "set multiplot layout 1,2 title 'C-grid {}x{} around NACA {} (chord {:.4g} m)'\n"
      "set size ratio -1\nunset key\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n"
      "set title 'near view'\nplot [{}:{}][{}:{}] 'grid_lines.csv' using 1:2 with lines lw 0.5 lc "
      "rgb '#1f4e9c'\n"
      "set title 'far field'\nplot [{}:{}][{}:{}] 'grid_lines.csv' using 1:2 with lines lw 0.5 lc "
      "rgb '#1f4e9c'\n"
      "unset multiplot\n",
      o.ni, o.nj, section.code, ch, -0.15 * ch, 1.25 * ch, -0.35 * ch, 0.35 * ch,
      0.5 * ch - 1.05 * r, ch + 1.05 * r, -1.05 * r, 1.05 * r);
  RunGnuplot(dir, script, {"grid.png"});

  const cfd::GridQuality& q = summary.smoothed;
  std::cout << fmt::format(
      "lco cfd grid: {}x{} cells (NACA {}, {} on the airfoil, far field {} chords) in {:.2f} s\n"
      "  {}\n"
      "  wall orthogonality {:.2f} deg (first interior line {:.2f} deg), max skew {:.1f} deg\n"
      "  max aspect ratio {:.3g}, max stretching i {:.3f} j {:.3f}, min area {:.3g} m^2\n"
      "  wall spacing {:.3g} m ({} chords, y+ ~ {:.2f} at Re {:.3g})\n"
      "  wrote {}/grid.xyz, grid.vtk, grid.json, grid.png\n",
      o.ni, o.nj, section.code, o.airfoil_cells, o.farfield, summary.seconds, summary.message,
      q.wall_orthogonality, q.first_line_orthogonality, q.max_skew, q.max_aspect_ratio,
      q.max_stretching_i, q.max_stretching_j, q.min_area, q.wall_spacing_min, o.wall_spacing,
      y_plus, re, f.out);
  return q.min_area > 0.0 ? 0 : 1;
}

struct PolarFlags {
  std::string case_path, out, alpha, model;
  std::optional<double> velocity;
  std::vector<std::string> set;
  bool no_plots = false;
  bool cold_start = false;
  bool no_unsteady_fallback = false;
};

// "-4,0,4" or "-4:16:2" (from:to:step, inclusive) or a mix "-4:4:2,6,8".
std::vector<double> ParseAlphaList(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  auto number = [&](const std::string& s) {
    size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || !std::isfinite(v) || std::abs(v) > 90.0) {
      throw InputError(
          "--alpha",
          fmt::format("\"{}\" in \"{}\" is not an angle in degrees within [-90, 90]", s, text));
    }
    return v;
  };
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw InputError("--alpha", fmt::format("\"{}\" has an empty entry", text));
    const auto c1 = item.find(':');
    if (c1 == std::string::npos) {
      out.push_back(number(item));
      continue;
    }
    const auto c2 = item.find(':', c1 + 1);
    if (c2 == std::string::npos)
      throw InputError("--alpha", fmt::format("\"{}\": a range is from:to:step", item));
    const double a = number(item.substr(0, c1)), b = number(item.substr(c1 + 1, c2 - c1 - 1)),
                 h = number(item.substr(c2 + 1));
    if (!(h > 0.0) || b < a || (b - a) / h > 1000) {
      throw InputError(
          "--alpha",
          fmt::format("\"{}\": need from <= to and a positive step (at most 1000 angles)", item));
    }
    for (int k = 0; a + k * h <= b + 1e-9 * h; ++k) out.push_back(a + k * h);
  }
  if (out.empty()) throw InputError("--alpha", "no angle given");
  return out;
}

cfd::Limiter ParseLimiter(const std::string& name) {
  if (name == "none") return cfd::Limiter::kNone;
  if (name == "minmod") return cfd::Limiter::kMinmod;
  if (name == "van-leer") return cfd::Limiter::kVanLeer;
  return cfd::Limiter::kVanAlbada;
}

}  // namespace

config::Case LoadCfdCase(const std::string& path, const std::vector<std::string>& set,
                         const std::optional<double>& velocity, const std::string& model,
                         const std::string& what) {
  std::vector<config::Override> overrides;
  for (const auto& a : set) overrides.push_back(config::Override::FromSet(a));
  if (velocity) overrides.push_back({fmt::format("flow.velocity={}", *velocity), "--velocity"});
  if (!model.empty()) overrides.push_back({"cfd.model=\"" + model + "\"", "--model"});
  config::Case c = config::LoadCase(path, overrides);
  if (!(c.flow.velocity > 0.0)) {
    throw InputError(velocity ? "--velocity" : c.source + ":flow.velocity",
                     fmt::format("{} m/s: {} needs a positive velocity", c.flow.velocity, what));
  }
  return c;
}

CfdSetup MakeCfdSetup(const config::Case& c) {
  const config::CfdSettings& k = c.cfd;
  CfdSetup s;
  cfd::GridOptions& go = s.grid;
  go.chord = 2.0 * c.structure.semichord;
  go.ni = k.ni;
  go.nj = k.nj;
  go.airfoil_cells = k.airfoil_cells;
  go.farfield = k.farfield;
  go.wall_spacing = k.wall_spacing;
  try {
    go.Validate();
  } catch (const InputError& e) {
    throw InputError(c.source + ":cfd." + e.where(), e.complaint());
  }
  cfd::SolverOptions& so = s.solver;
  so.model = cfd::ParseTurbulenceModel(k.model, c.source + ":cfd.model");
  so.cfl_max = k.cfl;
  so.cfl_start = std::min(so.cfl_start, k.cfl);
  so.beta = k.beta;
  so.muscl.limiter = ParseLimiter(k.limiter);
  so.stall_control = cfd::ParseStallControl(k.stall_control, c.source + ":cfd.stall_control");
  so.max_iterations = k.max_iterations;
  so.residual_drop = k.residual_drop;
  so.load_tolerance = k.load_tolerance;
  try {
    so.Validate();
  } catch (const InputError& e) {
    throw InputError(c.source + ":" + e.where(), e.complaint());
  }
  s.section = cfd::Naca4::Parse(c.cfd.airfoil, c.source + ":cfd.airfoil");
  s.reynolds = c.flow.velocity * go.chord / c.flow.kinematic_viscosity;
  return s;
}

cfd::StructuredGrid GenerateCheckedGrid(const config::Case& c, const CfdSetup& setup,
                                        cfd::GridSummary* summary) {
  const cfd::GridOptions& go = setup.grid;
  cfd::StructuredGrid grid = cfd::GenerateCGrid(setup.section, go, summary);
  if (!(summary->smoothed.min_area > 0.0)) {
    // Folded before any smoothing: the section itself (an outline that crosses itself) or the
    // algebraic spacing; folded only after it: the smoothing, which the repair could not undo.
    const bool algebraic = !(summary->algebraic.min_area > 0.0);
    throw InputError(
        c.source + ":cfd",
        fmt::format("the {}x{} grid around NACA {} with wall_spacing {:g} and {} airfoil cells "
                    "folds (smallest cell area {:.3g} m^2, {}): {}",
                    go.ni, go.nj, c.cfd.airfoil, go.wall_spacing, go.airfoil_cells,
                    summary->smoothed.min_area,
                    algebraic ? "already before smoothing" : "after smoothing and its repair",
                    algebraic ? "check cfd.airfoil (a thick, highly cambered section can cross "
                                "itself) and the spacing options"
                              : "choose a smaller wall_spacing or more nj"));
  }
  return grid;
}

cfd::StructuredGrid GenerateChordGrid(const config::Case& c, const CfdSetup& setup) {
  cfd::GridSummary summary;
  cfd::StructuredGrid grid = GenerateCheckedGrid(c, setup, &summary);
  const double chord = setup.grid.chord;
  for (int j = 0; j <= grid.nj(); ++j)
    for (int i = 0; i <= grid.ni(); ++i) {
      grid.x(i, j) /= chord;
      grid.y(i, j) /= chord;
    }
  return grid;
}

namespace {

// The time-accurate fallback's settings (cfd.unsteady_*, and cfd.max_inner, cfd.inner_drop as
// `cfd forced`), validated: InputError naming the case key.
cfd::TimeMeanOptions TimeMeanOptionsOf(const config::Case& c) {
  cfd::TimeMeanOptions o;
  o.time = c.cfd.unsteady_time;
  o.transient = c.cfd.unsteady_transient;
  o.dt = c.cfd.unsteady_time_step;
  o.settle_tolerance = c.cfd.unsteady_settle_tolerance;
  o.max_inner = c.cfd.max_inner;
  o.inner_drop = c.cfd.inner_drop;
  try {
    o.Validate();
  } catch (const InputError& e) {
    throw InputError(c.source + ":" + e.where(), e.complaint());
  }
  return o;
}

int CommandCfdPolar(const PolarFlags& f) {
  const config::Case c = LoadCfdCase(f.case_path, f.set, f.velocity, f.model, "a polar");
  const std::vector<double> alphas = ParseAlphaList(f.alpha);
  const CfdSetup setup = MakeCfdSetup(c);
  const config::CfdSettings& k = c.cfd;
  const cfd::GridOptions& go = setup.grid;
  const cfd::SolverOptions& so = setup.solver;
  const cfd::Naca4& section = setup.section;
  const double chord = go.chord;
  const double re = setup.reynolds;
  const bool fallback = !f.no_unsteady_fallback;
  const cfd::TimeMeanOptions to = TimeMeanOptionsOf(c);
  cfd::GridSummary gs;
  const cfd::StructuredGrid grid = GenerateCheckedGrid(c, setup, &gs);
  PrepareOutputDirectory(f.out);  // All input is valid from here on.
  const std::filesystem::path dir(f.out);
  std::cerr << fmt::format(
      "lco cfd polar: NACA {} at Re {:.4g} (U {:g} m/s, c {:g} m), {} model, grid {}x{} ({})\n",
      section.code, re, c.flow.velocity, chord, cfd::ToString(so.model), go.ni, go.nj, gs.message);
  Progress progress(fmt::format("polar {} angles", alphas.size()));
  nlohmann::json points = nlohmann::json::array();
  // The first eleven columns are those of the steady polar; the rest are filled for the points
  // computed time-accurately (empty otherwise).
  std::string csv =
      "alpha_deg,cl,cd,cd_pressure,cd_friction,cm,converged,status,iterations,residual_drop,"
      "seconds,steady_status,cl_min,cl_max,cl_rms,cd_min,cd_max,cd_rms,cm_min,cm_max,cm_rms,"
      "frequency_hz,strouhal,cl_half_difference,cd_half_difference,cm_half_difference,"
      "physical_steps,inner_iterations_mean\n";
  std::unique_ptr<cfd::FlowSolver> previous;
  int threads = 0;  // What the solver uses (SolverOptions::threads, capped by OMP_NUM_THREADS).
  int failed = 0, unsteady_points = 0, converged_points = 0;
  double steady_iterations = 0.0, steady_angles = 0.0;
  std::vector<std::string> tags, unsteady_tags;
  std::vector<double> unsteady_alphas;
  for (size_t n = 0; n < alphas.size(); ++n) {
    cfd::FlowConditions fc;
    fc.alpha_deg = alphas[n];
    fc.reynolds = re;
    fc.moment_reference = {k.moment_reference, 0.0};
    // Warm start from the previous angle if it converged (far fewer iterations along a polar).
    auto start_solver = [&](const cfd::SolverOptions& options) {
      auto out = std::make_unique<cfd::FlowSolver>(grid, chord, fc, options);
      if (previous && !f.cold_start) out->CopyStateFrom(*previous);
      return out;
    };
    auto solver = start_solver(so);
    threads = solver->options().threads;
    // Progress within the angle: 0.8 at the expected iteration count (600, then the mean of the
    // steady angles so far), then on towards 1 without reaching it, so that a slow point does
    // not show 100 % and an ETA of 0 s for most of its iterations (it did until 2026-12-14).
    const double expected = std::clamp(
        steady_angles > 0 ? steady_iterations / steady_angles : 600.0, 1.0,
        static_cast<double>(so.max_iterations));
    auto solve = [&](cfd::FlowSolver& flow) {
      return flow.SolveSteady([&](const cfd::IterationRecord& r) {
        const double it = r.iteration;
        const double within = it <= expected ? 0.8 * it / expected : 1.0 - 0.2 * expected / it;
        progress.Update(
            (n + within) / alphas.size(),
            fmt::format("alpha {:g} deg, iteration {}, CL {:.4f}", alphas[n], r.iteration, r.cl));
      });
    };
    cfd::SteadySummary s = solve(*solver);
    // A point that diverges is retried once, from the same start, at a quarter of the CFL: the
    // seed grid's Euler 16 and 20 deg diverge at CFL 200 and converge at 50, to the flows the
    // time-accurate fallback found (studies/cfd-validation/RESULTS.md, problem 15).
    cfd::SolverOptions used = so;
    double retried_cfl = 0.0;
    if (s.status == cfd::SteadySummary::Status::kDiverged && so.cfl_max > so.cfl_start) {
      used.cfl_max = std::max(so.cfl_start, 0.25 * so.cfl_max);
      retried_cfl = used.cfl_max;
      std::cerr << fmt::format("WARNING:   alpha {:g} deg: {}; retrying at CFL {:g}\n", alphas[n],
                               s.message, used.cfl_max);
      const cfd::SteadySummary first = s;
      solver = start_solver(used);
      s = solve(*solver);
      s.seconds += first.seconds;
      s.message = fmt::format("{} (at CFL {:g}, after diverging at CFL {:g}, iteration {})",
                              s.message, used.cfl_max, so.cfl_max, first.iterations);
    }
    const bool converged = s.status == cfd::SteadySummary::Status::kConverged;
    steady_iterations += s.iterations;
    ++steady_angles;
    const std::string tag = fmt::format("a{:+07.2f}", alphas[n]);
    tags.push_back(tag);
    std::cerr << (converged ? "" : "WARNING: ")
              << fmt::format("  alpha {:g} deg: {}\n", alphas[n], s.message);

    // No steady state: the point time-accurately, from the steady iterate (from the last angle
    // that did not diverge, or the free stream, after a divergence), on its own solver so that
    // the next angle starts from the steady iterate as without the fallback.
    std::unique_ptr<cfd::FlowSolver> marched;
    std::optional<cfd::TimeMeanSummary> u;
    cfd::WallDistribution mean_wall;
    std::string start;
    if (!converged && fallback) {
      marched = std::make_unique<cfd::FlowSolver>(grid, chord, fc, used);
      if (s.status != cfd::SteadySummary::Status::kDiverged) {
        marched->CopyStateFrom(*solver);
        start = "the steady iterate";
      } else if (previous) {
        marched->CopyStateFrom(*previous);
        start = fmt::format("the flow at {:g} deg", previous->conditions().alpha_deg);
      } else {
        start = "the free stream";
      }
      const int steps = static_cast<int>(std::llround(to.time / to.dt));
      std::cerr << fmt::format(
          "  alpha {:g} deg: time-accurate from {}, {} steps of {:g} c/U ({:g} c/U, the first {:g} "
          "discarded)\n",
          alphas[n], start, steps, to.dt, to.time, to.transient);
      Progress up(fmt::format("  alpha {:g} deg time-accurate", alphas[n]));
      int wall_samples = 0;
      u = cfd::SolveTimeMean(*marched, to, [&](const cfd::PhysicalStepRecord& r) {
        up.Update(static_cast<double>(r.step) / steps,
                  fmt::format("t {:.2f} c/U, CL {:.4f}, {} inner", r.time, r.loads.cl,
                              r.inner_iterations));
        if (r.diverged || r.time <= to.transient + 1e-9 * to.dt) return;
        // Time-mean wall distributions (Cp, Cf, y+) over the averaging window.
        const cfd::WallDistribution w = marched->ComputeWallDistribution();
        if (wall_samples++ == 0) {
          mean_wall = w;
        } else {
          for (size_t q = 0; q < w.cp.size(); ++q) {
            mean_wall.cp[q] += w.cp[q];
            mean_wall.cf[q] += w.cf[q];
            mean_wall.y_plus[q] += w.y_plus[q];
          }
        }
      });
      for (size_t q = 0; q < mean_wall.cp.size(); ++q) {
        mean_wall.cp[q] /= wall_samples;
        mean_wall.cf[q] /= wall_samples;
        mean_wall.y_plus[q] /= wall_samples;
      }
      up.Done(cfd::ToString(u->status));
      std::cerr << (u->status == cfd::TimeMeanSummary::Status::kSettled ? "" : "WARNING: ")
                << fmt::format("  alpha {:g} deg: {}\n", alphas[n], u->message);
    }
    const bool time_mean = u && u->status != cfd::TimeMeanSummary::Status::kDiverged;
    const bool settled = u && u->status == cfd::TimeMeanSummary::Status::kSettled;
    std::string status = cfd::ToString(s.status);
    if (u) {
      status = !time_mean ? "diverged" : settled ? "unsteady" : "unsteady not settled";
      if (time_mean) {
        ++unsteady_points;
        unsteady_tags.push_back(tag);
        unsteady_alphas.push_back(alphas[n]);
      }
    }
    if (!converged && !settled) ++failed;
    if (converged) ++converged_points;
    {
      const cfd::FlowSolver& shown = time_mean ? *marched : *solver;
      AtomicOutputFile vtk(dir / ("flow_" + tag + ".vtk"));
      cfd::WriteFlowVtk(vtk.stream(), shown, chord);
      vtk.Commit();
      AtomicOutputFile wall(dir / ("wall_" + tag + ".csv"));
      cfd::WriteWallCsv(wall.stream(), time_mean ? mean_wall : solver->ComputeWallDistribution());
      wall.Commit();
      AtomicOutputFile hist(dir / ("history_" + tag + ".csv"));
      cfd::WriteHistoryCsv(hist.stream(), s.history);
      hist.Commit();
      if (u) {
        AtomicOutputFile th(dir / ("unsteady_" + tag + ".csv"));
        th.stream() << "t,t_s,cl,cd,cm,cd_pressure,cd_friction,inner_iterations,inner_converged\n";
        for (const cfd::PhysicalStepRecord& r : u->history)
          th.stream() << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{}\n",
                                     r.time, r.time * chord / c.flow.velocity, r.loads.cl,
                                     r.loads.cd, r.loads.cm, r.loads.cd_pressure,
                                     r.loads.cd_friction, r.inner_iterations,
                                     r.inner_converged ? 1 : 0);
        th.Commit();
      }
    }
    const cfd::Loads& l = time_mean ? u->mean : s.loads;
    const double seconds = s.seconds + (u ? u->seconds : 0.0);
    csv += fmt::format("{:g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{},{},{},{:.3e},{:.3f}", alphas[n],
                       l.cl, l.cd, l.cd_pressure, l.cd_friction, l.cm, converged ? 1 : 0, status,
                       s.iterations, s.residual_drop, seconds);
    const double hz = time_mean ? u->frequency * c.flow.velocity / chord : 0.0;
    if (time_mean) {
      csv += fmt::format(
          ",{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{:.4g},"
          "{:.4g},{:.4g},{},{:.2f}\n",
          cfd::ToString(s.status), u->cl.min, u->cl.max, u->cl.rms, u->cd.min, u->cd.max,
          u->cd.rms, u->cm.min, u->cm.max, u->cm.rms, hz, u->frequency, u->cl.half_difference(),
          u->cd.half_difference(), u->cm.half_difference(), u->steps, u->inner_iterations_mean);
    } else {
      csv += "," + cfd::ToString(s.status) + std::string(16, ',') + "\n";
    }
    nlohmann::json point = {{"alpha_deg", alphas[n]},
                            {"cl", l.cl},
                            {"cd", l.cd},
                            {"cm", l.cm},
                            {"cd_pressure", l.cd_pressure},
                            {"cd_friction", l.cd_friction},
                            {"converged", converged},
                            {"status", status},
                            {"iterations", s.iterations},
                            {"residual_drop", s.residual_drop},
                            {"seconds", seconds},
                            {"message", u ? u->message : s.message},
                            {"retried_at_cfl", retried_cfl},  // 0: not retried.
                            {"flow_file", "flow_" + tag + ".vtk"},
                            {"wall_file", "wall_" + tag + ".csv"}};
    if (u) {
      auto stats = [](const cfd::SampleStatistics& x) {
        return nlohmann::json{{"mean", x.mean},
                              {"min", x.min},
                              {"max", x.max},
                              {"rms", x.rms},
                              {"first_half_mean", x.first_half_mean},
                              {"second_half_mean", x.second_half_mean}};
      };
      const double sin_a = std::abs(std::sin(alphas[n] * M_PI / 180.0));
      point["steady"] = {{"status", cfd::ToString(s.status)},
                         {"iterations", s.iterations},
                         {"residual_drop", s.residual_drop},
                         {"seconds", s.seconds},
                         {"message", s.message},
                         {"cl", s.loads.cl},
                         {"cd", s.loads.cd},
                         {"cm", s.loads.cm}};
      point["unsteady"] = {
          {"status", cfd::ToString(u->status)},
          {"message", u->message},
          {"start", start},
          {"steps", u->steps},
          {"samples", u->samples},
          {"window_c_over_u", u->window},
          {"cl", time_mean ? stats(u->cl) : nlohmann::json()},
          {"cd", time_mean ? stats(u->cd) : nlohmann::json()},
          {"cm", time_mean ? stats(u->cm) : nlohmann::json()},
          {"frequency_hz", hz},
          {"strouhal_chord", time_mean ? u->frequency : 0.0},
          {"strouhal_projected_height", time_mean ? u->frequency * sin_a : 0.0},
          {"frequency_resolution_hz",
           time_mean && u->window > 0.0 ? c.flow.velocity / chord / u->window : 0.0},
          {"inner_iterations_mean", u->inner_iterations_mean},
          {"steps_inner_not_converged", u->steps_inner_not_converged},
          {"seconds", u->seconds},
          {"history_file", "unsteady_" + tag + ".csv"}};
    }
    points.push_back(point);
    if (s.status != cfd::SteadySummary::Status::kDiverged) previous = std::move(solver);
  }
  progress.Done();
  {
    AtomicOutputFile out(dir / "polar.csv");
    out.stream() << csv;
    out.Commit();
  }
  nlohmann::json j = {{"case", c.source},
                      {"airfoil", "NACA " + section.code},
                      {"conditions",
                       {{"velocity_m_s", c.flow.velocity},
                        {"chord_m", chord},
                        {"kinematic_viscosity_m2_s", c.flow.kinematic_viscosity},
                        {"reynolds", re},
                        {"moment_reference_chords", k.moment_reference}}},
                      {"solver",
                       {{"model", cfd::ToString(so.model)},
                        {"beta", so.beta},
                        {"cfl", so.cfl_max},
                        {"limiter", k.limiter},
                        {"threads", threads},
                        {"stall_control", cfd::ToString(cfd::ResolveStallControl(so.stall_control, so.model))},
                        {"max_iterations", so.max_iterations},
                        {"residual_drop", so.residual_drop},
                        {"load_tolerance", so.load_tolerance},
                        {"warm_start", !f.cold_start}}},
                      {"unsteady_fallback",
                       fallback ? nlohmann::json{{"time_c_over_u", to.time},
                                                 {"transient_c_over_u", to.transient},
                                                 {"time_step_c_over_u", to.dt},
                                                 {"time_step_s", to.dt * chord / c.flow.velocity},
                                                 {"max_inner", to.max_inner},
                                                 {"inner_drop", to.inner_drop},
                                                 {"settle_tolerance", to.settle_tolerance},
                                                 {"point_vortex", so.point_vortex}}
                                : nlohmann::json(false)},
                      {"grid",
                       {{"ni", go.ni},
                        {"nj", go.nj},
                        {"airfoil_cells", go.airfoil_cells},
                        {"farfield_chords", go.farfield},
                        {"wall_spacing_chords", go.wall_spacing},
                        {"smoothing", gs.message}}},
                      {"points", points},
                      {"not_converged", failed},
                      {"unsteady_points", unsteady_points}};
  WriteJson(dir / "polar.json", j);

  if (!f.no_plots) {
    std::string cp_plot, cf_plot, res_plot;
    for (size_t n = 0; n < tags.size(); ++n) {
      const std::string sep = n == 0 ? "" : ", ";
      cp_plot += fmt::format("{}'wall_{}.csv' using 1:(-$3) with lines lw 1.5 title '{:g} deg'",
                             sep, tags[n], alphas[n]);
      cf_plot += fmt::format("{}'wall_{}.csv' using 1:4 with lines lw 1.2 title '{:g} deg'", sep,
                             tags[n], alphas[n]);
      res_plot += fmt::format("{}'history_{}.csv' using 1:4 with lines lw 1.2 title '{:g} deg'",
                              sep, tags[n], alphas[n]);
    }
    const std::string title =
        fmt::format("NACA {}, Re {:.3g}, {}", section.code, re, cfd::ToString(so.model));
    const std::string script = fmt::format(
        "set datafile separator ','\nset terminal pngcairo size 1500,500 enhanced font 'DejaVu "
        "Sans,11'\n"
        "set output '@polar.png@'\nset multiplot layout 1,3 title '{0}'\nset grid\nunset key\n"
        "set key bottom right\n"
        // Filled circles: converged; open squares with min..max bars: time means of unsteady
        // points; crosses: snapshots of points that neither converged nor were time-averaged.
        "conv(x) = strcol(8) eq 'converged' ? x : NaN\n"
        "unst(x) = (strcol(8) eq 'unsteady' || strcol(8) eq 'unsteady not settled') ? x : NaN\n"
        "snap(x) = strcol(8) eq 'not converged' && abs($2) < 10 ? x : NaN\n"
        "set xlabel 'alpha (deg)'\nset ylabel 'CL'\nplot 'polar.csv' skip 1 using 1:(conv($2)) "
        "with linespoints pt 7 lc rgb '#1f4e9c' title 'steady', '' skip 1 using 1:(unst($2)):13:14 "
        "with yerrorbars pt 4 ps 1.3 lc rgb '#c05a00' title 'unsteady: mean, min..max', '' skip 1 "
        "using 1:(snap($2)) with points pt 2 lc rgb '#888888' title 'not converged'\n"
        "set xlabel 'CD'\nset ylabel 'CL'\nplot 'polar.csv' skip 1 using (conv($3)):2 with "
        "linespoints pt 7 lc rgb '#9c1f1f' title 'steady', '' skip 1 using (unst($3)):2:16:17:13:14 "
        "with xyerrorbars pt 4 ps 1.3 lc rgb '#c05a00' title 'unsteady', '' skip 1 using "
        "(snap($3)):2 with points pt 2 lc rgb '#888888' title 'not converged'\n"
        "set xlabel 'alpha (deg)'\nset ylabel 'CM (about x/c = {1:g})'\nplot 'polar.csv' skip 1 "
        "using 1:(conv($6)) with linespoints pt 7 lc rgb '#1f7a3a' title 'steady', '' skip 1 using "
        "1:(unst($6)):19:20 with yerrorbars pt 4 ps 1.3 lc rgb '#c05a00' title 'unsteady', '' skip "
        "1 using 1:(snap($6)) with points pt 2 lc rgb '#888888' title 'not converged'\n"
        "unset multiplot\nset key default\n"
        "set terminal pngcairo size 1000,650 enhanced font 'DejaVu Sans,11'\nset key outside "
        "right\n"
        "set output '@cp.png@'\nset title 'Pressure: {0}'\nset xlabel 'x/c'\nset ylabel "
        "'-Cp'\nplot {2}\n"
        "set output '@cf.png@'\nset title 'Skin friction: {0}'\nset ylabel 'Cf'\nplot {3}\n"
        "set output '@convergence.png@'\nset title 'Convergence: {0}'\nset xlabel 'iteration'\n"
        "set ylabel 'RMS x-momentum residual'\nset logscale y\nplot {4}\n",
        title, k.moment_reference, cp_plot,
        so.model == cfd::TurbulenceModel::kEuler ? cp_plot : cf_plot, res_plot);
    std::vector<std::string> outputs = {"polar.png", "cp.png", "cf.png", "convergence.png"};
    std::string unsteady_script;
    if (!unsteady_tags.empty()) {
      std::string cl_plot, cd_plot;
      for (size_t n = 0; n < unsteady_tags.size(); ++n) {
        const std::string sep = n == 0 ? "" : ", ";
        cl_plot += fmt::format("{}'unsteady_{}.csv' using 1:3 with lines lw 1.2 title '{:g} deg'",
                               sep, unsteady_tags[n], unsteady_alphas[n]);
        cd_plot += fmt::format("{}'unsteady_{}.csv' using 1:4 with lines lw 1.2 title '{:g} deg'",
                               sep, unsteady_tags[n], unsteady_alphas[n]);
      }
      unsteady_script = fmt::format(
          "set terminal pngcairo size 1400,500 enhanced font 'DejaVu Sans,11'\n"
          "set output '@unsteady.png@'\nunset logscale y\nunset title\nset multiplot layout 1,2 title "
          "'Time-accurate points: {0} (averaged after t = {1:g} c/U)'\nset grid\nset key\n"
          "set xlabel 't (c/U)'\nset ylabel 'CL'\nset arrow 1 from {1:g}, graph 0 to {1:g}, "
          "graph 1 nohead dt 2\nplot {2}\nset ylabel 'CD'\nplot {3}\nunset multiplot\n",
          title, to.transient, cl_plot, cd_plot);
      outputs.push_back("unsteady.png");
    }
    RunGnuplot(dir, script + unsteady_script, outputs);
  }
  std::cout << fmt::format(
      "lco cfd polar: {} angles, {} converged{}; wrote {}/polar.csv, polar.json, flow_*.vtk, "
      "wall_*.csv{}{}\n",
      alphas.size(), converged_points,
      unsteady_points > 0 ? fmt::format(", {} time-accurate (unsteady)", unsteady_points) : "",
      f.out, unsteady_points > 0 ? ", unsteady_*.csv" : "",
      f.no_plots ? "" : unsteady_points > 0 ? ", polar.png, cp.png, cf.png, convergence.png, unsteady.png"
                                            : ", polar.png, cp.png, cf.png, convergence.png");
  for (const auto& p : points) {
    std::cout << fmt::format("  alpha {:6.2f} deg  CL {:8.5f}  CD {:8.5f}  CM {:8.5f}  {} ",
                             p["alpha_deg"].get<double>(), p["cl"].get<double>(),
                             p["cd"].get<double>(), p["cm"].get<double>(),
                             p["status"].get<std::string>());
    if (p.contains("unsteady") && !p["unsteady"]["cl"].is_null()) {
      const nlohmann::json& q = p["unsteady"];
      std::cout << fmt::format("(time mean; CL {:.4f}..{:.4f}, f {:.3g} Hz, St_c {:.3f}; {} steps)\n",
                               q["cl"]["min"].get<double>(), q["cl"]["max"].get<double>(),
                               q["frequency_hz"].get<double>(), q["strouhal_chord"].get<double>(),
                               q["steps"].get<int>());
    } else {
      std::cout << fmt::format("({} iterations)\n", p["iterations"].get<int>());
    }
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace

void AddCfdCommands(CLI::App& app, int* exit_code) {
  CLI::App* cfd = app.add_subcommand("cfd", "Embedded flow solver: grids and steady polars");
  cfd->require_subcommand(1);
  auto flags = std::make_shared<GridFlags>();
  CLI::App* grid = cfd->add_subcommand("grid",
                                       "C-grid around the case's NACA 4-digit section "
                                       "(cfd.airfoil): Plot3D, VTK, PNG and a quality report");
  grid->add_option("case", flags->case_path, "Case file (TOML)")->required();
  grid->add_option("--ni", flags->ni, "Cells around the C (default 300)");
  grid->add_option("--nj", flags->nj, "Cells normal to the wall (default 40, >= 4)");
  grid->add_option("--airfoil-cells", flags->airfoil_cells,
                   "Cells on the airfoil (default 200, even, < ni)");
  grid->add_option("--farfield", flags->farfield, "Far-field radius, chords (default 10, > 1)");
  grid->add_option("--wall-spacing", flags->wall_spacing,
                   "First cell height, chords (default 1e-4)");
  grid->add_option("--out", flags->out, "Output folder")->required();
  grid->callback([flags, exit_code]() { *exit_code = CommandCfdGrid(*flags); });

  auto pf = std::make_shared<PolarFlags>();
  CLI::App* polar = cfd->add_subcommand("polar",
                                        "Steady RANS polar of the case's section at flow.velocity: "
                                        "polar.csv/json, Cp/Cf plots, VTK flow files");
  polar->add_option("case", pf->case_path, "Case file (TOML)")->required();
  polar->add_option("--alpha", pf->alpha, "Angles, deg: a list -4,0,4 and/or ranges from:to:step")
      ->required();
  polar->add_option("--model", pf->model,
                    "euler | laminar | sa | sst | ke (cfd.model, default sa)");
  polar->add_option("--velocity", pf->velocity, "Free-stream velocity, m/s (flow.velocity)");
  polar->add_option("--set", pf->set, "Override a case key: --set cfd.ni=400 (repeatable)");
  polar->add_flag("--cold-start", pf->cold_start,
                  "Start every angle from the free stream (default: from the previous angle)");
  polar->add_flag("--no-unsteady-fallback", pf->no_unsteady_fallback,
                  "Report a point that does not converge as such (default: compute it "
                  "time-accurately and report its time mean, cfd.unsteady_*)");
  polar->add_flag("--no-plots", pf->no_plots, "Skip the PNG plots");
  polar->add_option("--out", pf->out, "Output folder")->required();
  polar->callback([pf, exit_code]() { *exit_code = CommandCfdPolar(*pf); });

  AddCfdForcedCommand(cfd, exit_code);
}

}  // namespace lcokit::cli
