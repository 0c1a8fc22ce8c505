#pragma once
// The TOML scene file of `blastgran run --scene FILE.toml` (issue 12), read and written from the
// one description of the options (scene::scene_option_table, run_option_table). Sections
// [geometry] [grains] [charge] [explosive] [run]; SI values, units in the key names where not SI
// base. Unknown sections and keys, wrong types and out-of-range values are InputErrors naming
// the file, [section] key, the value and the limit. toml++ stays in the driver: the library does
// not need it.
#include <blastgran/core/error.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/scene/scene_options.hpp>

#include <fmt/core.h>
#include <toml++/toml.h>

#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include <blastgran/scene/run_options.hpp>
#include "cli.hpp"

namespace blastgran::driver {

using scene::run_option_table;
using scene::RunOptions;

/// Largest scene file read [bytes]: a scene is a few kB; a size table of 10,000 entries ~200 kB.
constexpr std::uint64_t max_scene_file_bytes = 1u << 20;

/// What a scene file gave: its "section.key" names (for the checks of options that must have been
/// given explicitly, e.g. a sector for a spherical system).
struct SceneFileKeys {
  std::set<std::string, std::less<>> given;
  bool has(std::string_view name) const { return given.count(name) > 0; }
};

namespace detail {

inline std::vector<std::string_view> scene_sections() {
  std::vector<std::string_view> sections;
  scene::collect_sections(scene::scene_option_table(), sections);
  scene::collect_sections(run_option_table(), sections);
  return sections;
}

inline std::string toml_text(const toml::node& node) {
  std::ostringstream out;
  if (const auto* s = node.as_string())
    out << '"' << io::printable(s->get(), 60) << '"';
  else
    node.visit([&](const auto& n) { out << n; });
  std::string text = out.str();
  return text.size() > 80 ? text.substr(0, 77) + "..." : text;
}

/// One number of the file for field `f`: TOML integer or float, in f's range (file units).
template <class F>
double number_of(const toml::node& node, const F& f, const std::string& where) {
  double v = 0.0;
  if (const auto* i = node.as_integer())
    v = double(i->get());
  else if (const auto* d = node.as_floating_point())
    v = d->get();
  else
    fail("{} must be a number, not {}", where, toml_text(node));
  require(std::isfinite(v) && f.range.contains(v), "{} = {} must lie in {}", where, toml_text(node),
          f.range.text());
  return v;
}

template <class F>
std::int64_t integer_of(const toml::node& node, const F& f, const std::string& where) {
  const auto* i = node.as_integer();
  require(i != nullptr, "{} must be an integer, not {}", where, toml_text(node));
  require(f.range.contains(double(i->get())), "{} = {} must lie in {}", where, i->get(), f.range.text());
  return i->get();
}

/// Sets field `f` of `o` from `node`; `where` is "scene file 'F': [section] key".
template <class O>
void set_field(const scene::OptionField<O>& f, O& o, const toml::node& node, const std::string& where) {
  std::visit(
      [&](auto member) {
        using T = std::remove_cvref_t<decltype(o.*member)>;
        if constexpr (std::is_same_v<T, double>) {
          o.*member = f.to_si(number_of(node, f, where));
        } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t> ||
                             std::is_same_v<T, std::uint64_t>) {
          o.*member = T(integer_of(node, f, where));
        } else if constexpr (std::is_same_v<T, bool>) {
          const auto* b = node.as_boolean();
          require(b != nullptr, "{} must be true or false, not {}", where, toml_text(node));
          o.*member = b->get();
        } else if constexpr (std::is_same_v<T, std::string>) {
          const auto* s = node.as_string();
          require(s != nullptr, "{} must be a string, not {}", where, toml_text(node));
          const std::string value = s->get();
          if (!f.choices.empty()) {
            std::string allowed;
            bool ok = false;
            for (auto c : f.choices) {
              allowed += (allowed.empty() ? "" : ", ") + std::string(c);
              ok = ok || value == c;
            }
            require(ok, "{} = \"{}\" must be one of {}", where, io::printable(value, 60), allowed);
          }
          o.*member = value;
        } else {
          const auto* a = node.as_array();
          require(a != nullptr, "{} must be a list of numbers, not {}", where, toml_text(node));
          T values;
          for (std::size_t k = 0; k < a->size(); ++k)
            values.push_back(f.to_si(number_of(*a->get(k), f, fmt::format("{}[{}]", where, k))));
          o.*member = std::move(values);
        }
      },
      f.member);
}

template <class O>
const scene::OptionField<O>* find_field(const scene::OptionTable<O>& table, std::string_view section,
                                        std::string_view key) {
  for (const auto& f : table)
    if (f.section == section && f.key == key) return &f;
  return nullptr;
}

inline std::vector<std::string> section_keys(std::string_view section) {
  std::vector<std::string> keys;
  for (const auto& f : scene::scene_option_table())
    if (f.section == section) keys.emplace_back(f.key);
  for (const auto& f : run_option_table())
    if (f.section == section) keys.emplace_back(f.key);
  return keys;
}

constexpr std::string_view geometry_keys[] = {"dimension", "charge_radius_mm", "inner_radius_mm",
                                              "outer_radius_mm", "phi0"};

/// The geometry the file gave: with a system label too, each given key must agree with it; without
/// one, the label becomes the canonical one if that reads back exactly (else "": the fields).
inline void settle_geometry(scene::SceneOptions& s, const SceneFileKeys& keys, const std::string& source) {
  bool explicit_geometry = false;
  for (auto k : geometry_keys)
    explicit_geometry = explicit_geometry || keys.has(fmt::format("geometry.{}", k));
  if (!explicit_geometry) {
    s.resolve_geometry();
    return;
  }
  if (keys.has("geometry.system") && !s.label.empty()) {
    scene::SceneOptions derived = s;
    derived.resolve_geometry();
    const auto& table = scene::scene_option_table();
    for (auto k : geometry_keys) {
      if (!keys.has(fmt::format("geometry.{}", k))) continue;
      const auto* f = find_field(table, "geometry", k);
      require(
          scene::option_toml(*f, derived) == scene::option_toml(*f, s),
          "scene file '{}': [geometry] {} = {} disagrees with system = \"{}\" ({}): give one or the other",
          source, k, scene::option_toml(*f, s), s.label, scene::option_toml(*f, derived));
    }
    s = derived;
    return;
  }
  // Geometry keys without a label: the keys not given keep their defaults (the default system's).
  if (!keys.has("geometry.charge_radius_mm")) s.charge_radius_m = s.inner_radius_m;
  s.label.clear();
  try {
    const auto g = s.geometry();
    const std::string canonical = model::format_label(g);
    if (model::parse_label(canonical) == g) s.label = canonical;
  } catch (const InputError& error) {
    fail("scene file '{}': {}", source, error.what());
  }
}

}  // namespace detail

