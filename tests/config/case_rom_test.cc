// aero.model = rom:FILE in the case (config::LoadCase / ParseCase): FILE relative to the case
// file's folder when the case file gives it, to the working directory from a flag or --set; the
// ROM read and checked with the case (no file, a missing file, a nonsense file, another elastic
// axis: InputErrors naming the key or flag); MakeAeroModel gives the ROM, AeroModelLabel names it,
// and the run's fingerprint follows the file's bytes.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "../aero/jones_wagner_rom.h"
#include "lcokit/config/case.h"
#include "lcokit/core/error.h"

namespace lcokit::config {
namespace {

namespace fs = std::filesystem;

std::string ShippedText() {
  std::ifstream in(fs::path(LCOKIT_SOURCE_DIR) / "models" / "nata.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The shipped case with its aero.model line replaced.
std::string WithAeroModel(const std::string& value) {
  std::string text = ShippedText();
  const std::string line = "model = \"quasi-steady\"";
  const auto at = text.find(line);
  if (at == std::string::npos) throw std::logic_error("no aero.model line in the shipped case");
  return text.replace(at, line.size(), "model = \"" + value + "\"");
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class CaseWithRom : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "lcokit_caserom_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    fs::create_directories(dir_ / "cases");
    aero::WriteRom(dir_ / "cases" / "jw.rom.json", testing::JonesWagnerRom(-0.4));
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path WriteCase(const std::string& text) const {
    const fs::path path = dir_ / "cases" / "case.toml";
    std::ofstream(path) << text;
    return path;
  }
  // The InputError of loading, or nullopt.
  std::optional<InputError> ErrorOf(const fs::path& path,
                                    const std::vector<Override>& o = {}) const {
    try {
      LoadCase(path, o);
    } catch (const InputError& e) {
      return e;
    }
    return std::nullopt;
  }
  fs::path dir_;
};

// Runs the body with the working directory at `dir`, and back.
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const fs::path& dir) : old_(fs::current_path()) {
    fs::current_path(dir);
  }
  ~WorkingDirectory() { fs::current_path(old_); }

 private:
  fs::path old_;
};

TEST_F(CaseWithRom, ACaseFileNamesItsRomRelativeToItsFolder) {
  const fs::path path = WriteCase(WithAeroModel("rom:jw.rom.json"));
  const Case c = LoadCase(path);
  ASSERT_TRUE(c.aero.uses_rom());
  EXPECT_EQ(c.aero.rom_path, dir_ / "cases" / "jw.rom.json");
  EXPECT_EQ(AeroModelLabel(c), "rom:" + (dir_ / "cases" / "jw.rom.json").string());
  EXPECT_EQ(ValueText(c, "aero.model"), AeroModelLabel(c));
  const std::shared_ptr<const aero::AeroModel> model = MakeAeroModel(c);
  EXPECT_EQ(model->name(), AeroModelLabel(c));
  EXPECT_EQ(model->num_states(), 4);
  EXPECT_NE(dynamic_cast<const aero::RomAeroModel*>(model.get()), nullptr);
  EXPECT_EQ(MakeSystem(c).size(), 4 + 4);
  // The ROM's parameters are the file's.
  EXPECT_EQ(c.aero.rom->parameters.lambda, testing::JonesWagnerRom(-0.4).parameters.lambda);
  EXPECT_TRUE(c.warnings.empty());
}

TEST_F(CaseWithRom, AFlagOrSetNamesItRelativeToTheWorkingDirectory) {
  const fs::path path = WriteCase(ShippedText());
  const WorkingDirectory here(dir_);
  const Case c = LoadCase(path, {Override::Word("aero.model", "rom:cases/jw.rom.json", "--aero")});
  ASSERT_TRUE(c.aero.uses_rom());
  EXPECT_EQ(c.aero.rom_path, fs::path("cases/jw.rom.json"));
  EXPECT_EQ(AeroModelLabel(c), "rom:cases/jw.rom.json");
  const Case d = LoadCase(path, {Override::FromSet("aero.model=rom:cases/jw.rom.json")});
  EXPECT_EQ(AeroModelLabel(d), "rom:cases/jw.rom.json");
  // The same text in the case file is relative to the case's folder: cases/cases/jw.rom.json.
  const std::optional<InputError> e = ErrorOf(WriteCase(WithAeroModel("rom:cases/jw.rom.json")));
  ASSERT_TRUE(e);
  EXPECT_PRED2(Contains, e->complaint(),
               "no ROM file " + (dir_ / "cases" / "cases" / "jw.rom.json").string());
  // An analytic model given later drops the ROM.
  const Case q = LoadCase(WriteCase(WithAeroModel("rom:jw.rom.json")),
                          {Override::Word("aero.model", "theodorsen", "--aero")});
  EXPECT_FALSE(q.aero.uses_rom());
  EXPECT_EQ(AeroModelLabel(q), "theodorsen");
  EXPECT_EQ(MakeAeroModel(q)->name(), "theodorsen");
}

TEST_F(CaseWithRom, BadRomsAreInputErrorsNamingTheKeyOrFlag) {
  const fs::path plain = WriteCase(ShippedText());
  auto flag = [&](const std::string& value) {
    return ErrorOf(plain, {Override::Word("aero.model", value, "--aero")});
  };
  std::optional<InputError> e = flag("rom:");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), "--aero");
  EXPECT_PRED2(Contains, e->complaint(), "needs a model file");
  e = flag("rom:/nonexistent/model.rom.json");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), "--aero");
  EXPECT_PRED2(Contains, e->complaint(), "no ROM file /nonexistent/model.rom.json");
  e = flag("rom:" + dir_.string());
  ASSERT_TRUE(e);
  EXPECT_PRED2(Contains, e->complaint(), "is a folder");
  // Nonsense: the file's key named after the flag.
  const fs::path nonsense = dir_ / "nonsense.rom.json";
  std::ifstream in(dir_ / "cases" / "jw.rom.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["linear"]["poles"][0] = -1.0;
  std::ofstream(nonsense) << j.dump();
  e = flag("rom:" + nonsense.string());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), "--aero");
  EXPECT_PRED2(Contains, e->complaint(),
               nonsense.string() + ": linear.poles[0]: -1 is not positive");
  // A key of the wrong type that ReadRom reads without its checks: still one InputError.
  j["linear"]["poles"][0] = 0.0455;
  j["kind"] = 5;
  std::ofstream(dir_ / "kind.rom.json") << j.dump();
  e = flag("rom:" + (dir_ / "kind.rom.json").string());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), "--aero");
  EXPECT_PRED2(Contains, e->complaint(), (dir_ / "kind.rom.json").string() + ": ");
  std::ofstream(dir_ / "text.rom.json") << "not json";
  e = flag("rom:" + (dir_ / "text.rom.json").string());
  ASSERT_TRUE(e);
  EXPECT_PRED2(Contains, e->complaint(), "not JSON");
  // Another elastic axis than the case's.
  aero::WriteRom(dir_ / "other.rom.json", testing::JonesWagnerRom(-0.3));
  e = flag("rom:" + (dir_ / "other.rom.json").string());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), "--aero");
  EXPECT_PRED2(Contains, e->complaint(), "a = -0.3");
  EXPECT_PRED2(Contains, e->complaint(), "a = -0.4");
  // The same through --set, and from the case file.
  e = ErrorOf(plain, {Override::FromSet("aero.model=rom:" + (dir_ / "other.rom.json").string())});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), "--set aero.model");
  const fs::path in_file = WriteCase(WithAeroModel("rom:../other.rom.json"));
  e = ErrorOf(in_file);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where(), in_file.string() + ":aero.model");
  EXPECT_PRED2(Contains, e->complaint(), "a = -0.3");
  // The case's elastic axis moved to the ROM's makes it acceptable.
  EXPECT_NO_THROW(LoadCase(in_file, {Override::Number("structure.elastic_axis", -0.3, "--set")}));
  // A word that is no model lists rom:FILE among the accepted ones.
  e = flag("vortex-lattice");
  ASSERT_TRUE(e);
  EXPECT_PRED2(Contains, e->complaint(), "quasi-steady, theodorsen, none, rom:FILE");
}

