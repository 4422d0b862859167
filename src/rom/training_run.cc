#include "lcokit/rom/training_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "lcokit/cfd/forced_run.h"
#include "lcokit/config/setup.h"
#include "lcokit/core/checkpoint_io.h"
#include "lcokit/core/csv.h"
#include "lcokit/core/error.h"
#include "lcokit/core/ode_system.h"
#include "lcokit/core/version.h"
#include "lcokit/march/integrator.h"

namespace lcokit::rom {
namespace {

using Clock = std::chrono::steady_clock;

aero::Motion AeroMotion(const cfd::MotionSample& m) { return {m.h, m.alpha, m.h_dot, m.alpha_dot}; }

// The internal states of an aerodynamic model driven by a prescribed motion: x' = g(motion(t), U, x).
class DrivenAeroStates final : public OdeSystem {
 public:
  DrivenAeroStates(const aero::AeroModel& model, const cfd::PrescribedMotion& motion, double velocity)
      : model_(model), motion_(motion), velocity_(velocity) {}
  int size() const override { return model_.num_states(); }
  EvalStatus Rhs(double t, const double* x, double* xdot) const override {
    aero::Loads loads;
    model_.Evaluate(AeroMotion(motion_.At(t)), velocity_, x, &loads, xdot);
    for (int i = 0; i < size(); ++i)
      if (!std::isfinite(xdot[i])) return EvalStatus::kRecoverable;
    return EvalStatus::kOk;
  }
  EvalStatus Jacobian(double t, const double* x, Eigen::MatrixXd* jac) const override {
    Eigen::MatrixXd full;
    if (!model_.EvaluateJacobian(AeroMotion(motion_.At(t)), velocity_, x, &full)) return EvalStatus::kFatal;
    const int n = size();
    *jac = full.block(2, 5, n, n);
    return EvalStatus::kOk;
  }

