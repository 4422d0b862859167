// The NATA pitch-plunge structure (seed paper, Sheta et al. 2002, Eqs. 1-3).
//
//   m_t h'' + S(a) a'' + c_h h' + S'(a) a'^2 + k_h(h) h = -L - mu_h m_t g sgn_eps(h')
//   I_EA a'' + S(a) h''  + c_a a' + k_a(a) a            =  M - mu_a M_f sgn_eps(a')
//   S(a)  = m_w x_a b cos a - m_c r_c b sin a,   S'(a) = dS/da
//
// h plunge (m, positive down), a = alpha pitch (rad, positive nose up), L lift (N, positive up),
// M moment about the elastic axis (N m, positive nose up). The alpha'^2 term is S'(alpha), which
// is what Lagrange's equations give for the kinetic energy
//   T = 1/2 m_t h'^2 + S(a) h' a' + 1/2 I_EA a'^2,
// so that without damping and aerodynamics T + V is conserved.
//
// Coulomb friction is regularised for implicit integration and harmonic balance:
//   sgn_eps(v) = tanh(v / eps),   eps = friction_smoothing,
// in m/s for plunge and rad/s for pitch. The law tends to sgn(v) as eps -> 0; eps must be small
// against the LCO rates (about 0.3 m/s and 2 rad/s for NATA at 18 m/s).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "lcokit/core/polynomial.h"

namespace lcokit::structure {

// Physical parameters (Table 1 of the seed paper for the shipped case).
struct Parameters {
  double total_mass = 0.0;       // m_t, kg: everything that plunges (wing, cams, carriage).
  double wing_mass = 0.0;        // m_w, kg.
  double cam_mass = 0.0;         // m_c, kg.
  double semichord = 0.0;        // b, m.
  double span = 0.0;             // Wetted span, m (aerodynamic loads are per unit span x span).
  double elastic_axis = 0.0;     // a, semichords from midchord to the elastic axis, + aft.
  double cg_offset = 0.0;        // x_alpha, semichords from the elastic axis to the wing cg.
  double cam_offset = 0.0;       // r_c, semichords from the elastic axis to the cam.
  double inertia_ea = 0.0;       // I_EA, kg m^2, about the elastic axis (seed Eq. 3).
  std::vector<double> plunge_stiffness;  // k_h(h) = sum k_i h^i; k_i in N/m^(i+1).
  std::vector<double> pitch_stiffness;   // k_alpha(alpha) = sum k_i alpha^i; N m/rad^(i+1).
  double plunge_damping = 0.0;   // c_h, kg/s.
  double pitch_damping = 0.0;    // c_alpha, kg m^2/s.
  double plunge_friction = 0.0;  // mu_h, Coulomb coefficient: force mu_h m_t g.
  double pitch_friction = 0.0;   // mu_alpha: moment mu_alpha M_f.
  double friction_moment = 0.0;  // M_f, N m (not given in the paper; 0 in the shipped case).
  double friction_smoothing = 1e-2;  // eps of tanh(v/eps): m/s (plunge), rad/s (pitch).
  double gravity = 9.80665;      // g, m/s^2, for the plunge friction force.

  // Coulomb force level in plunge, N, and moment level in pitch, N m.
  double plunge_friction_force() const { return plunge_friction * total_mass * gravity; }
  double pitch_friction_torque() const { return pitch_friction * friction_moment; }
  // S(0) = m_w x_alpha b, kg m.
  double static_coupling() const { return wing_mass * cg_offset * semichord; }
  // r_cg = x_alpha b, m.
  double cg_distance() const { return cg_offset * semichord; }

  // Throws std::invalid_argument naming the field, value and rule broken.
  void Validate() const;
};

// The paper's model variants (its Figs. 11-15).
enum class StructureVariant {
  kNonlinear,        // Full model: polynomial stiffness and nonlinear kinematics.
  kLinear,           // Linear structure: k_h0, k_alpha0 only, S(alpha) = S(0), no alpha'^2 term.
  kLinearStiffness,  // k_h0, k_alpha0 only, nonlinear kinematics kept.
};
enum class DampingVariant {
  kAll,      // Viscous and Coulomb.
  kCoulomb,  // Coulomb friction only ("structural damping only", seed Fig. 14).
  kViscous,  // Viscous only.
  kNone,     // Neither (seed Fig. 15).
};

StructureVariant ParseStructureVariant(const std::string& name);  // throws invalid_argument
DampingVariant ParseDampingVariant(const std::string& name);
std::string ToString(StructureVariant v);
std::string ToString(DampingVariant v);

// Linear in-vacuo modes about the equilibrium h = alpha = 0.
struct Modes {
  Eigen::Vector2d frequency_hz;  // Ascending.
  Eigen::Matrix2d shapes;        // Columns: (h [m], alpha [rad]) normalised to unit alpha or h.
};

// The structural model. Const; states are passed in. All member templates work with double and
// ceres::Jet (exact Jacobians).
class NataStructure {
 public:
  NataStructure(Parameters parameters, StructureVariant structure = StructureVariant::kNonlinear,
                DampingVariant damping = DampingVariant::kAll);

  const Parameters& parameters() const { return p_; }
  StructureVariant structure_variant() const { return structure_; }
  DampingVariant damping_variant() const { return damping_; }

