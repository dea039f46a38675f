// Gravity as a scene parameter: N multiples of the study's 1 g, an acceleration in m/s2, or a
// named solar-system body. Everything downstream uses Gravity::g [m/s2] and Gravity::N [-].
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace burrow {

/// [m/s2] the study's 1 g (Wang et al. 2024 use N = g / 9.81).
inline constexpr double kEarthGravity = 9.81;
/// Allowed range of N = g / kEarthGravity: from small moons (Phobos, N ~ 6e-4) to fast centrifuges.
inline constexpr double kMinN = 1e-4;
inline constexpr double kMaxN = 1000.0;

struct Gravity {
  double g = kEarthGravity;  ///< [m/s2] gravitational acceleration
  double N = 1.0;            ///< [-] scaling number g / 9.81 (Table 2 of the study)
  std::string body;          ///< name of the body when given by name, else empty
};

/// Surface gravities [m/s2] of the named bodies, lower-case names, in a fixed order.
const std::vector<std::pair<std::string, double>>& KnownBodies();

/// Builds a Gravity; throws InputError naming `field` when the value is not finite or outside
/// [kMinN, kMaxN] (in N), or the body is unknown (with a list of the known ones).
Gravity GravityFromN(double N, const std::string& field = "gravity.N");
Gravity GravityFromG(double g, const std::string& field = "gravity.g");
Gravity GravityFromBody(const std::string& name, const std::string& field = "gravity.body");

/// [-] gravity.N from which a value looks like an acceleration in m/s2 given as N (Earth's 9.81).
inline constexpr double kSuspectN = 9.0;

/// The warning for a gravity given as N = g / 9.81 that looks like m/s2 was meant (N >= kSuspectN),
/// naming `field` and saying how Earth's gravity is written (`earth`), or "" when N is below that.
/// Not an error: centrifuge tests run at N = 10-100.
std::string GravityNWarning(double N, const std::string& field = "gravity.N",
                            const std::string& earth = "gravity.N = 1 or gravity.g = 9.81");

/// Parses a command-line gravity: a body name ("moon"), a multiple of g ("5", "1/6", "5g"),
/// or an acceleration with unit ("3.71m/s2").
Gravity ParseGravity(const std::string& text, const std::string& field = "--gravity");

}  // namespace burrow
