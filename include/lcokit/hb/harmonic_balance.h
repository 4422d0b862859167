// Harmonic balance for periodic solutions of an autonomous first-order system y' = f(y, lambda)
// (the full aeroelastic system: structure and every aerodynamic state), as a
// continuation::Problem so that branches of cycles can be followed in lambda.
//
// With tau = omega t, y(tau) = Y_0 + sum_{k=1..H} (Y_ck cos k tau + Y_sk sin k tau) for each of
// the n states (mean and all harmonics kept). The unknowns are the n (2H + 1) coefficients and
// omega; the equations are
//   omega D Y - F(Y, lambda) = 0      (n (2H + 1) equations: the Galerkin projection)
//   Y_s1[phase_state] = 0             (phase condition: the orbit starts at a cosine peak)
// where D is d/dtau in coefficient space and F the Fourier coefficients of f(y(tau_m)) at N
// equispaced samples (alternating frequency-time method, FFTW). N avoids aliasing for a
// polynomial nonlinearity of degree p when N >= (p + 1) H + 1. The Jacobian is exact:
//   d F / d Y = P diag(df/dy(y(tau_m))) B,
// with B the synthesis and P the projection matrices, and df/dy the system's exact Jacobian.
//
// Stability by Hill's method: the eigenvalues of dF/dY - omega D approximate the Floquet
// exponents (each repeated with shifts i k omega); one representative of each is kept,
// multipliers exp(2 pi sigma / omega). The n with the smallest |imaginary part| are taken when
// Liouville's identity (sum of real parts = mean trace of df/dy) confirms them, else the
// eigenvectors decide (the physical one is centred on harmonic 0; Lazarus & Thomas,
// C. R. Mecanique 338, 2010).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "lcokit/continuation/continuation.h"
#include "lcokit/core/ode_system.h"

namespace lcokit::hb {

struct Options {
  int harmonics = 7;            // H, harmonics kept (>= 1).
  int time_samples = 0;         // N; 0 = smallest power of two >= max(32, (degree + 1) H + 1).
  int nonlinearity_degree = 5;  // Polynomial degree of f for the aliasing rule (NATA: alpha^5).
  int phase_state = 1;          // State whose sin(tau) coefficient is pinned (NATA: pitch).
  void Validate(int num_states) const;
};

struct Floquet {
  Eigen::VectorXcd exponents;    // n Floquet exponents, 1/s.
  Eigen::VectorXcd multipliers;  // exp(exponent * period).
  int trivial = -1;              // Index of the exponent closest to 0 (phase shift).
  double max_modulus = 0.0;      // Largest |multiplier| apart from the trivial one.
  bool stable = false;           // All non-trivial |multipliers| < 1 + tolerance.
  // Where a non-trivial multiplier is closest to the unit circle, its value (for classifying
  // a loss of stability: near +1 fold, near -1 period doubling, complex Neimark-Sacker).
  std::complex<double> critical;
  // |sum Re(exponents) - mean trace(df/dy)| / (1 + |mean trace|): Liouville's identity, a check
  // of the selection and of the truncation.
  double liouville_residual = 0.0;
};

class HarmonicBalance final : public continuation::Problem {
 public:
  HarmonicBalance(const ParametricSystem& system, const Options& options);
  ~HarmonicBalance() override;
  HarmonicBalance(const HarmonicBalance&) = delete;
  HarmonicBalance& operator=(const HarmonicBalance&) = delete;

  int size() const override { return n_ * k_ + 1; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override;
  bool Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jlambda) const override;

  int num_states() const { return n_; }
  int harmonics() const { return h_; }
  int time_samples() const { return samples_; }
  const Options& options() const { return options_; }
  const ParametricSystem& system() const { return system_; }

  // Index of coefficient c of state j in x: c = 0 mean, 2k-1 cos k tau, 2k sin k tau.
  int Index(int state, int coefficient) const { return state * k_ + coefficient; }
  double Frequency(const Eigen::VectorXd& x) const { return x[n_ * k_]; }  // omega, rad/s.

