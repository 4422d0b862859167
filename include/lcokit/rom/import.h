// Import of another solver's forced-motion output into a training dataset (dataset.h), so that a
// ROM is fitted through the same path whatever solver made its records. lcokit's conventions are
// those of the dataset: h positive DOWN, alpha positive NOSE UP about the elastic axis, cl normal
// to the free stream (up), cd along it, cm about the elastic axis nose up, on q c and q c^2 per
// unit span.
//
// OpenFOAM, the forceCoeffs function object (postProcessing/NAME/TIME/...):
//  - coefficient.dat (openfoam.com, OpenCFD) or forceCoeffs.dat (openfoam.org, and openfoam.com
//    before coefficient.dat): whitespace-separated rows under '#' header lines. The column names
//    are read from the last '#' line before the data ("# Time Cd Cl CmPitch ..." or
//    "# Time Cm Cd Cl Cl(f) Cl(r)"; a repeated name, as in openfoam.org 3.0/4.0's doubled
//    header, counts once), so that any order works. Defaults: t_s <- Time, cl <- Cl, cd <- Cd,
//    cm <- CmPitch, else Cm.
//  - The header values "# liftDir : (0 1 0)", dragDir, pitchAxis, magUInf, lRef, Aref, CofR.
//  - Sign of the moment: the file's moment is about pitchAxis; it is nose up when
//    pitchAxis . (liftDir x dragDir) > 0 (flow along dragDir, lift up: a rotation about
//    liftDir x dragDir lifts the nose). openfoam.org's usual pitchAxis (0 0 1) with liftDir
//    (0 1 0), dragDir (1 0 0) is nose DOWN (negated); openfoam.com's coordinate system since
//    its forceCoeffs rewrite sets pitchAxis = liftDir x dragDir, nose UP (kept). Without the
//    directions in the header: pitch axis +z with lift +y and flow +x is assumed (negated).
//  - References: OpenFOAM divides by 0.5 rhoInf magUInf^2 Aref (and lRef for the moment). The
//    forces act over the solver's depth D (the span of its domain): --depth, else D = Aref / lRef
//    (the usual 2-D setting Aref = lRef x depth). Then, with lcokit's chord c and velocity U,
//      cl = Cl (magUInf/U)^2 Aref / (D c),   cm = Cm (magUInf/U)^2 Aref lRef / (D c^2)
//    (factor 1 when lRef = c and magUInf = U). rhoInf is not used (an incompressible solver's
//    coefficients do not depend on it). Rescaling is said in the notes.
//  - Moment reference: CofR is FIXED in space (forces.C reads it once). The geometry is the
//    case's section at full scale, its leading edge at the solver's origin and its chord along
//    dragDir at zero pitch, so CofR lies at x_from = CofR.dragDir / c chords aft of the leading
//    edge and z_from = CofR.liftDir / c above the chord line at rest (--moment-reference X_C
//    says where CofR is instead, on the chord line at rest). The elastic axis moves with the
//    plunge (pitch is about it), so the moment is transferred over the offset
//    (x_from - x_EA, z_from + h / c): TransferMomentOffset.
//  - The motion is not in the file: --motion (cfd::ParseMotionTable, t from the solver's 0),
//    sampled at the file's times.
// SU2, history.csv (CONV_FILENAME, TABULAR_FORMAT = CSV):
//  - quoted names in a comma-separated header ("Time_Iter","Cur_Time","CL","CD","CMz", ...).
//    Defaults: t_s <- Cur_Time, cl <- CL, cd <- CD, cm <- CMz, and the aeroelastic columns
//    plunge(MARKER), pitch(MARKER) (AddHistoryOutputPerSurface names them FIELD(MARKER)) when
//    present, AoA (deg) added to the pitch. Rows of inner iterations (HISTORY_WRT_FREQ_INNER > 0)
//    share their Cur_Time: the last row of each time step is kept (noted).
//  - Conventions (SU2_CFD CSolver::SolveTypicalSectionWingModel and the grid's
//    AeroelasticDeform): plunge is h / b of its typical-section model, positive DOWN (the force
//    on it is -CL), pitch in rad positive NOSE UP (the moment on it is -CMz; the grid is rotated
//    by -pitch about +z), both summed from 0 at the start; CMz is about +z, nose DOWN, so it is
//    negated; h_m = plunge x b (lcokit's b). CMz is about REF_ORIGIN_MOMENT, which SU2 moves
//    with the body: a point of the section. history.csv does not record it, nor REF_LENGTH and
//    REF_AREA: the moment is taken about the elastic axis (the typical-section model uses it so)
//    unless --moment-reference X_C (a body point on the chord: TransferMoment), and the
//    coefficients as on the chord and unit span.
// csv: any CSV (',' or ';' separated, quoted names, '#' comment lines before the header), with
//  --columns KEY=COLUMN,... mapping lcokit's quantities to the file's columns, the unit in the
//  key (ColumnKeys(): t_s | t_ms, h_m | h_mm | h_b, alpha_rad | alpha_deg, the rates and
//  accelerations likewise, cl, cd, cm); a column named by a key needs no mapping, and cd may be
//  absent (then 0). A column written -NAME is negated (a plunge positive up, a moment nose down). cm is about the elastic axis unless --moment-reference X_C (a body point
//  on the chord). --columns also overrides the defaults of the other formats.
//
// Then, for every format:
//  - The times must increase; a non-finite value is an error naming the row and column. A
//    record whose steps all lie within 1e-6 of their median is uniform (times set to exact
//    multiples of the mean step); otherwise it is resampled to the median step by linear
//    interpolation (noted, with the range of steps found).
//  - Rates and accelerations missing from the source are central differences (second order,
//    one-sided at the ends) on the uniform step, of the rates where these are known (noted).
//  - The record is shifted to start at t = 0 (noted) and s = U t / b is added.
// A file that lacks what is needed is an InputError naming the file, line and missing column.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "lcokit/core/flow_scales.h"
#include "lcokit/rom/dataset.h"

