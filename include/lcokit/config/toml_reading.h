// Checked reading of the TOML files other than the case (a campaign plan, a sweep spec): every
// complaint is an InputError naming "FILE:PREFIXKEY". Header-only users need toml++ (a Debian
// header package) on their include path.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace lcokit::config::toml_reading {

std::string Where(const std::filesystem::path& source, const std::string& key);
// The parsed file, or an InputError at "FILE:LINE:COLUMN".
toml::table Parse(const std::string& text, const std::filesystem::path& source);
// A table's keys must be known ones.
void CheckKeys(const toml::table& t, const std::set<std::string>& known,
               const std::filesystem::path& source, const std::string& prefix);
double NumberOf(const toml::table& t, const std::string& key, double fallback,
                const std::filesystem::path& source, const std::string& prefix);
std::string TextOf(const toml::table& t, const std::string& key, const std::string& fallback,
                   const std::filesystem::path& source, const std::string& prefix);
std::vector<double> NumbersOf(const toml::table& t, const std::string& key,
                              const std::filesystem::path& source, const std::string& prefix);
std::vector<std::string> TextsOf(const toml::table& t, const std::string& key,
                                 const std::filesystem::path& source, const std::string& prefix);

}  // namespace lcokit::config::toml_reading
