#include "common/scene.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "common/error.h"
#include "common/params.h"
#include "common/text.h"

namespace burrow {
namespace {

// one value as given in the file or on the command line, before it is checked against the table
struct Given {
  enum class Type { Integer, Float, String, Bool, Table, Array, Other } type = Type::Other;
  double number = 0.0;
  std::string text;
  std::vector<double> numbers;  // an array whose elements are all numbers
  bool numeric_array = false;
  ValueSource source = ValueSource::File;
  std::string where;  // "line 3" or "--set"
};

Given FromNode(const toml::node& node, ValueSource source, std::string where) {
  Given g;
  g.source = source;
  g.where = std::move(where);
  if (auto i = node.as_integer()) {
    g.type = Given::Type::Integer;
    g.number = static_cast<double>(i->get());
    g.text = std::to_string(i->get());
  } else if (auto f = node.as_floating_point()) {
    g.type = Given::Type::Float;
    g.number = f->get();
    g.text = FormatValue(f->get());
  } else if (auto s = node.as_string()) {
    g.type = Given::Type::String;
    g.text = s->get();
  } else if (auto b = node.as_boolean()) {
    g.type = Given::Type::Bool;
    g.text = b->get() ? "true" : "false";
  } else if (auto arr = node.as_array()) {
    g.type = Given::Type::Array;
    g.text = "[...]";
    g.numeric_array = true;
    std::vector<std::string> parts;
    for (auto&& el : *arr) {
      if (auto ei = el.as_integer()) g.numbers.push_back(static_cast<double>(ei->get()));
      else if (auto ef = el.as_floating_point()) g.numbers.push_back(ef->get());
      else g.numeric_array = false;
      if (g.numeric_array) parts.push_back(FormatValue(g.numbers.back()));
    }
    if (g.numeric_array) g.text = "[" + Join(parts, ", ") + "]";
  } else if (node.is_table()) {
    g.type = Given::Type::Table;
    g.text = "{...}";
  }
  return g;
}

std::string TypeName(Given::Type t) {
  switch (t) {
    case Given::Type::Integer: return "an integer";
    case Given::Type::Float: return "a number";
    case Given::Type::String: return "a string";
    case Given::Type::Bool: return "a boolean";
    case Given::Type::Table: return "a table";
    case Given::Type::Array: return "an array";
    default: return "an unsupported value";
  }
}

// keys that were renamed: the message names the new one
const std::map<std::string, std::string> kRenamedKeys = {{"dem.probe_install", "ip.install"}};

[[noreturn]] void UnknownKey(const std::string& key, const std::string& where) {
  auto renamed = kRenamedKeys.find(key);
  throw InputError("unknown key " + key + (where.empty() ? "" : " (" + where + ")") +
                   (renamed != kRenamedKeys.end() ? " (renamed " + renamed->second + ", same values)"
                                                  : DidYouMean(key, SceneParamKeys())) +
                   "; see docs/scenes.md for the keys");
}

// flattens a parsed TOML table into dotted keys
void Flatten(const toml::table& table, const std::string& prefix, std::map<std::string, Given>& out) {
  for (auto&& [k, node] : table) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    std::string where = "line " + std::to_string(node.source().begin.line);
    if (auto sub = node.as_table()) {
      if (FindParam(key)) UnknownKey(key + " (a table where a value belongs)", where);
      Flatten(*sub, key, out);
      continue;
    }
    if (!FindParam(key)) UnknownKey(key, where);
    out[key] = FromNode(node, ValueSource::File, where);
  }
}

Given ParseOverride(const std::string& assignment, std::string* key_out) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw InputError("--set " + assignment + ": expected KEY=VALUE, e.g. --set gravity.N=5");
  std::string key = Trim(assignment.substr(0, eq));
  std::string value = Trim(assignment.substr(eq + 1));
  if (!FindParam(key)) UnknownKey(key, "--set");
  if (value.empty()) throw InputError("--set " + key + "=: the value is empty");
  *key_out = key;
  // a fraction "1/6" (natural for gravity.N)
  auto slash = value.find('/');
  if (slash != std::string::npos) {
    char* end1 = nullptr;
    char* end2 = nullptr;
    std::string num = value.substr(0, slash), den = value.substr(slash + 1);
    double a = std::strtod(num.c_str(), &end1), b = std::strtod(den.c_str(), &end2);
    if (!num.empty() && !den.empty() && *end1 == '\0' && *end2 == '\0') {
      Given g;
      g.type = Given::Type::Float;
      g.number = a / b;
      g.text = FormatValue(a / b);
      g.source = ValueSource::Override;
      g.where = "--set";
      return g;
    }
  }
  // a TOML value ("5", "1e-3", "\"moon\"", "nan"); a bare word is taken as a string
  try {
    toml::table parsed = toml::parse("v = " + value);
    if (parsed.contains("v")) return FromNode(*parsed.get("v"), ValueSource::Override, "--set");
  } catch (const toml::parse_error&) {
    // not a TOML value: a bare word
  }
  Given g;
  g.type = Given::Type::String;
  g.text = value;
  g.source = ValueSource::Override;
  g.where = "--set";
  return g;
}