 private:
  const aero::AeroModel& model_;
  const cfd::PrescribedMotion& motion_;
  double velocity_;
};

// The hash of a grid's node coordinates (a dataset's grid_hash).
std::string GridHash(const cfd::StructuredGrid& grid) {
  std::string xy;
  for (int j = 0; j <= grid.nj(); ++j)
    for (int i = 0; i <= grid.ni(); ++i) xy += fmt::format("{:.12g},{:.12g};", grid.x(i, j), grid.y(i, j));
  return fmt::format("{:016x}", checkpoint::Checksum(xy));
}

DatasetManifest ManifestOf(const config::Case& c, const std::string& model, double dt, const nlohmann::json& signal) {
  DatasetManifest m;
  m.source = "lcokit";
  m.lcokit_version = Version();
  m.flow_model = model;
  m.velocity = c.flow.velocity;
  m.density = c.flow.density;
  m.kinematic_viscosity = c.flow.kinematic_viscosity;
  m.reynolds = config::FlowScalesOf(c).reynolds();
  m.semichord = c.structure.semichord;
  m.elastic_axis = c.structure.elastic_axis;
  m.time_step = dt;
  m.signal = signal;
  m.conventions = LcokitConventions();
  if (!IsAnalyticModel(model)) {
    m.grid_ni = c.cfd.grid.ni;
    m.grid_nj = c.cfd.grid.nj;
    m.grid_airfoil_cells = c.cfd.grid.airfoil_cells;
  }
  return m;
}

void Append(DatasetRecord* r, double t, const cfd::MotionSample& m, double u, double b) {
  r->t.push_back(t);
  r->s.push_back(u * t / b);
  r->h.push_back(m.h);
  r->alpha.push_back(m.alpha);
  r->hdot.push_back(m.h_dot);
  r->alphadot.push_back(m.alpha_dot);
  r->hddot.push_back(m.h_ddot);
  r->alphaddot.push_back(m.alpha_ddot);
}

TrainingRunSummary RunAnalytic(const config::Case& base, const TrainingRunOptions& o, int steps) {
  config::Case c = base;
  c.aero.UseAnalytic(aero::ParseAnalyticModel(o.model));
  const std::shared_ptr<const aero::AeroModel> model = config::MakeAeroModel(c);
  const double u = c.flow.velocity, b = c.structure.semichord;
  const FlowScales scales = config::FlowScalesOf(c);
  const double q_span = scales.dynamic_pressure() * scales.chord() * c.structure.span;
  TrainingRunSummary out;
  out.manifest = ManifestOf(c, o.model, o.dt, o.signal);
  const int n = model->num_states();
  std::vector<Eigen::VectorXd> states;
  if (n > 0) {
    Eigen::VectorXd x0(n);
    model->SteadyStates(AeroMotion(o.motion->At(0.0)), u, x0.data());
    march::IntegratorOptions io;
    io.relative_tolerance = 1e-10;
    io.absolute_tolerance = 1e-12;
    io.output_interval = o.dt;
    march::Trajectory tr;
    const DrivenAeroStates system(*model, *o.motion, u);
    const march::IntegratorSummary is = march::Integrate(system, 0.0, steps * o.dt, x0, io, &tr);
    if (!is.ok()) {
      out.status = TrainingRunSummary::Status::kDiverged;
      out.message = "the aerodynamic states: " + is.message;
      return out;
    }
    states = tr.y;
  }
  const Eigen::Matrix2d added = model->AddedMass();
  for (int k = 0; k <= steps; ++k) {
    const double t = k * o.dt;
    const cfd::MotionSample m = o.motion->At(t);
    Append(&out.record, t, m, u, b);
    aero::Loads l0;
    std::vector<double> xdot(n);
    model->Evaluate(AeroMotion(m), u, n > 0 ? states[std::min<std::size_t>(k, states.size() - 1)].data() : nullptr,
                    &l0, xdot.data());
    const Eigen::Vector2d loads = Eigen::Vector2d(l0.lift, l0.moment) + added * Eigen::Vector2d(m.h_ddot, m.alpha_ddot);
    out.record.lift.push_back(loads[0]);
    out.record.moment.push_back(loads[1]);
    out.record.cl.push_back(loads[0] / q_span);
    out.record.cd.push_back(0.0);
    out.record.cm.push_back(loads[1] / (q_span * scales.chord()));
    if (o.progress && k % 64 == 0) o.progress(static_cast<double>(k) / steps, fmt::format("t {:.3f} s", t));
  }
  return out;
}

TrainingRunSummary RunRans(const config::Case& c, const TrainingRunOptions& o, int steps) {
  cfd::ForcedRunOptions f = config::ForcedRunOptionsOf(c, o.motion, o.dt, steps);
  if (o.threads > 0) f.solver.threads = o.threads;
  f.checkpoint = o.checkpoint;
  f.fingerprint = o.fingerprint;
  f.resume = o.resume;
  f.progress = o.progress;
  f.log = o.log;
  f.stop_after = o.stop_after;
  const cfd::StructuredGrid grid = config::GenerateChordGrid(c, config::MakeCfdSetup(c));
  const cfd::ForcedRunSummary s = cfd::RunForcedMotion(grid, f);
  TrainingRunSummary out;
  out.manifest = ManifestOf(c, o.model, o.dt, o.signal);
  out.manifest.grid_hash = GridHash(grid);
  if (s.status != cfd::ForcedRunSummary::Status::kComplete) {
    out.status = TrainingRunSummary::Status::kDiverged;
    out.message = s.message;
    return out;
  }
  const double u = c.flow.velocity, b = c.structure.semichord;
  // The start (t = 0: at rest, the steady flow of the held section) and every step.
  const cfd::MotionSample m0 = o.motion->At(0.0);
  Append(&out.record, 0.0, m0, u, b);
  const FlowScales scales = config::FlowScalesOf(c);
  const double q_span = scales.dynamic_pressure() * scales.chord() * c.structure.span;
  const cfd::Loads l0 = s.initial_loads;
  out.record.cl.push_back(l0.cl);
  out.record.cd.push_back(l0.cd);
  out.record.cm.push_back(l0.cm);
  out.record.lift.push_back(l0.cl * q_span);
  out.record.moment.push_back(l0.cm * q_span * scales.chord());
  // The times and the motion exact (the rows hold them to 9 digits, as cfd forced's loads.csv):
  // step n at n dt, the motion there.
  for (std::size_t n = 0; n < s.rows.size(); ++n) {
    const cfd::ForcedLoadsRow& r = s.rows[n];
    const double t = static_cast<double>(n + 1) * o.dt;
    Append(&out.record, t, o.motion->At(t), u, b);
    out.record.cl.push_back(r.cl);
    out.record.cd.push_back(r.cd);
    out.record.cm.push_back(r.cm);
    out.record.lift.push_back(r.lift);
    out.record.moment.push_back(r.moment);
  }
  return out;
}

}  // namespace

bool IsAnalyticModel(const std::string& model) {
  return model == "theodorsen" || model == "quasi-steady";
}

void CheckModelName(const std::string& model, const std::string& where) {
  for (const char* m : {"sa", "sst", "ke", "laminar", "euler", "theodorsen", "quasi-steady"})
    if (model == m) return;
  throw InputError(where, fmt::format("\"{}\" is not one of sa, sst, ke, laminar, euler, theodorsen, quasi-steady", model));
}

void TrainingRunOptions::Validate() const {
  CheckModelName(model, "model");
  LCOKIT_CHECK(motion != nullptr);
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("time_step", fmt::format("{} s must be positive", dt));
  if (!(duration > 0.0) || duration / dt > 1e7)
    throw InputError("duration", fmt::format("{} s in steps of {} s", duration, dt));
}

TrainingRunSummary RunTrainingRecord(const config::Case& c, const TrainingRunOptions& o) {
  o.Validate();
  config::RequirePositiveVelocity(c, "a training record");
  const auto start = Clock::now();
  const int steps = static_cast<int>(std::llround(o.duration / o.dt));
  TrainingRunSummary out = IsAnalyticModel(o.model) ? RunAnalytic(c, o, steps) : RunRans(c, o, steps);
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  out.manifest.wall_seconds = out.seconds;
  return out;
}

Dataset CoupledRunDataset(const config::Case& c, const std::string& model, const march::CoupledRunSummary& s,
                          const nlohmann::json& signal) {
  const march::History& h = s.result.history;
  Dataset d;
  const double dt = h.size() > 1 ? h.t[1] - h.t[0] : 0.0;
  const bool analytic = IsAnalyticModel(model) || model.rfind("rom:", 0) == 0;
  d.manifest = ManifestOf(c, analytic ? (IsAnalyticModel(model) ? model : "rom") : model, dt, signal);
  if (!analytic) d.manifest.grid_hash = GridHash(config::GenerateChordGrid(c, config::MakeCfdSetup(c)));
  d.manifest.wall_seconds = s.wall_seconds;
  d.manifest.notes.push_back("a coupled run (the structure free, the loads of each step's accepted flow solve)");
  const FlowScales scales = config::FlowScalesOf(c);
  const double q_span = scales.dynamic_pressure() * scales.chord() * c.structure.span;
  const double u = c.flow.velocity, b = c.structure.semichord;
  DatasetRecord& r = d.record;
  for (std::size_t i = 0; i < h.size(); ++i) {
    r.t.push_back(h.t[i]);
    r.s.push_back(u * h.t[i] / b);
    r.h.push_back(h.h[i]);
    r.alpha.push_back(h.alpha[i]);
    r.hdot.push_back(h.hdot[i]);
    r.alphadot.push_back(h.alphadot[i]);
    r.hddot.push_back(h.hddot[i]);
    r.alphaddot.push_back(h.alphaddot[i]);
    r.lift.push_back(h.lift[i]);
    r.moment.push_back(h.moment[i]);
    r.cl.push_back(h.lift[i] / q_span);
    r.cm.push_back(h.moment[i] / (q_span * scales.chord()));
    // The drag of step i (log entry i - 1); at the start the first step's.
    r.cd.push_back(s.log.size() == 0 ? 0.0 : s.log.cd[i == 0 ? 0 : std::min(i - 1, s.log.size() - 1)]);
  }
  return d;
}

namespace {

nlohmann::json ReadRunSummary(const std::filesystem::path& run) {
  const std::filesystem::path file = run / "summary.json";
  std::ifstream in(file);
  if (!in) throw InputError(run.string(), "has no summary.json: not the folder of a finished coupled run");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), std::string("not JSON: ") + e.what());
  }
}

