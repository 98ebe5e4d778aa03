#include "heart/calibrate/observation_vector.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/observe/observations.h"
#include "heart/observe/volume_table.h"

namespace heart::calibrate {
namespace {

const char* const kQuantities[] = {"V_min", "q_max", "q_min", "EDV", "ESV", "EF", "P_max"};

bool needs_pressure(const std::vector<ObservationKey>& keys, const std::string& side) {
  for (const auto& k : keys)
    if (k.ventricle == side && k.quantity == "P_max") return true;
  return false;
}

// The quantities of one ventricle from its volume (and pressure) samples at frame times.
double quantity(const std::string& q, const Observations& o, const std::vector<double>& p_kPa) {
  if (q == "V_min") return o.v_min / units::mL;
  if (q == "q_max") return o.q_max / units::mL;
  if (q == "q_min") return o.q_min / units::mL;
  if (q == "EDV") return o.edv / units::mL;
  if (q == "ESV") return o.esv / units::mL;
  if (q == "EF") return 100 * o.ef;
  return *std::max_element(p_kPa.begin(), p_kPa.end());  // P_max
}

Eigen::VectorXd values_at_frames(const std::vector<double>& t, double period,
                                 const std::vector<std::vector<double>>& volume_m3,
                                 const std::vector<std::vector<double>>& pressure_kPa,
                                 const std::vector<std::string>& sides,
                                 const std::vector<ObservationKey>& keys,
                                 std::optional<int> harmonics) {
  Eigen::VectorXd z(static_cast<Eigen::Index>(keys.size()));
  for (std::size_t s = 0; s < sides.size(); ++s) {
    const FlowCurve f = flow_curve(Curve{t, volume_m3[s], period}, {std::nullopt, harmonics});
    const Observations o = observe(f);
    for (std::size_t k = 0; k < keys.size(); ++k)
      if (keys[k].ventricle == sides[s])
        z[static_cast<Eigen::Index>(k)] = quantity(keys[k].quantity, o, pressure_kPa[s]);
  }
  return z;
}

std::vector<std::string> sides_of(const std::vector<ObservationKey>& keys) {
  std::vector<std::string> sides;
  for (const auto& k : keys)
    if (std::find(sides.begin(), sides.end(), k.ventricle) == sides.end())
      sides.push_back(k.ventricle);
  return sides;
}

}  // namespace

std::string ObservationKey::unit() const {
  if (quantity == "q_max" || quantity == "q_min") return "mL/s";
  if (quantity == "EF") return "%";
  if (quantity == "P_max") return "kPa";
  return "mL";
}

std::string ObservationKey::column() const {
  const std::string u = unit();
  return ventricle + "_" + quantity + "_" + (u == "mL/s" ? "mL_s" : u == "%" ? "pct" : u);
}

std::vector<ObservationKey> parse_observation_keys(const std::string& list) {
  std::vector<ObservationKey> keys;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    const auto dot = item.find('.');
    ObservationKey k;
    if (dot != std::string::npos) k = {item.substr(0, dot), item.substr(dot + 1)};
    const bool known = std::find(std::begin(kQuantities), std::end(kQuantities), k.quantity) !=
                       std::end(kQuantities);
    if (dot == std::string::npos || (k.ventricle != "LV" && k.ventricle != "RV") || !known)
      fail_input(
          "unknown observation '{}' (expected LV. or RV. followed by V_min, q_max, q_min, EDV, "
          "ESV, EF or P_max)",
          item);
    for (const auto& other : keys)
      if (other.name() == k.name()) fail_input("observation '{}' is named twice", item);
    keys.push_back(k);
  }
  if (keys.empty()) fail_input("no observations named");
  return keys;
}