std::string Where(const Given& g) { return g.where.empty() ? "" : " (" + g.where + ")"; }

// checks one given value against its table row and writes it into the scene
void Apply(const ParamDef& p, const Given& g, Scene& scene, ResolvedValue& rv) {
  rv.source = g.source;
  switch (p.kind) {
    case ParamKind::Real:
    case ParamKind::Integer: {
      bool numeric = g.type == Given::Type::Float || g.type == Given::Type::Integer;
      if (p.kind == ParamKind::Integer && g.type == Given::Type::Float && std::isfinite(g.number) &&
          g.number == std::floor(g.number))
        numeric = true;
      if (!numeric)
        throw InputError(p.key + " = " + (g.type == Given::Type::String ? "\"" + g.text + "\"" : g.text) +
                         Where(g) + ": must be " + (p.kind == ParamKind::Integer ? "an integer " : "a number ") +
                         p.RangeText() + ", not " + TypeName(g.type));
      p.Check(g.number, g.where);
      rv.text = FormatValue(g.number);
      if (p.real) *p.real(scene) = g.number * p.to_si;
      if (p.integer) *p.integer(scene) = static_cast<int>(g.number);
      break;
    }
    case ParamKind::Choice: {
      if (g.type != Given::Type::String)
        throw InputError(p.key + " = " + g.text + Where(g) + ": must be " + p.RangeText() + ", not " +
                         TypeName(g.type));
      std::string word = ToLower(g.text);
      bool ok = false;
      for (const auto& c : p.choices) ok = ok || c == word;
      if (!ok)
        throw InputError(p.key + " = \"" + g.text + "\"" + Where(g) + ": must be " + p.RangeText() +
                         DidYouMean(word, p.choices));
      rv.text = word;
      if (p.text) *p.text(scene) = word;
      break;
    }
    case ParamKind::RealList: {
      if (g.type != Given::Type::Array || !g.numeric_array || g.numbers.empty())
        throw InputError(p.key + " = " + g.text + Where(g) + ": must be a non-empty list of numbers, " +
                         p.RangeText() + ", e.g. " + p.default_text);
      for (size_t i = 0; i < g.numbers.size(); ++i) {
        try {
          p.Check(g.numbers[i], g.where);
        } catch (const InputError& e) {
          throw InputError("element " + std::to_string(i + 1) + " of " + e.what());
        }
      }
      rv.text = g.text;
      if (p.list) {
        std::vector<double>& v = *p.list(scene);
        v.clear();
        for (double x : g.numbers) v.push_back(x * p.to_si);
      }
      break;
    }
    case ParamKind::Text:
      if (g.type != Given::Type::String)
        throw InputError(p.key + " = " + g.text + Where(g) + ": must be a string, not " + TypeName(g.type));
      rv.text = g.text;
      if (p.text) *p.text(scene) = g.text;
      break;
  }
}

