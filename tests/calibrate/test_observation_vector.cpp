// The observation vector of a finely sampled simulated curve, taken at the data's frames
// after the time shift, against the data's own.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "heart/calibrate/observation_vector.h"
#include "heart/core/error.h"
#include "support/test_support.h"

namespace heart::calibrate {
namespace {

constexpr double kT = 0.93;

double volume(double t) {  // mL: a smooth periodic ejection and filling
  const double p = 2 * M_PI * t / kT;
  return 120 - 30 * (1 - std::cos(p)) - 8 * std::sin(2 * p);
}

std::filesystem::path write_curve(const std::filesystem::path& path, int n, double delay,
                                  bool closing_sample) {
  std::ofstream f(path);
  f << "t_s,V_LV_mL,P_LV_kPa\n";
  for (int k = 0; k <= n - (closing_sample ? 0 : 1); ++k) {
    const double t = kT * k / n;
    f << t << "," << volume(t - delay) << "," << 10 + std::sin(2 * M_PI * (t - delay) / kT) << "\n";
  }
  return path;
}

TEST(ObservationVector, SimulatedCurveMatchesTheDataAfterTheShift) {
  const auto dir = test::temp_dir();
  const ObservedCurves data =
      read_observed(write_curve(dir / "obs.csv", 30, 0, false), std::nullopt, std::nullopt);
  EXPECT_NEAR(data.period, kT, 1e-12);
  const auto keys = parse_observation_keys("LV.V_min,LV.q_max,LV.q_min,LV.EF,LV.P_max");
  const Eigen::VectorXd z_obs = observed_values(data, keys);
  // The simulation: 120 steps and its closing sample, delayed by 61 ms.
  const io::Table sim = io::read_csv(write_curve(dir / "sim.csv", 120, 0.061, true));
  const SimulatedObservations s = simulated_values(sim, data, keys, true);
  EXPECT_NEAR(s.shift_s, -0.061, 1e-3);  // advanced by 61 ms, it matches
  for (Eigen::Index i = 0; i < z_obs.size(); ++i)
    EXPECT_NEAR(s.z[i], z_obs[i], 5e-3 * std::abs(z_obs[i])) << keys[std::size_t(i)].name();
  // Without the shift the phase differs, and with it the sampled flows.
  const SimulatedObservations u = simulated_values(sim, data, keys, false);
  EXPECT_EQ(u.shift_s, 0);
  EXPECT_EQ(u.aligned.rows(), 30u);
}

TEST(ObservationVector, RefusesWhatItCannotCompare) {
  const auto dir = test::temp_dir();
  const auto obs = write_curve(dir / "obs.csv", 30, 0, false);
  EXPECT_THROW(parse_observation_keys("LV.V_max"), InputError);
  EXPECT_THROW(parse_observation_keys("V_min"), InputError);
  EXPECT_THROW(parse_observation_keys("LV.V_min,LV.V_min"), InputError);
  // 30 frames 31 ms apart are not one period of 1 s.
  try {
    read_observed(obs, 1.0, std::nullopt);
    ADD_FAILURE() << "accepted a period the frames disagree with";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disagrees with the period"), std::string::npos)
        << e.what();
  }
  const ObservedCurves data = read_observed(obs, std::nullopt, std::nullopt);
  EXPECT_THROW(observed_values(data, parse_observation_keys("RV.V_min")), InputError);
}

}  // namespace
}  // namespace heart::calibrate
