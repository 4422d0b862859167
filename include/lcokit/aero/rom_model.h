// The identified aerodynamic reduced-order model of a pitching and plunging section: a
// continuous-time model in reduced time s = U t / b, fitted from forced-motion records
// (rom/rom_fit.h), and an AeroModel that harmonic balance, continuation, Floquet analysis and time
// marching use as they use Theodorsen.
//
// Inputs (reduced, dimensionless): u = (alpha, h'/U, b alpha'/U), pitch about the elastic axis,
// plunge rate (h positive down) and pitch rate. Outputs: CL on q c and CM about the elastic axis
// on q c^2 (c = 2 b, q = rho U^2 / 2), without the added-mass part.
//
//   Linear part (Roger's rational-function form, shared real lag poles):
//     d xi_ij / ds = lambda_i (u_j - xi_ij),          i = 1..n, j = 1, 2 (alpha, h'/U), lambda_i > 0
//     y_lin = D u + sum_i C_i xi_i                    (C_i: 2 x 2, D: 2 x 3)
//   The steady gain is D + sum_i C_i, the frequency response D + sum_i C_i lambda_i/(i k + lambda_i).
//   Stable by construction: lambda_i = exp(theta_i) is what the fit varies, so every pole
//   -lambda_i is negative real. The pitch rate has no lag state of its own: since b alpha'/U is
//   d alpha/ds, its lag would be lambda_i (alpha - xi_i1), a combination of D and C_i's first
//   column. (Format 1 had it, three states per pole: a direction the fit could not identify, along
//   which the fitted C and D grew to hundreds and cancelled, so that the loads amplified any
//   mismatch between a record's alpha and alpha' a hundredfold. ReadRom converts such a file
//   exactly.) In memory C_i is 2 x 3 with a zero third column, so that it multiplies u.
//
//   Nonlinear part (structure "nonlinear"): the separation lags. A state phi follows the
//   three-quarter-chord downwash angle w = alpha + h'/U + (1/2 - a) b alpha'/U with its own time
//   constant 1/lambda_phi,
//     d phi / ds = lambda_phi (w - phi),
//   and the loads carry odd polynomial terms of it, chosen from the library {phi^3, phi^5} per
//   output by the fit: y = y_lin + sum_p P_p phi^p. Each output that has terms has its own phi
//   (phi_cl with lambda_phi, phi_cm with lambda_phi_cm): the moment's nonlinearity lags the
//   downwash otherwise than the lift's does (Beddoes-Leishman's separation point and centre of
//   pressure have their own time constants), and with one shared lag the fit could not serve
//   both (studies/rom/RESULTS.md, section 9). A Wiener model with its own lags: a static
//   nonlinearity of a lagged angle (the lift slope falling off towards stall, the moment's
//   nonlinearity), whose lag opens the CL-alpha loop as separation does. The state dynamics stay
//   linear and stable, the nonlinearity is bounded in the state, so every fitted model is
//   bounded-input bounded-state.
//
//   Added mass: from potential flow (Theodorsen's non-circulatory acceleration terms, the
//   AeroModel split [L; M] = [L0; M0] + A q''). At the LCO's reduced frequencies (k ~ 0.1) it is
//   k^2 small and not identifiable apart from the data's noise; taking it from theory keeps the
//   coupled system an explicit ODE. The fit removes it from the data before it fits the rest.
//
// The file (*.rom.json, WriteRom / ReadRom) holds the structure, the parameters with their
// covariance, the section, the datasets it was fitted on (by hash), the fit's metrics and the
// validity envelope.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lcokit/aero/aero_model.h"
#include "lcokit/aero/theodorsen.h"

namespace lcokit::aero {

enum class RomStructure { kLinear, kNonlinear };
// "linear" | "nonlinear"; InputError(where, ...) otherwise.
RomStructure ParseRomStructure(const std::string& name, const std::string& where = "--structure");
std::string ToString(RomStructure structure);

// The exponents of the nonlinear library.
inline const std::vector<int> kRomPowers = {3, 5};
// The inputs with lag states: alpha and h'/U (not b alpha'/U, whose lag those give).
inline constexpr int kRomLagInputs = 2;

struct RomParameters {
  RomStructure structure = RomStructure::kLinear;
  std::vector<double> lambda;  // Lag poles (reduced), > 0.
  Eigen::Matrix<double, 2, 3> d = Eigen::Matrix<double, 2, 3>::Zero();
  std::vector<Eigen::Matrix<double, 2, 3>> c;  // One per pole; the third column (pitch rate) zero.
  // Nonlinear part (structure kNonlinear): the lags of phi_cl (if CL has terms) and phi_cm (if
  // CM has terms).
  double lambda_phi = 0.0, lambda_phi_cm = 0.0;
  // cl_poly[p], cm_poly[p]: the coefficient of phi^kRomPowers[p]; cl_used[p], cm_used[p]: whether
  // the term is in the model.
  std::vector<double> cl_poly, cm_poly;
  std::vector<bool> cl_used, cm_used;