LoadedScene Resolve(std::map<std::string, Given> given, const std::vector<std::string>& overrides) {
  // overrides replace file values; an override of a one-of member drops the group's other members
  for (const auto& assignment : overrides) {
    std::string key;
    Given g = ParseOverride(assignment, &key);
    const ParamDef* p = FindParam(key);
    if (!p->group.empty())
      for (const auto& q : SceneParams())
        if (q.group == p->group) given.erase(q.key);
    given[key] = g;
  }

  LoadedScene out;
  std::map<std::string, std::string> group_member;  // group -> key given
  for (const auto& [key, g] : given) {
    const ParamDef* p = FindParam(key);
    if (p->group.empty()) continue;
    auto [it, fresh] = group_member.emplace(p->group, key);
    if (!fresh)
      throw InputError("both " + it->second + " and " + key + " are given: give only one of the " +
                       p->group + " keys");
  }

  for (const auto& p : SceneParams()) {
    ResolvedValue rv{p.key, "", p.unit, ValueSource::Default};
    auto it = given.find(p.key);
    bool in_group = !p.group.empty();
    bool group_given = in_group && group_member.count(p.group);
    if (it != given.end()) {
      Apply(p, it->second, out.scene, rv);
    } else if (in_group && (group_given || !p.HasDefault())) {
      continue;  // another member of the group was given, or this member has no default
    } else if (p.kind == ParamKind::Text) {
      rv.text = p.default_text;
      if (p.text) *p.text(out.scene) = p.default_text;
    } else if (p.kind == ParamKind::RealList) {
      toml::table parsed = toml::parse("v = " + p.default_text);
      Given d = FromNode(*parsed.get("v"), ValueSource::Default, "");
      Apply(p, d, out.scene, rv);
    } else {
      Given d;
      d.source = ValueSource::Default;
      if (p.kind == ParamKind::Choice) {
        d.type = Given::Type::String;
        d.text = p.default_text;
      }
      else {
        d.type = Given::Type::Float;
        d.number = p.default_value;
        d.text = FormatValue(p.default_value);
      }
      Apply(p, d, out.scene, rv);
    }
    out.values.push_back(rv);
  }

  // resolve the one-of groups
  auto value_of = [&](const std::string& key) -> const ResolvedValue* {
    for (const auto& v : out.values)
      if (v.key == key) return &v;
    return nullptr;
  };
  if (auto v = value_of("gravity.body")) out.scene.gravity = GravityFromBody(v->text);
  else if (auto v = value_of("gravity.g")) out.scene.gravity = GravityFromG(std::stod(v->text));
  else out.scene.gravity = GravityFromN(std::stod(value_of("gravity.N")->text));
  if (auto v = value_of("soil.void_ratio")) {
    double e = std::stod(v->text);
    out.scene.soil.porosity = e / (1.0 + e);
    FindParam("soil.porosity")->Check(out.scene.soil.porosity);
  }
  ValidateScene(out.scene);
  return out;
}

std::string Prefixed(const std::string& origin, const std::string& msg) {
  return origin.empty() ? msg : "scene " + origin + ": " + msg;
}

}  // namespace

