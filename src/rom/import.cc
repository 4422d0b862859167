#include "lcokit/rom/import.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string_view>

#include "lcokit/cfd/prescribed_motion.h"
#include "lcokit/core/error.h"
#include "lcokit/core/version.h"

namespace lcokit::rom {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// The quantities of a record; kAoa is SU2's free-stream angle of attack (deg), not a --columns key.
enum Quantity {
  kT,
  kH,
  kAlpha,
  kHdot,
  kAlphadot,
  kHddot,
  kAlphaddot,
  kCl,
  kCd,
  kCm,
  kAoa,
  kQuantities
};
const char* const kQuantityName[kQuantities] = {"the time",
                                                "the plunge",
                                                "the pitch",
                                                "the plunge rate",
                                                "the pitch rate",
                                                "the plunge acceleration",
                                                "the pitch acceleration",
                                                "the lift",
                                                "the drag",
                                                "the moment",
                                                "the angle of attack"};

struct KeyInfo {
  const char* key;
  Quantity quantity;
  double factor;            // To SI (times b for h_b).
  bool semichords = false;  // h_b: plunge over the semichord.
};
const std::vector<KeyInfo>& Keys() {
  static const std::vector<KeyInfo> keys = {
      {"t_s", kT, 1.0},
      {"t_ms", kT, 1e-3},
      {"h_m", kH, 1.0},
      {"h_mm", kH, 1e-3},
      {"h_b", kH, 1.0, true},
      {"alpha_rad", kAlpha, 1.0},
      {"alpha_deg", kAlpha, kDeg},
      {"hdot_m_s", kHdot, 1.0},
      {"hdot_mm_s", kHdot, 1e-3},
      {"alphadot_rad_s", kAlphadot, 1.0},
      {"alphadot_deg_s", kAlphadot, kDeg},
      {"hddot_m_s2", kHddot, 1.0},
      {"hddot_mm_s2", kHddot, 1e-3},
      {"alphaddot_rad_s2", kAlphaddot, 1.0},
      {"alphaddot_deg_s2", kAlphaddot, kDeg},
      {"cl", kCl, 1.0},
      {"cd", kCd, 1.0},
      {"cm", kCm, 1.0},
  };
  return keys;
}
const KeyInfo* FindKey(const std::string& key) {
  for (const auto& k : Keys())
    if (key == k.key) return &k;
  return nullptr;
}

std::string KnownKeys() {
  std::string s;
  for (const auto& k : Keys()) s += (s.empty() ? "" : ", ") + std::string(k.key);
  return s;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

// The cells of a line: split at `separator`, or at runs of blanks when it is ' '.
void SplitCells(std::string_view line, char separator, std::vector<std::string_view>* cells) {
  cells->clear();
  if (separator == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      cells->push_back(line.substr(i, j - i));
      i = j;
    }
    return;
  }
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == separator) {
      cells->push_back(Trim(line.substr(start, i - start)));
      start = i + 1;
    }
  }
}

// The lines of a text with their numbers (from 1), a UTF-8 byte-order mark dropped.
struct Line {
  int number;
  std::string_view text;
};
std::vector<Line> Lines(const std::string& text) {
  std::string_view all(text);
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);
  std::vector<Line> lines;
  int number = 0;
  std::size_t start = 0;
  while (start <= all.size()) {
    std::size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    ++number;
    std::string_view l = all.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back({number, l});
    if (end == all.size()) break;
    start = end + 1;
  }
  return lines;
}

bool Blank(std::string_view s) { return Trim(s).empty(); }

// The file's header: the column names, where they are, the "# key : value" entries of OpenFOAM.
struct Header {
  std::vector<std::string> names;
  int line = 0;                // Of the names.
  std::size_t first_data = 0;  // Index in the lines of the first row after the header.
  char separator = ',';
  std::map<std::string, std::string> values;
};

Header ReadOpenFoamHeader(const std::vector<Line>& lines, const std::string& file) {
  Header h;
  h.separator = ' ';
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    std::string_view l = Trim(lines[i].text);
    if (l.empty()) continue;
    if (l.front() != '#') break;
    l.remove_prefix(1);
    l = Trim(l);
    if (l.empty()) continue;
    const auto colon = l.find(':');
    if (colon != std::string_view::npos) {
      const std::string_view key = Trim(l.substr(0, colon));
      if (!key.empty() && key.find_first_of(" \t") == std::string_view::npos) {
        h.values[std::string(key)] = std::string(Trim(l.substr(colon + 1)));
        continue;
      }
    }
    std::vector<std::string_view> cells;
    SplitCells(l, ' ', &cells);
    h.names.assign(cells.begin(), cells.end());
    h.line = lines[i].number;
  }
  h.first_data = i;
  if (h.names.empty())
    throw InputError(file,
                     "has no '#' header line naming the columns (\"# Time Cd Cl CmPitch ...\" of "
                     "coefficient.dat or \"# Time Cm Cd Cl ...\" of forceCoeffs.dat)");
  return h;
}