double SummaryNumber(const nlohmann::json& j, const std::string& file, const char* group, const char* key) {
  const nlohmann::json* v = group == nullptr ? &j : (j.contains(group) ? &j[group] : nullptr);
  const std::string name = group == nullptr ? key : fmt::format("{}.{}", group, key);
  if (v == nullptr || !v->is_object() || !v->contains(key) || !(*v)[key].is_number())
    throw InputError(file + ": " + name, "missing or not a number (a summary of lco couple?)");
  const double x = (*v)[key].get<double>();
  if (!std::isfinite(x)) throw InputError(file + ": " + name, "not finite");
  return x;
}

// The columns of a CSV file by name, every row; InputError(FILE:ROW, ...) for a bad cell.
std::vector<std::vector<double>> ReadColumns(const std::filesystem::path& path,
                                             const std::vector<std::string>& names) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path.string(), "is empty");
  const std::vector<std::string> header = csv::SplitLine(line);
  std::vector<int> index;
  for (const auto& n : names) {
    const auto it = std::find(header.begin(), header.end(), n);
    if (it == header.end()) throw InputError(path.string() + ":1", fmt::format("no column \"{}\"", n));
    index.push_back(static_cast<int>(it - header.begin()));
  }
  std::vector<std::vector<double>> cols(names.size());
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = csv::SplitLine(line);
    const std::string at = fmt::format("{}:{}", path.string(), row);
    for (std::size_t k = 0; k < names.size(); ++k) cols[k].push_back(csv::Number(cells, index[k], names[k], at));
  }
  return cols;
}