void ValidateScene(const Scene& s) {
  auto fail = [](const std::string& msg) { throw InputError(msg); };
  auto m = [](double v) { return FormatValue(v) + " m"; };
  const double rad2deg = 180.0 / M_PI;
  if (s.probe.cone_diameter > s.probe.shaft_diameter)
    fail("probe.cone_diameter = " + m(s.probe.cone_diameter) + ": must be <= probe.shaft_diameter = " +
         m(s.probe.shaft_diameter) + " (the neck and tip pass through the shaft's hole)");
  if (s.soil.strength == "constant" && s.soil.psi > s.soil.phi)
    fail("soil.psi = " + FormatValue(s.soil.psi * rad2deg) + " deg: must be <= soil.phi = " +
         FormatValue(s.soil.phi * rad2deg) + " deg (dilation cannot exceed friction)");
  double expanded = s.probe.shaft_diameter * (1.0 + s.cycle.ER_S_max);
  if (expanded >= s.chamber.diameter)
    fail("chamber.diameter = " + m(s.chamber.diameter) +
         ": must exceed the fully expanded shaft, probe.shaft_diameter * (1 + cycle.ER_S_max) = " + m(expanded));
  double cone_height = 0.5 * s.probe.cone_diameter / std::tan(0.5 * s.probe.cone_angle);
  double probe_length = s.probe.shaft_length + s.probe.neck_length + s.probe.tip_length + cone_height;
  if (s.ip.depth < probe_length)
    fail("ip.depth = " + m(s.ip.depth) + ": must be >= the probe's length " + m(probe_length) +
         " (shaft + neck + tip + cone), so that the probe is embedded when the cycle starts");
  if (s.ip.depth >= s.chamber.height)
    fail("ip.depth = " + m(s.ip.depth) + ": must be < chamber.height = " + m(s.chamber.height));
  if (s.cycle.target_depth > 0.0 && s.cycle.target_depth <= s.ip.depth)
    fail("cycle.target_depth = " + m(s.cycle.target_depth) + ": must be 0 (off) or > ip.depth = " + m(s.ip.depth));
  if (s.cycle.target_depth >= s.chamber.height)
    fail("cycle.target_depth = " + m(s.cycle.target_depth) + ": must be < chamber.height = " + m(s.chamber.height));

  // DEM: PRM zones, compaction and settling (docs/dem.md)
  const DemSceneSpec& d = s.dem;
  auto list = [](const std::vector<double>& v) {
    std::vector<std::string> parts;
    for (double x : v) parts.push_back(FormatValue(x));
    return "[" + Join(parts, ", ") + "]";
  };
  if (d.zone_radii.size() != d.zone_scales.size())
    fail("dem.zone_scales = " + list(d.zone_scales) + ": must have one scaling factor per zone of dem.zone_radii = " +
         list(d.zone_radii) + " (" + std::to_string(d.zone_radii.size()) + " zones)");
  for (size_t i = 1; i < d.zone_radii.size(); ++i)
    if (!(d.zone_radii[i] > d.zone_radii[i - 1]))
      fail("dem.zone_radii = " + list(d.zone_radii) + ": must be increasing (zone " + std::to_string(i + 1) +
           " ends at " + FormatValue(d.zone_radii[i]) + " <= " + FormatValue(d.zone_radii[i - 1]) + ")");
  if (!d.zone_radii.empty() && d.zone_radii.back() != 1.0)
    fail("dem.zone_radii = " + list(d.zone_radii) + ": the last zone must end at the chamber wall (last value 1)");
  if (d.settle_friction > s.soil.friction)
    fail("dem.settle_friction = " + FormatValue(d.settle_friction) + ": must be <= soil.friction = " +
         FormatValue(s.soil.friction) + " (settling friction is the reduced one)");
  // every zone must hold its coarsest grain across its width, and the chamber several of them
  const double Rc = 0.5 * s.chamber.diameter * d.chamber_scale;
  const double k = d.size_ratio;
  for (size_t i = 0; i < d.zone_radii.size() && i < d.zone_scales.size(); ++i) {
    double d_max = d.zone_scales[i] * s.soil.d50 * d.particle_scale * 2.0 * k / (1.0 + k);
    double width = Rc * (d.zone_radii[i] - (i == 0 ? 0.0 : d.zone_radii[i - 1]));
    if (d_max > width)
      fail("dem.zone_scales = " + list(d.zone_scales) + ": zone " + std::to_string(i + 1) + " is " + m(width) +
           " wide (dem.chamber_scale x chamber.diameter / 2 x zone width) but its largest grain is " + m(d_max) +
           " (zone factor x soil.d50 x dem.particle_scale x 2 k / (1 + k)): use fewer zones, smaller factors or a larger chamber");
    if (d_max > 0.5 * s.chamber.height * d.chamber_scale)
      fail("dem.zone_scales = " + list(d.zone_scales) + ": zone " + std::to_string(i + 1) + "'s largest grain " +
           m(d_max) + " exceeds half the DEM bed height dem.chamber_scale x chamber.height = " +
           m(s.chamber.height * d.chamber_scale));
  }
}