Header ReadCsvHeader(const std::vector<Line>& lines, const std::string& file, bool comments) {
  Header h;
  std::size_t i = 0;
  while (i < lines.size() &&
         (Blank(lines[i].text) || (comments && Trim(lines[i].text).front() == '#')))
    ++i;
  if (i == lines.size()) throw InputError(file, "is empty: no header line naming the columns");
  const std::string_view l = lines[i].text;
  h.separator = l.find(',') != std::string_view::npos   ? ','
                : l.find(';') != std::string_view::npos ? ';'
                                                        : ' ';
  std::vector<std::string_view> cells;
  SplitCells(l, h.separator, &cells);
  for (auto c : cells) h.names.emplace_back(Trim(c));
  h.line = lines[i].number;
  h.first_data = i + 1;
  return h;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Index of `name` in the header (its first occurrence), -1 if absent.
int IndexOf(const Header& h, const std::string& name) {
  for (std::size_t k = 0; k < h.names.size(); ++k)
    if (h.names[k] == name) return static_cast<int>(k);
  return -1;
}

std::string ColumnList(const Header& h) {
  std::string s;
  const std::size_t shown = std::min<std::size_t>(h.names.size(), 40);
  for (std::size_t k = 0; k < shown; ++k) s += (k ? ", " : "") + h.names[k];
  if (shown < h.names.size()) s += fmt::format(", ... ({} in all)", h.names.size());
  return s;
}

// A column read for a quantity: where, its unit factor, negated or not.
struct Source {
  std::string key;   // The --columns key (or the default's).
  std::string name;  // The file's column.
  int index = -1;
  double factor = 1.0;
  bool negate = false;
  bool from_user = false;
};

// The column of `key` named `spec` (a leading '-' negates); InputError naming it if absent.
Source Resolve(const Header& h, const std::string& file, const std::string& key, std::string spec,
               bool from_user, double semichord) {
  const KeyInfo* info = FindKey(key);
  Source s;
  s.key = key;
  s.from_user = from_user;
  if (!spec.empty() && spec.front() == '-' && IndexOf(h, spec) < 0) {
    s.negate = true;
    spec.erase(spec.begin());
  }
  s.name = spec;
  s.index = IndexOf(h, spec);
  s.factor = info ? info->factor * (info->semichords ? semichord : 1.0) : 1.0;
  if (s.index < 0) {
    std::string hint;
    for (const auto& n : h.names)
      if (Lower(n) == Lower(spec)) hint = fmt::format(" (did you mean \"{}\"?)", n);
    const Quantity q = info ? info->quantity : kAoa;
    throw InputError(
        fmt::format("{}:{}", file, h.line),
        fmt::format("no column \"{}\" for {} ({}){}; the columns are: {}; {}", spec,
                    kQuantityName[q], key, hint, ColumnList(h),
                    from_user ? "check --columns"
                              : fmt::format("map another with --columns {}=NAME", key)));
  }
  return s;
}

double ParseNumber(std::string_view cell, const std::string& where, const std::string& column) {
  cell = Trim(cell);
  double v = NAN;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (!cell.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (cell.empty() || ec != std::errc() || ptr != last)
    throw InputError(where, fmt::format("column \"{}\" = \"{}\" is not a number", column, cell));
  if (!std::isfinite(v))
    throw InputError(where, fmt::format("column \"{}\" = \"{}\" is not finite", column, cell));
  return v;
}

std::array<double, 3> ParseVector(const std::string& text, const std::string& where,
                                  const std::string& key) {
  std::string t = text;
  for (char& c : t)
    if (c == '(' || c == ')') c = ' ';
  std::istringstream in(t);
  std::array<double, 3> v{};
  if (!(in >> v[0] >> v[1] >> v[2]) || !std::isfinite(v[0] + v[1] + v[2]))
    throw InputError(where,
                     fmt::format("header value {} = \"{}\" is not a vector (x y z)", key, text));
  return v;
}

double ParseHeaderNumber(const std::string& text, const std::string& where,
                         const std::string& key) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || !std::isfinite(v))
    throw InputError(where,
                     fmt::format("header value {} = \"{}\" is not a finite number", key, text));
  return v;
}

using Vec3 = std::array<double, 3>;
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Unit(Vec3 v, const std::string& where, const std::string& key) {
  const double n = std::sqrt(Dot(v, v));
  if (!(n > 0.0)) throw InputError(where, fmt::format("header value {} is a zero vector", key));
  for (double& x : v) x /= n;
  return v;
}
std::string VecText(const Vec3& v) { return fmt::format("({:g} {:g} {:g})", v[0], v[1], v[2]); }

// First derivative on a uniform step: central differences, second-order one-sided at the ends.
std::vector<double> Derivative(const std::vector<double>& y, double dt) {
  const std::size_t n = y.size();
  std::vector<double> d(n);
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i - 1]) / (2.0 * dt);
  d[0] = (-3.0 * y[0] + 4.0 * y[1] - y[2]) / (2.0 * dt);
  d[n - 1] = (3.0 * y[n - 1] - 4.0 * y[n - 2] + y[n - 3]) / (2.0 * dt);
  return d;
}
// Second derivative likewise (needs 4 samples).
std::vector<double> SecondDerivative(const std::vector<double>& y, double dt) {
  const std::size_t n = y.size();
  std::vector<double> d(n);
  const double dt2 = dt * dt;
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (y[i + 1] - 2.0 * y[i] + y[i - 1]) / dt2;
  d[0] = (2.0 * y[0] - 5.0 * y[1] + 4.0 * y[2] - y[3]) / dt2;
  d[n - 1] = (2.0 * y[n - 1] - 5.0 * y[n - 2] + 4.0 * y[n - 3] - y[n - 4]) / dt2;
  return d;
}

