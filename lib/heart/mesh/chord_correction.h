#pragma once
// The boundary of a mesh of a smooth surface, moved off its chords. The mesher puts each
// boundary node on the surface, so each flat facet is a chord: on a convex cavity it cuts a
// cap off (d = r^2 / 2R deep for a facet of circumradius r, 3 r^2 / 8R on average), and a
// coarse endocardium loses several per cent of the cavity's volume (-5.1% at 10k cells on the
// segmentation phantom). Moving every node across the surface by a quarter of its umbrella
// depth (the normal distance from the node to its neighbours' centroid, l^2 / 2R on a sphere)
// puts the facets astride the surface instead: the volume error on both sides falls an order
// faster with the facet size (8 rather than 4 per halving on a sphere), at no extra cell
// (docs/meshing.md).
//
// Only where the surface is smooth at the facets' scale: nodes on a rim between two kinds of
// face (labels), at a crease (a face normal over 30 degrees from the node's), or in `pinned`
// stay; no node moves more than 5% of its mean edge; a move that would shrink a cell to under
// half its volume is halved, then dropped.
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

struct ChordCorrection {
  std::size_t moved = 0, pinned = 0;       // boundary nodes
  double max_offset = 0, mean_offset = 0;  // m, of the moved nodes
};

// faces: the mesh's boundary, outward; kind: one value per face (the label across it), a node
// on faces of two kinds stays.
ChordCorrection correct_chords(TetMesh& mesh, const std::vector<Triangle>& faces,
                               const std::vector<int>& kind);

}  // namespace heart