  // S(alpha) and dS/dalpha, kg m.
  template <typename T>
  T Coupling(const T& alpha) const {
    using std::cos;
    using std::sin;
    if (structure_ == StructureVariant::kLinear) return T(p_.static_coupling());
    const double b = p_.semichord;
    return p_.wing_mass * p_.cg_offset * b * cos(alpha) - p_.cam_mass * p_.cam_offset * b * sin(alpha);
  }
  template <typename T>
  T CouplingDerivative(const T& alpha) const {
    using std::cos;
    using std::sin;
    if (structure_ == StructureVariant::kLinear) return T(0.0);
    const double b = p_.semichord;
    return -p_.wing_mass * p_.cg_offset * b * sin(alpha) - p_.cam_mass * p_.cam_offset * b * cos(alpha);
  }

  // S(alpha) and dS/dalpha together from one sine and one cosine (the per-sample path of
  // harmonic balance); the same values, bit for bit, as Coupling and CouplingDerivative.
  template <typename T>
  void CouplingWithDerivative(const T& alpha, T* s, T* ds) const {
    using std::cos;
    using std::sin;
    if (structure_ == StructureVariant::kLinear) {
      *s = T(p_.static_coupling());
      *ds = T(0.0);
      return;
    }
    const double b = p_.semichord;
    const double w = p_.wing_mass * p_.cg_offset * b, k = p_.cam_mass * p_.cam_offset * b;
    const T c = cos(alpha), sn = sin(alpha);
    *s = w * c - k * sn;
    *ds = -w * sn - k * c;
  }

  // d^2 S / d alpha^2 (kg m): -S(alpha) for the nonlinear kinematics, 0 for the linear variant.
  double CouplingSecondDerivative(double alpha) const {
    return structure_ == StructureVariant::kLinear ? 0.0 : -Coupling(alpha);
  }

  // Stiffness polynomials in use (truncated to the constant term for linear variants).
  const std::vector<double>& plunge_stiffness() const { return plunge_stiffness_; }
  const std::vector<double>& pitch_stiffness() const { return pitch_stiffness_; }

  // Restoring force k_h(h) h (N) and moment k_alpha(alpha) alpha (N m).
  template <typename T>
  T RestoringForce(const T& h) const {
    return EvaluatePolynomial(plunge_stiffness_, h) * h;
  }
  template <typename T>
  T RestoringMoment(const T& alpha) const {
    return EvaluatePolynomial(pitch_stiffness_, alpha) * alpha;
  }

  // Mass matrix [[m_t, S], [S, I_EA]] at alpha, row-major into m[4].
  template <typename T>
  void MassMatrix(const T& alpha, T m[4]) const {
    const T s = Coupling(alpha);
    m[0] = T(p_.total_mass);
    m[1] = s;
    m[2] = s;
    m[3] = T(p_.inertia_ea);
  }

  // Every structural term but inertia, moved to the right-hand side: generalised forces
  //   f_h = -c_h h' - S'(a) a'^2 - k_h(h) h - mu_h m_t g tanh(h'/eps)
  //   f_a = -c_a a' - k_a(a) a - mu_a M_f tanh(a'/eps)
  // so that M(alpha) q'' = f + (aerodynamic generalised forces [-L, M]).
  // q = (h, alpha), v = (h', alpha').
  template <typename T>
  void InternalForces(const T q[2], const T v[2], T f[2]) const {
    InternalForces(q, v, CouplingDerivative(q[1]), f);
  }
  // The same with dS/dalpha at q[1] given (ds).
  template <typename T>
  void InternalForces(const T q[2], const T v[2], const T& ds, T f[2]) const {
    using std::tanh;
    f[0] = -RestoringForce(q[0]) - ds * v[1] * v[1];
    f[1] = -RestoringMoment(q[1]);
    if (viscous_) {
      f[0] -= p_.plunge_damping * v[0];
      f[1] -= p_.pitch_damping * v[1];
    }
    if (coulomb_) {
      const double eps = p_.friction_smoothing;
      f[0] -= p_.plunge_friction_force() * tanh(v[0] / eps);
      f[1] -= p_.pitch_friction_torque() * tanh(v[1] / eps);
    }
  }

  // InternalForces in double with its exact partial derivatives in closed form (the
  // per-sample Jacobians of harmonic balance, where the Jet version costs several times more):
  // dfdq[i][j] = d f_i / d q_j and dfdv[i][j] = d f_i / d v_j, units of f over those of q, v.
  void InternalForcesWithJacobian(const double q[2], const double v[2], double f[2],
                                  double dfdq[2][2], double dfdv[2][2]) const;
  // The same with S and dS/dalpha at q[1] given (s, ds: CouplingWithDerivative).
  void InternalForcesWithJacobian(const double q[2], const double v[2], double s, double ds,
                                  double f[2], double dfdq[2][2], double dfdv[2][2]) const;

  // Kinetic energy T (J) and potential energy of the springs V (J).
  double KineticEnergy(double alpha, double hdot, double alphadot) const;
  double PotentialEnergy(double h, double alpha) const;

  // Linear modes of M(0) q'' + K q = 0, K = diag(k_h0, k_alpha0).
  Modes InVacuoModes() const;

 private:
  Parameters p_;
  StructureVariant structure_;
  DampingVariant damping_;
  bool viscous_;
  bool coulomb_;
  std::vector<double> plunge_stiffness_;
  std::vector<double> pitch_stiffness_;
};

}  // namespace lcokit::structure
