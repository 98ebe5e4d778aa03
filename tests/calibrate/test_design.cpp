// Parameter spaces, designs and study folders; sensitivities and the SVD ranking on models
// whose answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "heart/beat/beat_parameters.h"
#include "heart/calibrate/design.h"
#include "heart/calibrate/sensitivity.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "support/test_support.h"

namespace heart::calibrate {
namespace {

const io::ParameterSchema& schema() {
  return beat::beat_schema();
}

TEST(ParameterSpace, LogCoordinatesAndTable1Ranges) {
  const ParameterSpace s = space_from_keys("active.sigma0, lv.R_p,active.alpha", schema());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].transform, Transform::log);
  EXPECT_NEAR(s[0].lo, 4e6, 1e-6);
  EXPECT_NEAR(s[0].prior_sd(), 0.5 * std::log(10.0 / 4.0), 1e-12);
  EXPECT_EQ(s[2].transform, Transform::linear);  // alpha's range starts at 0
  EXPECT_NEAR(s[2].prior_sd(), 0.4, 1e-12);
  const io::Parameters base(schema());
  const Eigen::VectorXd t = s.theta(base);
  EXPECT_NEAR(t[0], std::log(7e6), 1e-12);
  // Clipped into the accepted bounds (alpha in [0, 10]), named.
  Eigen::VectorXd far = t;
  far[2] = -3;
  std::vector<std::string> clipped;
  const io::Parameters p = s.apply(base, far, &clipped);
  EXPECT_EQ(p.si("active.alpha"), 0);
  ASSERT_EQ(clipped.size(), 1u);
  EXPECT_EQ(clipped[0], "active.alpha");
  EXPECT_THROW(space_from_keys("active.sigma", schema()), InputError);
  EXPECT_THROW(space_from_keys("beat.period", schema()), InputError);  // no range
  EXPECT_THROW(space_from_keys("passive.K,passive.K", schema()), InputError);
  EXPECT_EQ(space_with_all_ranges(schema()).size(), 16u);  // Table 1's 14 and the two leaks
}