TEST_F(CaseWithRom, AnotherSemichordIsAWarning) {
  aero::WriteRom(dir_ / "cases" / "wide.rom.json", testing::JonesWagnerRom(-0.4, 0.2));
  const Case c = LoadCase(WriteCase(WithAeroModel("rom:wide.rom.json")));
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_PRED2(Contains, c.warnings[0], "b = 0.2 m");
  EXPECT_PRED2(Contains, c.warnings[0], "0.1064 m");
}

TEST_F(CaseWithRom, ARomItsFitDidNotStandBehindIsAWarning) {
  aero::RomFile rom = testing::JonesWagnerRom(-0.4);
  rom.metrics = {{"converged", false},
                 {"validation", {{"passed", false}, {"max_nrmse_cl", 0.02}, {"max_nrmse_cm", 0.05}}}};
  aero::WriteRom(dir_ / "cases" / "weak.rom.json", rom);
  const Case c = LoadCase(WriteCase(WithAeroModel("rom:weak.rom.json")));
  ASSERT_EQ(c.warnings.size(), 2u);
  EXPECT_PRED2(Contains, c.warnings[0], "did not converge");
  EXPECT_PRED2(Contains, c.warnings[1], "missed its pass marks");
  // A model that passed says nothing.
  rom.metrics = {{"converged", true}, {"validation", {{"passed", true}}}};
  aero::WriteRom(dir_ / "cases" / "good.rom.json", rom);
  EXPECT_TRUE(LoadCase(WriteCase(WithAeroModel("rom:good.rom.json"))).warnings.empty());
}

