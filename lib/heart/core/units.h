#pragma once
// Units at the edges. Inside the library everything is SI (m, kg, s, Pa); files and command
// lines speak mm, mL, ms, kPa, mmHg. Every conversion goes through the constants and parsers here.
#include <string>
#include <string_view>

namespace heart::units {

inline constexpr double m = 1.0;
inline constexpr double mm = 1e-3;
inline constexpr double s = 1.0;
inline constexpr double ms = 1e-3;
inline constexpr double mL = 1e-6;  // m^3
inline constexpr double Pa = 1.0;
inline constexpr double kPa = 1e3;
inline constexpr double MPa = 1e6;
inline constexpr double mmHg = 133.322387415;  // Pa

// Physical dimension as exponents of (m, kg, s).
struct Dimension {
  int length = 0, mass = 0, time = 0;
  bool operator==(const Dimension&) const = default;
};

struct Unit {
  double to_si = 1.0;  // multiply a value in this unit by to_si to get SI
  Dimension dim;
};

// Parses a unit expression such as "mm", "mL/s", "MPa.m^-3.s", "kg*m^-3", "1".
// Throws std::invalid_argument with a short reason on an unknown or malformed unit.
Unit parse_unit(std::string_view text);

// Parses "7 MPa", "120 mmHg", "0.9" (a bare number is in default_unit) and returns the SI value.
// Throws std::invalid_argument when the number is malformed or the unit's dimension differs
// from default_unit's.
double parse_quantity(std::string_view text, std::string_view default_unit);

std::string to_string(const Dimension& d);

}  // namespace heart::units
