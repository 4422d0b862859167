#include "lcokit/coupling/partitioned.h"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lcokit/core/checkpoint_io.h"
#include "lcokit/core/error.h"

namespace lcokit::coupling {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// BDF coefficients: D(z) = (c0 z^{n+1} - c1 z^n + c2 z^{n-1}) / dt.
struct Bdf {
  double c0, c1, c2;
};
Bdf BdfOfStep(int completed_steps) {
  return completed_steps >= 1 ? Bdf{1.5, 2.0, 0.5} : Bdf{1.0, 1.0, 0.0};
}

using checkpoint::Get;
using checkpoint::Put;
void PutMagic(std::ostream& os, const char (&magic)[9]) { os.write(magic, 8); }
void GetMagic(std::istream& is, const char (&magic)[9], const std::string& where,
              const char* what) {
  char m[8];
  is.read(m, 8);
  if (!is || std::string(m, 8) != std::string(magic, 8))
    throw InputError(where, fmt::format("is not a checkpoint of {} (or of another version)", what));
}

using Vector6 = Eigen::Matrix<double, 6, 1>;
Vector6 AsVector(const InterfaceMotion& m) {
  Vector6 v;
  v << m.h, m.alpha, m.hdot, m.alphadot, m.hddot, m.alphaddot;
  return v;
}
InterfaceMotion AsMotion(const Vector6& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

// ---------------------------------------------------------------------------------------------
// Analytic aerodynamics as a flow module.
class AnalyticFlowModule final : public FlowModule {
 public:
  AnalyticFlowModule(std::shared_ptr<const aero::AeroModel> model, double velocity)
      : model_(std::move(model)), velocity_(velocity), n_(model_->num_states()) {
    x_n_ = x_nm1_ = x_ = Eigen::VectorXd::Zero(n_);
  }
  std::string name() const override { return model_->name(); }
  Eigen::Matrix2d AddedMass() const override { return model_->AddedMass(); }

  FlowSolveRecord Initialise(const InterfaceMotion& start, double dt) override {
    dt_ = dt;
    step_ = 0;
    model_->SteadyStates(ToAero(start), velocity_, x_n_.data());
    x_nm1_ = x_ = x_n_;
    return LoadsAt(start, x_n_);
  }
  void Resume(const InterfaceMotion&, double dt, std::istream& is,
              const std::string& where) override {
    dt_ = dt;
    GetMagic(is, kMagic, where, "an analytic flow module");
    std::int32_t step = 0, n = 0;
    Get(is, &step, where);
    Get(is, &n, where);
    if (n != n_) throw InputError(where, fmt::format("checkpoint of a model with {} states", n));
    for (int i = 0; i < n_; ++i) Get(is, &x_n_[i], where);
    for (int i = 0; i < n_; ++i) Get(is, &x_nm1_[i], where);
    step_ = step;
    x_ = x_n_;
  }
  void BeginStep(const InterfaceMotion&) override { x_ = x_n_; }
  FlowSolveRecord Solve(const InterfaceMotion& m) override {
    const auto t0 = Clock::now();
    // BDF for the states: c0 x / dt - g(m, x) = (c1 x^n - c2 x^{n-1}) / dt, Newton with the
    // model's exact Jacobian (one iteration for the linear Jones-Wagner states).
    const Bdf b = BdfOfStep(step_);
    const aero::Motion am = ToAero(m);
    FlowSolveRecord r;
    if (n_ > 0) {
      const Eigen::VectorXd rhs = (b.c1 * x_n_ - b.c2 * x_nm1_) / dt_;
      Eigen::MatrixXd jac;
      aero::Loads loads;
      Eigen::VectorXd xdot(n_);
      for (int it = 0; it < 20; ++it) {
        model_->Evaluate(am, velocity_, x_.data(), &loads, xdot.data());
        const Eigen::VectorXd g = b.c0 / dt_ * x_ - xdot - rhs;
        model_->EvaluateJacobian(am, velocity_, x_.data(), &jac);
        const Eigen::MatrixXd dg =
            b.c0 / dt_ * Eigen::MatrixXd::Identity(n_, n_) - jac.block(2, 5, n_, n_);
        const Eigen::VectorXd dx = dg.partialPivLu().solve(-g);
        x_ += dx;
        if (dx.lpNorm<Eigen::Infinity>() <= 1e-14 * (1.0 + x_.lpNorm<Eigen::Infinity>())) break;
      }
    }
    r = LoadsAt(m, x_);
    r.flow_seconds = Seconds(t0);
    return r;
  }
  void EndStep() override {
    x_nm1_ = x_n_;
    x_n_ = x_;
    ++step_;
  }
  void Save(std::ostream& os) const override {
    PutMagic(os, kMagic);
    Put<std::int32_t>(os, step_);
    Put<std::int32_t>(os, n_);
    for (int i = 0; i < n_; ++i) Put(os, x_n_[i]);
    for (int i = 0; i < n_; ++i) Put(os, x_nm1_[i]);
  }

 private:
  static constexpr char kMagic[9] = "LCOAER01";
  static aero::Motion ToAero(const InterfaceMotion& m) {
    return {m.h, m.alpha, m.hdot, m.alphadot};
  }
  FlowSolveRecord LoadsAt(const InterfaceMotion& m, const Eigen::VectorXd& x) const {
    aero::Loads l0;
    Eigen::VectorXd xdot(n_);
    model_->Evaluate(ToAero(m), velocity_, x.data(), &l0, xdot.data());
    const Eigen::Vector2d total =
        Eigen::Vector2d(l0.lift, l0.moment) + model_->AddedMass() * Eigen::Vector2d(m.hddot, m.alphaddot);
    FlowSolveRecord r;
    r.loads = {total[0], total[1]};
    if (!std::isfinite(total[0]) || !std::isfinite(total[1])) {
      r.diverged = true;
      r.message = "non-finite aerodynamic loads";
    }
    return r;
  }

  std::shared_ptr<const aero::AeroModel> model_;
  double velocity_;
  int n_;
  double dt_ = 0.0;
  int step_ = 0;
  Eigen::VectorXd x_n_, x_nm1_, x_;
};

}  // namespace

std::unique_ptr<FlowModule> MakeAnalyticFlowModule(std::shared_ptr<const aero::AeroModel> model,
                                                   double velocity) {
  LCOKIT_CHECK(model != nullptr);
  return std::make_unique<AnalyticFlowModule>(std::move(model), velocity);
}

// ---------------------------------------------------------------------------------------------
// Structure.

StructureStepper::StructureStepper(structure::NataStructure structure)
    : structure_(std::move(structure)) {}

InterfaceMotion StructureStepper::Solution::motion() const {
  return {y[0], y[1], y[2], y[3], qddot[0], qddot[1]};
}

InterfaceMotion StructureStepper::motion() const {
  return {y_n_[0], y_n_[1], y_n_[2], y_n_[3], a_n_[0], a_n_[1]};
}

void StructureStepper::Start(const Eigen::Vector4d& y0, const InterfaceLoads& loads0,
                             const Eigen::Matrix2d& added_mass) {
  step_ = 0;
  y_n_ = y_nm1_ = y0;
  f_n_ = f_nm1_ = loads0;
  // (M - B A) q'' = f + B [L0; M0] with [L; M] = [L0; M0] + A q'': loads0 holds the loads at
  // zero acceleration.
  const double q[2] = {y0[0], y0[1]}, v[2] = {y0[2], y0[3]};
  double f[2], m[4];
  structure_.InternalForces(q, v, f);
  structure_.MassMatrix(y0[1], m);
  Eigen::Matrix2d mass;
  mass << m[0], m[1], m[2], m[3];
  const Eigen::Matrix2d b = Eigen::Vector2d(-1.0, 1.0).asDiagonal();
  a_n_ = (mass - b * added_mass)
             .partialPivLu()
             .solve(Eigen::Vector2d(f[0] - loads0.lift, f[1] + loads0.moment));
  f_n_ = f_nm1_ = {loads0.lift + (added_mass * a_n_)[0], loads0.moment + (added_mass * a_n_)[1]};
}

StructureStepper::Solution StructureStepper::Solve(const InterfaceLoads& loads, double dt) const {
  const Bdf b = BdfOfStep(step_);
  // Unknown y = (q, v) at t_{n+1}:
  //   R_q = D(q) - v = 0,   R_v = M(alpha) D(v) - f(q, v) - [-L; M] = 0.
  const Eigen::Vector4d hist = (b.c1 * y_n_ - b.c2 * y_nm1_) / dt;
  Solution s;
  s.y = y_n_ + dt * Eigen::Vector4d(y_n_[2], y_n_[3], a_n_[0], a_n_[1]);
  const double k = b.c0 / dt;
  for (int it = 1; it <= 30; ++it) {
    const double q[2] = {s.y[0], s.y[1]}, v[2] = {s.y[2], s.y[3]};
    double f[2], dfdq[2][2], dfdv[2][2], m[4];
    structure_.InternalForcesWithJacobian(q, v, f, dfdq, dfdv);
    structure_.MassMatrix(s.y[1], m);
    const double ds = structure_.CouplingDerivative(s.y[1]);
    const Eigen::Vector4d d = k * s.y - hist;  // D(q), D(v).
    Eigen::Vector4d r;
    r[0] = d[0] - s.y[2];
    r[1] = d[1] - s.y[3];
    r[2] = m[0] * d[2] + m[1] * d[3] - f[0] + loads.lift;
    r[3] = m[2] * d[2] + m[3] * d[3] - f[1] - loads.moment;
    Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
    j(0, 0) = k;
    j(0, 2) = -1.0;
    j(1, 1) = k;
    j(1, 3) = -1.0;
    for (int i = 0; i < 2; ++i)
      for (int c = 0; c < 2; ++c) {
        j(2 + i, c) = -dfdq[i][c];
        j(2 + i, 2 + c) = k * m[2 * i + c] - dfdv[i][c];
      }
    // dM/dalpha D(v): M = [[m_t, S], [S, I]], dS/dalpha = ds.
    j(2, 1) += ds * d[3];
    j(3, 1) += ds * d[2];
    const Eigen::Vector4d dy = j.partialPivLu().solve(-r);
    s.y += dy;
    s.newton_iterations = it;
    if (!dy.allFinite()) break;
    const Eigen::Vector4d scale = s.y.cwiseAbs().cwiseMax(Eigen::Vector4d::Constant(1e-3));
    if ((dy.cwiseAbs().array() <= 1e-13 * scale.array()).all()) {
      s.converged = true;
      break;
    }
  }
  s.qddot = (k * s.y - hist).tail<2>();
  if (!s.y.allFinite() || !s.qddot.allFinite()) s.converged = false;
  return s;
}

void StructureStepper::Accept(const Solution& solution, const InterfaceLoads& loads) {
  y_nm1_ = y_n_;
  y_n_ = solution.y;
  a_n_ = solution.qddot;
  f_nm1_ = f_n_;
  f_n_ = loads;
  ++step_;
}

namespace {
constexpr char kStructureMagic[9] = "LCOSTR01";
constexpr char kCouplingMagic[9] = "LCOCPL01";
}  // namespace

void StructureStepper::Save(std::ostream& os) const {
  PutMagic(os, kStructureMagic);
  Put<std::int32_t>(os, step_);
  for (int i = 0; i < 4; ++i) Put(os, y_n_[i]);
  for (int i = 0; i < 4; ++i) Put(os, y_nm1_[i]);
  for (int i = 0; i < 2; ++i) Put(os, a_n_[i]);
  for (double v : {f_n_.lift, f_n_.moment, f_nm1_.lift, f_nm1_.moment}) Put(os, v);
}

void StructureStepper::Load(std::istream& is, const std::string& where) {
  GetMagic(is, kStructureMagic, where, "the structure");
  std::int32_t step = 0;
  Get(is, &step, where);
  if (step < 0) throw InputError(where, "checkpoint is corrupt (negative step)");
  step_ = step;
  for (int i = 0; i < 4; ++i) Get(is, &y_n_[i], where);
  for (int i = 0; i < 4; ++i) Get(is, &y_nm1_[i], where);
  for (int i = 0; i < 2; ++i) Get(is, &a_n_[i], where);
  for (double* v : {&f_n_.lift, &f_n_.moment, &f_nm1_.lift, &f_nm1_.moment}) Get(is, v, where);
}

// ---------------------------------------------------------------------------------------------
// Coupling.

void CouplingOptions::Validate() const {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("coupling.time_step", fmt::format("{} s is not a positive time step", dt));
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw InputError("coupling.tolerance", fmt::format("{} is not positive", tolerance));
  if (max_subiterations < 1 || max_subiterations > 1000)
    throw InputError("coupling.max_subiterations",
                     fmt::format("{} is not in 1..1000", max_subiterations));
  if (!(initial_relaxation > 0.0 && initial_relaxation <= 1.0))
    throw InputError("coupling.relaxation",
                     fmt::format("{} is not in (0, 1]", initial_relaxation));
  LCOKIT_CHECK(chord > 0.0 && velocity > 0.0);
}

PartitionedCoupling::PartitionedCoupling(StructureStepper structure,
                                         std::unique_ptr<FlowModule> flow, CouplingOptions options)
    : structure_(std::move(structure)), flow_(std::move(flow)), options_(options) {
  options_.Validate();
  LCOKIT_CHECK(flow_ != nullptr);
}

FlowSolveRecord PartitionedCoupling::Initialise(const Eigen::Vector4d& y0) {
  const InterfaceMotion start{y0[0], y0[1], y0[2], y0[3], 0.0, 0.0};
  FlowSolveRecord r = flow_->Initialise(start, options_.dt);
  if (!r.diverged) structure_.Start(y0, r.loads, flow_->AddedMass());
  return r;
}

void PartitionedCoupling::Save(std::ostream& os) const {
  PutMagic(os, kCouplingMagic);
  Put(os, options_.dt);
  structure_.Save(os);
  flow_->Save(os);
}

void PartitionedCoupling::Resume(const Eigen::Vector4d& y0, std::istream& is,
                                 const std::string& where) {
  GetMagic(is, kCouplingMagic, where, "a coupled run");
  double dt = 0.0;
  Get(is, &dt, where);
  if (dt != options_.dt)
    throw InputError(where, fmt::format("checkpoint has the time step {:.9g} s, this run {:.9g} s",
                                        dt, options_.dt));
  structure_.Load(is, where);
  const InterfaceMotion start{y0[0], y0[1], y0[2], y0[3], 0.0, 0.0};
  flow_->Resume(start, options_.dt, is, where);
}

CoupledStepRecord PartitionedCoupling::Advance() {
  const double dt = options_.dt;
  const double c = options_.chord, u = options_.velocity;
  const Vector6 scale = (Vector6() << 1.0 / c, 1.0, 1.0 / u, c / u, c / (u * u), c * c / (u * u))
                            .finished();
  CoupledStepRecord rec;
  rec.step = structure_.step() + 1;
  rec.time = dt * rec.step;
  auto fail = [&](const std::string& why) {
    rec.diverged = true;
    rec.message = fmt::format("diverged at step {} (t = {:.6g} s): {}", rec.step, rec.time, why);
    return rec;
  };
  auto check_structure = [&](const StructureStepper::Solution& s) -> std::string {
    if (!s.converged)
      return fmt::format("the structural Newton iterations failed ({} iterations)",
                         s.newton_iterations);
    if (std::abs(s.y[1]) > 1.0) return fmt::format("pitch {:.4g} rad beyond 1 rad", s.y[1]);
    if (std::abs(s.y[0]) > 0.5) return fmt::format("plunge {:.4g} m beyond 0.5 m", s.y[0]);
    return "";
  };

  // Predictor: the structure under the extrapolated loads.
  const InterfaceLoads& fn = structure_.loads();
  const InterfaceLoads& fnm1 = structure_.previous_loads();
  const InterfaceLoads predicted =
      structure_.step() >= 1 ? InterfaceLoads{2.0 * fn.lift - fnm1.lift, 2.0 * fn.moment - fnm1.moment}
                             : fn;
  auto ts = Clock::now();
  StructureStepper::Solution s = structure_.Solve(predicted, dt);
  rec.structure_seconds += Seconds(ts);
  if (const std::string why = check_structure(s); !why.empty()) return fail(why);
  Vector6 m = AsVector(s.motion());
  flow_->BeginStep(AsMotion(m));

  Vector6 r_previous = Vector6::Zero();
  double omega = options_.initial_relaxation;
  for (int k = 1; k <= options_.max_subiterations; ++k) {
    const FlowSolveRecord f = flow_->Solve(AsMotion(m));
    rec.inner_iterations += f.inner_iterations;
    rec.inner_converged = rec.inner_converged && f.inner_converged;
    rec.flow_seconds += f.flow_seconds;
    rec.grid_seconds += f.grid_seconds;
    rec.subiterations = k;
    if (f.diverged) return fail("the flow: " + f.message);
    ts = Clock::now();
    s = structure_.Solve(f.loads, dt);
    rec.structure_seconds += Seconds(ts);
    if (const std::string why = check_structure(s); !why.empty()) return fail(why);
    const Vector6 r = (AsVector(s.motion()) - m).cwiseProduct(scale);
    const double res = r.lpNorm<Eigen::Infinity>();
    if (k == 1) rec.first_residual = res;
    rec.residual = res;
    rec.flow = f;
    rec.structure = s;
    if (res <= options_.tolerance) {
      rec.converged = true;
      break;
    }
    if (k >= 2 && options_.aitken) {
      // Aitken: omega_k = -omega_{k-1} r_{k-1} . (r_k - r_{k-1}) / |r_k - r_{k-1}|^2.
      const Vector6 dr = r - r_previous;
      const double den = dr.squaredNorm();
      if (den > 0.0) omega = -omega * r_previous.dot(dr) / den;
      if (!std::isfinite(omega) || omega == 0.0) omega = options_.initial_relaxation;
    }
    r_previous = r;
    m += omega * r.cwiseQuotient(scale);
  }
  // Accepted: the structure's last solution under the last loads (an unconverged step is logged
  // as such and kept: the march goes on).
  structure_.Accept(rec.structure, rec.flow.loads);
  flow_->EndStep();
  return rec;
}

CoupledStepRecord PartitionedCoupling::AdvancePrescribed(const InterfaceMotion& m) {
  CoupledStepRecord rec;
  rec.step = structure_.step() + 1;
  rec.time = options_.dt * rec.step;
  flow_->BeginStep(m);
  const FlowSolveRecord f = flow_->Solve(m);
  rec.inner_iterations = f.inner_iterations;
  rec.inner_converged = f.inner_converged;
  rec.flow_seconds = f.flow_seconds;
  rec.grid_seconds = f.grid_seconds;
  rec.subiterations = 1;
  rec.flow = f;
  if (f.diverged) {
    rec.diverged = true;
    rec.message = fmt::format("diverged at step {} (t = {:.6g} s): the flow: {}", rec.step, rec.time, f.message);
    return rec;
  }
  rec.converged = true;  // Nothing to converge: the motion is given.
  rec.structure.y = Eigen::Vector4d(m.h, m.alpha, m.hdot, m.alphadot);
  rec.structure.qddot = Eigen::Vector2d(m.hddot, m.alphaddot);
  rec.structure.converged = true;
  structure_.Accept(rec.structure, f.loads);
  flow_->EndStep();
  return rec;
}

}  // namespace lcokit::coupling