TEST_F(CaseWithRom, TheFingerprintFollowsTheRomFilesBytes) {
  const fs::path path = WriteCase(WithAeroModel("rom:jw.rom.json"));
  const auto a = ResolvedValues(LoadCase(path));
  const auto b = ResolvedValues(LoadCase(path));
  EXPECT_EQ(a, b);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.back().first, "aero.model.file_checksum");
  EXPECT_EQ(a.back().second.size(), 16u);
  // One coefficient changed in its last digits: same path, other bytes, another fingerprint.
  aero::RomFile rom = testing::JonesWagnerRom(-0.4);
  rom.parameters.d(0, 0) *= 1.0 + 1e-12;
  aero::WriteRom(dir_ / "cases" / "jw.rom.json", rom);
  const auto c = ResolvedValues(LoadCase(path));
  ASSERT_EQ(a.size(), c.size());
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == c[i]) continue;
    ++differing;
    EXPECT_EQ(a[i].first, "aero.model.file_checksum");
  }
  EXPECT_EQ(differing, 1);
  // Without a ROM there is no such entry.
  const auto d = ResolvedValues(LoadCase(WriteCase(ShippedText())));
  for (const auto& [key, value] : d) EXPECT_NE(key, "aero.model.file_checksum");
}

TEST(Schema, AeroModelDocumentsRomFile) {
  for (const KeyInfo& k : Schema()) {
    if (k.key != "aero.model") continue;
    EXPECT_EQ(k.range, "quasi-steady | theodorsen | none | rom:FILE");
    EXPECT_PRED2(Contains, k.doc, "rom:FILE");
    EXPECT_EQ(k.default_text, "quasi-steady");
    return;
  }
  FAIL() << "no aero.model in the schema";
}

}  // namespace
}  // namespace lcokit::config
