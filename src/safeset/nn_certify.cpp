#include "safeset/nn_certify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "model/error.hpp"

namespace advroad {
namespace {

using Points = Eigen::Matrix<double, 4, Eigen::Dynamic>;
using Point = std::array<double, 3>;  // (d, mu, v) in the kernel's units

// The network's verdict h_nn >= c on the kernel's states: it sees v / sqrt(f).
class Verdict {
 public:
  Verdict(const NnKernel& net, double kmax, double accel_fraction)
      : net_(net), kmax_(kmax), v_scale_(1.0 / std::sqrt(accel_fraction)) {}

  // safe[i] = h_nn(point_of(i)) >= c for i < n, in parallel batches.
  template <typename PointOf>
  void batch(std::int64_t n, const PointOf& point_of, std::vector<std::uint8_t>& safe) const {
    safe.resize(static_cast<std::size_t>(n));
    constexpr std::int64_t kBatch = 4096;
#pragma omp parallel for schedule(static)
    for (std::int64_t start = 0; start < n; start += kBatch) {
      const std::int64_t m = std::min(kBatch, n - start);
      Points x(4, m);
      for (std::int64_t i = 0; i < m; ++i) {
        const Point p = point_of(start + i);
        x.col(i) << p[0], p[1], p[2] * v_scale_, kmax_;
      }
      const Eigen::VectorXd h = net_.forward_batch(x);
      for (std::int64_t i = 0; i < m; ++i) safe[static_cast<std::size_t>(start + i)] = h(i) >= net_.cutoff();
    }
  }
  void batch(const std::vector<Point>& points, std::vector<std::uint8_t>& safe) const {
    batch(static_cast<std::int64_t>(points.size()), [&](std::int64_t i) { return points[static_cast<std::size_t>(i)]; }, safe);
  }

 private:
  const NnKernel& net_;
  double kmax_, v_scale_;
};

// The refined lattice over the kernel's grid box.
struct Lattice {
  Axis axis[3];
  std::int64_t size() const { return std::int64_t(axis[0].n) * axis[1].n * axis[2].n; }
  std::int64_t stride(int a) const { return a == 0 ? 1 : a == 1 ? axis[0].n : std::int64_t(axis[0].n) * axis[1].n; }
  int coordinate(std::int64_t index, int a) const { return static_cast<int>((index / stride(a)) % axis[a].n); }
  Point point(std::int64_t index) const {
    return {axis[0].value(coordinate(index, 0)), axis[1].value(coordinate(index, 1)), axis[2].value(coordinate(index, 2))};
  }
};

Lattice refined(const KernelSpec& s, int refine) {
  const Axis* grid[3] = {&s.d, &s.mu, &s.v};
  Lattice l;
  for (int a = 0; a < 3; ++a) l.axis[a] = {grid[a]->start, grid[a]->end, (grid[a]->n - 1) * refine + 1};
  return l;
}

// Lattice edges whose two ends the network judges differently, as (safe end, unsafe end).
std::vector<std::pair<Point, Point>> sign_changes(const Lattice& l, const std::vector<std::uint8_t>& safe) {
  const int slices = l.axis[2].n;
  std::vector<std::vector<std::pair<Point, Point>>> per_slice(static_cast<std::size_t>(slices));
  const std::int64_t slice_size = l.stride(2);
#pragma omp parallel for schedule(dynamic, 4)
  for (int iv = 0; iv < slices; ++iv) {
    auto& out = per_slice[static_cast<std::size_t>(iv)];
    for (std::int64_t k = 0; k < slice_size; ++k) {
      const std::int64_t i = iv * slice_size + k;
      for (int a = 0; a < 3; ++a) {
        if (l.coordinate(i, a) + 1 >= l.axis[a].n) continue;
        const std::int64_t j = i + l.stride(a);
        const bool si = safe[static_cast<std::size_t>(i)], sj = safe[static_cast<std::size_t>(j)];
        if (si != sj) out.emplace_back(si ? l.point(i) : l.point(j), si ? l.point(j) : l.point(i));
      }
    }
  }
  std::vector<std::pair<Point, Point>> edges;
  for (auto& s : per_slice) edges.insert(edges.end(), s.begin(), s.end());
  return edges;
}

// Bisects every edge to the level set; returns the safe ends of the final brackets.
std::vector<Point> bisect(const Verdict& verdict, std::vector<std::pair<Point, Point>> edges, int steps) {
  std::vector<Point> mid(edges.size());
  std::vector<std::uint8_t> safe;
  for (int step = 0; step < steps; ++step) {
    for (std::size_t e = 0; e < edges.size(); ++e)
      for (int a = 0; a < 3; ++a) mid[e][a] = 0.5 * (edges[e].first[a] + edges[e].second[a]);
    verdict.batch(mid, safe);
    for (std::size_t e = 0; e < edges.size(); ++e) (safe[e] ? edges[e].first : edges[e].second) = mid[e];
  }
  std::vector<Point> samples;
  samples.reserve(edges.size());
  for (const auto& e : edges) samples.push_back(e.first);
  return samples;
}

class KernelLookup {
 public:
  explicit KernelLookup(const Kernel& k) : k_(k), s_(k.spec) {}

  // The cell the kernel's projection rule assigns to p, or -1 outside the grid.
  std::int64_t cell(const Point& p) const {
    const int id = s_.d.nearest(p[0]), imu = s_.mu.nearest(p[1]), iv = s_.v.nearest(p[2]);
    return id < 0 || imu < 0 || iv < 0 ? -1 : s_.index(id, imu, iv);
  }
  bool safe(std::int64_t cell) const { return cell >= 0 && k_.safe[static_cast<std::size_t>(cell)] != 0; }