/// Applies the scene file text `text` (named `source` in messages) to `o`; returns its keys.
inline SceneFileKeys apply_scene_text(std::string_view text, const std::string& source, RunOptions& o) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& error) {
    fail("scene file '{}', line {}, column {}: {}", source, error.source().begin.line,
         error.source().begin.column, io::printable(error.description(), 200));
  }
  const auto sections = detail::scene_sections();
  std::vector<std::string> section_names(sections.begin(), sections.end());
  std::string joined;
  for (auto s : sections) joined += (joined.empty() ? "" : "], [") + std::string(s);
  SceneFileKeys keys;
  for (const auto& [name, node] : root) {
    const std::string section(name.str());
    const auto* table = node.as_table();
    require(table != nullptr, "scene file '{}': key '{}' is outside a section ([{}])", source,
            io::printable(section, 60), joined);
    require(std::find(sections.begin(), sections.end(), section) != sections.end(),
            "scene file '{}': unknown section [{}]{} (sections: [{}])", source, io::printable(section, 60),
            cli::nearest_name(section, section_names).empty()
                ? std::string()
                : " (did you mean [" + cli::nearest_name(section, section_names) + "]?)",
            joined);
    for (const auto& [key_name, value] : *table) {
      const std::string key(key_name.str());
      const std::string where =
          fmt::format("scene file '{}': [{}] {}", source, section, io::printable(key, 60));
      if (const auto* f = detail::find_field(scene::scene_option_table(), section, key))
        detail::set_field(*f, o.scene, value, where);
      else if (const auto* r = detail::find_field(run_option_table(), section, key))
        detail::set_field(*r, o, value, where);
      else {
        const std::string near = cli::nearest_name(key, detail::section_keys(section));
        fail("{}: unknown key{}", where, near.empty() ? std::string() : " (did you mean '" + near + "'?)");
      }
      keys.given.insert(section + "." + key);
    }
  }
  detail::settle_geometry(o.scene, keys, source);
  try {
    o.scene.validate();
    o.validate();
  } catch (const InputError& error) {
    fail("scene file '{}': {}", source, error.what());
  }
  return keys;
}

/// Reads a scene file (through io::read_regular_file, at most max_scene_file_bytes) into `o`.
inline SceneFileKeys apply_scene_file(const std::string& path, RunOptions& o) {
  return apply_scene_text(io::read_regular_file(path, max_scene_file_bytes, "scene file"), path, o);
}

/// `o` as a scene file: every key of every section, with its unit and help as a comment; the
/// domain key of the other dimension (sector_deg in 3D, domain in 2D) commented out, since a
/// scene file that gives it is refused.
inline std::string scene_toml(const RunOptions& o) {
  std::string out = "# blastgran scene file (blastgran run --scene FILE.toml); SI, units in the key names\n";
  const std::string other = o.scene.geometry().dimension == 2 ? "domain = " : "sector_deg = ";
  for (auto section : detail::scene_sections()) {
    out += fmt::format("\n[{}]\n", section);
    std::string lines = scene::section_toml(section, scene::scene_option_table(), o.scene);
    if (section == "geometry" && lines.find("\n" + other) != std::string::npos)
      lines.insert(lines.find("\n" + other) + 1, "# ");
    out += lines;
    out += scene::section_toml(section, run_option_table(), o);
  }
  return out;
}

/// The reference of the scene file's keys (docs/manual/scene_file.md's generated part).
inline std::string scene_markdown() {
  const RunOptions defaults;
  std::string out;
  for (auto section : detail::scene_sections()) {
    out += fmt::format(
        "\n### [{}]\n\n| key | unit | default | range | option | meaning |\n|---|---|---|---|---|---|\n",
        section);
    out += scene::section_markdown(section, scene::scene_option_table(), defaults.scene);
    out += scene::section_markdown(section, run_option_table(), defaults);
  }
  return out;
}

/// The value of --scene in `args` ("" if none): the file is read before the command line, whose
/// options then override it.
inline std::string scene_argument(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--scene" && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind("--scene=", 0) == 0) return args[i].substr(8);
  }
  return {};
}

}  // namespace blastgran::driver
