#include "lcokit/structure/nata_structure.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace lcokit::structure {
namespace {

void RequireFinite(const char* name, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{} = {}: must be a finite number", name, value));
  }
}
void RequirePositive(const char* name, double value) {
  RequireFinite(name, value);
  if (!(value > 0.0)) {
    throw std::invalid_argument(fmt::format("{} = {}: must be positive", name, value));
  }
}
void RequireNonNegative(const char* name, double value) {
  RequireFinite(name, value);
  if (value < 0.0) {
    throw std::invalid_argument(fmt::format("{} = {}: must not be negative", name, value));
  }
}

}  // namespace

void Parameters::Validate() const {
  RequirePositive("total_mass", total_mass);
  RequireNonNegative("wing_mass", wing_mass);
  RequireNonNegative("cam_mass", cam_mass);
  RequirePositive("semichord", semichord);
  RequirePositive("span", span);
  RequireFinite("elastic_axis", elastic_axis);
  RequireFinite("cg_offset", cg_offset);
  RequireFinite("cam_offset", cam_offset);
  RequirePositive("inertia_ea", inertia_ea);
  RequireNonNegative("plunge_damping", plunge_damping);
  RequireNonNegative("pitch_damping", pitch_damping);
  RequireNonNegative("plunge_friction", plunge_friction);
  RequireNonNegative("pitch_friction", pitch_friction);
  RequireNonNegative("friction_moment", friction_moment);
  RequirePositive("friction_smoothing", friction_smoothing);
  RequirePositive("gravity", gravity);
  if (wing_mass + cam_mass > total_mass) {
    throw std::invalid_argument(fmt::format(
        "wing_mass + cam_mass = {} exceeds total_mass = {}: the plunging mass includes both",
        wing_mass + cam_mass, total_mass));
  }
  for (const auto* poly : {&plunge_stiffness, &pitch_stiffness}) {
    const char* name = poly == &plunge_stiffness ? "plunge_stiffness" : "pitch_stiffness";
    if (poly->empty()) {
      throw std::invalid_argument(fmt::format("{}: needs at least the constant coefficient", name));
    }
    for (std::size_t i = 0; i < poly->size(); ++i) {
      if (!std::isfinite((*poly)[i])) {
        throw std::invalid_argument(
            fmt::format("{}[{}] = {}: must be a finite number", name, i, (*poly)[i]));
      }
    }
    if (!((*poly)[0] > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "{}[0] = {}: the linear stiffness must be positive", name, (*poly)[0]));
    }
  }
  // Positive-definite mass matrix at alpha = 0 (and the model needs it at every alpha reached).
  const double s0 = static_coupling();
  if (total_mass * inertia_ea - s0 * s0 <= 0.0) {
    throw std::invalid_argument(fmt::format(
        "inertia_ea = {}: the mass matrix is not positive definite (m_t I_EA = {} <= S(0)^2 = {})",
        inertia_ea, total_mass * inertia_ea, s0 * s0));
  }
}

StructureVariant ParseStructureVariant(const std::string& name) {
  if (name == "nonlinear") return StructureVariant::kNonlinear;
  if (name == "linear") return StructureVariant::kLinear;
  if (name == "linear-stiffness") return StructureVariant::kLinearStiffness;
  throw std::invalid_argument("'" + name +
                              "' is not a structure model (nonlinear, linear, linear-stiffness)");
}

DampingVariant ParseDampingVariant(const std::string& name) {
  if (name == "all") return DampingVariant::kAll;
  if (name == "coulomb") return DampingVariant::kCoulomb;
  if (name == "viscous") return DampingVariant::kViscous;
  if (name == "none") return DampingVariant::kNone;
  throw std::invalid_argument("'" + name + "' is not a damping model (all, coulomb, viscous, none)");
}

std::string ToString(StructureVariant v) {
  switch (v) {
    case StructureVariant::kNonlinear: return "nonlinear";
    case StructureVariant::kLinear: return "linear";
    case StructureVariant::kLinearStiffness: return "linear-stiffness";
  }
  return "?";
}

std::string ToString(DampingVariant v) {
  switch (v) {
    case DampingVariant::kAll: return "all";
    case DampingVariant::kCoulomb: return "coulomb";
    case DampingVariant::kViscous: return "viscous";
    case DampingVariant::kNone: return "none";
  }
  return "?";
}

