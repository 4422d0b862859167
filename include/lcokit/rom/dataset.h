// Training datasets for aerodynamic reduced-order models: one folder per record of a section in
// a known motion and the loads on it, from a lcokit forced-motion run (RANS or analytic), or
// imported from another solver's output.
//
//   DIR/loads.csv     uniform time samples, the columns of kColumns (and, where the source has
//                     them, lift_N and moment_Nm):
//                       t_s             time, s (from 0, uniform)
//                       s               reduced time U t / b
//                       h_m, alpha_rad  plunge (positive DOWN), pitch (positive NOSE UP, about the
//                                       elastic axis), as everywhere in lcokit
//                       hdot_m_s, alphadot_rad_s, hddot_m_s2, alphaddot_rad_s2   their rates
//                       cl, cd, cm      lift (normal to the free stream, positive up), drag, and
//                                       pitching moment about the elastic axis (nose up positive),
//                                       on q c (per unit span) and q c^2
//   DIR/dataset.json  the manifest: where the record came from and how to read it (DatasetManifest)
//
// Written atomically, the manifest last, so that a folder with a manifest holds a whole record.
// ReadDataset checks the folder as a fit would rely on it, with one-line InputErrors naming the
// file, row and column: a missing column, a non-uniform or non-increasing time, a non-finite
// value, a manifest that contradicts the CSV. CheckCompatible refuses to mix records a fit
// cannot use together.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lcokit::rom {

// The columns of loads.csv, in order; lift_N and moment_Nm may follow.
extern const std::vector<std::string> kColumns;

struct DatasetManifest {
  int format = 1;                // Of the dataset folder.
  std::string source = "lcokit";  // lcokit | openfoam | su2 | csv | lco couple (train from-run) | lco couple
  std::string source_file;       // The imported file (empty for lcokit runs).
  std::string lcokit_version;    // That wrote the dataset.
  std::string flow_model;        // sa, sst, ke, laminar, euler, theodorsen, quasi-steady, or
                                 // what an imported record says (--model), "unknown" if nothing.
  // The flow grid (lcokit runs): cells and a hash of the node coordinates; 0 / empty if none.
  int grid_ni = 0, grid_nj = 0, grid_airfoil_cells = 0;
  std::string grid_hash;
  double velocity = 0.0;             // U, m/s.
  double density = 0.0;              // rho, kg/m^3.
  double kinematic_viscosity = 0.0;  // nu, m^2/s.
  double reynolds = 0.0;             // U c / nu.
  double semichord = 0.0;            // b, m.
  double elastic_axis = 0.0;         // a, semichords aft of midchord: the pitch axis and the
                                     // moment reference of cm.
  double time_step = 0.0;            // s, of loads.csv.
  int samples = 0;                   // Rows of loads.csv.
  nlohmann::json signal;             // The motion's design (excitation.h) or {"type": "file", ...}.
  double wall_seconds = 0.0;         // The cost of making the record.
  std::vector<std::string> notes;    // What was done to the source (e.g. "resampled ...").
  // The sign and unit conventions applied, as text (the defaults describe lcokit's).
  nlohmann::json conventions;
  double moment_reference_chords() const { return 0.5 * (1.0 + elastic_axis); }
};

// The samples of loads.csv.
struct DatasetRecord {
  std::vector<double> t, s, h, alpha, hdot, alphadot, hddot, alphaddot, cl, cd, cm;
  std::vector<double> lift, moment;  // N, N m (whole span); empty when the source has none.
  std::size_t size() const { return t.size(); }
};

struct Dataset {
  std::filesystem::path dir;
  DatasetManifest manifest;
  DatasetRecord record;
};

// lcokit's conventions (DatasetManifest::conventions of a lcokit record).
nlohmann::json LcokitConventions();

// Writes DIR/loads.csv and DIR/dataset.json (creating DIR); samples and time_step of the
// manifest are set from the record. Throws std::runtime_error if the folder cannot be written.
void WriteDataset(const std::filesystem::path& dir, const DatasetManifest& manifest,
                  const DatasetRecord& record);
// Reads and checks a dataset folder. InputError naming the file (and row, column) otherwise.
Dataset ReadDataset(const std::filesystem::path& dir);
// Whether `dir` holds a dataset (a dataset.json).
bool IsDataset(const std::filesystem::path& dir);

// Records a fit may use together: the same semichord, elastic axis (to 1e-9 relative) and,
// unless `allow_mixed_models`, the same flow model. InputError naming the first record that
// differs from the first and what differs.
void CheckCompatible(const std::vector<Dataset>& records, bool allow_mixed_models = false);

}  // namespace lcokit::rom
