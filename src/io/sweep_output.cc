#include "lcokit/io/sweep_output.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include "lcokit/core/atomic_file.h"
#include "lcokit/core/error.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"

namespace lcokit::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<const sweep::PointRow*> SortedRows(const sweep::ReportInput& in) {
  std::vector<const sweep::PointRow*> rows;
  for (const auto& r : in.rows) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto* a, const auto* b) { return a->index < b->index; });
  return rows;
}

// ---- Export -----------------------------------------------------------------------------------

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvValue(const json& v) {
  if (v.is_number()) return fmt::format("{:.10g}", v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return CsvField(v.get<std::string>());
  return "";  // null; arrays and objects are not scalar outputs.
}

bool IsScalar(const json& v) { return v.is_primitive() && !v.is_binary(); }

// The scalar outputs' names in the order first seen (rows by index, names within a row as stored).
std::vector<std::string> ScalarOutputNames(const std::vector<const sweep::PointRow*>& rows) {
  std::vector<std::string> names;
  for (const auto* p : rows) {
    if (!p->outputs.is_object()) continue;
    for (const auto& [name, value] : p->outputs.items()) {
      if (IsScalar(value) && std::find(names.begin(), names.end(), name) == names.end())
        names.push_back(name);
    }
  }
  return names;
}

const json& Member(const json& obj, const std::string& key) {
  static const json kNull = nullptr;
  if (!obj.is_object()) return kNull;
  const auto it = obj.find(key);
  return it == obj.end() ? kNull : *it;
}

// ---- Plots ------------------------------------------------------------------------------------

// `s` inside a single-quoted gnuplot string.
std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string Cell(const json& v) {
  return v.is_number() ? fmt::format("{:.10g}", v.get<double>()) : "";
}

// Histograms of `outputs` (those with one in the summary) into NAME.png from NAME.csv (one
// block per output: center, count, width). Returns whether the plot was drawn.
bool PlotHistograms(const fs::path& dir, const std::string& name, const std::string& title,
                    const std::string& xlabel, const json& summary,
                    const std::vector<std::pair<std::string, std::string>>& outputs) {
  static const char* kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
  std::string data, plot;
  int block = 0;
  for (const auto& [output, label] : outputs) {
    const json& d = Member(Member(summary, "outputs"), output);
    const json& h = Member(d, "histogram");
    if (!h.is_object()) continue;
    const std::vector<double> edges = h["edges"].get<std::vector<double>>();
    const std::vector<std::int64_t> counts = h["counts"].get<std::vector<std::int64_t>>();
    const double span = edges.back() - edges.front();
    data += fmt::format("# {}: center,count,width\n", output);
    for (std::size_t i = 0; i < counts.size(); ++i) {
      // A single value (all points alike) gets a bar of 1 % of its magnitude.
      const double width =
          span > 0 ? edges[i + 1] - edges[i] : std::max(1e-3, 0.01 * std::abs(edges[i]));
      data +=
          fmt::format("{:.10g},{},{:.10g}\n", 0.5 * (edges[i] + edges[i + 1]), counts[i], width);
    }
    data += "\n\n";
    plot += fmt::format("{}'{}.csv' index {} using 1:2:3 with boxes lc rgb '{}' title {}",
                        block ? ", " : "", name, block, kColors[block % 4],
                        Quoted(fmt::format("{} (n = {})", label, d["n"].get<std::int64_t>())));
    ++block;
  }
  if (block == 0) return false;
  WriteFileAtomically(dir / (name + ".csv"), data);
  std::string s = "set termoption noenhanced\nset output '@" + name + ".png@'\n";
  s += "set title " + Quoted(title) + " noenhanced\n";
  s += "set style fill transparent solid 0.5 border -1\nset yrange [0:*]\n";
  s += "set offsets graph 0.05, graph 0.05, graph 0.05, 0\n";
  s += "set xlabel " + Quoted(xlabel) + "\nset ylabel 'points'\nplot " + plot + "\n";
  return RunGnuplot(dir, s, {name + ".png"});
}

bool PlotEnvelope(const fs::path& dir, const std::string& title, const json& e) {
  if (!e.is_object() || Member(e, "points").get<std::int64_t>() == 0) return false;
  const json& v = e["velocity_m_s"];
  const json& a = e["pitch_amplitude_rad"];
  const json& h = e["plunge_amplitude_m"];
  std::string data =
      "# velocity_m_s,pitch_q05,pitch_q50,pitch_q95,plunge_q05,plunge_q50,plunge_q95,"
      "stable_lco_fraction\n";
  bool any = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    any = any || a["q50"][i].is_number();
    data += fmt::format("{},{},{},{},{},{},{},{}\n", Cell(v[i]), Cell(a["q05"][i]),
                        Cell(a["q50"][i]), Cell(a["q95"][i]), Cell(h["q05"][i]), Cell(h["q50"][i]),
                        Cell(h["q95"][i]), Cell(e["stable_lco_fraction"][i]));
  }
  WriteFileAtomically(dir / "envelope.csv", data);
  std::string s = "set termoption noenhanced\nset output '@envelope.png@'\n";
  s += "set multiplot layout 3,1 title " + Quoted(title) +
       " noenhanced\nset key top left\nset lmargin 12\n";
  s += fmt::format("set xrange [{}:{}]\nset xlabel ''\n", Cell(v.front()), Cell(v.back()));
  auto panel = [&](const std::string& ylabel, int lo, int mid, int hi, const char* color) {
    if (!any)
      return "set ylabel " + Quoted(ylabel) +
             "\nplot 0 with lines lc rgb '#555555' title 'no stable LCO at any point'\n";
    return fmt::format(
        "set ylabel {0}\nplot 'envelope.csv' using 1:{1}:{3} with filledcurves fc rgb '{4}' "
        "fs transparent solid 0.25 noborder title '5-95 %', '' using 1:{2} with linespoints lw 2 "
        "pt 7 ps 0.6 lc rgb '{4}' title 'median'\n",
        Quoted(ylabel), lo, mid, hi, color);
  };
  s += panel("pitch amplitude (rad)", 2, 3, 4, "#d62728");
  s += panel("plunge amplitude (m)", 5, 6, 7, "#1f77b4");
  s += "set xlabel 'velocity (m/s)'\nset ylabel 'points with a stable LCO'\nset yrange [0:1.05]\n";
  s += "plot 'envelope.csv' using 1:8 with linespoints lw 2 pt 7 ps 0.6 lc rgb '#444444' "
       "title 'fraction'\n";
  s += "unset multiplot\n";
  return RunGnuplot(dir, s, {"envelope.png"});
}

