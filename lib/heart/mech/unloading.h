#pragma once
// The stress-free reference of a body seen loaded: given its loaded positions x* (an image's
// end-diastolic mesh) and a map X -> x(X) that loads a body of reference positions X (a static
// solve), find X with x(X) = x*. The backward displacement method (Sellier 2011; Bols et al.
// 2013): the fixed point X = x* - u(X), u = x(X) - X, iterated as
//   X_{k+1} = X_k + r_k,   r_k = x* - x(X_k),
// accelerated by Anderson mixing over the last few updates (Walker and Ni 2011; the IQN-ILS of
// fluid-structure coupling, Degroote et al. 2009): the plain iteration's linear rate, slow
// under large deformations and divergent for the Land ellipsoid at 10 kPa (13.5 mm at its
// apex; Aitken's scalar relaxation stalled at 4e-3 mm after 30 iterations), converges there
// in 27 with a history of 10 (5 was erratic). An update that would invert
// a cell of X falls back to the plain step, halved until none does.
#include <functional>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart::mech {

struct UnloadOptions {
  double tolerance = 1e-6;  // m: the largest nodal distance |x(X) - x*| accepted
  int max_iterations = 40;
  int memory = 10;  // Anderson's history (0: the plain backward displacement iteration)
};

struct UnloadReport {
  int iterations = 0;             // reference updates made
  std::vector<double> residuals;  // m: max_n |x(X_k) - x*|_n per loaded state k
  double seconds = 0;
};

// x(X): the positions of the body of reference X under the loads. `guess` (may be null): a
// state near the answer to start Newton from (the last loaded state moved with the reference).
// RuntimeError if the solve fails.
using LoadMap = std::function<Points(const Points& reference, const Points* guess)>;

// From X_0 = `start` (often x* itself), the reference X with max |x(X) - x*| <= tolerance.
// tets: the cells, to keep every X positively oriented. RuntimeError (with the residual
// history) when the iteration does not converge in max_iterations or grows for three
// iterations in a row.
Points unload(const Points& target, const Points& start, const std::vector<Tetrahedron>& tets,
              const LoadMap& load, const UnloadOptions& options, UnloadReport& report);

// The mesh at reference positions X (its points) of a body whose cell array `fibre` was given
// at the loaded positions x: each fibre mapped by F^-1 (F = dx/dX per cell) and normalised,
// so that the loaded body's fibres are the given ones again. A mesh without it is left.
void pull_back_fibres(TetMesh& at_reference, const Points& x);

}  // namespace heart::mech
