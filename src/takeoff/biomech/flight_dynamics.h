#pragma once

// Rotation from angular momentum (the paper's third goal): the whole-body
// angular momentum about the COM at take-off, the moment of inertia of the
// flight shape about the somersault axis, and the somersault they predict,
//   s = ∫ L_s / I_s(t) dt  over the flight,
// where L_s is the angular momentum about the somersault axis (+ =
// backward, as somersault_deg) and I_s(t) each frame's moment of inertia
// about that axis through the COM. In free flight the angular momentum is
// constant, so L is estimated from every pair of successive airborne frames
// (body_inertia.h) and averaged; its spread over the flight checks that it
// is constant (noise, or poses that break the physics). Exact for a planar
// somersault; a twisting body's L leaves the somersault axis and the
// prediction counts only its component along it. The somersault axis is
// the body's lateral axis at the first flight frame made horizontal (the
// reference of rotation.h). With hand supports (a flic-flac) the hands
// change L: each arc has its own, and the turn on the hands is the measured
// one (rotation.h) between the hand instants.

#include <Eigen/Core>
#include <array>

#include <vector>

#include "takeoff/biomech/body_inertia.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff {

struct JumpMetrics;  // jump_metrics.h, which holds a FlightDynamics

// Rotation dynamics of one jump.
struct FlightDynamics {
  bool valid = false;  // false when no arc had two usable airborne frames
  Eigen::Vector3d somersault_axis = Eigen::Vector3d::UnitY();  // unit, horizontal, the body's left
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // first arc, world, kg m²/s
  double somersault_angular_momentum = 0.0;  // first arc, about the axis, + = backward, kg m²/s
  double angular_momentum_spread = 0.0;  // std of the first arc's pair estimates about the axis, kg m²/s
  int num_pairs = 0;                     // frame pairs averaged (all arcs)
  double mean_inertia = 0.0;             // time mean of I_s(t) over the airborne arcs, kg m²
  double mean_inverse_inertia = 0.0;     // time mean of 1 / I_s(t) over them, 1 / (kg m²)
  double predicted_somersault_rad = 0.0;  // ∫ L_s / I_s dt take-off → landing, + = backward
  double hand_somersault_rad = 0.0;       // of that, the measured turn on the hands
  double measured_minus_predicted_rad = 0.0;  // jump.somersault_rad − predicted
  // I_s of the standard shapes for this athlete's segment lengths, kg m²,
  // indexed by FlightShape.
  std::array<double, kNumFlightShapes> shape_inertia{};
};

// The rotation dynamics of a measured jump (takeoff/landing instants, hand
// supports and somersault_rad of `jump` are used).
FlightDynamics AnalyzeFlightDynamics(const BodySeries& series, const JumpMetrics& jump,
                                     const KeypointMassModel& model);

// ∫ f over [t0, t1] of the piecewise-linear interpolant through (times[i],
// values[i]) (times ascending), held constant beyond the first and last
// sample; 0 for no samples.
double IntegratePiecewiseLinear(const std::vector<double>& times, const std::vector<double>& values,
                                double t0, double t1);

}  // namespace takeoff
