// Tetrahedral mesh clean-up: islands and pinches removed, arrays kept in step.
#include <gtest/gtest.h>

#include "heart/mesh/tet_mesh_ops.h"

using namespace heart;

namespace {

// Two tetrahedra sharing a face (points 0-4), and one apart (points 5-8), with a cell and a
// point array numbering them.
TetMesh pair_and_island() {
  TetMesh m;
  m.points.resize(3, 9);
  m.points << 0, 1, 0, 0, 1, 5, 6, 5, 5,  //
      0, 0, 1, 0, 1, 0, 0, 1, 0,          //
      0, 0, 0, 1, 1, 0, 0, 0, 1;
  m.tets = {{0, 1, 2, 3}, {5, 6, 7, 8}, {1, 2, 3, 4}};
  m.cell_data["id"] = DataArray{1, false, {10, 11, 12}};
  DataArray p{1, false, {}};
  for (int v = 0; v < 9; ++v) p.values.push_back(v);
  m.point_data["id"] = p;
  return m;
}

}  // namespace

TEST(TetMeshOps, RemoveIslandsKeepsTheLargestFaceConnectedPiece) {
  TetMesh m = pair_and_island();
  EXPECT_EQ(remove_islands(m), 1u);
  ASSERT_EQ(m.tets.size(), 2u);
  EXPECT_EQ(m.points.cols(), 5);
  EXPECT_EQ(m.cell_data["id"].values, (std::vector<double>{10, 12}));
  EXPECT_EQ(m.point_data["id"].values, (std::vector<double>{0, 1, 2, 3, 4}));
  // A connected mesh is left as it is.
  TetMesh again = m;
  EXPECT_EQ(remove_islands(again), 0u);
  EXPECT_EQ(again.tets, m.tets);
  // Pieces touching only at a vertex are islands too.
  TetMesh v = pair_and_island();
  v.tets[1] = {4, 6, 7, 8};
  EXPECT_EQ(remove_islands(v), 1u);
  EXPECT_EQ(v.tets.size(), 2u);
}
