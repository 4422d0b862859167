// Identification of the aerodynamic ROM of aero/rom_model.h from training records (dataset.h).
//
// The fit, per structure and order:
//  1. The data are reduced (s = U t / b, inputs alpha, h'/U, b alpha'/U with their exact
//     s-derivatives) and the potential-flow added mass is removed from CL and CM.
//  2. Linear identification by variable projection: given the lag poles the outputs are linear
//     in C and D, so each candidate pole set is a linear least-squares problem on the simulated
//     lag states of the whole records (the simulation error, not a one-step-ahead error). Pole
//     sets are searched on a logarithmic grid (every combination up to order 3, greedily above)
//     and the best refined off the grid over the log-poles alone (NLopt BOBYQA, derivative-free:
//     at most 4 + 2 parameters with the separation lags, each evaluation one least-squares solve;
//     the nonlinear start takes each lag as the best of a grid for its own output).
//  3. Ceres (Levenberg-Marquardt, automatic derivatives through the whole simulated records)
//     minimises the output error of every record jointly over the log-poles, C and D (and, for
//     the nonlinear structure, the log separation lags of CL and CM (of the outputs with terms)
//     and the chosen polynomial terms), started from 2. The lags are bounded to [1e-3, 20].
//     CL and CM residuals are scaled by the training data's RMS so both outputs count.
//  4. Candidates are compared after at most 60 iterations, the chosen one is solved to the end.
//     Order (1..max_order, or the one asked) and the nonlinear terms (each subset of {phi^3,
//     phi^5} for CL and for CM) are chosen on the held-out records when there are any (by the
//     sum of their NRMSEs over the pass marks; the smallest model within 2 % of the best, or
//     within 1e-3 of it), else by the Bayesian information criterion on the training residuals.
//  5. The covariance of the parameters: Ceres's (J^T J)^-1 at the optimum times the residual
//     variance. The residuals of neighbouring samples are correlated, so these standard errors
//     are optimistic; they rank parameters, they do not bound them.
// NRMSE here is RMS(model - data) / standard deviation of the data, of the whole coefficient
// (the added mass included), per record.
#pragma once

#include <complex>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "lcokit/aero/rom_model.h"
#include "lcokit/rom/dataset.h"

namespace lcokit::rom {

// Dataset folders as given on a command line: a dataset folder, or a campaign folder (with
// campaign.json and records/) standing for all its records. `role` "training" or "validation"
// keeps only the records of that role in a campaign (empty: all). InputError naming the folder.
std::vector<Dataset> ReadDatasets(const std::vector<std::filesystem::path>& dirs,
                                  const std::string& role = "");
// The record's role in its campaign design ("training", "validation"), "training" if none.
std::string RoleOf(const Dataset& d);
// A short name of the record: its folder's name.
std::string NameOf(const Dataset& d);

struct RomFitOptions {
  aero::RomStructure structure = aero::RomStructure::kLinear;
  int order = 0;      // Lag poles; 0: chosen automatically in 1..max_order.
  int max_order = 4;
  bool allow_mixed_models = false;  // Records of different flow models in one fit.
  int max_iterations = 200;         // Of each Ceres solve.
  // Convergence of Ceres: the relative change of the cost per iteration (Ceres's
  // function_tolerance; the gradient and parameter tolerances are 1e-2 of it). Stricter stops
  // crawl to the iteration limit on RANS records, whose optimum is flat.
  double tolerance = 1e-8;
  // The pass marks of held-out records (NRMSE of CL, CM): the selection minimises the sum of the
  // held-out NRMSEs over them.
  double pass_nrmse_cl = 0.02, pass_nrmse_cm = 0.05;
  std::function<void(double fraction, const std::string& detail)> progress;
  void Validate() const;  // InputError naming the option.
};

// One candidate of the order or term selection.
struct RomCandidate {
  int order = 0;
  std::string terms;        // "linear", or "cl: phi^3; cm: phi^3 phi^5".
  int parameters = 0;
  double cost = 0.0;        // Half the sum of squared scaled residuals (training).
  double bic = 0.0;
  double train_nrmse_cl = 0.0, train_nrmse_cm = 0.0;
  double holdout_nrmse_cl = -1.0, holdout_nrmse_cm = -1.0;  // -1: no held-out records.
  bool converged = false;
  bool chosen = false;
};

struct RecordError {
  std::string name, dir, role;  // role: training | holdout
  double velocity = 0.0;
  double nrmse_cl = 0.0, nrmse_cm = 0.0;
};

struct RomFitSummary {
  aero::RomFile rom;          // The chosen model, metrics and envelope filled.
  bool converged = false;     // Ceres converged on the chosen model.
  std::string message;        // Ceres's report of the chosen model's final solve.
  int iterations = 0;
  std::string selection;      // "held-out records" or "BIC".
  std::vector<RomCandidate> candidates;
  std::vector<RecordError> records;
  double seconds = 0.0;
};

// Fits a ROM. InputError: no records, incompatible records (CheckCompatible), records too short
// for the order (fewer than 20 samples per parameter, or shorter than 3 time constants of the
// slowest pole of the grid).
RomFitSummary FitRom(const std::vector<Dataset>& training, const std::vector<Dataset>& holdout,
                     const RomFitOptions& options);
// The input checks of FitRom alone (a command makes them before it prepares its output folder).
void CheckFitInput(const std::vector<Dataset>& training, const std::vector<Dataset>& holdout,
                   const RomFitOptions& options);

// The ROM's prediction of a record, as validation reads it.
struct RomPrediction {
  std::string name, dir;
  double velocity = 0.0, semichord = 0.0;
  std::vector<double> t, alpha, h, cl_data, cm_data, cl_model, cm_model;
  double nrmse_cl = 0.0, nrmse_cm = 0.0;
  // The worst tenth of the record (windows of a tenth, every twentieth), by the sum of the two
  // outputs' windowed RMS error over their whole-record standard deviations.
  double worst_t0 = 0.0, worst_t1 = 0.0, worst_nrmse_cl = 0.0, worst_nrmse_cm = 0.0;
  std::string envelope;  // Empty if the record lies inside the ROM's envelope.
};
// InputError if the record's semichord or elastic axis is not the ROM's.
RomPrediction PredictRecord(const aero::RomFile& rom, const Dataset& record);

// NRMSE as above: RMS(model - data) / standard deviation of data.
double Nrmse(const std::vector<double>& model, const std::vector<double>& data);

}  // namespace lcokit::rom

namespace lcokit::rom {

// The frequency response a record measures, at the lines of a one-channel multisine design
// (pitch only or plunge only): the DFT of cl and cm over the last whole period of the record
// over that of the motion (alpha per rad, or h / b), the added mass included. Empty for other
// records.
struct MeasuredResponse {
  double k = 0.0;
  std::complex<double> cl, cm;
};
std::vector<MeasuredResponse> MeasuredFrequencyResponse(const Dataset& d, bool* pitch);

}  // namespace lcokit::rom