// The output whose sensitivities are drawn: the fold speed, else the first key output with a
// coefficient; empty if none has one.
std::string SensitivityOutput(const json& summary, const std::vector<std::string>& keys) {
  const json& sens = Member(summary, "sensitivity");
  auto has_rho = [&](const std::string& k) {
    const json& list = Member(sens, k);
    return list.is_array() && std::any_of(list.begin(), list.end(),
                                          [](const json& f) { return f["rho"].is_number(); });
  };
  if (has_rho("fold_velocity_m_s")) return "fold_velocity_m_s";
  for (const auto& k : keys) {
    if (has_rho(k)) return k;
  }
  return "";
}

bool PlotSensitivity(const fs::path& dir, const std::string& title, const json& summary,
                     const std::string& output) {
  if (output.empty()) return false;
  const json& list = summary["sensitivity"][output];
  std::string data = "# factor_number,spearman_rho,n\n", tics;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string factor = list[i]["factor"].get<std::string>();
    tics += fmt::format("{}{} {}", i ? ", " : "",
                        Quoted(list[i]["rho"].is_number() ? factor : factor + " (n/a)"), i);
    if (list[i]["rho"].is_number())
      data += fmt::format("{},{:.10g},{}\n", i, list[i]["rho"].get<double>(),
                          list[i]["n"].get<std::int64_t>());
  }
  WriteFileAtomically(dir / "sensitivity.csv", data);
  std::string s = "set termoption noenhanced\nset output '@sensitivity.png@'\n";
  s += "set title " + Quoted(title) + " noenhanced\n";
  s += fmt::format("set xrange [-0.6:{}]\nset yrange [-1:1]\nset xtics ({}) rotate by 20 right\n",
                   static_cast<double>(list.size()) - 0.4, tics);
  s += "set ylabel 'Spearman rank correlation'\nset boxwidth 0.6\n";
  s += "set style fill solid 0.7 border -1\nset xzeroaxis lt -1\n";
  s += "plot 'sensitivity.csv' using 1:2 with boxes lc rgb '#1f77b4' notitle\n";
  return RunGnuplot(dir, s, {"sensitivity.png"});
}