  // y at `points` equispaced tau over one period (n x points).
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& x, int points) const;
  // Amplitude of harmonic k (>= 1) of state j, and the half peak-to-peak of state j.
  double HarmonicAmplitude(const Eigen::VectorXd& x, int state, int k) const;
  double HalfPeakToPeak(const Eigen::VectorXd& x, int state) const;

  // Relative size of the highest harmonic kept: max over states of |c_H| / max_k |c_k|.
  double TruncationEstimate(const Eigen::VectorXd& x) const;

  // Unknowns from one period of samples (n x M, M >= 2H + 1, equispaced, the first at t = 0 and
  // the last one sample before the period) and omega; the phase is shifted so that the phase
  // condition holds.
  Eigen::VectorXd FromSamples(const Eigen::MatrixXd& samples, double omega) const;
  // Unknowns y_eq + amplitude Re(v e^{i tau}) (v the Hopf eigenvector), omega.
  Eigen::VectorXd FromEigenvector(const Eigen::VectorXd& y_equilibrium, const Eigen::VectorXcd& v,
                                  double omega, double amplitude) const;
  // The same solution represented with another number of harmonics (truncated or zero-padded).
  Eigen::VectorXd Resized(const Eigen::VectorXd& x, int from_harmonics) const;

  // Floquet multipliers by Hill's method at a converged solution. With `guess` (the Floquet
  // result of a neighbouring solution on the same branch), the Hill eigenvalues nearest its
  // exponents are found by inverse iteration instead of the QR of the whole Hill matrix (about
  // 5 times cheaper), accepted under the same Liouville check; else the QR as without it.
  Floquet HillFloquet(const Eigen::VectorXd& x, double lambda, double tolerance = 1e-6,
                      const Floquet* guess = nullptr) const;

  // The sample matrices (for tests): B (N x K) and P (K x N), K = 2H + 1.
  // (Made on first use: the transforms themselves go by FFTW.)
  const Eigen::MatrixXd& synthesis() const;
  const Eigen::MatrixXd& projection() const;

 private:
  bool SampleStates(const Eigen::VectorXd& x, Eigen::MatrixXd* y) const;
  void Project(const Eigen::MatrixXd& samples, double* coefficients) const;  // n x N -> n K
  Eigen::MatrixXd Derivative() const;                                        // D (K x K)
  bool CoefficientJacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* dfdy_hat,
                           Eigen::VectorXd* dfdl_hat) const;

  const ParametricSystem& system_;
  Options options_;
  int n_, h_, k_, samples_;
  void MakeSampleMatrices() const;
  mutable Eigen::MatrixXd synthesis_, projection_;
  struct Fft;
  std::unique_ptr<Fft> fft_;
  // Work arrays of the const evaluations (no allocation per call), and the coefficient
  // Jacobians of the last kCachedJacobians points they were asked for: a branch point's
  // tangent and, once the branch is followed, its Hill stability need the same one. As the FFT
  // buffers, they make an object unsafe to share between threads.
  static constexpr int kCachedJacobians = 64;
  struct CachedJacobian {
    Eigen::VectorXd x;
    double lambda = 0.0;
    Eigen::MatrixXd a;
    Eigen::VectorXd al;
  };
  struct Work {
    Eigen::MatrixXd y, f, entries, jm;
    Eigen::VectorXd lm;
    std::vector<CachedJacobian> cache;
    int next_slot = 0;
  };
  std::unique_ptr<Work> work_;
  mutable std::unique_ptr<Fft> fine_fft_;  // 16 points per period of harmonic H (>= 64).
};

// The smallest power of two >= max(32, (degree + 1) H + 1).
int AutoTimeSamples(int harmonics, int degree);

}  // namespace lcokit::hb