TEST(ParameterSpace, SpaceFileWithUnitsAndItsRefusals) {
  const auto dir = test::temp_dir();
  auto write = [&](const std::string& text) {
    const auto p = dir / "space.yaml";
    std::ofstream(p) << text;
    return p;
  };
  const ParameterSpace s =
      read_space(write("parameters:\n  active.sigma0: {range: [4000 kPa, 9 MPa], levels: 4}\n"
                       "  passive.K: {}\n  active.mu: {transform: linear}\n"),
                 schema());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[0].hi, 9e6, 1e-6);
  EXPECT_EQ(s[0].levels, 4);
  EXPECT_EQ(s[2].transform, Transform::linear);
  for (const char* bad :
       {"parameters:\n  active.sigma: {}\n", "parameters:\n  passive.K: {range: [30, 6]}\n",
        "parameters:\n  passive.K: {range: [6 mm, 25 mm]}\n",
        "parameters:\n  passive.K: {levels: 1}\n", "parameters:\n  passive.K: {step: 1}\n",
        "params: {}\n"}) {
    try {
      read_space(write(bad), schema());
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("space.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(Design, OneAtATimeGridAndSigmaPointsRoundTrip) {
  const io::Parameters base(schema());
  const ParameterSpace s = space_from_keys("active.sigma0,passive.K", schema());
  const Study oat = one_at_a_time_design(s, base, 5);
  EXPECT_EQ(oat.runs.size(), 11u);
  EXPECT_NEAR(std::exp(oat.runs[1].theta[0]), 4e6, 1e-3);
  EXPECT_NEAR(std::exp(oat.runs[5].theta[0]), 10e6, 1e-3);
  EXPECT_NEAR(std::exp(oat.runs[3].theta[0]), std::sqrt(40.0) * 1e6, 1e-3);  // log-even
  EXPECT_EQ(grid_design(s, base, 3).runs.size(), 9u);
  EXPECT_THROW(grid_design(space_from_keys("passive.K", schema()), base, 3), InputError);

  const Study sig = sigma_design(s, base, s.prior_sd(), {0.1, 2, 0});
  ASSERT_EQ(sig.runs.size(), 5u);
  const auto dir = test::temp_dir() / "study";
  {
    cli::OutputFiles out;
    write_study(sig, dir, out);
    out.commit();
  }
  for (const char* f : {"design.yaml", "base.yaml", "design.csv", "runs/004/params.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const Study back = read_study(dir, schema());
  EXPECT_EQ(back.kind, "sigma");
  EXPECT_EQ(back.runs.size(), 5u);
  EXPECT_LT((back.sd - sig.sd).norm(), 1e-15);
  EXPECT_LT((back.sigma_matrix() - sig.sigma_matrix()).cwiseAbs().maxCoeff(), 1e-9);
  const io::Parameters run1 = io::read_parameters(dir / "runs/001/params.yaml", schema());
  EXPECT_NEAR(run1.si("active.sigma0"), std::exp(sig.runs[1].theta[0]), 1e-3);
  EXPECT_EQ(run1.si("passive.K"), base.si("passive.K"));
}

TEST(Sensitivity, PowerLawsGiveTheirExponents) {
  // Z_0 = sigma0^2 / K, Z_1 = K^0.5: d ln Z / d ln X is the exponent, exactly.
  const io::Parameters base(schema());
  const ParameterSpace s = space_from_keys("active.sigma0,passive.K", schema());
  const Study oat = one_at_a_time_design(s, base, 4);
  Eigen::MatrixXd Z(2, Eigen::Index(oat.runs.size()));
  for (std::size_t r = 0; r < oat.runs.size(); ++r) {
    const double a = std::exp(oat.runs[r].theta[0]), k = std::exp(oat.runs[r].theta[1]);
    Z(0, Eigen::Index(r)) = a * a / k;
    Z(1, Eigen::Index(r)) = std::sqrt(k);
  }
  Z(1, 2) = NAN;  // a failed run is left out
  const auto sens = oat_sensitivities(oat, Z);
  ASSERT_EQ(sens.size(), 4u);
  EXPECT_NEAR(sens[0].dlnz_dlnx, 2, 1e-9);
  EXPECT_NEAR(sens[1].dlnz_dlnx, 0, 1e-9);
  EXPECT_EQ(sens[1].levels_used, 3);
  EXPECT_NEAR(sens[2].dlnz_dlnx, -1, 1e-9);
  EXPECT_NEAR(sens[3].dlnz_dlnx, 0.5, 1e-9);
  EXPECT_NEAR(sens[0].range_pct, 100 * (100.0 - 16.0) / 49.0, 1e-6);
}

TEST(Sensitivity, SvdRankingFindsTheInfluentialParameters) {
  // Four parameters, two observations: only sigma0 and R_p act, R_p on the second alone.
  const io::Parameters base(schema());
  const ParameterSpace s = space_from_keys("active.sigma0,active.mu,passive.K,lv.R_p", schema());
  const Study sig = sigma_design(s, base, s.prior_sd(), {0.1, 2, 0});
  const Eigen::VectorXd t0 = sig.runs[0].theta;
  Eigen::MatrixXd Z(2, Eigen::Index(sig.runs.size()));
  for (std::size_t r = 0; r < sig.runs.size(); ++r) {
    const Eigen::VectorXd d = sig.runs[r].theta - t0;
    Z(0, Eigen::Index(r)) = std::exp(1.0 * d[0] + 0.001 * d[1]);
    Z(1, Eigen::Index(r)) = std::exp(0.3 * d[0] - 0.8 * d[3] + 0.001 * d[2]);
  }
  const SvdAnalysis a = svd_analysis(sig, Z);
  ASSERT_EQ(a.order.size(), 4u);
  EXPECT_EQ(a.suggested, 2);
  EXPECT_TRUE((a.order[0] == 0 && a.order[1] == 3) || (a.order[0] == 3 && a.order[1] == 0));
  EXPECT_GT(a.singular[0], a.singular[1]);
}

}  // namespace
}  // namespace heart::calibrate