// ---- report.html ------------------------------------------------------------------------------

std::string Html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A number of the summary for a table cell ("-" for null).
std::string Num(const json& v, const char* spec = "{:.5g}") {
  return v.is_number() ? fmt::format(fmt::runtime(spec), v.get<double>()) : "&ndash;";
}

std::string Percent(const json& v) {
  return v.is_number() ? fmt::format("{:.1f} %", 100 * v.get<double>()) : "&ndash;";
}

std::string Row(const std::vector<std::string>& cells, const char* tag = "td") {
  std::string r = "<tr>";
  for (const auto& c : cells) r += fmt::format("<{0}>{1}</{0}>", tag, c);
  return r + "</tr>\n";
}

std::string Rule(const json& r) {
  std::vector<std::string> parts;
  if (r["min"].is_number()) parts.push_back("&ge; " + Num(r["min"], "{:g}"));
  if (r["max"].is_number()) parts.push_back("&le; " + Num(r["max"], "{:g}"));
  std::string s = parts.empty() ? "any" : parts[0] + (parts.size() > 1 ? " and " + parts[1] : "");
  return s + (r["pass_when_empty"].get<bool>() ? "; empty passes" : "; empty fails");
}

std::string Code(const std::string& s) { return "<code>" + Html(s) + "</code>"; }

std::string Int(const json& v) { return std::to_string(v.get<std::int64_t>()); }

std::string CountsHtml(const json& summary) {
  const json& c = summary["counts"];
  std::string h = "<h2>Points</h2>\n<table>\n";
  h += Row({"total", "done", "failed", "skipped", "remaining"}, "th");
  h += Row(
      {Int(c["total"]), Int(c["done"]), Int(c["failed"]), Int(c["skipped"]), Int(c["remaining"])});
  h += "</table>\n";
  if (const json& t = summary["throughput"]; t.is_object()) {
    h += fmt::format(
        "<p>This run: {} points in {:.1f} s with {} workers, {:.3g} points per second.</p>\n",
        Int(t["points"]), t["wall_seconds"].get<double>(), Int(t["workers"]),
        t["points_per_second"].get<double>());
  }
  return h;
}

std::string RequirementsHtml(const json& requirements) {
  std::string h = "<h2>Requirements</h2>\n";
  if (requirements.empty()) return h + "<p>The spec states no requirement.</p>\n";
  h += "<p>Over the done points; the interval is Wilson's score interval at 95 %.</p>\n<table>\n";
  h += Row({"requirement", "output", "rule", "judged", "pass", "fail", "pass rate", "95 % interval",
            "failing points (first 20)"},
           "th");
  for (const json& r : requirements) {
    std::string failing;
    for (const json& i : r["failing_points"])
      failing += fmt::format("{}{}", failing.empty() ? "" : " ", Int(i));
    if (r["fail"].get<std::size_t>() > r["failing_points"].size()) failing += " &hellip;";
    const json& w = r["interval_95"];
    h += Row({Html(r["name"].get<std::string>()), Code(r["output"].get<std::string>()), Rule(r),
              Int(r["judged"]), Int(r["pass"]), Int(r["fail"]), Percent(r["pass_rate"]),
              w.is_array() ? Percent(w[0]) + " &ndash; " + Percent(w[1]) : "&ndash;", failing});
  }
  return h + "</table>\n";
}

std::string OutputsHtml(const json& outputs, const std::vector<std::string>& keys) {
  std::string h =
      "<h2>Key outputs</h2>\n<p>Over the done points; quantiles by linear interpolation; empty: "
      "the output does not exist at that point (e.g. no fold in the range).</p>\n<table>\n";
  h += Row({"output", "n", "empty", "mean", "std", "min", "5 %", "50 %", "95 %", "max"}, "th");
  for (const auto& k : keys) {
    const json& d = Member(outputs, k);
    if (!d.is_object()) continue;
    h += Row({Code(k), Int(d["n"]), Int(d["empty"]), Num(d["mean"]), Num(d["std"]), Num(d["min"]),
              Num(d["q05"]), Num(d["q50"]), Num(d["q95"]), Num(d["max"])});
  }
  return h + "</table>\n";
}