namespace lcokit::rom {

enum class ImportFormat { kOpenFoam, kSu2, kCsv };
// "openfoam", "su2", "csv"; else InputError(where, ...).
ImportFormat ParseImportFormat(const std::string& name, const std::string& where = "--format");
std::string ToString(ImportFormat format);

// The keys --columns accepts (quantity and unit, e.g. "alpha_deg"), in the order of help texts.
const std::vector<std::string>& ColumnKeys();
// "KEY=COLUMN,KEY=COLUMN" (COLUMN may start with '-': negated) into a map; an unknown key, a
// key given twice, two units of one quantity or an entry without '=' is an InputError(where).
std::map<std::string, std::string> ParseColumnMapping(const std::string& text,
                                                      const std::string& where = "--columns");

struct ImportOptions {
  ImportFormat format = ImportFormat::kCsv;
  std::filesystem::path file;         // The solver's output.
  std::filesystem::path motion_file;  // t, h, alpha (and hdot, alphadot); needed for OpenFOAM.
  // U, rho, nu and b of the record: the case's (or the flags') flow and section.
  FlowScales flow;
  double elastic_axis = 0.0;  // a, semichords aft of midchord: the pitch axis and cm's point.
  // Where the solver's moment reference is, chords aft of the leading edge (on the chord line);
  // unset: OpenFOAM's CofR from the header, the elastic axis for SU2 and csv.
  std::optional<double> moment_reference;
  // OpenFOAM: the spanwise depth of the solver's domain that its forces act over, m; unset:
  // Aref / lRef of the header.
  std::optional<double> depth;
  // lcokit's quantity (a key of ColumnKeys()) -> the file's column, e.g. "cl" -> "Cl(f)".
  std::map<std::string, std::string> columns;
  std::string flow_model = "unknown";  // What made the record, for the manifest.
  // The file's moment is positive nose up (true) or nose down (false); unset: the format's
  // convention (OpenFOAM from its header, SU2 nose down, csv nose up).
  std::optional<bool> moment_nose_up;
  // Said first in the manifest's notes (e.g. where the section and flow came from).
  std::vector<std::string> context_notes;
  // InputError naming the flag: a non-positive or non-finite U, rho, nu, b (--velocity,
  // --density, --viscosity, --semichord), a outside (-1, 1) (--elastic-axis), a moment reference
  // outside [-1, 2] chords, a depth that is not positive or given for another format than
  // openfoam, an unknown --columns key, an empty file name or model.
  void Validate() const;
};

// The dataset of an imported record (not written: WriteDataset does that).
struct ImportedDataset {
  DatasetManifest manifest;
  DatasetRecord record;
};
// Reads options.file (and options.motion_file) and imports them. InputError naming the file
// (line, column) or the flag for bad input.
ImportedDataset ImportRecord(const ImportOptions& options);
// The same from the files' contents (`text` of options.file, `motion_text` of
// options.motion_file, empty without one); the paths only name them in messages.
ImportedDataset ImportRecordFromText(const ImportOptions& options, const std::string& text,
                                     const std::string& motion_text);

// The moment coefficient about the point at x_to (chords aft of the leading edge) from the one
// about x_from, both points of the section on its chord, for a section pitched by alpha with
// lift cl and drag cd (normal to and along the free stream):
//   cm_to = cm_from - (x_from - x_to) (cl cos alpha + cd sin alpha),   nose up positive.
// (The chord-normal force cl cos alpha + cd sin alpha acting at x_from.)
double TransferMoment(double cm_from, double x_from, double x_to, double cl, double cd,
                      double alpha);
// The same for any two points: the one of cm_from lies dx chords downstream of (along the free
// stream) and dz chords above (normal to it, up) the one of cm_to:
//   cm_to = cm_from - dx cl + dz cd,   nose up positive.
// TransferMoment is dx = d cos alpha, dz = -d sin alpha with d = x_from - x_to.
double TransferMomentOffset(double cm_from, double dx, double dz, double cl, double cd);

}  // namespace lcokit::rom
