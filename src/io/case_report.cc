#include "lcokit/io/case_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lcokit/config/setup.h"

namespace lcokit::io {
namespace {

// The ROM of aero.model = rom:FILE: its file, structure, order, poles, section and envelope.
void ReportRom(std::ostream& os, const config::Case& c) {
  const aero::RomFile& rom = *c.aero.rom;
  const aero::RomParameters& m = rom.parameters;
  auto line = [&os](const std::string& what, const std::string& text) {
    os << fmt::format("  {:<32} {}\n", what, text);
  };
  os << "\nrom (aero.model = " << config::AeroModelLabel(c) << ")\n";
  line("file", fmt::format("{} (checksum {})", c.aero.rom_path.string(), c.aero.rom_checksum));
  std::string poles;
  for (double l : m.lambda) poles += fmt::format("{}{:.6g}", poles.empty() ? "" : ", ", l);
  line("structure", fmt::format("{}, order {} (lag poles {}; {} states)",
                                aero::ToString(m.structure), m.order(), poles, m.num_states()));
  if (m.structure == aero::RomStructure::kNonlinear) {
    std::string terms;
    for (std::size_t q = 0; q < aero::kRomPowers.size(); ++q) {
      if (m.cl_used[q])
        terms += fmt::format("{}cl phi^{} {:+.6g}", terms.empty() ? "" : ", ", aero::kRomPowers[q],
                             m.cl_poly[q]);
      if (m.cm_used[q])
        terms += fmt::format("{}cm phi^{} {:+.6g}", terms.empty() ? "" : ", ", aero::kRomPowers[q],
                             m.cm_poly[q]);
    }
    line("separation lag",
         fmt::format("{}{}{}", m.has_phi_cl() ? fmt::format("lambda_phi {:.6g}; ", m.lambda_phi) : "",
                     m.has_phi_cm() ? fmt::format("lambda_phi_cm {:.6g}; ", m.lambda_phi_cm) : "",
                     terms.empty() ? "no terms" : terms));
  }
  line("static lift slope",
       fmt::format("{:.6g} /rad (2 pi = {:.6g})", aero::StaticLiftSlope(m), 2.0 * M_PI));
  line("section",
       fmt::format("b = {:g} m, a = {:g}, from {} records ({} datasets), lcokit {}",
                   rom.section.semichord, rom.section.elastic_axis, rom.section.flow_model,
                   rom.datasets.is_array() ? rom.datasets.size() : 0,
                   rom.lcokit_version.empty() ? "unknown" : rom.lcokit_version));
  const aero::RomEnvelope& e = rom.envelope;
  line("envelope",
       fmt::format("|alpha| <= {:.4g} rad, |h|/b <= {:.4g}, k in [{:.4g}, {:.4g}], U in [{:.4g}, "
                   "{:.4g}] m/s, Re in [{:.4g}, {:.4g}]",
                   e.max_alpha, e.max_plunge, e.k_min, e.k_max, e.velocity_min, e.velocity_max,
                   e.reynolds_min, e.reynolds_max));
  const double u = c.flow.velocity;
  if (u > 0.0 && (u < e.velocity_min || u > e.velocity_max))
    line("", fmt::format("the case's velocity {:g} m/s is outside the trained range", u));
}

}  // namespace

void ReportCase(std::ostream& os, const config::Case& c) {
  const structure::Parameters& p = c.structure;
  os << fmt::format("case {} ({}): {}\n\n", c.name, c.source, c.description);
  auto row = [&os](const std::string& key, const std::string& value, const std::string& unit,
                   const std::string& note) {
    os << fmt::format("  {:<32} {:>16} {:<14} {}\n", key, value, unit, note);
  };
  auto num = [](double v) { return fmt::format("{:.8g}", v); };
  // Every key of the schema with its value, unit and meaning, section by section.
  std::string section;
  for (const config::KeyInfo& k : config::Schema()) {
    const std::string head = k.key.substr(0, k.key.find('.'));
    if (head == "case" || k.key == "structure.inertia_wing_cam_cg") continue;
    if (head != section) {
      section = head;
      os << section << "\n";
    }
    const std::string unit = k.unit == "-" ? "" : k.unit;
    const std::string value = config::ValueText(c, k.key);
    if (k.key == "structure.plunge_stiffness" || k.key == "structure.pitch_stiffness") {
      os << fmt::format("  {:<32} {}  {}\n", k.key, value, unit);
      if (k.key == "structure.pitch_stiffness" && p.pitch_stiffness.size() > 1) {
        std::string norm;
        for (std::size_t i = 1; i < p.pitch_stiffness.size(); ++i)
          norm += fmt::format(" {:+.8g} a^{}", p.pitch_stiffness[i] / p.pitch_stiffness[0], i);
        os << fmt::format("  {:<32} k_alpha = {:.8g} (1{})\n", "", p.pitch_stiffness[0], norm);
      }
      continue;
    }
    std::string note = k.description;
    if (k.key == "structure.inertia_ea" && c.inertia_from_eq3) note = "I_EA (from Eq. 3)";
    row(k.key, value, unit, note);
  }

  if (c.aero.uses_rom()) ReportRom(os, c);

  const structure::NataStructure s = config::MakeStructure(c);
  const double b = p.semichord;
  os << "\nderived\n";
  row("r_cg = x_alpha b", num(p.cg_distance()), "m", "elastic axis to wing cg");
  row("r_c b", num(p.cam_offset * b), "m", "elastic axis to cam");
  row("S(0) = m_w x_alpha b", num(s.Coupling(0.0)), "kg m", "static imbalance at alpha = 0");
  row("I_EA", num(p.inertia_ea), "kg m^2", "");
  row("Coulomb force mu_h m_t g", num(p.plunge_friction_force()), "N", "plunge");
  row("Coulomb moment mu_alpha M_f", num(p.pitch_friction_torque()), "N m",
      p.friction_moment == 0.0 ? "pitch (M_f = 0: off)" : "pitch");
  row("chord", num(2.0 * b), "m", "");
  FlowScales scales = config::FlowScalesOf(c);
  row("Reynolds number U c / nu", num(scales.reynolds()), "-", "");
  scales.velocity = std::max(scales.velocity, 1e-12);
  row("reduced frequency at 2.8 Hz", num(scales.ReducedFrequency(2.8)), "-", "k = omega b / U");
  const structure::Modes modes = s.InVacuoModes();
  os << "\nin-vacuo linear modes (about h = alpha = 0, " << structure::ToString(s.structure_variant())
     << " structure)\n";
  for (int i = 0; i < 2; ++i) {
    os << fmt::format("  mode {}: {:.4f} Hz, shape (h, alpha) = ({:+.5g} m, {:+.5g} rad)\n", i + 1,
                      modes.frequency_hz[i], modes.shapes(0, i), modes.shapes(1, i));
  }
  os << fmt::format("  uncoupled: plunge sqrt(k_h/m_t) = {:.4f} Hz, pitch sqrt(k_a0/I_EA) = {:.4f} Hz\n",
                    std::sqrt(p.plunge_stiffness[0] / p.total_mass) / (2 * M_PI),
                    std::sqrt(p.pitch_stiffness[0] / p.inertia_ea) / (2 * M_PI));
}

}  // namespace lcokit::io
