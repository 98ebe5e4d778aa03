#include "heart/core/units.h"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace heart::units {
namespace {

struct Named {
  std::string_view name;
  Unit unit;
};

constexpr Dimension L{1, 0, 0}, M{0, 1, 0}, T{0, 0, 1}, NONE{0, 0, 0};
constexpr Dimension PRESSURE{-1, 1, -2}, VOLUME{3, 0, 0};

constexpr double kPi = 3.14159265358979323846;

const std::array kNamed = {
    Named{"1", {1.0, NONE}},
    Named{"rad", {1.0, NONE}},
    Named{"deg", {kPi / 180, NONE}},
    Named{"%", {0.01, NONE}},
    Named{"m", {1.0, L}},
    Named{"cm", {1e-2, L}},
    Named{"mm", {mm, L}},
    Named{"um", {1e-6, L}},
    Named{"kg", {1.0, M}},
    Named{"g", {1e-3, M}},
    Named{"s", {1.0, T}},
    Named{"ms", {ms, T}},
    Named{"min", {60.0, T}},
    Named{"Hz", {1.0, {0, 0, -1}}},
    Named{"bpm", {1.0 / 60, {0, 0, -1}}},
    Named{"Pa", {1.0, PRESSURE}},
    Named{"kPa", {kPa, PRESSURE}},
    Named{"MPa", {MPa, PRESSURE}},
    Named{"GPa", {1e9, PRESSURE}},
    Named{"mmHg", {mmHg, PRESSURE}},
    Named{"cmH2O", {98.0665, PRESSURE}},
    Named{"N", {1.0, {1, 1, -2}}},
    Named{"J", {1.0, {2, 1, -2}}},
    Named{"W", {1.0, {2, 1, -3}}},
    Named{"L", {1e-3, VOLUME}},
    Named{"mL", {mL, VOLUME}},
    Named{"uL", {1e-9, VOLUME}},
};

Unit lookup(std::string_view name) {
  for (const auto& n : kNamed)
    if (n.name == name) return n.unit;
  throw std::invalid_argument(fmt::format("unknown unit '{}'", name));
}

Unit power(Unit u, int p) {
  return {std::pow(u.to_si, p), {u.dim.length * p, u.dim.mass * p, u.dim.time * p}};
}

Unit times(Unit a, Unit b) {
  return {a.to_si * b.to_si,
          {a.dim.length + b.dim.length, a.dim.mass + b.dim.mass, a.dim.time + b.dim.time}};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

Unit parse_unit(std::string_view text) {
  text = trim(text);
  if (text.empty()) throw std::invalid_argument("empty unit");
  Unit result;
  int sign = +1;  // '/' divides by the next factor only
  size_t i = 0;
  while (i <= text.size()) {
    size_t j = text.find_first_of(".*/", i);
    if (j == std::string_view::npos) j = text.size();
    std::string_view factor = trim(text.substr(i, j - i));
    if (factor.empty()) throw std::invalid_argument(fmt::format("malformed unit '{}'", text));
    int exponent = 1;
    if (auto caret = factor.find('^'); caret != std::string_view::npos) {
      std::string_view e = factor.substr(caret + 1);
      auto [ptr, ec] = std::from_chars(e.data(), e.data() + e.size(), exponent);
      if (ec != std::errc() || ptr != e.data() + e.size())
        throw std::invalid_argument(fmt::format("malformed exponent in unit '{}'", text));
      factor = factor.substr(0, caret);
    }
    result = times(result, power(lookup(factor), sign * exponent));
    if (j == text.size()) break;
    sign = text[j] == '/' ? -1 : +1;
    i = j + 1;
  }
  return result;
}

double parse_quantity(std::string_view text, std::string_view default_unit) {
  std::string_view s = trim(text);
  double value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || !std::isfinite(value))
    throw std::invalid_argument(fmt::format("'{}' is not a number with an optional unit", text));
  std::string_view unit_text = trim(std::string_view(ptr, s.data() + s.size() - ptr));
  const Unit expected = parse_unit(default_unit);
  if (unit_text.empty()) return value * expected.to_si;
  const Unit given = parse_unit(unit_text);
  if (!(given.dim == expected.dim))
    throw std::invalid_argument(fmt::format("unit '{}' is not a {} like '{}'", unit_text,
                                            to_string(expected.dim), default_unit));
  return value * given.to_si;
}

std::string to_string(const Dimension& d) {
  if (d == NONE) return "dimensionless quantity";
  std::string out;
  auto add = [&](const char* sym, int e) {
    if (e == 0) return;
    if (!out.empty()) out += ".";
    out += e == 1 ? std::string(sym) : fmt::format("{}^{}", sym, e);
  };
  add("m", d.length);
  add("kg", d.mass);
  add("s", d.time);
  return "quantity in " + out;
}

}  // namespace heart::units
