// Times one evaluation of the nodal-pressure solid (Mooney-Rivlin, fibre frames, matrix
// viscosity, an active fibre tension) on a fibred mesh, as the beat's Newton iterations call it:
// the forces alone (a line-search trial) and the forces with the tangent, at a perturbed
// state; the fastest of ten, in milliseconds, with the thread count. The mesh needs the cell
// array `fibre` (heart-fibres writes it).
// Usage: assembly fibred.vtu   (run by bench/assembly.sh)
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "heart/core/parallel.h"
#include "heart/core/stopwatch.h"
#include "heart/io/vtk_files.h"
#include "heart/mech/solid.h"

static const int kRepeats =
    std::getenv("ASSEMBLY_REPEATS") ? std::atoi(std::getenv("ASSEMBLY_REPEATS")) : 10;

int main(int argc, char** argv) {
  using namespace heart;
  if (argc != 2) {
    std::fprintf(stderr, "usage: assembly fibred.vtu\n");
    return 2;
  }
  try {
    const TetMesh mesh = io::read_tet_mesh(argv[1]);
    mech::SolidOptions options;
    options.bulk_modulus = 1e6;
    options.element_fraction = 5e-4;
    mech::Solid solid(mesh, std::make_shared<mech::MooneyRivlin>(1e3, 1e3),
                      mech::fibre_frames(mesh, argv[1]), options);
    solid.set_active_tension(std::vector<double>(mesh.tets.size(), 2e4));
    solid.set_viscosity(100, 0.01, mesh.points);
    mech::BlockPattern pattern(solid.nodes());
    solid.add_pattern(pattern);
    mech::BlockMatrix K(std::move(pattern), std::vector<char>(3 * mesh.points.cols(), 0));
    // A smooth stretch and a little noise: every term of the tangent is nonzero.
    std::mt19937 random(1);
    std::uniform_real_distribution<double> noise(-1e-5, 1e-5);
    Points x = mesh.points;
    for (Eigen::Index n = 0; n < x.cols(); ++n) {
      x(2, n) *= 1.02;
      for (int i = 0; i < 3; ++i) x(i, n) += noise(random);
    }
    Eigen::VectorXd f;
    auto fastest = [&](bool tangent) {
      double best = 1e30;
      for (int k = 0; k < kRepeats; ++k) {
        f.setZero(3 * x.cols());
        if (tangent) K.set_zero();
        const Stopwatch clock;
        solid.evaluate(x, &f, tangent ? &K : nullptr);
        best = std::min(best, clock.seconds());
      }
      return 1e3 * best;
    };
    const double forces = fastest(false), both = fastest(true);
    std::printf(
        "%zu tetrahedra, %ld nodes, %d threads: forces %.1f ms, forces and tangent %.1f ms\n",
        mesh.tets.size(), static_cast<long>(x.cols()), thread_count(), forces, both);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "assembly: %s\n", e.what());
    return 1;
  }
  return 0;
}
