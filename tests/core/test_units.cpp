#include <gtest/gtest.h>

#include <stdexcept>

#include "heart/core/units.h"

using namespace heart::units;

TEST(Units, CompoundUnitsToSI) {
  EXPECT_DOUBLE_EQ(parse_unit("MPa.m^-3.s").to_si, 1e6);
  EXPECT_EQ(parse_unit("MPa.m^-3.s").dim, (Dimension{-4, 1, -1}));
  EXPECT_DOUBLE_EQ(parse_unit("mm/s").to_si, 1e-3);
  EXPECT_EQ(parse_unit("mL/s").dim, (Dimension{3, 0, -1}));
  EXPECT_DOUBLE_EQ(parse_unit("mL/s").to_si, 1e-6);
  EXPECT_DOUBLE_EQ(parse_unit("kg*m^-3").to_si, 1.0);
}

TEST(Units, QuantitiesWithAndWithoutUnits) {
  EXPECT_DOUBLE_EQ(parse_quantity("7 MPa", "MPa"), 7e6);
  EXPECT_DOUBLE_EQ(parse_quantity("7", "MPa"), 7e6);
  EXPECT_NEAR(parse_quantity("120 mmHg", "kPa"), 15998.69, 0.01);
  EXPECT_DOUBLE_EQ(parse_quantity("900 mm/s", "m/s"), 0.9);
  EXPECT_DOUBLE_EQ(parse_quantity("0.28 MPa.s", "Pa.s"), 0.28e6);
  EXPECT_DOUBLE_EQ(parse_quantity("-70 deg", "rad"), -70 * 3.14159265358979323846 / 180);
}

TEST(Units, WrongDimensionOrUnknownUnitIsRefused) {
  EXPECT_THROW(parse_quantity("7 mm", "MPa"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("7 furlongs", "m"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("seven", "m"), std::invalid_argument);
  EXPECT_THROW(parse_unit("m^x"), std::invalid_argument);
  EXPECT_THROW(parse_unit("m..s"), std::invalid_argument);
}