ObservedCurves read_observed(const std::filesystem::path& path, std::optional<double> period,
                             std::optional<int> harmonics) {
  ObservedCurves d;
  d.source = path.string();
  d.table = io::read_csv(path);
  d.harmonics = harmonics;
  const std::string side = d.table.has("V_LV_mL") ? "LV" : "RV";
  const Curve c = read_volume_curve(d.table, side, period, false);
  d.period = *c.period;
  d.t = c.t;
  // The frames must cover one period evenly: t_k = t_0 + k T / n.
  const double n = static_cast<double>(d.t.size());
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    const double expected = d.t.front() + static_cast<double>(k) * d.period / n;
    if (std::abs(d.t[k] - expected) > 1e-3 * d.period / n)
      fail_input(
          "{}: frame {} is at t = {} s; {} frames over a period of {} s put it at {} s (the frame "
          "count disagrees with the period)",
          d.source, k, d.t[k], d.t.size(), d.period, expected);
  }
  return d;
}

ObservedCurves frame_grid(double period, int frames) {
  if (frames < 3) fail_input("{} frames: at least 3 are needed", frames);
  ObservedCurves d;
  d.source = "the frame grid";
  d.period = period;
  for (int k = 0; k < frames; ++k) d.t.push_back(period * k / frames);
  return d;
}

std::vector<ObservationKey> all_observation_keys() {
  std::vector<ObservationKey> keys;
  for (const char* side : {"LV", "RV"})
    for (const char* q : kQuantities) keys.push_back({side, q});
  return keys;
}

Eigen::VectorXd observed_values(const ObservedCurves& data,
                                const std::vector<ObservationKey>& keys) {
  const auto sides = sides_of(keys);
  std::vector<std::vector<double>> vol, pres;
  for (const auto& s : sides) {
    const std::string col = "V_" + s + "_mL";
    if (!data.table.has(col))
      fail_input("{}: no column {} (needed by the observations)", data.source, col);
    Curve c = read_volume_curve(data.table, s, data.period, false);
    vol.push_back(c.v);
    std::vector<double> p;
    if (needs_pressure(keys, s)) {
      const std::string pc = "P_" + s + "_kPa";
      if (!data.table.has(pc))
        fail_input("{}: no column {} (needed by {}.P_max)", data.source, pc, s);
      p = data.table.numbers(pc);
      p.resize(c.v.size());
    }
    pres.push_back(p);
  }
  return values_at_frames(data.t, data.period, vol, pres, sides, keys, data.harmonics);
}

SimulatedObservations simulated_values(const io::Table& curves, const ObservedCurves& data,
                                       const std::vector<ObservationKey>& keys, bool shift) {
  const auto sides = sides_of(keys);
  SimulatedObservations out;
  std::vector<Curve> sim;
  for (const auto& s : sides) {
    if (!curves.has("V_" + s + "_mL"))
      fail_input("{}: no column V_{}_mL (needed by the observations)", curves.source(), s);
    sim.push_back(read_volume_curve(curves, s, data.period, false));
  }
  if (shift) {
    const std::string s0 = sides.front();
    const Curve obs = read_volume_curve(data.table, s0, data.period, false);
    out.shift_s = best_time_shift(sim.front(), obs);
  }
  out.aligned.add("t_s", data.t);
  std::vector<std::vector<double>> vol, pres;
  for (std::size_t s = 0; s < sides.size(); ++s) {
    std::vector<double> v(data.t.size()), mL(data.t.size());
    for (std::size_t k = 0; k < data.t.size(); ++k) {
      v[k] = interpolate(sim[s], data.t[k] - out.shift_s);
      mL[k] = v[k] / units::mL;
    }
    out.aligned.add("V_" + sides[s] + "_mL", mL);
    std::vector<double> p;
    if (needs_pressure(keys, sides[s])) {
      const std::string pc = "P_" + sides[s] + "_kPa";
      if (!curves.has(pc)) fail_input("{}: no column {}", curves.source(), pc);
      Curve pcurve = sim[s];
      pcurve.v = curves.numbers(pc);
      pcurve.v.resize(sim[s].t.size());
      for (double tk : data.t) p.push_back(interpolate(pcurve, tk - out.shift_s));
      out.aligned.add(pc, p);
    }
    vol.push_back(std::move(v));
    pres.push_back(std::move(p));
  }
  out.z = values_at_frames(data.t, data.period, vol, pres, sides, keys, data.harmonics);
  return out;
}

}  // namespace heart::calibrate
