#include "lcokit/coupling/aeroelastic_system.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "lcokit/core/autodiff.h"

namespace lcokit::coupling {
namespace {

// The structure's mass matrix plus the aerodynamic added mass A, in the equations' sign: the
// generalised aero force is B [L; M] with B = diag(-1, 1) (lift acts against positive-down h).
// s = S(alpha), the structure's coupling term.
template <typename T>
void TotalMass(const structure::NataStructure& structure, const Eigen::Matrix2d& a, const T& s,
               T mass[4]) {
  mass[0] = T(structure.parameters().total_mass) + a(0, 0);
  mass[1] = s + a(0, 1);
  mass[2] = s - a(1, 0);
  mass[3] = T(structure.parameters().inertia_ea) - a(1, 1);
}

// Aero outputs (L0, M0, x') at the inputs z for double, or lifted through the model's exact
// Jacobian for Jets.
bool AeroOutputs(const aero::AeroModel& model, const double* z, double* out) {
  const int n = model.num_states();
  aero::Motion m{z[0], z[1], z[2], z[3]};
  aero::Loads loads;
  model.Evaluate(m, z[4], z + 5, &loads, out + 2);
  out[0] = loads.lift;
  out[1] = loads.moment;
  (void)n;
  return true;
}

template <int N>
bool AeroOutputs(const aero::AeroModel& model, const ceres::Jet<double, N>* z,
                 ceres::Jet<double, N>* out) {
  const int n = model.num_states();
  // Per-thread scratch: this runs once per time sample in every harmonic-balance Jacobian.
  thread_local std::vector<double> zv, values;
  thread_local Eigen::MatrixXd jac;
  zv.resize(5 + n);
  values.resize(2 + n);
  for (int i = 0; i < 5 + n; ++i) zv[i] = z[i].a;
  AeroOutputs(model, zv.data(), values.data());
  if (!model.EvaluateJacobian(aero::Motion{zv[0], zv[1], zv[2], zv[3]}, zv[4], zv.data() + 5,
                              &jac)) {
    return false;
  }
  LiftThroughJacobian(z, values.data(), jac, out);
  return true;
}

}  // namespace

AeroelasticSystem::AeroelasticSystem(structure::NataStructure structure,
                                     std::shared_ptr<const aero::AeroModel> aero, double velocity)
    : structure_(std::move(structure)), aero_(std::move(aero)), velocity_(velocity) {
  if (!aero_) throw std::invalid_argument("AeroelasticSystem: no aerodynamic model");
  if (!(velocity >= 0.0) || !std::isfinite(velocity)) {
    throw std::invalid_argument(fmt::format("velocity = {}: must be finite and >= 0", velocity));
  }
}

template <typename T>
bool AeroelasticSystem::Eval(const T* y, const T& velocity, T* ydot, T* loads) const {
  const int n = aero_->num_states();
  constexpr int kSmall = 16;
  T z_small[kSmall + 5], out_small[kSmall + 2];
  std::vector<T> z_big, out_big;
  T* z = z_small;
  T* out = out_small;
  if (n > kSmall) {
    z_big.resize(5 + n);
    out_big.resize(2 + n);
    z = z_big.data();
    out = out_big.data();
  }
  for (int i = 0; i < 4; ++i) z[i] = y[i];
  z[4] = velocity;
  for (int i = 0; i < n; ++i) z[5 + i] = y[4 + i];
  if (!AeroOutputs(*aero_, z, out)) return false;

  T mass[4], s, ds;
  structure_.CouplingWithDerivative(y[1], &s, &ds);
  const Eigen::Matrix2d a = aero_->AddedMass();
  TotalMass(structure_, a, s, mass);
  T f[2];
  structure_.InternalForces(y, y + 2, ds, f);
  f[0] -= out[0];
  f[1] += out[1];
  const T det = mass[0] * mass[3] - mass[1] * mass[2];
  if (!(ScalarValue(det) > 0.0)) return false;
  const T hddot = (mass[3] * f[0] - mass[1] * f[1]) / det;
  const T alphaddot = (mass[0] * f[1] - mass[2] * f[0]) / det;
  ydot[0] = y[2];
  ydot[1] = y[3];
  ydot[2] = hddot;
  ydot[3] = alphaddot;
  for (int i = 0; i < n; ++i) ydot[4 + i] = out[2 + i];
  if (loads != nullptr) {
    loads[0] = out[0] + a(0, 0) * hddot + a(0, 1) * alphaddot;
    loads[1] = out[1] + a(1, 0) * hddot + a(1, 1) * alphaddot;
  }
  return true;
}

EvalStatus AeroelasticSystem::Rhs(double /*t*/, const double* y, double* ydot) const {
  return RhsAtVelocity(y, velocity_, ydot);
}

EvalStatus AeroelasticSystem::RhsAtVelocity(const double* y, double velocity, double* ydot) const {
  for (int i = 0; i < size(); ++i) {
    if (!std::isfinite(y[i])) return EvalStatus::kRecoverable;
  }
  if (!Eval(y, velocity, ydot, static_cast<double*>(nullptr))) return EvalStatus::kFatal;
  for (int i = 0; i < size(); ++i) {
    if (!std::isfinite(ydot[i])) return EvalStatus::kRecoverable;
  }
  return EvalStatus::kOk;
}

EvalStatus AeroelasticSystem::JacobianWithVelocity(const double* y, Eigen::MatrixXd* jac) const {
  return JacobianAtVelocity(y, velocity_, jac);
}

EvalStatus AeroelasticSystem::JacobianAtVelocity(const double* y, double velocity,
                                                 Eigen::MatrixXd* jac) const {
  const int n = size();
  double x_small[32];
  std::vector<double> x_big;
  double* x = x_small;
  if (n + 1 > 32) {
    x_big.resize(n + 1);
    x = x_big.data();
  }
  for (int i = 0; i < n; ++i) x[i] = y[i];
  x[n] = velocity;
  const bool ok = ForwardJacobian<8>(
      [this, n](const auto* in, auto* out) {
        using T = std::remove_cv_t<std::remove_reference_t<decltype(*in)>>;
        return Eval<T>(in, in[n], out, static_cast<T*>(nullptr));
      },
      x, n + 1, n, nullptr, jac);
  return ok ? EvalStatus::kOk : EvalStatus::kFatal;
}

EvalStatus AeroelasticSystem::Jacobian(double /*t*/, const double* y, Eigen::MatrixXd* jac) const {
  Eigen::MatrixXd full;
  const EvalStatus status = JacobianWithVelocity(y, &full);
  if (status != EvalStatus::kOk) return status;
  *jac = full.leftCols(size());
  return EvalStatus::kOk;
}

EvalStatus AeroelasticSystem::Evaluate(const double* y, Snapshot* snapshot) const {
  std::vector<double> ydot(size());
  double loads[2];
  if (!Eval(y, velocity_, ydot.data(), loads)) return EvalStatus::kFatal;
  snapshot->hddot = ydot[2];
  snapshot->alphaddot = ydot[3];
  snapshot->lift = loads[0];
  snapshot->moment = loads[1];
  return EvalStatus::kOk;
}

std::string AeroelasticSystem::DivergenceReason(double t, const double* y) const {
  for (int i = 0; i < size(); ++i) {
    if (!std::isfinite(y[i])) return fmt::format("non-finite state at t = {:.4f} s", t);
  }
  if (std::abs(y[1]) > kPitchLimit) {
    return fmt::format("pitch {:.3f} rad exceeds {:.1f} rad at t = {:.4f} s", y[1], kPitchLimit, t);
  }
  if (std::abs(y[0]) > kPlungeLimit) {
    return fmt::format("plunge {:.3f} m exceeds {:.1f} m at t = {:.4f} s", y[0], kPlungeLimit, t);
  }
  return {};
}

Eigen::VectorXd AeroelasticSystem::ReleaseState(double h0, double alpha0, double hdot0,
                                                double alphadot0) const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(size());
  y << h0, alpha0, hdot0, alphadot0, Eigen::VectorXd::Zero(aero_->num_states());
  if (aero_->num_states() > 0) {
    aero_->SteadyStates(aero::Motion{h0, alpha0, 0.0, 0.0}, velocity_, y.data() + 4);
  }
  return y;
}

