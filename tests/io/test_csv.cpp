#include <gtest/gtest.h>

#include <fstream>

#include "heart/core/error.h"
#include "heart/io/csv.h"
#include "support/test_support.h"

using namespace heart;

TEST(Csv, RoundTrip) {
  const auto path = test::temp_dir() / "t.csv";
  io::Table t;
  t.add("t_s", {0, 0.5, 1});
  t.add("V_LV_mL", {120.25, 80, 1e-9});
  io::write_csv(path, t);
  const io::Table r = io::read_csv(path);
  ASSERT_EQ(r.columns(), t.columns());
  EXPECT_EQ(r.numbers("V_LV_mL"), (std::vector<double>{120.25, 80, 1e-9}));
}

TEST(Csv, MessagesNameFileColumnAndLine) {
  const auto path = test::temp_dir() / "bad.csv";
  std::ofstream(path) << "t_s,V_LV_mL\n0,1\n0.1,abc\n";
  const io::Table r = io::read_csv(path);
  try {
    r.numbers("V_LV_mL");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'abc'"), std::string::npos);
  }
  try {
    r.numbers("V_RV_mL");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'V_RV_mL'"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "a,b\n1,2,3\n";
  EXPECT_THROW(io::read_csv(path), InputError);
  EXPECT_THROW(io::read_csv(path.parent_path() / "missing.csv"), InputError);
}
