#include "heart/mech/dynamic_problem.h"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "heart/beat/time_scheme.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::mech {
namespace {

// A probe: the reference cell holding it and its barycentric weights there.
struct Probe {
  std::string name;
  PointLocation at;
  Eigen::Vector3d displacement(const TetMesh& mesh, const Points& x) const {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    const auto& t = mesh.tets[at.cell];
    for (int a = 0; a < 4; ++a) u += at.weights[a] * (x.col(t[a]) - mesh.points.col(t[a]));
    return u;
  }
};

}  // namespace

DynamicResult run_dynamic_problem(const StaticProblem& p, const TetMesh& mesh,
                                  const SurfaceMesh& surfaces, const std::string& source) {
  if (!p.dynamics) fail_input("{}: no 'dynamics' block (a static problem: --static)", p.source);
  const DynamicSettings& d = *p.dynamics;
  ProblemSetup setup = setup_problem(p, mesh, surfaces, source);
  Mechanics& mech = *setup.mechanics;
  Solid& solid = *setup.linear;
  const Waveform pressure = d.face_pressure ? Waveform(*d.face_pressure, d.duration) : Waveform();
  const Waveform tension = d.active_tension ? Waveform(*d.active_tension, d.duration) : Waveform();
  std::vector<Probe> probes;
  for (const auto& [name, q] : p.probes) {
    Probe pr{name, locate_point(mesh.points, mesh.tets, q)};
    if (pr.at.outside > 1e-6)
      fail_input("{}: probe {} ({:.4g}, {:.4g}, {:.4g}) mm is outside the mesh {}", p.source, name,
                 q.x() / units::mm, q.y() / units::mm, q.z() / units::mm, source);
    probes.push_back(pr);
  }
  DynamicResult result;
  std::vector<std::string> cols = {"time"};
  for (const auto& pr : probes)
    for (const char* c : {"ux", "uy", "uz"}) cols.push_back(pr.name + "_" + c);
  result.series.set_columns(cols);
  result.loads.set_columns(
      {"time", "face_pressure_kPa", "active_tension_kPa", "newton_iterations"});
  const long steps = std::lround(d.duration / d.step);
  const long every = std::lround(d.output_interval / d.step);
  Points x = mesh.points, x_prev = x, v = Points::Zero(3, x.cols()), v_prev = v;
  int iterations_since = 0;
  auto output = [&](double t, const Points& y) {
    std::vector<std::string> row = {io::format_number(t)};
    for (const auto& pr : probes) {
      const Eigen::Vector3d u = pr.displacement(mesh, y) / units::mm;
      for (int k = 0; k < 3; ++k) row.push_back(io::format_number(u[k]));
    }
    result.series.add_row(row);
    result.loads.add_row({io::format_number(t), io::format_number(pressure.at(t) / units::kPa),
                          io::format_number(tension.at(t) / units::kPa),
                          std::to_string(iterations_since)});
    iterations_since = 0;
  };
  output(0, x);
  // Newton's floor from the size of the loads over the whole run (their peak stress times the
  // boundary's area), not from the loads at the start, which are zero.
  double area = 0;
  for (const auto& t : surfaces.triangles)
    area += 0.5 * (surfaces.points.col(t[1]) - surfaces.points.col(t[0]))
                      .cross(surfaces.points.col(t[2]) - surfaces.points.col(t[0]))
                      .norm();
  NewtonOptions newton = p.newton;
  newton.absolute_tolerance =
      newton.load_tolerance * std::max(pressure.peak(), tension.peak()) * area;
  StaticSolver solver(mech, newton);
  const std::vector<double> mass = lumped_mass(mesh, d.density);
  const auto scheme = d.order == 2 ? beat::TimeScheme::bdf2 : beat::TimeScheme::backward_euler;
  for (long n = 0; n < steps; ++n) {
    const double t1 = (n + 1) * d.step;
    const beat::StepWeights w = beat::step_weights(scheme, d.step, n == 0 ? 0 : d.step);
    Inertia inertia{mass, w.start(x, x_prev), w.start(v, v_prev), w.h, 0};
    if (d.viscosity > 0) {
      if (w.before == 0)
        solid.set_viscosity(d.viscosity, w.h, x);
      else
        solid.set_viscosity(d.viscosity, w.h, x, x_prev, w.now, w.before);
    }
    // The loads at the step's end, where the implicit step balances them.
    if (!mech.face_loads().empty()) {
      const double pf = pressure.at(t1);
      mech.face_loads()[0].pressure = {pf, pf};
    }
    const double ta = tension.at(t1);
    mech.active_scale() = {ta, ta};
    Points y = x + d.step * v;  // predictor: constant velocity
    solid.reset_linearisation();
    NewtonReport r;
    try {
      r = solver.dynamic_step(y, inertia);
    } catch (const RuntimeError& e) {
      fail_runtime("{}: step {} (t = {:.4g} s) failed: {}", p.source, n + 1, t1, e.what());
    }
    iterations_since += r.iterations;
    x_prev = x;
    v_prev = v;
    v = (y - inertia.x_n) / w.h;
    x = y;
    if ((n + 1) % every == 0) {
      output(t1, x);
      spdlog::debug("t = {:.3f} s: {} Newton iterations", t1, r.iterations);
    }
  }
  result.x = x;
  result.steps = static_cast<int>(steps);
  result.solver = solver.totals();
  result.factor_nonzeros = solver.factor_nonzeros();
  result.free_dofs = mech.matrix().free_dofs();
  return result;
}

}  // namespace heart::mech
