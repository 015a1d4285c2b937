// Fuzz target: polyline -> smooth curvature (src/road, Road::from_polyline, and
// growing the road with extend() and trim_before()).
//
// The bytes are decoded into a polyline rather than taken as raw doubles, so that
// most inputs are roads (steps of up to 40 m, jumps of up to 500 m, near-duplicates around the
// 1 mm duplicate distance, exact repeats, spikes and long jumps) while some carry
// NaN, infinities and huge coordinates or attributes. Layout:
//   byte 0      road options (defaults mostly; bit 7: read raw option values)
//   byte 1      how many points go to from_polyline, the rest to extend() in 1-3 chunks
//   then        one point per record: a mode byte and its values (see next_point)
// Bad input must be an InputError. An accepted road must have finite, consistent
// geometry: kappa finite and never above the spline's exact max |kappa|, finite
// poses and projections, attributes positive; extend() leaves kappa before
// old end - refit_length bit for bit as it was (and the whole road when it fails);
// trim_before() changes nothing at or after the new start.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <sstream>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "road/road.hpp"

using namespace advroad;

namespace {

constexpr std::size_t kMaxPoints = 300;
// Legal roads are kept below this length [m] so that an input takes milliseconds;
// the road's own limit (2e6 knot intervals) is reached by huge or non-finite raw
// coordinates and by tiny knot spacings, which it refuses before any work.
constexpr double kLengthBudget = 1000.0;
constexpr double kRoadLimitIntervals = 2e6;  // Road's kMaxIntervals
constexpr int kSamples = 200;  // s values checked along a road

RoadOptions decode_options(fuzz::ByteReader& in) {
  const std::uint8_t flags = in.byte();
  RoadOptions o;
  constexpr double kKnots[] = {0.5, 0.25, 1.0, 2.0};
  constexpr double kSmoothing[] = {3.0, 0.15, 1.0, 10.0};
  o.knot_spacing = kKnots[flags & 3];
  o.smoothing_length = kSmoothing[(flags >> 2) & 3];
  o.refit_length = std::max(o.refit_length, 10.0 * o.knot_spacing);
  if (flags & 0x10) o.fidelity_tolerance = 0.001 + in.byte() * 0.001;
  if (flags & 0x20) o.duplicate_distance = 1e-6 + in.byte() * 1e-3;
  if (flags & 0x40) o.max_vertex_boost = 1.0 + in.byte();
  if (flags & 0x80) {  // anything, to exercise RoadOptions::validate
    switch (in.byte() % 4) {
      case 0: o.knot_spacing = in.raw_double(); break;
      case 1: o.smoothing_length = in.raw_double(); break;
      case 2: o.duplicate_distance = in.raw_double(); break;
      default: o.refit_length = in.raw_double(); break;
    }
  }
  return o;
}

double attribute(fuzz::ByteReader& in) {
  const std::uint8_t b = in.byte();
  if (b == 255) return in.raw_double();
  return b / 8.0;  // 0 is invalid
}

// The next point from the previous one (`last`, the first point is at the origin).
PathPoint next_point(fuzz::ByteReader& in, const PathPoint& last) {
  PathPoint p = last;
  const std::uint8_t mode = in.byte();
  if (mode < 160) {  // an ordinary step
    p.x += in.scaled(40.0);
    p.y += in.scaled(40.0);
  } else if (mode < 200) {  // around the duplicate distance
    p.x += in.scaled(0.005);
    p.y += in.scaled(0.005);
  } else if (mode < 215) {  // the same point again
  } else if (mode < 225) {  // a long jump
    p.x += in.scaled(500.0);
    p.y += in.scaled(500.0);
  } else if (mode < 235) {  // any coordinates at all
    p.x = in.raw_double();
    p.y = in.raw_double();
  } else {  // new lane attributes, then a step
    p.speed_limit = attribute(in);
    p.widths.left = attribute(in);
    p.widths.right = attribute(in);
    p.x += in.scaled(40.0);
    p.y += in.scaled(40.0);
  }
  return p;
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

std::string where(double s) {
  std::ostringstream out;
  out.precision(17);
  out << " at s = " << s;
  return out.str();
}

bool finite_pose(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading); }

void check_road(const Road& road) {
  const double s0 = road.start(), s1 = road.length();
  fuzz::check(std::isfinite(s0) && std::isfinite(s1) && s1 > s0, "road range is empty or not finite");
  const double peak = road.max_abs_curvature(s0, s1);
  fuzz::check(std::isfinite(peak), "max |kappa| is not finite");
  for (int i = 0; i <= kSamples; ++i) {
    const double s = s0 + (s1 - s0) * i / kSamples;
    const CurvatureSample k = road.curvature(s);
    fuzz::check(std::isfinite(k.kappa) && std::isfinite(k.dkappa) && std::isfinite(k.ddkappa), "kappa not finite" + where(s));
    fuzz::check(std::abs(k.kappa) <= peak * (1.0 + 1e-12) + 1e-300, "|kappa| above the spline's max |kappa|" + where(s));
    const double local = road.max_abs_curvature(s, s + 0.37 * (s1 - s0) / kSamples);
    fuzz::check(std::abs(k.kappa) <= local * (1.0 + 1e-12) + 1e-300 && local <= peak * (1.0 + 1e-12) + 1e-300,
                "windowed max |kappa| " + number(local) + " inconsistent with kappa " + number(k.kappa) + " and max " +
                    number(peak) + where(s));
    fuzz::check(road.speed_limit(s) > 0 && std::isfinite(road.speed_limit(s)), "speed limit not positive" + where(s));
    const LaneWidths w = road.widths(s);
    fuzz::check(w.left > 0 && w.right > 0 && std::isfinite(w.left) && std::isfinite(w.right), "lane width not positive" + where(s));
    const Pose2 p = road.pose(s);
    fuzz::check(finite_pose(p), "pose not finite" + where(s));
    if (i % 20 == 0) {
      const Pose2 g = road.to_global(s, 0.5, 0.1);
      fuzz::check(finite_pose(g), "to_global not finite" + where(s));
      const FrenetPose f = road.project(g.x, g.y, g.heading, s);
      fuzz::check(std::isfinite(f.s) && std::isfinite(f.d) && std::isfinite(f.mu), "projection not finite" + where(s));
    }
  }
  // Far off the road and with a useless hint: still an answer.
  const FrenetPose far = road.project(1e4, -1e4, 0.0, std::nan(""));
  fuzz::check(std::isfinite(far.s) && std::isfinite(far.d) && std::isfinite(far.mu), "projection of a far point not finite");
}

std::vector<double> kappa_samples(const Road& road, double from, double to) {
  std::vector<double> out;
  for (int i = 0; i <= 100; ++i) out.push_back(road.curvature(from + (to - from) * i / 100).kappa);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::ByteReader in(data, size);
  const RoadOptions options = decode_options(in);
  const std::uint8_t split = in.byte();
  std::vector<PathPoint> points;
  PathPoint last;
  last.widths = {1.75, 1.75};
  double length = 0.0;
  while (!in.empty() && points.size() < kMaxPoints) {
    const PathPoint p = next_point(in, last);
    const double step = std::hypot(p.x - last.x, p.y - last.y);
    // Over budget but finite and within the road's limit: legal, only slow.
    const double total = length + step;
    if (std::isfinite(step) && total > kLengthBudget && total <= 1.01 * kRoadLimitIntervals * options.knot_spacing) continue;
    if (std::isfinite(step)) length += step;
    last = p;
    points.push_back(last);
  }
  const std::size_t first = std::max<std::size_t>(2, points.size() * (split & 0x3f) / 63);
  const std::span<const PathPoint> all(points);
  const auto initial = all.first(std::min(first, all.size()));

  std::optional<Road> road;
  if (!fuzz::accepts([&] { road.emplace(Road::from_polyline(initial, options)); })) return 0;
  check_road(*road);

  // Grow it by the remaining points, in up to three chunks.
  std::size_t next = initial.size();
  const std::size_t chunks = 1 + (split >> 6) % 3;
  const std::size_t chunk = std::max<std::size_t>(1, (points.size() - next + chunks - 1) / chunks);
  while (next < points.size()) {
    const auto part = all.subspan(next, std::min(chunk, points.size() - next));
    next += part.size();
    const double old_start = road->start(), old_end = road->length();
    const double fixed_until = old_end - road->options().refit_length;
    const auto before_far = kappa_samples(*road, old_start, std::max(old_start, fixed_until - 1e-9));
    const auto before_all = kappa_samples(*road, old_start, old_end);
    const bool grown = fuzz::accepts([&] { road->extend(part); });
    if (!grown) {
      fuzz::check(road->length() == old_end && kappa_samples(*road, old_start, old_end) == before_all,
                  "a failed extend() changed the road");
      break;
    }
    fuzz::check(road->length() >= old_end, "extend() shortened the road");
    if (fixed_until > old_start)
      fuzz::check(kappa_samples(*road, old_start, fixed_until - 1e-9) == before_far, "extend() changed kappa before old end - refit_length");
    check_road(*road);
  }

  // Forget the first part of it: nothing at or after the new start may change.
  const double cut = road->start() + (road->length() - road->start()) * (split & 7) / 8.0;
  const auto before = kappa_samples(*road, cut, road->length());
  road->trim_before(cut);
  fuzz::check(road->start() <= cut, "trim_before() dropped road after the cut");
  fuzz::check(kappa_samples(*road, cut, road->length()) == before, "trim_before() changed kappa after the cut");
  check_road(*road);
  return 0;
}