std::string WorstHtml(const json& worst, const std::vector<std::string>& factors) {
  const std::string output = worst["output"].get<std::string>();
  std::string h = "<h2>Worst points</h2>\n";
  if (worst["points"].empty()) return h + "<p>No done point has a " + Code(output) + ".</p>\n";
  h += fmt::format("<p>The {} {} of the done points, with their inputs.</p>\n<table>\n",
                   Html(worst["order"].get<std::string>()), Code(output));
  std::vector<std::string> head = {"index", Html(output)};
  for (const auto& f : factors) head.push_back(Html(f));
  h += Row(head, "th");
  for (const json& p : worst["points"]) {
    std::vector<std::string> cells = {Int(p["index"]), Num(p["value"], "{:.6g}")};
    for (const auto& f : factors) cells.push_back(Num(Member(p["inputs"], f), "{:.6g}"));
    h += Row(cells);
  }
  return h + "</table>\n";
}

std::string SensitivityHtml(const json& sensitivity, const std::vector<std::string>& keys,
                            const std::vector<std::string>& factors) {
  std::string h = "<h2>Sensitivity</h2>\n";
  if (factors.empty()) return h + "<p>The sweep has no factor.</p>\n";
  h += "<p>Spearman rank correlation of each key output with each factor over the done points that "
       "have both (ties by average rank; n beside); &ndash;: the factor or the output does not "
       "vary.</p>\n<table>\n";
  std::vector<std::string> head = {"factor"}, outputs;
  for (const auto& k : keys) {
    if (!Member(sensitivity, k).is_array()) continue;
    outputs.push_back(k);
    head.push_back(Code(k));
  }
  h += Row(head, "th");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    std::vector<std::string> cells = {Code(factors[i])};
    for (const auto& k : outputs) {
      const json& f = sensitivity[k][i];
      cells.push_back(fmt::format("{} (n = {})", Num(f["rho"], "{:+.3f}"), Int(f["n"])));
    }
    h += Row(cells);
  }
  return h + "</table>\n";
}

std::string FailuresHtml(const json& f) {
  std::string h = fmt::format(
      "<h2>Failures</h2>\n<p>{} failed, {} skipped; {} distinct messages{}.</p>\n",
      Int(f["failed"]), Int(f["skipped"]), Int(f["distinct"]),
      f["distinct"].get<std::size_t>() > f["messages"].size() ? " (the first ones below)" : "");
  if (f["messages"].empty()) return h;
  h += "<table>\n" + Row({"status", "points", "first point", "message"}, "th");
  for (const json& m : f["messages"]) {
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td></tr>\n",
                     Html(m["status"].get<std::string>()), Int(m["count"]), Int(m["first_index"]),
                     Html(m["message"].get<std::string>()));
  }
  return h + "</table>\n";
}

// `images`: caption and base64 PNG of each plot drawn.
std::string ReportHtml(const sweep::ReportInput& in, const json& summary,
                       const std::vector<std::pair<std::string, std::string>>& images) {
  const std::vector<std::string> keys = sweep::KeyOutputs(in.analysis);
  std::string factors;
  for (const auto& k : in.factor_keys)
    factors += fmt::format("{}{}", factors.empty() ? "" : ", ", Code(k));
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += fmt::format("<title>{}: sweep report</title>\n", Html(in.name));
  h += "<style>body{font-family:sans-serif;margin:2em;max-width:75em}"
       "table{border-collapse:collapse;margin:0.5em 0 1.5em}"
       "th,td{border:1px solid #bbb;padding:0.25em 0.6em;text-align:right}th{background:#eee}"
       "td.l{text-align:left}img{max-width:100%}</style>\n</head><body>\n";
  h += fmt::format(
      "<h1>Sweep {}</h1>\n<p>Analysis <b>{}</b>; factors: {}. Written {} by lcokit.</p>\n",
      Html(in.name), Html(in.analysis), factors.empty() ? "none" : factors, UtcNow());
  h += CountsHtml(summary);
  h += RequirementsHtml(summary["requirements"]);
  h += OutputsHtml(summary["outputs"], keys);
  for (const auto& [caption, png] : images) {
    h += fmt::format("<h2>{0}</h2>\n<p><img alt=\"{0}\" src=\"data:image/png;base64,{1}\"></p>\n",
                     Html(caption), png);
  }
  h += WorstHtml(summary["worst_points"], in.factor_keys);
  h += SensitivityHtml(summary["sensitivity"], keys, in.factor_keys);
  h += FailuresHtml(summary["failures"]);
  return h + "</body></html>\n";
}

}  // namespace