double AeroelasticSystem::MechanicalEnergy(const double* y) const {
  return structure_.KineticEnergy(y[1], y[2], y[3]) + structure_.PotentialEnergy(y[0], y[1]);
}

EvalStatus AeroelasticSystem::ClosedFormJacobianAtVelocity(const double* y, double velocity,
                                                           Eigen::MatrixXd* dfdy,
                                                           Eigen::VectorXd* dfdu) const {
  const int na = aero_->num_states();
  const int n = 4 + na;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) return EvalStatus::kRecoverable;
  }
  // Aero outputs (L0, M0, x') and their Jacobian in z = (h, alpha, h', alpha', U, x).
  thread_local Eigen::MatrixXd ja;
  thread_local std::vector<double> xdot;
  xdot.resize(na);
  const aero::Motion motion{y[0], y[1], y[2], y[3]};
  aero::Loads loads;
  aero_->Evaluate(motion, velocity, y + 4, &loads, xdot.data());
  if (!aero_->EvaluateJacobian(motion, velocity, y + 4, &ja)) return EvalStatus::kFatal;
  // Column of z for column c of [df/dy, df/dU]: states 0..3 -> 0..3, aero states -> 5.., U -> 4.
  auto zcol = [](int c, int nn) { return c < 4 ? c : (c == nn ? 4 : c + 1); };

  double mass[4], s, s1;  // S(alpha), dS/dalpha = dM_01/dalpha = dM_10/dalpha
  structure_.CouplingWithDerivative(y[1], &s, &s1);
  const Eigen::Matrix2d a = aero_->AddedMass();
  TotalMass(structure_, a, s, mass);
  double f[2], dfdq[2][2], dfdv[2][2];
  structure_.InternalForcesWithJacobian(y, y + 2, s, s1, f, dfdq, dfdv);
  f[0] -= loads.lift;
  f[1] += loads.moment;
  const double det = mass[0] * mass[3] - mass[1] * mass[2];
  if (!(det > 0.0)) return EvalStatus::kFatal;
  const double hddot = (mass[3] * f[0] - mass[1] * f[1]) / det;
  const double alphaddot = (mass[0] * f[1] - mass[2] * f[0]) / det;

  if (dfdy->rows() != n || dfdy->cols() != n) dfdy->resize(n, n);
  if (dfdu != nullptr && dfdu->size() != n) dfdu->resize(n);
  for (int c = 0; c <= n; ++c) {
    if (c == n && dfdu == nullptr) break;
    const int zc = zcol(c, n);
    // d f / d column, then d q'' = M^-1 (df - dM q'').
    double d0 = -ja(0, zc), d1 = ja(1, zc);
    if (c < 2) {
      d0 += dfdq[0][c];
      d1 += dfdq[1][c];
    } else if (c < 4) {
      d0 += dfdv[0][c - 2];
      d1 += dfdv[1][c - 2];
    }
    if (c == 1) {
      d0 -= s1 * alphaddot;
      d1 -= s1 * hddot;
    }
    const double dh = (mass[3] * d0 - mass[1] * d1) / det;
    const double da = (mass[0] * d1 - mass[2] * d0) / det;
    double* col = c < n ? dfdy->col(c).data() : dfdu->data();
    col[0] = c == 2 ? 1.0 : 0.0;
    col[1] = c == 3 ? 1.0 : 0.0;
    col[2] = dh;
    col[3] = da;
    for (int i = 0; i < na; ++i) col[4 + i] = ja(2 + i, zc);
  }
  for (int c = 0; c < n; ++c) {
    if (!dfdy->col(c).allFinite()) return EvalStatus::kRecoverable;
  }
  return EvalStatus::kOk;
}

EvalStatus VelocityFamily::Jacobian(const double* y, double lambda, Eigen::MatrixXd* dfdy,
                                    Eigen::VectorXd* dfdlambda) const {
  return system_.ClosedFormJacobianAtVelocity(y, lambda, dfdy, dfdlambda);
}

}  // namespace lcokit::coupling
