#include "common/gravity.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "common/error.h"
#include "common/text.h"

namespace burrow {

const std::vector<std::pair<std::string, double>>& KnownBodies() {
  // mean surface gravity [m/s2] (NASA planetary fact sheets); earth is the study's 9.81
  static const std::vector<std::pair<std::string, double>> bodies = {
      {"earth", kEarthGravity}, {"moon", 1.62},     {"mars", 3.71},    {"mercury", 3.70},
      {"venus", 8.87},          {"titan", 1.352},   {"europa", 1.315}, {"ganymede", 1.428},
      {"callisto", 1.235},      {"io", 1.796},      {"enceladus", 0.113}, {"ceres", 0.28},
      {"vesta", 0.25},          {"pluto", 0.62},    {"phobos", 0.0057},
  };
  return bodies;
}

Gravity GravityFromN(double N, const std::string& field) {
  if (!std::isfinite(N) || N < kMinN || N > kMaxN)
    throw InputError(field + " = " + FormatValue(N) + ": must be a finite multiple of 9.81 m/s2 in [" +
                     FormatValue(kMinN) + ", " + FormatValue(kMaxN) + "]");
  return Gravity{N * kEarthGravity, N, ""};
}

Gravity GravityFromG(double g, const std::string& field) {
  if (!std::isfinite(g) || g < kMinN * kEarthGravity || g > kMaxN * kEarthGravity)
    throw InputError(field + " = " + FormatValue(g) + " m/s2: must be finite and in [" +
                     FormatValue(kMinN * kEarthGravity) + ", " + FormatValue(kMaxN * kEarthGravity) +
                     "] m/s2");
  return Gravity{g, g / kEarthGravity, ""};
}

Gravity GravityFromBody(const std::string& name, const std::string& field) {
  std::string lower = ToLower(name);
  std::vector<std::string> names;
  for (const auto& [body, g] : KnownBodies()) {
    if (body == lower) return Gravity{g, g / kEarthGravity, body};
    names.push_back(body);
  }
  throw InputError(field + " = \"" + name + "\": unknown body" + DidYouMean(lower, names) +
                   "; known bodies: " + Join(names, ", "));
}

std::string GravityNWarning(double N, const std::string& field, const std::string& earth) {
  if (!(N >= kSuspectN)) return "";
  const std::string n = FormatValue(N);
  return field + " = " + n + ": that is " + n + " x 9.81 m/s2 = " + FormatNumber("%.4g", N * kEarthGravity) +
         " m/s2; for Earth use " + earth + " (N counts multiples of 9.81 m/s2)";
}

Gravity ParseGravity(const std::string& text, const std::string& field) {
  std::string t = Trim(ToLower(text));
  if (t.empty()) throw InputError(field + " is empty: give a body name, a multiple of g or m/s2");
  if (std::isalpha(static_cast<unsigned char>(t[0]))) return GravityFromBody(t, field);
  // "a/b" fractions, an optional trailing "g", or a trailing "m/s2"
  char* end = nullptr;
  double value = std::strtod(t.c_str(), &end);
  std::string rest = Trim(std::string(end));
  if (!rest.empty() && rest[0] == '/') {
    char* end2 = nullptr;
    std::string denom_text = rest.substr(1);
    double denom = std::strtod(denom_text.c_str(), &end2);
    if (end2 == denom_text.c_str() || denom == 0.0)
      throw InputError(field + " = \"" + text + "\": not a valid fraction");
    value /= denom;
    rest = Trim(std::string(end2));
  }
  if (end == t.c_str()) throw InputError(field + " = \"" + text + "\": not a number or a body name");
  if (rest.empty() || rest == "g") return GravityFromN(value, field);
  if (rest == "m/s2" || rest == "m/s^2") return GravityFromG(value, field);
  throw InputError(field + " = \"" + text + "\": unknown unit \"" + rest + "\" (use g or m/s2)");
}

}  // namespace burrow
