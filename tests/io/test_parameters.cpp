#include <gtest/gtest.h>

#include "heart/core/error.h"
#include "heart/io/parameters.h"
#include "support/test_support.h"

using namespace heart;

namespace {
const io::ParameterSchema& schema() {
  static const io::ParameterSchema s({
      {"active.sigma0", "MPa", 7, 1, 100, "maximum active stress"},
      {"circulation.R_p", "MPa.m^-3.s", 100, 10, 1000, "peripheral resistance"},
      {"P_at0", "kPa", 1, 0, 5, "initial atrial pressure"},
  });
  return s;
}

std::string message_of(const std::string& yaml) {
  try {
    io::parse_parameters(yaml, "p.yaml", schema());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Parameters, UnitsDefaultsAndNesting) {
  const auto p =
      io::parse_parameters("active:\n  sigma0: 10 MPa\nP_at0: 7.5 mmHg\n", "p.yaml", schema());
  EXPECT_DOUBLE_EQ(p.si("active.sigma0"), 10e6);
  EXPECT_NEAR(p.si("P_at0"), 999.9, 0.1);
  EXPECT_DOUBLE_EQ(p.si("circulation.R_p"), 100e6);  // default
}

TEST(Parameters, ErrorsNameFileLineAndKey) {
  EXPECT_NE(
      message_of("active:\n  sigma1: 3\n").find("p.yaml:2: unknown parameter 'active.sigma1'"),
      std::string::npos);
  EXPECT_NE(message_of("P_at0: 9 kPa\n").find("p.yaml:1"), std::string::npos);
  EXPECT_NE(message_of("P_at0: 9 kPa\n").find("outside"), std::string::npos);
  EXPECT_NE(message_of("P_at0: 1 mm\n").find("'P_at0'"), std::string::npos);
  EXPECT_NE(message_of("P_at0: [1, 2]\n").find("'P_at0'"), std::string::npos);
  EXPECT_NE(message_of("P_at0: : :\n  - x").find("malformed YAML"), std::string::npos);
}

TEST(Parameters, WriteThenReadGivesTheSameValues) {
  auto p = io::parse_parameters("active.sigma0: 12.5 MPa\n", "p.yaml", schema());
  const auto path = test::temp_dir() / "out.yaml";
  io::write_parameters(path, p);
  const auto q = io::read_parameters(path, schema());
  for (const auto& s : schema().specs()) EXPECT_DOUBLE_EQ(q.si(s.key), p.si(s.key)) << s.key;
}