  // Smallest L-inf index distance from p's nearest grid point (clamped) to a safe
  // cell, at most kMaxCellDistance + 1.
  int cells_to_safe(const Point& p) const {
    const int c[3] = {clamped(s_.d, p[0]), clamped(s_.mu, p[1]), clamped(s_.v, p[2])};
    const int n[3] = {s_.d.n, s_.mu.n, s_.v.n};
    for (int r = 1; r <= kMaxCellDistance; ++r)
      for (int dv = -r; dv <= r; ++dv)
        for (int dm = -r; dm <= r; ++dm)
          for (int dd = -r; dd <= r; ++dd) {
            if (std::max({std::abs(dd), std::abs(dm), std::abs(dv)}) != r) continue;
            const int i = c[0] + dd, j = c[1] + dm, k = c[2] + dv;
            if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
            if (k_.safe[static_cast<std::size_t>(s_.index(i, j, k))]) return r;
          }
    return kMaxCellDistance + 1;
  }

  // Whether one of the 8 grid points around p (the corners of its grid box) is safe:
  // if not, p is outside the kernel by more than the grid's resolution.
  bool box_has_safe_corner(const Point& p) const {
    const int i = lower(s_.d, p[0]), j = lower(s_.mu, p[1]), k = lower(s_.v, p[2]);
    for (int c = 0; c < 8; ++c)
      if (k_.safe[static_cast<std::size_t>(s_.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)))]) return true;
    return false;
  }

  // v minus the highest safe speed of p's (d, mu) column at or below p; -1 if none.
  double v_excess(const Point& p) const {
    const int id = clamped(s_.d, p[0]), imu = clamped(s_.mu, p[1]);
    for (int iv = clamped(s_.v, p[2]); iv >= 0; --iv)
      if (k_.safe[static_cast<std::size_t>(s_.index(id, imu, iv))]) return std::max(0.0, p[2] - s_.v.value(iv));
    return -1.0;
  }

 private:
  static int lower(const Axis& a, double x) {
    return std::clamp(static_cast<int>(std::floor((x - a.start) / a.step())), 0, a.n - 2);
  }
  static int clamped(const Axis& a, double x) {
    return std::clamp(static_cast<int>(std::lround((x - a.start) / a.step())), 0, a.n - 1);
  }
  const Kernel& k_;
  const KernelSpec& s_;
};

bool farther(const BoundaryFalsePositive& a, const BoundaryFalsePositive& b) {
  if (a.cells_to_safe != b.cells_to_safe) return a.cells_to_safe > b.cells_to_safe;
  const double ea = a.v_excess < 0 ? INFINITY : a.v_excess, eb = b.v_excess < 0 ? INFINITY : b.v_excess;
  return ea > eb;
}

}  // namespace

NnCertification certify_network(const NnKernel& network, const Kernel& kernel, double accel_fraction,
                                const NnSampling& sampling) {
  if (sampling.refine < 1 || sampling.refine > 8) throw InputError("boundary lattice refinement must be 1 to 8, got " + std::to_string(sampling.refine));
  if (sampling.bisection_steps < 1 || sampling.bisection_steps > 60)
    throw InputError("bisection steps must be 1 to 60, got " + std::to_string(sampling.bisection_steps));
  if (!(accel_fraction > 0 && accel_fraction <= 1)) throw InputError("a_max fraction must be in (0, 1], got " + std::to_string(accel_fraction));
  const auto t0 = std::chrono::steady_clock::now();
  const KernelSpec& s = kernel.spec;
  const Verdict verdict(network, s.kappa_max, accel_fraction);
  NnCertification out;
  out.kmax = s.kappa_max;
  out.accel_fraction = accel_fraction;
  out.cells = s.cell_count();

  // Aggregate: every cell of the kernel.
  std::vector<std::uint8_t> nn_safe;
  verdict.batch(
      out.cells, [&](std::int64_t c) { const ReducedState<double> z = s.cell_state(c); return Point{z.d, z.mu, z.v}; }, nn_safe);
  for (std::int64_t c = 0; c < out.cells; ++c) {
    const bool grid = kernel.safe[static_cast<std::size_t>(c)] != 0, nn = nn_safe[static_cast<std::size_t>(c)] != 0;
    out.safe_cells += grid;
    out.false_positive += nn && !grid;
    out.false_negative += grid && !nn;
  }

  // Boundary: sign changes on the refined lattice, bisected to h_nn = c.
  const Lattice lattice = refined(s, sampling.refine);
  for (int a = 0; a < 3; ++a) out.lattice[a] = lattice.axis[a].n;
  verdict.batch(lattice.size(), [&](std::int64_t i) { return lattice.point(i); }, nn_safe);
  const std::vector<Point> samples = bisect(verdict, sign_changes(lattice, nn_safe), sampling.bisection_steps);
  out.boundary_samples = static_cast<std::int64_t>(samples.size());
  const KernelLookup lookup(kernel);
  for (const Point& p : samples) {
    if (lookup.safe(lookup.cell(p))) continue;
    ++out.boundary_false_positive;
    out.boundary_beyond_grid += !lookup.box_has_safe_corner(p);
    const BoundaryFalsePositive fp{p[0], p[1], p[2], lookup.cells_to_safe(p), lookup.v_excess(p)};
    ++out.boundary_fp_by_cells[static_cast<std::size_t>(fp.cells_to_safe - 1)];
    if (!out.has_worst || farther(fp, out.worst)) out.worst = fp, out.has_worst = true;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace advroad
