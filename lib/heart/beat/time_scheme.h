#pragma once
// The beat's time schemes, as one backward Euler step from a blended start.
//
// Every part of the beat (the solid's inertia and viscosity, the base dashpots, the BCS law of
// each cell, the Windkessel, the cavity volume balance) advances by a backward Euler step
//   y_{n+1} = y_0 + h f(y_{n+1}).
// Variable-step BDF2 is that same step with a blended start and a shorter length,
//   y_0 = w_n y_n + w_prev y_{n-1},   h_eff = h (1 + r) / (1 + 2 r),   r = h / h_prev,
//   w_n = (1 + r)^2 / (1 + 2 r),  w_prev = -r^2 / (1 + 2 r)
// (r = 1: y_0 = (4 y_n - y_{n-1}) / 3, h_eff = 2 h / 3), so each part keeps its one step and
// only the beat's loop knows the scheme. BDF2 is second order and L-stable: the stiff BCS
// series element and the valves' flow jumps are damped as by backward Euler, without its
// first-order lag of the flows and peak pressures. Its velocity is v_{n+1} = (x_{n+1} - x_0) /
// h_eff. The first step of a run has no history and is backward Euler.
//
// Steps: a fixed step, or steps chosen by a local error estimate (StepControl) on a dyadic
// grid inside each image frame, so that every frame time is a step time (the observations
// sample the curve there, no interpolation), between frame / max_steps_per_frame and
// frame / steps_per_frame (heart/beat/beat_parameters.cpp).
namespace heart::beat {

enum class TimeScheme { backward_euler = 1, bdf2 = 2 };

struct StepWeights {
  double now = 1, before = 0;  // w_n, w_prev
  double h = 0;                // h_eff, s
  // The blended start of a quantity from its values at t_n and t_{n-1}.
  template <class T>
  T start(const T& y_n, const T& y_prev) const {
    if (before == 0) return y_n;
    return now * y_n + before * y_prev;
  }
};

struct StepControl {
  double tick = 0;          // s, the finest step
  long ticks_per_beat = 0;  // a multiple of 2^max_level
  int max_level = 0;        // a step is 2^level ticks, at most 2^max_level (the fixed step)
  int start_level = 0;      // the first step's
  // Local error of the cavity volumes per step, relative to the end-diastolic volume (the
  // BDF2 estimate against a quadratic extrapolation); 0: every step 2^start_level ticks.
  double tolerance = 0;
  bool adaptive() const { return tolerance > 0; }
};

// The local error of the BDF2 step that ended at y1 at t1, from the last three accepted
// (t, y): for equal steps, the quadratic extrapolation p misses y(t1) by h^3 y''' and BDF2 by
// -2/9 h^3 y''', so the step's error is 2/7 (y1 - p(t1)).
inline double bdf2_error(const double t[3], const double y[3], double t1, double y1) {
  double p = 0;
  for (int i = 0; i < 3; ++i) {
    double l = 1;
    for (int j = 0; j < 3; ++j)
      if (j != i) l *= (t1 - t[j]) / (t[i] - t[j]);
    p += l * y[i];
  }
  return 2.0 / 7.0 * (y1 - p);
}

// h: this step's length; h_prev: the last step's (0: none, the first step).
inline StepWeights step_weights(TimeScheme scheme, double h, double h_prev) {
  if (scheme == TimeScheme::backward_euler || h_prev <= 0) return {1, 0, h};
  const double r = h / h_prev, d = 1 + 2 * r;
  return {(1 + r) * (1 + r) / d, -r * r / d, h * (1 + r) / d};
}

}  // namespace heart::beat
