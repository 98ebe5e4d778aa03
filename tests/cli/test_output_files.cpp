#include <gtest/gtest.h>

#include <fstream>

#include "heart/cli/output_files.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

TEST(OutputFiles, NothingAppearsUntilCommit) {
  const fs::path dir = heart::test::temp_dir();
  {
    heart::cli::OutputFiles out;
    const fs::path tmp = out.add(dir / "sub" / "a.csv");
    EXPECT_EQ(tmp.parent_path(), dir / "sub");
    EXPECT_EQ(tmp.extension(), ".csv");
    std::ofstream(tmp) << "x\n";
    EXPECT_FALSE(fs::exists(dir / "sub" / "a.csv"));
    // no commit: a failed run leaves neither the file nor its temporary
  }
  EXPECT_FALSE(fs::exists(dir / "sub" / "a.csv"));
  EXPECT_TRUE(fs::is_empty(dir / "sub"));
  {
    heart::cli::OutputFiles out;
    std::ofstream(out.add(dir / "b.nii.gz")) << "x\n";
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "b.nii.gz"));
}