// y(t) sampled at the increasing `at` by linear interpolation of (t, y); t increasing.
std::vector<double> Interpolate(const std::vector<double>& t, const std::vector<double>& y,
                                const std::vector<double>& at) {
  std::vector<double> out(at.size());
  std::size_t k = 1;
  for (std::size_t i = 0; i < at.size(); ++i) {
    while (k + 1 < t.size() && t[k] < at[i]) ++k;
    const double w = std::clamp((at[i] - t[k - 1]) / (t[k] - t[k - 1]), 0.0, 1.0);
    out[i] = y[k - 1] + w * (y[k] - y[k - 1]);
  }
  return out;
}

std::string ReadFileText(const std::filesystem::path& path, const std::string& flag) {
  if (std::filesystem::is_directory(path))
    throw InputError(path.string(), "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(
        flag.empty() ? path.string() : flag,
        flag.empty() ? "cannot read the file" : fmt::format("cannot read {}", path.string()));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool Same(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

}  // namespace

ImportFormat ParseImportFormat(const std::string& name, const std::string& where) {
  if (name == "openfoam") return ImportFormat::kOpenFoam;
  if (name == "su2") return ImportFormat::kSu2;
  if (name == "csv") return ImportFormat::kCsv;
  throw InputError(where, fmt::format("\"{}\" is not a format (openfoam | su2 | csv)", name));
}

std::string ToString(ImportFormat format) {
  switch (format) {
    case ImportFormat::kOpenFoam:
      return "openfoam";
    case ImportFormat::kSu2:
      return "su2";
    case ImportFormat::kCsv:
      return "csv";
  }
  return "?";
}

const std::vector<std::string>& ColumnKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& info : Keys()) k.emplace_back(info.key);
    return k;
  }();
  return keys;
}

std::map<std::string, std::string> ParseColumnMapping(const std::string& text,
                                                      const std::string& where) {
  std::map<std::string, std::string> m;
  std::map<Quantity, std::string> quantities;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string entry(Trim(std::string_view(text).substr(start, end - start)));
    start = end + 1;
    if (entry.empty()) {
      if (end == text.size()) break;
      throw InputError(where, fmt::format("\"{}\" has an empty entry (KEY=COLUMN,...)", text));
    }
    const auto eq = entry.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size())
      throw InputError(where, fmt::format("\"{}\" is not KEY=COLUMN (e.g. alpha_deg=AoA)", entry));
    const std::string key(Trim(std::string_view(entry).substr(0, eq)));
    const std::string column(Trim(std::string_view(entry).substr(eq + 1)));
    const KeyInfo* info = FindKey(key);
    if (!info)
      throw InputError(where, fmt::format("unknown quantity \"{}\" in \"{}\" (known: {})", key,
                                          entry, KnownKeys()));
    if (m.count(key)) throw InputError(where, fmt::format("\"{}\" is given twice", key));
    if (quantities.count(info->quantity))
      throw InputError(
          where, fmt::format("\"{}\" and \"{}\" both give {}: give one", quantities[info->quantity],
                             key, kQuantityName[info->quantity]));
    quantities[info->quantity] = key;
    m[key] = column;
    if (end == text.size()) break;
  }
  return m;
}

void ImportOptions::Validate() const {
  auto positive = [](double v, const char* flag, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(flag, fmt::format("{} = {} must be positive and finite", what, v));
  };
  if (file.empty()) throw InputError("FILE", "no file to import");
  positive(flow.velocity, "--velocity", "the velocity (m/s)");
  positive(flow.density, "--density", "the density (kg/m^3)");
  positive(flow.kinematic_viscosity, "--viscosity", "the kinematic viscosity (m^2/s)");
  positive(flow.semichord, "--semichord", "the semichord (m)");
  if (!(elastic_axis > -1.0 && elastic_axis < 1.0))
    throw InputError(
        "--elastic-axis",
        fmt::format("a = {} is not in (-1, 1) semichords from midchord", elastic_axis));
  if (moment_reference && !(*moment_reference >= -1.0 && *moment_reference <= 2.0))
    throw InputError("--moment-reference",
                     fmt::format("{} chords is not in [-1, 2] (chords aft of the leading edge)",
                                 *moment_reference));
  if (depth) {
    positive(*depth, "--depth", "the depth (m)");
    if (format != ImportFormat::kOpenFoam)
      throw InputError("--depth",
                       "applies to --format openfoam only (its Aref over the solver's depth)");
  }
  for (const auto& [key, column] : columns) {
    if (!FindKey(key))
      throw InputError("--columns",
                       fmt::format("unknown quantity \"{}\" (known: {})", key, KnownKeys()));
    if (column.empty() || column == "-")
      throw InputError("--columns", fmt::format("\"{}\" has no column", key));
  }
  if (flow_model.empty() || flow_model.find_first_of("\n\r") != std::string::npos)
    throw InputError("--model", fmt::format("\"{}\" is not a model name", flow_model));
}

double TransferMomentOffset(double cm_from, double dx, double dz, double cl, double cd) {
  return cm_from - dx * cl + dz * cd;
}

double TransferMoment(double cm_from, double x_from, double x_to, double cl, double cd,
                      double alpha) {
  const double d = x_from - x_to;
  return TransferMomentOffset(cm_from, d * std::cos(alpha), -d * std::sin(alpha), cl, cd);
}

