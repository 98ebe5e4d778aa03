#include "heart/phantom/beating.h"

#include <Eigen/Geometry>

#include <cmath>

#include "heart/core/units.h"

namespace heart::phantom {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Segment {
  double start, end;  // fractions of the period
  double from, to;    // volume fraction, in units of ef below 1
};
// f = 1 - ef * level; levels: 0 end-diastole, 1 end-systole.
constexpr Segment kSegments[] = {
    {0.00, 0.05, 0.00, 0.00},  // isovolumic contraction
    {0.05, 0.35, 0.00, 1.00},  // ejection
    {0.35, 0.43, 1.00, 1.00},  // isovolumic relaxation
    {0.43, 0.63, 1.00, 0.25},  // rapid filling
    {0.63, 0.83, 0.25, 0.15},  // diastasis
    {0.83, 1.00, 0.15, 0.00},  // atrial contraction
};

const Segment& segment_at(double phase) {
  for (const auto& s : kSegments)
    if (phase < s.end) return s;
  return kSegments[std::size(kSegments) - 1];
}

double phase_of(double t, double period) {
  double p = std::fmod(t / period, 1.0);
  return p < 0 ? p + 1 : p;
}

}  // namespace

double BeatLaw::fraction(double t) const {
  const double p = phase_of(t, period);
  const Segment& s = segment_at(p);
  const double u = (p - s.start) / (s.end - s.start);
  const double level = s.from + (s.to - s.from) * 0.5 * (1 - std::cos(kPi * u));
  return 1 - ef * level;
}

double BeatLaw::fraction_rate(double t) const {
  const double p = phase_of(t, period);
  const Segment& s = segment_at(p);
  const double d = (s.end - s.start) * period;
  const double u = (p - s.start) / (s.end - s.start);
  return -ef * (s.to - s.from) * 0.5 * kPi * std::sin(kPi * u) / d;
}

Eigen::Matrix3d BeatLaw::deformation(double t) const {
  const double f = fraction(t);
  const double s_l = std::pow(f, 0.25), s_r = std::pow(f, 0.375);  // s_r^2 s_l = f
  const double phi = twist * (1 - f) / ef;
  return Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
         Eigen::Vector3d(s_r, s_r, s_l).asDiagonal();
}

std::vector<Chamber> two_chamber_heart(double period) {
  using units::mm;
  Chamber lv, rv;
  lv.shell.endo = {27 * mm, 60 * mm, 15 * mm};
  lv.shell.epi = {37 * mm, 70 * mm, 15 * mm};
  rv.shell.endo = {30 * mm, 60 * mm, 15 * mm};
  rv.shell.epi = {34 * mm, 64 * mm, 15 * mm};
  rv.shell.offset = Eigen::Vector3d((37 + 34 + 20) * mm, 0, 0);
  lv.law.period = rv.law.period = period;
  lv.law.ef = 0.58;
  // Same stroke volume on both sides.
  rv.law.ef = lv.law.ef * enclosed_volume(lv.shell.endo) / enclosed_volume(rv.shell.endo);
  rv.law.twist = 0.05;
  return {lv, rv};
}

}  // namespace heart::phantom