  int order() const { return static_cast<int>(lambda.size()); }
  // Whether CL (CM) has nonlinear terms, so a phi_cl (phi_cm) state.
  bool has_phi_cl() const;
  bool has_phi_cm() const;
  // States: kRomLagInputs per pole, then phi_cl and phi_cm (those there are).
  int num_states() const { return kRomLagInputs * order() + (has_phi_cl() ? 1 : 0) + (has_phi_cm() ? 1 : 0); }
  // The free parameters as the fit sees them (log of the poles, then C, D, log lambda_phi and log
  // lambda_phi_cm (those there are) and the used polynomial coefficients), and back.
  std::vector<double> Pack() const;
  void Unpack(const std::vector<double>& packed);
  std::vector<std::string> PackedNames() const;
  // Whether everything is finite and the poles positive; the first problem as text otherwise.
  std::string Problem() const;
};

// Where the model was trained: a run outside says so.
struct RomEnvelope {
  double max_alpha = 0.0;        // rad, the largest |alpha| of the training records.
  double max_plunge = 0.0;       // h / b.
  double k_min = 0.0, k_max = 0.0;  // Reduced frequencies excited (the designs' band).
  double velocity_min = 0.0, velocity_max = 0.0;  // m/s.
  double reynolds_min = 0.0, reynolds_max = 0.0;
  // Empty if (|alpha|, |h|/b, k, U) is inside; else what is outside, e.g.
  // "pitch amplitude 0.31 rad above the trained 0.25 rad".
  std::string Outside(double alpha_amplitude, double plunge_amplitude_over_b, double k,
                      double velocity) const;
};

// The section and flow the model belongs to.
struct RomSection {
  double semichord = 0.0;     // b, m, of the training records.
  double elastic_axis = 0.0;  // a: the pitch axis and moment reference.
  std::string flow_model;     // sa, theodorsen, ...
};

struct RomFile {
  int format = 2;
  RomParameters parameters;
  Eigen::MatrixXd covariance;  // Of Pack(), empty if not computed.
  RomSection section;
  RomEnvelope envelope;
  nlohmann::json datasets;  // [{name, dir, hash, velocity, role}]
  nlohmann::json metrics;   // The fit's: per-record NRMSE, cost, iterations, converged.
  std::string lcokit_version;
};

void WriteRom(const std::filesystem::path& path, const RomFile& rom);
// The envelope as the file holds it (also what fit.json and lco rom info show).
nlohmann::json EnvelopeJson(const RomEnvelope& envelope);
// The standard errors of Pack() (square roots of the covariance's diagonal); empty without one.
std::vector<double> StandardErrors(const RomFile& rom);
// Reads and checks a ROM file: InputError("FILE: KEY", ...) for a missing key, a wrong type, a
// non-finite number, a pole that is not positive, a matrix of the wrong size. A format 1 file (a
// pitch-rate lag state per pole) comes back in format 2's form, the same model for every motion
// (ConvertFormat1), its covariance carried through the map's Jacobian.
RomFile ReadRom(const std::filesystem::path& path);
// Folds the pitch-rate lag columns C_i(:, 3) of a format 1 model into D(:, 1) and C_i(:, 1)
// (xi_i3 = lambda_i (alpha - xi_i1)); *jacobian, if given, is d Pack(new) / d Pack(old) with
// Pack(old) format 1's packing (six C entries per pole).
RomParameters ConvertFormat1(const RomParameters& old, Eigen::MatrixXd* jacobian = nullptr);


// The model's outputs in reduced form (for the fit, validation and frequency responses), templated
// on the scalar so that Ceres differentiates a whole simulated record.
//
// Reduced inputs at sample k: u(s_k) and du/ds(s_k) (exact rates from the motion), integrated by
// the exact convolution of each lag with the cubic Hermite interpolant of u between samples
// (6-point Gauss-Legendre of the kernel), so the simulation error is O(ds^4), not the sample step.
struct ReducedRecord {
  double ds = 0.0;                    // Sample spacing in s.
  std::vector<Eigen::Vector3d> u, du;  // Inputs and their s-derivatives.
  std::vector<double> cl, cm;          // Data without the added-mass part.
  std::vector<double> cl_added, cm_added;  // The added-mass part removed (potential flow).
};

// u, du and the data with the added mass removed; `elastic_axis` a, `semichord` b.
ReducedRecord ReduceRecord(const std::vector<double>& alpha, const std::vector<double>& hdot,
                           const std::vector<double>& alphadot, const std::vector<double>& hddot,
                           const std::vector<double>& alphaddot, const std::vector<double>& cl,
                           const std::vector<double>& cm, double velocity, double dt,
                           double semichord, double elastic_axis);

// The potential-flow added-mass coefficients: CL_am = pi b (h'' - b a alpha'') / U^2,
// CM_am = pi (b a h'' - b^2 (1/8 + a^2) alpha'') / (2 U^2).
void AddedMassCoefficients(double hddot, double alphaddot, double velocity, double semichord,
                           double elastic_axis, double* cl, double* cm);

// Simulates the model on a record from the steady state at its first sample; cl, cm without the
// added mass. T = double or ceres::Jet.
template <typename T>
void SimulateReduced(const std::vector<T>& lambda, const std::vector<Eigen::Matrix<T, 2, 3>>& c,
                     const Eigen::Matrix<T, 2, 3>& d, bool nonlinear, const T& lambda_phi,
                     const T& lambda_phi_cm, const std::vector<T>& cl_poly, const std::vector<T>& cm_poly,
                     double elastic_axis, const ReducedRecord& r, std::vector<T>* cl,
                     std::vector<T>* cm);

// The same for a RomParameters (double).
void SimulateReduced(const RomParameters& p, double elastic_axis, const ReducedRecord& r,
                     std::vector<double>* cl, std::vector<double>* cm);

// Small-amplitude frequency response at reduced frequency k, with the added mass: CL and CM per
// radian of pitch about the elastic axis, and per h/b of plunge (h positive down).
struct FrequencyPoint {
  double k = 0.0;
  std::complex<double> cl_pitch, cm_pitch, cl_plunge, cm_plunge;
};
FrequencyPoint FrequencyResponse(const RomParameters& p, double elastic_axis, double k);
// The same for Jones-Wagner Theodorsen with lift slope 2 pi (the reference of the plots).
FrequencyPoint TheodorsenFrequencyResponse(double elastic_axis, double k, bool jones = false);
// dCL/dalpha at rest (1/rad), small amplitude.
double StaticLiftSlope(const RomParameters& p);

// The ROM as an AeroModel of a section: loads L0 = rho U^2 b span CL, M0 = 2 rho U^2 b^2 span CM,
// the added mass of potential flow. States (physical time): per pole xi_i1 (rad) and xi_i2 (m/s,
// scaled by U so that U = 0 is regular), then phi_cl and phi_cm (rad; those there are).
class RomAeroModel final : public TemplatedAeroModel<RomAeroModel> {
 public:
  // `section`: the case's (its semichord, elastic axis, span and density). The ROM's elastic
  // axis must be the case's (InputError naming `where` otherwise): its moment is about that axis.
  RomAeroModel(RomFile rom, const SectionFlow& section, std::string label,
               const std::string& where = "aero.model");
  std::string name() const override { return label_; }
  int num_states() const override { return p_.num_states(); }
  Eigen::Matrix2d AddedMass() const override { return added_mass_; }
  void SteadyStates(const Motion& motion, double velocity, double* x) const override;
  const RomFile& rom() const { return rom_; }

  template <typename T>
  void Compute(const T* z, T* out) const;

 private:
  RomFile rom_;
  RomParameters p_;
  aero::SectionFlow s_;
  std::string label_;
  Eigen::Matrix2d added_mass_;
};

// Reads a ROM file as the AeroModel of a section ("rom:FILE" of aero.model). InputError(where,
// ...) if the path is empty or missing, the file is nonsense or its elastic axis is not the
// section's.
std::shared_ptr<const RomAeroModel> LoadRomAeroModel(const std::filesystem::path& path,
                                                     const SectionFlow& section,
                                                     const std::string& where);

}  // namespace lcokit::aero

#include "lcokit/aero/internal/rom_model_impl.h"
