// The sweep spec (SPEC.toml): the base case, the analysis per point and its options, the factors
// (grids and random factors) over numeric case keys, the Monte Carlo design, the requirements.
//
//   [sweep]
//   case = "models/nata.toml"      # relative to the spec's folder, else to the working folder
//   analysis = "branch"            # branch | simulate | couple
//   samples = 200                  # Monte Carlo samples per grid point (0 or absent: grid only)
//   seed = 1
//   design = "lhs"                 # random | lhs (Latin hypercube) | sobol (default lhs)
//   [analysis]                     # the analysis' own options, named as its command's flags
//   from = 10.0                    # (branch: from, to, aero, structure, damping, harmonics,
//   to = 24.0                      #  samples, seeds, seed-alpha0, seed-h0, seed-t-end,
//   aero = "quasi-steady"          #  envelope-points; simulate: velocity, aero, structure,
//                                  #  damping, integrator, h0, alpha0, t-end; couple: velocity,
//                                  #  model, structure, damping, h0, alpha0, t-end; all: set = [...])
//   [[factor]]                     # a grid factor: values = [...], or from/to/step, or
//   key = "structure.friction_moment"   # from/to/count
//   values = [0.0, 2.0, 4.0]
//   [[factor]]                     # a random factor: normal (mean, std; min/max truncate it),
//   key = "structure.plunge_damping"    # lognormal (mean, std of the value, or mu, sigma of its
//   distribution = "normal"        # log), uniform (min, max)
//   mean = 27.43
//   std = 2.0
//   [[factor]]                     # the cam polynomial from `lco fit-cam`'s fit.json: a
//   distribution = "fit-cam"       # correlated normal of (k0, c1..cN) with its covariance
//   file = "fit.json"              # (key: structure.pitch_stiffness unless given)
//   [[requirement]]
//   name = "no LCO below 15 m/s"
//   output = "fold_velocity_m_s"   # an output of the analysis
//   min = 15.0                     # and/or max; when_empty = "pass" | "fail" (default fail)
//
// A point's inputs are fixed by the spec and its index alone: index = grid point * S + sample
// (S = max(samples, 1)), the grid in the factors' order with the last factor fastest; sample j
// takes the j-th row of the design, which the seed fixes. The same samples are used at every grid
// point (common random numbers). With samples = 0 a random factor stays at its nominal value
// (normal, fit-cam: the mean; lognormal: the mean; uniform: the midpoint).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lcokit/config/case.h"
#include "lcokit/core/checkpoint_file.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/sweep/point.h"

namespace lcokit::sweep {

enum class Analysis { kBranch, kSimulate, kCouple };
std::string ToString(Analysis a);
enum class Design { kRandom, kLatinHypercube, kSobol };
std::string ToString(Design d);

struct Factor {
  enum class Kind { kGrid, kNormal, kLognormal, kUniform, kCorrelatedNormal };
  Kind kind = Kind::kGrid;
  std::string key;                 // The case key set.
  std::string where;               // "SPEC:factor[2]" for messages.
  std::vector<double> values;      // kGrid.
  // kNormal: mean, std and the truncation [low, high] (infinite when not truncated).
  // kLognormal: mu, sigma of the log. kUniform: [low, high].
  double mean = 0.0, std = 0.0, mu = 0.0, sigma = 0.0;
  double low = -HUGE_VAL, high = HUGE_VAL;
  // kCorrelatedNormal (the cam polynomial): the mean and the Cholesky factor of the covariance of
  // (k0, c1, ..., cN); names "KEY.k0", "KEY.normalized[1]", ...
  Eigen::VectorXd mvn_mean;
  Eigen::MatrixXd mvn_factor;
  std::vector<std::string> names;  // The inputs it gives (one, except kCorrelatedNormal).
  bool random() const { return kind != Kind::kGrid; }
  int dimensions() const;          // Uniforms it takes from the design (0 for a grid).
};

struct SweepSpec {
  std::filesystem::path path;       // The spec file.
  std::string name;                 // [sweep] name, or the file's stem.
  std::string text;                 // The spec as read.
  std::filesystem::path case_path;
  std::string case_text;            // The base case as read (the points parse it with overrides).
  Analysis analysis = Analysis::kBranch;
  std::vector<config::Override> overrides;  // From [analysis] (aero, set, ...), before the factors.
  hb::BifurcationStudyOptions branch;       // branch: from, to and the study's options.
  int envelope_points = 29;                 // branch: velocities of the amplitude envelope.
  std::string couple_model = "sa";          // couple: the flow model (lco couple --model).
  int samples = 0;
  std::uint64_t seed = 1;
  Design design = Design::kLatinHypercube;
  std::vector<Factor> factors;
  std::vector<Requirement> requirements;
  Eigen::MatrixXd uniforms;         // The design: samples x dimensions, in (0, 1).
  // What fixes every point's result: lcokit's version, the spec's text, the case's, and the files
  // they name (fit-cam's fit.json, the ROM).
  checkpoint::Fingerprint fingerprint;

  std::int64_t grid_points() const;
  std::int64_t samples_per_grid_point() const { return samples > 0 ? samples : 1; }
  std::int64_t total_points() const { return grid_points() * samples_per_grid_point(); }
  std::vector<std::string> input_names() const;  // Every factor's names, in order.
};

// Reads and checks the spec, the base case and every factor's key (the case with each factor at
// its nominal value must be valid). Throws InputError naming the file and key.
SweepSpec ReadSweepSpec(const std::filesystem::path& path);

struct PointInputs {
  nlohmann::json values = nlohmann::json::object();  // input name -> number
  std::vector<config::Override> overrides;            // The spec's, then the factors'.
};
// The inputs of point `index` (0 <= index < total_points()).
PointInputs InputsOf(const SweepSpec& spec, std::int64_t index);

// The design's uniforms: `rows` x `dimensions` in (0, 1), a function of the seed alone.
Eigen::MatrixXd DesignUniforms(Design design, std::int64_t rows, int dimensions, std::uint64_t seed);

}  // namespace lcokit::sweep
