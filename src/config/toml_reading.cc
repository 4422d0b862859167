// Checked reading of the TOML files other than the case (config/toml_reading.h).
#include "lcokit/config/toml_reading.h"

#include <fmt/format.h>

#include "lcokit/core/error.h"

namespace lcokit::config::toml_reading {

toml::table Parse(const std::string& text, const std::filesystem::path& source) {
  try {
    return toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}", source.string(), at.line, at.column), std::string(e.description()));
  }
}

std::string Where(const std::filesystem::path& source, const std::string& key) {
  return source.string() + ":" + key;
}

void CheckKeys(const toml::table& t, const std::set<std::string>& known, const std::filesystem::path& source,
               const std::string& prefix) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (!known.count(key)) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw InputError(Where(source, prefix + key), "unknown key (known: " + list + ")");
    }
  }
}

double NumberOf(const toml::table& t, const std::string& key, double fallback,
                const std::filesystem::path& source, const std::string& prefix) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  if (auto f = n->as_floating_point()) return f->get();
  if (auto i = n->as_integer()) return static_cast<double>(i->get());
  throw InputError(Where(source, prefix + key), "is not a number");
}

std::string TextOf(const toml::table& t, const std::string& key, const std::string& fallback,
                   const std::filesystem::path& source, const std::string& prefix) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  if (auto s = n->as_string()) return s->get();
  throw InputError(Where(source, prefix + key), "is not a string");
}

std::vector<double> NumbersOf(const toml::table& t, const std::string& key,
                              const std::filesystem::path& source, const std::string& prefix) {
  std::vector<double> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) throw InputError(Where(source, prefix + key), "is not an array of numbers");
  for (const toml::node& e : *a) {
    if (auto f = e.as_floating_point()) out.push_back(f->get());
    else if (auto i = e.as_integer()) out.push_back(static_cast<double>(i->get()));
    else throw InputError(Where(source, prefix + key), "is not an array of numbers");
  }
  return out;
}

std::vector<std::string> TextsOf(const toml::table& t, const std::string& key,
                                 const std::filesystem::path& source, const std::string& prefix) {
  std::vector<std::string> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) throw InputError(Where(source, prefix + key), "is not an array of strings");
  for (const toml::node& e : *a) {
    if (auto s = e.as_string()) out.push_back(s->get());
    else throw InputError(Where(source, prefix + key), "is not an array of strings");
  }
  return out;
}

}  // namespace lcokit::config::toml_reading