NataStructure::NataStructure(Parameters parameters, StructureVariant structure,
                             DampingVariant damping)
    : p_(std::move(parameters)),
      structure_(structure),
      damping_(damping),
      viscous_(damping == DampingVariant::kAll || damping == DampingVariant::kViscous),
      coulomb_(damping == DampingVariant::kAll || damping == DampingVariant::kCoulomb),
      plunge_stiffness_(p_.plunge_stiffness),
      pitch_stiffness_(p_.pitch_stiffness) {
  p_.Validate();
  if (structure_ != StructureVariant::kNonlinear) {
    plunge_stiffness_.resize(1);
    pitch_stiffness_.resize(1);
  }
}

namespace {

// p(x) x and its derivative p(x) + p'(x) x (Horner for p and p' together).
void RestoringWithSlope(const std::vector<double>& c, double x, double* value, double* slope) {
  double p = 0.0, dp = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) {
    dp = dp * x + p;
    p = p * x + *it;
  }
  *value = p * x;
  *slope = p + dp * x;
}

}  // namespace

void NataStructure::InternalForcesWithJacobian(const double q[2], const double v[2], double f[2],
                                               double dfdq[2][2], double dfdv[2][2]) const {
  double s, ds;
  CouplingWithDerivative(q[1], &s, &ds);
  InternalForcesWithJacobian(q, v, s, ds, f, dfdq, dfdv);
}

void NataStructure::InternalForcesWithJacobian(const double q[2], const double v[2], double s,
                                               double ds, double f[2], double dfdq[2][2],
                                               double dfdv[2][2]) const {
  double kh, dkh, ka, dka;
  RestoringWithSlope(plunge_stiffness_, q[0], &kh, &dkh);
  RestoringWithSlope(pitch_stiffness_, q[1], &ka, &dka);
  const double s1 = ds, s2 = structure_ == StructureVariant::kLinear ? 0.0 : -s;
  f[0] = -kh - s1 * v[1] * v[1];
  f[1] = -ka;
  dfdq[0][0] = -dkh;
  dfdq[0][1] = -s2 * v[1] * v[1];
  dfdq[1][0] = 0.0;
  dfdq[1][1] = -dka;
  dfdv[0][0] = 0.0;
  dfdv[0][1] = -2.0 * s1 * v[1];
  dfdv[1][0] = 0.0;
  dfdv[1][1] = 0.0;
  if (viscous_) {
    f[0] -= p_.plunge_damping * v[0];
    f[1] -= p_.pitch_damping * v[1];
    dfdv[0][0] -= p_.plunge_damping;
    dfdv[1][1] -= p_.pitch_damping;
  }
  if (coulomb_) {
    const double eps = p_.friction_smoothing;
    const double th = std::tanh(v[0] / eps), ta = std::tanh(v[1] / eps);
    const double fh = p_.plunge_friction_force(), fa = p_.pitch_friction_torque();
    f[0] -= fh * th;
    f[1] -= fa * ta;
    dfdv[0][0] -= fh * (1.0 - th * th) / eps;
    dfdv[1][1] -= fa * (1.0 - ta * ta) / eps;
  }
}

double NataStructure::KineticEnergy(double alpha, double hdot, double alphadot) const {
  return 0.5 * p_.total_mass * hdot * hdot + Coupling(alpha) * hdot * alphadot +
         0.5 * p_.inertia_ea * alphadot * alphadot;
}

double NataStructure::PotentialEnergy(double h, double alpha) const {
  return SpringPotential(plunge_stiffness_, h) + SpringPotential(pitch_stiffness_, alpha);
}

Modes NataStructure::InVacuoModes() const {
  Eigen::Matrix2d mass;
  const double s0 = Coupling(0.0);
  mass << p_.total_mass, s0, s0, p_.inertia_ea;
  Eigen::Matrix2d stiffness = Eigen::Matrix2d::Zero();
  stiffness(0, 0) = plunge_stiffness_[0];
  stiffness(1, 1) = pitch_stiffness_[0];
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> solver(stiffness, mass);
  Modes modes;
  for (int i = 0; i < 2; ++i) {
    modes.frequency_hz[i] = std::sqrt(solver.eigenvalues()[i]) / (2.0 * M_PI);
    Eigen::Vector2d shape = solver.eigenvectors().col(i);
    // Normalise so that the dominant component (in energy terms) is 1.
    const double scale = std::abs(shape[1]) * std::sqrt(p_.inertia_ea) >
                                 std::abs(shape[0]) * std::sqrt(p_.total_mass)
                             ? shape[1]
                             : shape[0];
    modes.shapes.col(i) = shape / scale;
  }
  return modes;
}

}  // namespace lcokit::structure