Scene DefaultScene() { return LoadSceneFromString("", "defaults").scene; }

LoadedScene LoadSceneFromString(const std::string& toml_text, const std::string& origin,
                                const std::vector<std::string>& overrides) {
  try {
    toml::table parsed;
    try {
      parsed = toml::parse(toml_text, origin);
    } catch (const toml::parse_error& err) {
      throw InputError("not valid TOML at line " + std::to_string(err.source().begin.line) + ", column " +
                       std::to_string(err.source().begin.column) + ": " + std::string(err.description()));
    }
    std::map<std::string, Given> given;
    Flatten(parsed, "", given);
    LoadedScene loaded = Resolve(std::move(given), overrides);
    loaded.path = origin;
    return loaded;
  } catch (const InputError& e) {
    throw InputError(Prefixed(origin == "defaults" ? "" : origin, e.what()));
  }
}

LoadedScene LoadScene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("scene " + path + ": cannot be read (missing file or no permission)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.find('\0') != std::string::npos)
    throw InputError("scene " + path + ": is a binary file, not a TOML scene");
  return LoadSceneFromString(text, path, overrides);
}

std::vector<std::string> ReadParameterFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("parameter file " + path + ": cannot be read (missing file or no permission)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  toml::table parsed;
  try {
    parsed = toml::parse(buffer.str(), path);
  } catch (const toml::parse_error& err) {
    throw InputError("parameter file " + path + ": not valid TOML at line " +
                     std::to_string(err.source().begin.line) + ": " + std::string(err.description()));
  }
  std::map<std::string, Given> given;
  try {
    Flatten(parsed, "", given);
  } catch (const InputError& e) {
    throw InputError("parameter file " + path + ": " + e.what());
  }
  std::vector<std::string> out;
  for (const auto& [key, g] : given) {
    std::ostringstream value;
    if (g.type == Given::Type::String) value << toml::value<std::string>(g.text);
    else value << g.text;
    out.push_back(key + "=" + value.str());
  }
  return out;
}

LoadedScene LoadSceneWithParams(const std::string& path, const std::vector<std::string>& param_files,
                                const std::vector<std::string>& overrides) {
  std::vector<std::string> all;
  for (const auto& f : param_files) {
    auto assignments = ReadParameterFile(f);
    all.insert(all.end(), assignments.begin(), assignments.end());
  }
  all.insert(all.end(), overrides.begin(), overrides.end());
  return LoadScene(path, all);
}

std::string SceneToToml(const LoadedScene& loaded) {
  std::ostringstream out;
  out << "# resolved scene: every key with its value (scene-file units); rerun with burrow run FILE\n";
  std::string section = "";
  for (const auto& v : loaded.values) {
    auto dot = v.key.find('.');
    std::string sec = dot == std::string::npos ? "" : v.key.substr(0, dot);
    std::string name = dot == std::string::npos ? v.key : v.key.substr(dot + 1);
    if (sec != section) {
      out << "\n[" << sec << "]\n";
      section = sec;
    }
    const ParamDef* p = FindParam(v.key);
    bool quoted = p->kind == ParamKind::Choice || p->kind == ParamKind::Text;
    std::ostringstream value;
    if (quoted) value << toml::value<std::string>(v.text);
    else value << v.text;
    out << name << " = " << value.str() << "  # " << (v.unit == "-" ? "" : "[" + v.unit + "] ") << p->doc << "\n";
  }
  return out.str();
}

}  // namespace burrow
