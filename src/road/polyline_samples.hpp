#pragma once
// The data a centreline fit sees: the input polyline resampled along its segments.
//
// A lane shape is a polyline: between two vertices the lane is the straight
// segment, so a fit to the vertices alone would bulge across a long straight with
// only its two end points. Resampling every segment at <= `spacing` and weighting
// each sample by the arc length it stands for makes the data term an integral of
// the squared distance to the polyline, independent of how unevenly the vertices
// were spaced (tiny segments get tiny weight). Vertices get an extra weight
// because on a sampled curve they are the true points and the chords between them
// cut inside the curve.
#include <Eigen/Core>
#include <vector>

namespace advroad {

struct FitSample {
  double s = 0.0;           // arc length along the polyline (cumulative chord)
  Eigen::Vector2d point{};  // position relative to the road's origin
  double weight = 0.0;      // [m] of polyline this sample stands for
  bool vertex = false;      // an input point (not a resampled one)
  double boost = 1.0;       // weight factor raised where the fit misses a vertex
};

class PolylineSamples {
 public:
  PolylineSamples(double spacing, double vertex_weight);

  // Appends a vertex at s = last s + distance; the first vertex is at s = 0.
  // Returns its s. The caller drops duplicates first.
  double append_vertex(const Eigen::Vector2d& point);

  // Forgets samples before s (keeps the last vertex whatever s is).
  void drop_before(double s);

  const std::vector<FitSample>& samples() const { return samples_; }
  std::vector<FitSample>& samples() { return samples_; }
  bool empty() const { return samples_.empty(); }
  const Eigen::Vector2d& last_vertex() const { return samples_.back().point; }
  double last_s() const { return samples_.back().s; }

 private:
  double spacing_;
  double vertex_weight_;
  std::vector<FitSample> samples_;
};

}  // namespace advroad
