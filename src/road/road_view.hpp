#pragma once
// What the controller needs to know of the road: curvature with two derivatives,
// speed limit and lane half-widths as functions of arc length s. The Road class
// implements it; tests may supply their own.
#include "model/road_constraint.hpp"

namespace advroad {

// kappa(s) and its first two derivatives with respect to s. kappa enters the NLP
// through the decision variable s, so the solver needs all three.
struct CurvatureSample {
  double kappa = 0.0;
  double dkappa = 0.0;
  double ddkappa = 0.0;
};

class RoadView {
 public:
  virtual ~RoadView() = default;
  // Arc length [0, length()] over which the road is known.
  virtual double length() const = 0;
  // The end of the road that no longer changes when more road is loaded (the
  // braking envelope's s_known, SPEC 8.1): length() unless the road is still growing.
  virtual double settled_length() const { return length(); }
  // Twice continuously differentiable in s; constant extrapolation beyond the ends.
  virtual CurvatureSample curvature(double s) const = 0;
  virtual double speed_limit(double s) const = 0;
  virtual LaneWidths widths(double s) const = 0;
  // max |kappa| over [s0, s1] (clamped to the known road), used by adaptive kmax.
  virtual double max_abs_curvature(double s0, double s1) const = 0;
};

}  // namespace advroad