// lco couple's model name from the summary's flow label (config::CfdFlowLabel, or the analytic
// model's own name).
std::string ModelOfFlowLabel(const std::string& label, const std::string& where) {
  for (const char* m : {"sa", "sst", "ke", "laminar", "euler"})
    if (label == config::CfdFlowLabel(m)) return m;
  if (IsAnalyticModel(label) || label.rfind("rom:", 0) == 0) return label;
  throw InputError(where, fmt::format("\"{}\" is not a flow model of lco couple", label));
}

}  // namespace

std::filesystem::path CoupledRunCaseFile(const std::filesystem::path& run) {
  const nlohmann::json j = ReadRunSummary(run);
  const std::string file = (run / "summary.json").string();
  if (!j.contains("case") || !j["case"].is_object() || !j["case"].contains("file") || !j["case"]["file"].is_string())
    throw InputError(file + ": case.file", "missing: give the run's case (--case)");
  return j["case"]["file"].get<std::string>();
}

Dataset ReadCoupledRunDataset(const std::filesystem::path& run, config::Case c) {
  const nlohmann::json j = ReadRunSummary(run);
  const std::string file = (run / "summary.json").string();
  const double velocity = SummaryNumber(j, file, nullptr, "velocity_m_s");
  const double dt = SummaryNumber(j, file, "coupling", "time_step_s");
  if (!(velocity > 0.0) || !(dt > 0.0)) throw InputError(file, "velocity and time step must be positive");
  if (!j.contains("case") || !j["case"].contains("aero_model") || !j["case"]["aero_model"].is_string())
    throw InputError(file + ": case.aero_model", "missing (a summary of lco couple?)");
  const std::string model = ModelOfFlowLabel(j["case"]["aero_model"].get<std::string>(), file + ": case.aero_model");
  c.flow.velocity = velocity;
  march::CoupledRunSummary s;
  march::History& h = s.result.history;
  const std::filesystem::path history = run / "history.csv";
  auto cols = ReadColumns(history, {"t_s", "h_m", "alpha_rad", "hdot_m_s", "alphadot_rad_s", "hddot_m_s2",
                                    "alphaddot_rad_s2", "lift_N", "moment_Nm"});
  if (cols[0].size() < 2) throw InputError(history.string(), "has fewer than two rows");
  for (std::size_t i = 0; i < cols[0].size(); ++i)
    if (std::abs(cols[0][i] - i * dt) > 1e-6 + 1e-9 * i * dt)
      throw InputError(fmt::format("{}:{}", history.string(), i + 2),
                       fmt::format("t_s = {} is not step {} of {} s (summary.json): not one run's record", cols[0][i],
                                   i, dt));
  for (std::size_t i = 0; i < cols[0].size(); ++i) h.t.push_back(i * dt);
  h.h = std::move(cols[1]);
  h.alpha = std::move(cols[2]);
  h.hdot = std::move(cols[3]);
  h.alphadot = std::move(cols[4]);
  h.hddot = std::move(cols[5]);
  h.alphaddot = std::move(cols[6]);
  h.lift = std::move(cols[7]);
  h.moment = std::move(cols[8]);
  const std::filesystem::path coupling = run / "coupling.csv";
  if (std::filesystem::exists(coupling)) s.log.cd = ReadColumns(coupling, {"cd"})[0];
  // CoupledRunDataset reads the log's size from its residuals.
  s.log.residual.assign(s.log.cd.size(), 0.0);
  if (j.contains("integrator") && j["integrator"].is_object() && j["integrator"].contains("wall_seconds") &&
      j["integrator"]["wall_seconds"].is_number())
    s.wall_seconds = j["integrator"]["wall_seconds"].get<double>();
  nlohmann::json signal = {{"type", "coupled run"}, {"run", run.string()}, {"velocity_m_s", velocity},
                           {"verdict", j.value("verdict", "")}};
  if (j.contains("case") && j["case"].contains("alpha0_rad")) signal["alpha0_rad"] = j["case"]["alpha0_rad"];
  if (j.contains("case") && j["case"].contains("h0_m")) signal["h0_m"] = j["case"]["h0_m"];
  Dataset d = CoupledRunDataset(c, model, s, signal);
  d.manifest.source = "lco couple";
  d.manifest.source_file = run.string();
  d.manifest.notes.push_back(fmt::format("read back from {} (history.csv, coupling.csv, summary.json)", run.string()));
  return d;
}

}  // namespace lcokit::rom