void WriteSweepReport(const fs::path& dir, const sweep::ReportInput& in, const json& summary,
                      bool plots) {
  fs::create_directories(dir);
  WriteJson(dir / "summary.json", summary);
  std::vector<std::pair<std::string, std::string>> images;  // Caption, base64 PNG.
  auto embed = [&](bool drawn, const std::string& caption, const std::string& png) {
    if (drawn) images.emplace_back(caption, Base64(ReadBytes(dir / png)));
  };
  if (plots) {
    const std::string points =
        fmt::format("{} done points", summary["counts"]["done"].get<std::int64_t>());
    if (in.analysis == "branch") {
      embed(
          PlotHistograms(
              dir, "onset",
              fmt::format("{}: LCO onset (fold) and flutter (Hopf) speeds, {}", in.name, points),
              "velocity (m/s)", summary,
              {{"fold_velocity_m_s", "fold (LCO onset)"}, {"hopf_velocity_m_s", "Hopf (flutter)"}}),
          "Onset and flutter speeds", "onset.png");
    } else {
      embed(PlotHistograms(
                dir, "amplitude", fmt::format("{}: LCO pitch amplitude, {}", in.name, points),
                "pitch amplitude (rad)", summary, {{"pitch_amplitude_rad", "pitch amplitude"}}),
            "Pitch amplitude", "amplitude.png");
    }
    embed(
        PlotEnvelope(
            dir,
            fmt::format(
                "{}: amplitude envelope, median and 5-95 % band over the points with a stable LCO",
                in.name),
            summary["envelope"]),
        "Amplitude envelope", "envelope.png");
    const std::string output = SensitivityOutput(summary, sweep::KeyOutputs(in.analysis));
    embed(PlotSensitivity(
              dir,
              fmt::format("{}: Spearman rank correlation of {} with each factor", in.name, output),
              summary, output),
          "Sensitivity of " + output, "sensitivity.png");
  }
  WriteFileAtomically(dir / "report.html", ReportHtml(in, summary, images));
}

void WriteSweepExport(std::ostream& os, const sweep::ReportInput& in, const std::string& format) {
  if (format != "csv" && format != "json")
    throw InputError("--format", fmt::format("\"{}\" is not one of csv, json", format));
  const std::vector<const sweep::PointRow*> rows = SortedRows(in);
  const std::vector<std::string> outputs = ScalarOutputNames(rows);
  if (format == "csv") {
    os << "index";
    for (const auto& k : in.factor_keys) os << ',' << CsvField(k);
    for (const auto& k : outputs) os << ',' << CsvField(k);
    os << ",status,message\n";
    for (const auto* p : rows) {
      os << p->index;
      for (const auto& k : in.factor_keys) os << ',' << CsvValue(Member(p->inputs, k));
      for (const auto& k : outputs) os << ',' << CsvValue(Member(p->outputs, k));
      os << ',' << sweep::ToString(p->status) << ',' << CsvField(p->message) << '\n';
    }
    return;
  }
  os << "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto* p = rows[i];
    nlohmann::ordered_json j;
    j["index"] = p->index;
    for (const auto& k : in.factor_keys) j[k] = Member(p->inputs, k);
    if (p->outputs.is_object()) {
      for (const auto& [name, value] : p->outputs.items()) {
        if (IsScalar(value)) j[name] = value;
      }
    }
    j["status"] = sweep::ToString(p->status);
    j["message"] = p->message;
    os << (i ? ",\n  " : "\n  ") << j.dump();
  }
  os << (rows.empty() ? "]\n" : "\n]\n");
}

}  // namespace lcokit::io