namespace {

// What is imported, shared by the stages below; they add to its notes and conversions.
struct Import {
  const ImportOptions& o;
  std::string file;
  double b, c, U, x_ea;  // Semichord, chord (m), velocity (m/s), elastic axis (chords from the LE).
  std::vector<std::string> notes, converted;
  std::string At(int line) const { return fmt::format("{}:{}", file, line); }
  bool Is(ImportFormat f) const { return o.format == f; }
};

// The header and the column read for each quantity.
struct Columns {
  Header header;
  std::array<std::optional<Source>, kQuantities> src;
  bool motion_from_file = false;
};

// The format's default columns, replaced by the user's per quantity.
std::map<std::string, std::string> ColumnSpec(const Import& x, const Header& h) {
  std::map<std::string, std::string> spec;
  if (x.Is(ImportFormat::kOpenFoam)) {
    spec = {{"t_s", "Time"},
            {"cl", "Cl"},
            {"cd", "Cd"},
            {"cm", IndexOf(h, "CmPitch") >= 0 ? "CmPitch" : "Cm"}};
  } else if (x.Is(ImportFormat::kSu2)) {
    spec = {{"t_s", "Cur_Time"}, {"cl", "CL"}, {"cd", "CD"}, {"cm", "CMz"}};
    std::vector<std::string> plunges, pitches;
    for (const auto& n : h.names) {
      if (n.rfind("plunge(", 0) == 0) plunges.push_back(n);
      if (n.rfind("pitch(", 0) == 0) pitches.push_back(n);
    }
    const bool user_motion =
        std::any_of(x.o.columns.begin(), x.o.columns.end(), [](const auto& kv) {
          const Quantity q = FindKey(kv.first)->quantity;
          return q == kH || q == kAlpha;
        });
    if ((plunges.size() > 1 || pitches.size() > 1) && !user_motion && x.o.motion_file.empty())
      throw InputError(
          x.At(h.line),
          fmt::format("has the plunge and pitch of several markers ({}, {}): choose one with "
                      "--columns h_b=plunge(MARKER),alpha_rad=pitch(MARKER)",
                      fmt::join(plunges, ", "), fmt::join(pitches, ", ")));
    if (plunges.size() == 1) spec["h_b"] = plunges[0];
    if (pitches.size() == 1) spec["alpha_rad"] = pitches[0];
  } else {
    // csv: a column named by a key (t_s, h_m, alpha_rad, ..., cl, cd, cm) is that quantity, the
    // first such column of each quantity; --columns maps the others.
    std::array<bool, kQuantities> taken{};
    for (const auto& k : Keys())
      if (!taken[k.quantity] && IndexOf(h, k.key) >= 0) spec[k.key] = k.key, taken[k.quantity] = true;
  }
  for (const auto& [key, column] : x.o.columns) {
    const Quantity q = FindKey(key)->quantity;
    for (auto it = spec.begin(); it != spec.end();)
      it = FindKey(it->first)->quantity == q ? spec.erase(it) : std::next(it);
  }
  for (const auto& [key, column] : x.o.columns) spec[key] = column;
  return spec;
}

Columns ChooseColumns(Import& x, const std::vector<Line>& lines) {
  Columns cols;
  const Header& h = cols.header = x.Is(ImportFormat::kOpenFoam)
                                      ? ReadOpenFoamHeader(lines, x.file)
                                      : ReadCsvHeader(lines, x.file, x.Is(ImportFormat::kCsv));
  auto& src = cols.src;
  for (const auto& [key, column] : ColumnSpec(x, h))
    src[FindKey(key)->quantity] = Resolve(h, x.file, key, column, x.o.columns.count(key) > 0, x.b);
  if (x.Is(ImportFormat::kSu2) && IndexOf(h, "AoA") >= 0)
    src[kAoa] = Source{"aoa_deg", "AoA", IndexOf(h, "AoA"), kDeg, false, false};
  const std::string where = x.Is(ImportFormat::kCsv) ? "--columns" : x.At(h.line);
  for (const auto& [q, key] : {std::pair{kT, "t_s"}, std::pair{kCl, "cl"}, std::pair{kCm, "cm"}})
    if (!src[q])
      throw InputError(
          where,
          fmt::format("no column for {}: map it with --columns {}=COLUMN (the columns are: {})",
                      kQuantityName[q], key, ColumnList(h)));
  cols.motion_from_file = !x.o.motion_file.empty();
  if (cols.motion_from_file) {
    for (Quantity q : {kH, kAlpha, kHdot, kAlphadot, kHddot, kAlphaddot})
      if (src[q] && src[q]->from_user)
        throw InputError("--columns",
                         fmt::format("maps {} ({}) and --motion gives the motion: give one",
                                     kQuantityName[q], src[q]->key));
    if (src[kH] || src[kAlpha])
      x.notes.push_back(
          fmt::format("the file's plunge and pitch ({}, {}) ignored: the motion is {}'s",
                      src[kH] ? src[kH]->name : "-", src[kAlpha] ? src[kAlpha]->name : "-",
                      x.o.motion_file.string()));
    src[kH].reset();
    src[kAlpha].reset();
  } else if (src[kH].has_value() != src[kAlpha].has_value()) {
    const bool plunge = src[kH].has_value();
    throw InputError(
        where,
        fmt::format("has {} ({}) but no column for {}: map it with --columns, or give --motion",
                    plunge ? "the plunge" : "the pitch", (plunge ? src[kH] : src[kAlpha])->name,
                    plunge ? "the pitch" : "the plunge"));
  } else if (!src[kH]) {
    if (x.Is(ImportFormat::kOpenFoam))
      throw InputError(
          "--motion",
          fmt::format("{}: a forceCoeffs file holds no motion; give the motion table the run "
                      "followed (t, h, alpha[, hdot, alphadot] in s, m, rad)",
                      x.file));
    if (x.Is(ImportFormat::kSu2))
      throw InputError(x.At(h.line),
                       "has no plunge(MARKER) and pitch(MARKER) columns (the AEROELASTIC history "
                       "output) and no --motion was given: give the motion table the run followed");
    throw InputError("--columns",
                     "no plunge and pitch: map h_m (or h_mm, h_b) and alpha_rad (or alpha_deg), or "
                     "give --motion");
  }
  if (src[kHdot].has_value() != src[kAlphadot].has_value() ||
      src[kHddot].has_value() != src[kAlphaddot].has_value())
    throw InputError("--columns",
                     "map both rates (hdot and alphadot) and both accelerations, or neither");
  return cols;
}

// The file's rows of the chosen columns, in SI units; times increasing.
struct Raw {
  std::array<std::vector<double>, kQuantities> v;
  int first_line = 0;
};

Raw ReadRows(Import& x, const std::vector<Line>& lines, const Columns& cols) {
  Raw raw;
  const auto& src = cols.src;
  std::vector<std::string_view> cells;
  int inner_rows = 0;
  for (std::size_t i = cols.header.first_data; i < lines.size(); ++i) {
    const std::string_view l = lines[i].text;
    if (Blank(l) || Trim(l).front() == '#') continue;
    SplitCells(l, cols.header.separator, &cells);
    const std::string where = x.At(lines[i].number);
    std::array<double, kQuantities> v{};
    for (int q = 0; q < kQuantities; ++q) {
      if (!src[q]) continue;
      const Source& s = *src[q];
      if (s.index >= static_cast<int>(cells.size()))
        throw InputError(where,
                         fmt::format("the row has {} cells: column \"{}\" (number {}) is missing",
                                     cells.size(), s.name, s.index + 1));
      v[q] = ParseNumber(cells[s.index], where, s.name) * s.factor * (s.negate ? -1.0 : 1.0) +
             0.0;  // No -0.
    }
    std::vector<double>& t = raw.v[kT];
    if (!t.empty() && v[kT] <= t.back()) {
      // SU2 writes a row per inner iteration of a time step: the last one is the converged one.
      if (!x.Is(ImportFormat::kSu2) || v[kT] != t.back())
        throw InputError(
            where, fmt::format("{} = {:.10g} does not increase (the row before has {:.10g}){}",
                               src[kT]->name, v[kT] / src[kT]->factor, t.back() / src[kT]->factor,
                               x.Is(ImportFormat::kOpenFoam)
                                   ? "; a restarted run? keep one copy of the overlapping times"
                                   : ""));
      for (auto& column : raw.v)
        if (!column.empty()) column.pop_back();
      ++inner_rows;
    }
    if (raw.first_line == 0) raw.first_line = lines[i].number;
    for (int q = 0; q < kQuantities; ++q)
      if (src[q]) raw.v[q].push_back(v[q]);
  }
  if (inner_rows > 0)
    x.notes.push_back(
        fmt::format("{} rows of inner iterations dropped: the last row of each time step kept (SU2 "
                    "writes one per inner iteration when HISTORY_WRT_FREQ_INNER > 0)",
                    inner_rows));
  if (raw.v[kT].size() < 4)
    throw InputError(
        x.file, fmt::format("has {} rows of data: a record needs at least 4", raw.v[kT].size()));
  return raw;
}

// The samples on a uniform step: T (the solver's times) and the file's columns there.
struct Uniform {
  std::vector<double> T;
  double dt = 0.0;
  std::array<std::vector<double>, kQuantities> y;
};

Uniform MakeUniform(Import& x, const Raw& raw) {
  const std::vector<double>& t = raw.v[kT];
  const std::size_t n_raw = t.size();
  std::vector<double> steps(n_raw - 1);
  for (std::size_t i = 0; i + 1 < n_raw; ++i) steps[i] = t[i + 1] - t[i];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const auto [min_step, max_step] = std::minmax_element(steps.begin(), steps.end());
  const double span = t.back() - t.front();
  const bool uniform = std::max(*max_step - median, median - *min_step) <= 1e-6 * median;
  Uniform u;
  std::size_t n = n_raw;
  u.dt = span / static_cast<double>(n - 1);
  if (!uniform) {
    u.dt = median;
    n = static_cast<std::size_t>(std::floor(span / u.dt + 1e-9)) + 1;
    if (n > 20000000)
      throw InputError(
          x.file, fmt::format("would need {} samples at its median step {:.6g} s over {:.6g} s", n,
                              u.dt, span));
    x.notes.push_back(fmt::format(
        "resampled to uniform time: the file's {} rows have steps from {:.6g} to {:.6g} s; {} "
        "samples at the median step {:.6g} s by linear interpolation",
        n_raw, *min_step, *max_step, n, u.dt));
  }
  u.T.resize(n);
  for (std::size_t k = 0; k < n; ++k) u.T[k] = t.front() + static_cast<double>(k) * u.dt;
  for (int q = kH; q < kQuantities; ++q)
    if (!raw.v[q].empty()) u.y[q] = uniform ? raw.v[q] : Interpolate(t, raw.v[q], u.T);
  return u;
}

struct Motion {
  std::vector<double> h, alpha, hdot, alphadot, hddot, alphaddot;
  std::string source;  // "file" or "columns".
};

Motion MotionOf(Import& x, const Columns& cols, const Uniform& u, const std::string& motion_text,
                int first_line) {
  Motion m;
  const auto& src = cols.src;
  bool rates = false, accelerations = false;
  std::vector<double> aoa = src[kAoa] ? u.y[kAoa] : std::vector<double>();
  const bool has_aoa = std::any_of(aoa.begin(), aoa.end(), [](double v) { return v != 0.0; });
  if (cols.motion_from_file) {
    const std::string name = x.o.motion_file.string();
    const cfd::TableMotion table = cfd::ParseMotionTable(motion_text, name);
    const double tolerance = std::max(1e-9 * std::max(1.0, table.end()), 1e-6 * u.dt);
    if (u.T.front() < -tolerance)
      throw InputError(
          x.At(first_line),
          fmt::format("starts at t = {:.10g} s, before the motion's t = 0", u.T.front()));
    if (u.T.back() > table.end() + tolerance)
      throw InputError(
          "--motion",
          fmt::format("{} ends at t = {:.10g} s, before the record's last time {:.10g} s", name,
                      table.end(), u.T.back()));
    for (double t : u.T) {
      const cfd::MotionSample s = table.At(std::clamp(t, 0.0, table.end()));
      m.h.push_back(s.h);
      m.alpha.push_back(s.alpha);
      m.hdot.push_back(s.h_dot);
      m.alphadot.push_back(s.alpha_dot);
      m.hddot.push_back(s.h_ddot);
      m.alphaddot.push_back(s.alpha_ddot);
    }
    rates = accelerations = table.has_rates();
    m.source = "file";
    x.notes.push_back(
        table.has_rates()
            ? fmt::format("motion from {} (with rates: its cubic Hermite interpolant gives h, "
                          "alpha, their rates and accelerations at the file's times)",
                          name)
            : fmt::format("motion from {} (no rates: h, alpha interpolated linearly at the "
                          "file's times)",
                          name));
    if (has_aoa)
      x.notes.push_back(fmt::format(
          "history.csv has AoA = {:.6g} deg: the motion file's alpha is taken as the whole angle "
          "of attack",
          aoa.front() / kDeg));
  } else {
    m.h = u.y[kH];
    m.alpha = u.y[kAlpha];
    if ((rates = src[kHdot].has_value())) {
      m.hdot = u.y[kHdot];
      m.alphadot = u.y[kAlphadot];
    }
    if ((accelerations = src[kHddot].has_value())) {
      m.hddot = u.y[kHddot];
      m.alphaddot = u.y[kAlphaddot];
    }
    m.source = "columns";
    x.notes.push_back(
        fmt::format("motion from the file's columns {} and {}", src[kH]->name, src[kAlpha]->name));
    if (has_aoa) {
      for (std::size_t k = 0; k < m.alpha.size(); ++k) m.alpha[k] += aoa[k];
      x.converted.push_back(
          fmt::format("alpha = pitch + AoA (SU2's free-stream angle of attack, {:.6g} deg)",
                      aoa.front() / kDeg));
    }
  }
  if (!rates) {
    m.hdot = Derivative(m.h, u.dt);
    m.alphadot = Derivative(m.alpha, u.dt);
  }
  if (!accelerations) {
    m.hddot = rates ? Derivative(m.hdot, u.dt) : SecondDerivative(m.h, u.dt);
    m.alphaddot = rates ? Derivative(m.alphadot, u.dt) : SecondDerivative(m.alpha, u.dt);
  }
  if (!rates && !accelerations)
    x.notes.push_back(
        "rates and accelerations of h and alpha: central differences on the uniform step");
  else if (!accelerations)
    x.notes.push_back(
        "accelerations of h and alpha: central differences of the rates on the uniform step");
  return m;
}

// The unit and sign conversions of the columns read.
void NoteColumnConversions(Import& x, const Columns& cols) {
  const auto& src = cols.src;
  if (x.Is(ImportFormat::kSu2) && src[kAlpha] && src[kAlpha]->key == "alpha_rad")
    x.converted.push_back(fmt::format(
        "pitch from SU2's {} in rad, positive nose up as lcokit's: kept", src[kAlpha]->name));
  for (int q = 0; q < kQuantities; ++q) {
    if (!src[q] || q == kAoa) continue;
    const Source& s = *src[q];
    const KeyInfo* info = FindKey(s.key);
    if (s.negate)
      x.converted.push_back(fmt::format("{} negated (--columns {}=-{})", s.name, s.key, s.name));
    if (info->semichords) {
      x.converted.push_back(
          fmt::format("plunge {} as h / b, times b = {:.6g} m{}", s.name, x.b,
                      x.Is(ImportFormat::kSu2)
                          ? "; sign kept (SU2's typical section has h positive down, as lcokit)"
                          : ""));
    } else if (info->factor == kDeg) {
      x.converted.push_back(fmt::format("{} from deg to rad", s.name));
    } else if (info->factor != 1.0) {
      x.converted.push_back(
          fmt::format("{} from {} to {}", s.name, q == kT ? "ms" : "mm", q == kT ? "s" : "m"));
    }
  }
}

struct Loads {
  std::vector<double> cl, cd, cm;
};

// OpenFOAM's loads: the sign of the moment from the header's directions, the references, and
// the moment from the fixed CofR to the elastic axis.
void ConvertOpenFoamLoads(Import& x, const Columns& cols, const Motion& m, Loads* l) {
  const Header& h = cols.header;
  const std::string where = x.file + ":header";
  const std::string name = cols.src[kCm]->name;
  const bool directions =
      h.values.count("liftDir") && h.values.count("dragDir") && h.values.count("pitchAxis");
  Vec3 lift{0, 1, 0}, drag{1, 0, 0}, pitch{0, 0, 1};
  if (directions) {
    lift = Unit(ParseVector(h.values.at("liftDir"), where, "liftDir"), where, "liftDir");
    drag = Unit(ParseVector(h.values.at("dragDir"), where, "dragDir"), where, "dragDir");
    pitch = Unit(ParseVector(h.values.at("pitchAxis"), where, "pitchAxis"), where, "pitchAxis");
    if (std::abs(Dot(lift, drag)) > 1e-6)
      throw InputError(where, fmt::format("liftDir {} and dragDir {} are not perpendicular",
                                          VecText(lift), VecText(drag)));
  }
  const double s = Dot(pitch, Cross(lift, drag));
  if (std::abs(s) < 0.999)
    throw InputError(
        where,
        fmt::format("pitchAxis {} is not normal to liftDir {} and dragDir {}: not the section's "
                    "pitching moment",
                    VecText(pitch), VecText(lift), VecText(drag)));
  bool nose_up = s > 0.0;
  std::string sign =
      fmt::format("about pitchAxis {} with liftDir {}, dragDir {}: nose {}{}", VecText(pitch),
                  VecText(lift), VecText(drag), nose_up ? "up" : "down",
                  directions ? "" : "; no directions in the header: the usual 2-D setting assumed");
  if (x.o.moment_nose_up && *x.o.moment_nose_up != nose_up) {
    nose_up = *x.o.moment_nose_up;
    sign = fmt::format("--moment-positive nose-{} overrides the header's directions",
                       nose_up ? "up" : "down");
  }
  x.converted.push_back(fmt::format("{} {} ({})", name, nose_up ? "kept" : "negated", sign));
  const std::size_t n = l->cm.size();
  for (double& v : l->cm) v = nose_up ? v : -v;

  if (h.values.count("magUInf") && h.values.count("lRef") && h.values.count("Aref")) {
    const double u_ref = ParseHeaderNumber(h.values.at("magUInf"), where, "magUInf");
    const double l_ref = ParseHeaderNumber(h.values.at("lRef"), where, "lRef");
    const double a_ref = ParseHeaderNumber(h.values.at("Aref"), where, "Aref");
    if (!(u_ref > 0.0 && l_ref > 0.0 && a_ref > 0.0))
      throw InputError(
          where, fmt::format("magUInf {}, lRef {}, Aref {} must be positive", u_ref, l_ref, a_ref));
    const double depth = x.o.depth ? *x.o.depth : a_ref / l_ref;
    const double force = (u_ref / x.U) * (u_ref / x.U) * a_ref / (depth * x.c),
                 moment = force * l_ref / x.c;
    if (!Same(force, 1.0) || !Same(moment, 1.0)) {
      for (std::size_t k = 0; k < n; ++k) {
        l->cl[k] *= force;
        l->cd[k] *= force;
        l->cm[k] *= moment;
      }
      x.notes.push_back(fmt::format(
          "rescaled to lcokit's references (q c per unit span and q c^2, c = {:.6g} m, U = {:.6g} "
          "m/s): the file's "
          "magUInf = {:.6g} m/s, lRef = {:.6g} m, Aref = {:.6g} m^2 over a depth of {:.6g} m ({}); "
          "cl, cd times {:.9g}, "
          "cm times {:.9g}{}",
          x.c, x.U, u_ref, l_ref, a_ref, depth, x.o.depth ? "--depth" : "Aref / lRef", force,
          moment,
          Same(u_ref, x.U)
              ? ""
              : "; if the solver's free stream was magUInf, give --velocity magUInf instead"));
    } else {
      x.notes.push_back(fmt::format(
          "the file's references are lcokit's (lRef = c = {:.6g} m, magUInf = U = {:.6g} m/s, "
          "Aref over a depth of {:.6g} m): not rescaled",
          x.c, x.U, depth));
    }
  } else {
    x.notes.push_back(
        "no magUInf, lRef, Aref in the header: the coefficients taken as on lcokit's references");
  }

  double x_from = 0.0, z_from = 0.0;
  std::string from;
  if (x.o.moment_reference) {
    x_from = *x.o.moment_reference;
    from =
        fmt::format("CofR at x = {:.6g} c (--moment-reference) on the chord line at rest", x_from);
  } else if (h.values.count("CofR")) {
    const Vec3 cofr = ParseVector(h.values.at("CofR"), where, "CofR");
    x_from = Dot(cofr, drag) / x.c;
    z_from = Dot(cofr, lift) / x.c;
    from = fmt::format(
        "CofR {} m, at x = {:.6g} c, z = {:.6g} c (the leading edge taken at the solver's origin, "
        "the "
        "chord along dragDir at rest; --moment-reference X_C says otherwise)",
        VecText(cofr), x_from, z_from);
  } else {
    throw InputError(
        where,
        "has no CofR: give --moment-reference X_C (where the moment is taken, chords aft of the "
        "leading edge)");
  }
  for (std::size_t k = 0; k < n; ++k)
    l->cm[k] =
        TransferMomentOffset(l->cm[k], x_from - x.x_ea, z_from + m.h[k] / x.c, l->cl[k], l->cd[k]);
  x.notes.push_back(fmt::format(
      "moment transferred from {}, fixed in space, to the elastic axis x = {:.6g} c, which "
      "moves with the plunge: cm_EA = cm - (x_CofR - x_EA) cl + (z_CofR + h / c) cd",
      from, x.x_ea));
}

// SU2's and csv's loads: the sign of the moment, and the moment from a point of the section.
void ConvertOtherLoads(Import& x, const Columns& cols, const Motion& m, Loads* l) {
  const bool su2 = x.Is(ImportFormat::kSu2);
  const bool nose_up = x.o.moment_nose_up ? *x.o.moment_nose_up : !su2;
  const std::string sign = x.o.moment_nose_up
                               ? fmt::format("--moment-positive nose-{}", nose_up ? "up" : "down")
                           : su2 ? "SU2's CMz is about +z, nose down"
                                 : "nose up, lcokit's";
  x.converted.push_back(
      fmt::format("{} {} ({})", cols.src[kCm]->name, nose_up ? "kept" : "negated", sign));
  for (double& v : l->cm) v = nose_up ? v : -v;
  if (x.o.moment_reference) {
    for (std::size_t k = 0; k < l->cm.size(); ++k)
      l->cm[k] =
          TransferMoment(l->cm[k], *x.o.moment_reference, x.x_ea, l->cl[k], l->cd[k], m.alpha[k]);
    x.notes.push_back(fmt::format(
        "moment transferred from x = {:.6g} c (--moment-reference, a point of the section) to "
        "the elastic axis x = {:.6g} c: cm_EA = cm - (x_ref - x_EA) (cl cos alpha + cd sin alpha)",
        *x.o.moment_reference, x.x_ea));
  } else {
    x.notes.push_back(fmt::format(
        "the moment taken as about the elastic axis x = {:.6g} c ({}; --moment-reference X_C "
        "if it was about another point)",
        x.x_ea, su2 ? "history.csv does not record REF_ORIGIN_MOMENT" : "no --moment-reference"));
  }
  if (su2)
    x.notes.push_back(
        "REF_LENGTH and REF_AREA are not in history.csv: the coefficients taken as on the chord "
        "and unit span");
}

DatasetManifest ManifestOf(const Import& x, const Columns& cols, const Motion& m, double dt,
                           std::size_t n) {
  DatasetManifest d;
  d.source = ToString(x.o.format);
  d.source_file = x.file;
  d.lcokit_version = Version();
  d.flow_model = x.o.flow_model;
  d.velocity = x.U;
  d.density = x.o.flow.density;
  d.kinematic_viscosity = x.o.flow.kinematic_viscosity;
  d.reynolds = x.o.flow.reynolds();
  d.semichord = x.b;
  d.elastic_axis = x.o.elastic_axis;
  d.time_step = dt;
  d.samples = static_cast<int>(n);
  d.signal = {{"type", "imported"}, {"format", ToString(x.o.format)}, {"motion", m.source}};
  if (cols.motion_from_file) d.signal["motion_file"] = x.o.motion_file.string();
  d.notes = x.notes;
  d.conventions = LcokitConventions();
  d.conventions["converted"] = x.converted;
  nlohmann::json columns = nlohmann::json::object();
  for (const auto& s : cols.src)
    if (s) columns[s->key] = (s->negate ? "-" : "") + s->name;
  d.conventions["source_columns"] = columns;
  return d;
}

}  // namespace

ImportedDataset ImportRecord(const ImportOptions& options) {
  options.Validate();
  const std::string text = ReadFileText(options.file, "");
  const std::string motion =
      options.motion_file.empty() ? std::string() : ReadFileText(options.motion_file, "--motion");
  return ImportRecordFromText(options, text, motion);
}

ImportedDataset ImportRecordFromText(const ImportOptions& o, const std::string& text,
                                     const std::string& motion_text) {
  o.Validate();
  Import x{o,
           o.file.string(),
           o.flow.semichord,
           o.flow.chord(),
           o.flow.velocity,
           0.5 * (1.0 + o.elastic_axis),
           o.context_notes,
           {}};
  const std::vector<Line> lines = Lines(text);
  const Columns cols = ChooseColumns(x, lines);
  const Raw raw = ReadRows(x, lines, cols);
  const Uniform u = MakeUniform(x, raw);
  const Motion m = MotionOf(x, cols, u, motion_text, raw.first_line);
  NoteColumnConversions(x, cols);
  Loads loads{u.y[kCl], u.y[kCd], u.y[kCm]};
  if (!cols.src[kCd]) {
    loads.cd.assign(u.T.size(), 0.0);
    x.notes.push_back("no drag column: cd = 0 throughout (a ROM of CL and CM does not use it)");
  }
  if (x.Is(ImportFormat::kOpenFoam)) {
    ConvertOpenFoamLoads(x, cols, m, &loads);
  } else {
    ConvertOtherLoads(x, cols, m, &loads);
  }
  const std::size_t n = u.T.size();
  const double mean_cd =
      std::accumulate(loads.cd.begin(), loads.cd.end(), 0.0) / static_cast<double>(n);
  if (mean_cd < 0.0)
    x.notes.push_back(fmt::format(
        "the mean cd is negative ({:.4g}): is the drag direction opposite to the free stream?",
        mean_cd));
  if (u.T.front() != 0.0)
    x.notes.push_back(
        fmt::format("time shifted by {:.10g} s so that the record starts at t = 0", -u.T.front()));

  ImportedDataset d;
  DatasetRecord& r = d.record;
  for (std::size_t k = 0; k < n; ++k) {
    r.t.push_back(static_cast<double>(k) * u.dt);
    r.s.push_back(o.flow.ToReduced(r.t.back()));
  }
  r.h = m.h;
  r.alpha = m.alpha;
  r.hdot = m.hdot;
  r.alphadot = m.alphadot;
  r.hddot = m.hddot;
  r.alphaddot = m.alphaddot;
  r.cl = std::move(loads.cl);
  r.cd = std::move(loads.cd);
  r.cm = std::move(loads.cm);
  d.manifest = ManifestOf(x, cols, m, u.dt, n);
  return d;
}

}  // namespace lcokit::rom
