#include "road/centreline_spline.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/error.hpp"
#include "road/uniform_bspline.hpp"

namespace advroad {
namespace {

constexpr int kDegree = CentrelineSpline::kDegree;
constexpr int kOrder = kDegree + 1;
constexpr auto kCentrelineBasis = bspline::blending_matrix<CentrelineSpline::kDegree>();
constexpr auto kGram3 = bspline::derivative_gram<CentrelineSpline::kDegree>(3);
constexpr auto kGram2 = bspline::derivative_gram<CentrelineSpline::kDegree>(2);

using LocalMatrix = Eigen::Matrix<double, kOrder, kOrder>;
using LocalRhs = Eigen::Matrix<double, kOrder, 2>;

// Normal equations of the free control points, accumulated as a band (the
// couplings of control i reach i + kDegree at most), with the held controls'
// contribution moved to the right-hand side. Solving factorises in place.
class BandedNormalEquations {
 public:
  BandedNormalEquations(int first_free, std::span<const Eigen::Vector2d> controls)
      : first_free_(first_free),
        controls_(controls),
        band_(static_cast<std::size_t>(controls.size()) - static_cast<std::size_t>(first_free), std::array<double, kOrder>{}),
        rhs_(Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(controls.size()) - first_free, 2)) {}

  // Adds 1/2 c^T H c - g^T c over controls first_control .. first_control + kDegree.
  void add(int first_control, const LocalMatrix& hessian, const LocalRhs& gradient) {
    for (int a = 0; a < kOrder; ++a) {
      const int row = first_control + a - first_free_;
      if (row < 0) continue;
      rhs_.row(row) += gradient.row(a);
      for (int b = 0; b < kOrder; ++b) {
        const int col = first_control + b - first_free_;
        if (col < 0) {
          rhs_.row(row) -= hessian(a, b) * controls_[static_cast<std::size_t>(first_control + b)].transpose();
        } else if (col <= row) {
          band_[static_cast<std::size_t>(row)][static_cast<std::size_t>(row - col)] += hessian(a, b);
        }
      }
    }
  }

  // Banded Cholesky, O(n kDegree^2): the normal matrix is SPD and its band is
  // tiny, so this beats a general sparse factorisation by far on long roads.
  Eigen::MatrixX2d solve() {
    const int size = static_cast<int>(band_.size());
    const auto at = [this](int row, int col) -> double& {
      return band_[static_cast<std::size_t>(row)][static_cast<std::size_t>(row - col)];
    };
    for (int i = 0; i < size; ++i) {
      for (int j = std::max(0, i - kDegree); j <= i; ++j) {
        double sum = at(i, j);
        for (int k = std::max(0, i - kDegree); k < j; ++k) sum -= at(i, k) * at(j, k);
        if (i == j) {
          if (!(sum > 0.0)) throw InputError("centreline fit: normal equations are not positive definite");
          at(i, i) = std::sqrt(sum);
        } else {
          at(i, j) = sum / at(j, j);
        }
      }
    }
    Eigen::MatrixX2d x = rhs_;
    for (int i = 0; i < size; ++i) {
      for (int k = std::max(0, i - kDegree); k < i; ++k) x.row(i) -= at(i, k) * x.row(k);
      x.row(i) /= at(i, i);
    }
    for (int i = size - 1; i >= 0; --i) {
      for (int k = i + 1; k <= std::min(size - 1, i + kDegree); ++k) x.row(i) -= at(k, i) * x.row(k);
      x.row(i) /= at(i, i);
    }
    return x;
  }

 private:
  int first_free_;
  std::span<const Eigen::Vector2d> controls_;
  std::vector<std::array<double, kOrder>> band_;  // band_[row][row - col], col <= row
  Eigen::MatrixX2d rhs_;
};

// Value and first three derivatives of sum_m poly[m] u^m (Horner carried to the
// derivatives: each level accumulates the Taylor coefficient, times j! at the end).
CurvePoint horner(const std::array<Eigen::Vector2d, kOrder>& poly, double u) {
  CurvePoint p;
  p.r = poly[kOrder - 1];
  p.dr.setZero();
  p.ddr.setZero();
  p.dddr.setZero();
  for (int m = kOrder - 2; m >= 0; --m) {
    p.dddr = p.dddr * u + p.ddr;
    p.ddr = p.ddr * u + p.dr;
    p.dr = p.dr * u + p.r;
    p.r = p.r * u + poly[m];
  }
  p.ddr *= 2.0;
  p.dddr *= 6.0;
  return p;
}

}  // namespace

CentrelineSpline::CentrelineSpline(double s_begin, double knot_spacing, double smoothing_length)
    : s_begin_(s_begin),
      spacing_(knot_spacing),
      lambda3_(std::pow(smoothing_length, 6)),
      lambda2_(1e-4 * std::pow(smoothing_length, 4)) {}

void CentrelineSpline::cover(double s_end) {
  const int needed = std::max(1, static_cast<int>(std::ceil((s_end - s_begin_) / spacing_ - 1e-9)));
  if (needed <= interval_count()) return;
  const Eigen::Vector2d fill = controls_.empty() ? Eigen::Vector2d::Zero() : controls_.back();
  controls_.resize(static_cast<std::size_t>(needed + kDegree), fill);
  polys_.resize(static_cast<std::size_t>(needed));
}

void CentrelineSpline::fit(std::span<const FitSample> samples, int first_free) {
  first_free = std::clamp(first_free, 0, control_count());
  if (first_free == control_count()) return;
  const int first_interval = std::max(0, first_free - kDegree);
  BandedNormalEquations equations(first_free, controls_);

  // Roughness penalty, the same matrix on every interval (uniform grid), scaled
  // from t to s: d^n/ds^n = h^-n d^n/dt^n and ds = h dt.
  LocalMatrix penalty;
  const double scale3 = lambda3_ / std::pow(spacing_, 5);
  const double scale2 = lambda2_ / std::pow(spacing_, 3);
  for (int a = 0; a < kOrder; ++a) {
    for (int b = 0; b < kOrder; ++b) penalty(a, b) = scale3 * kGram3[a][b] + scale2 * kGram2[a][b];
  }
  const LocalRhs no_gradient = LocalRhs::Zero();
  for (int k = first_interval; k < interval_count(); ++k) equations.add(k, penalty, no_gradient);

  const double first_s = knot(first_interval);
  auto sample = std::lower_bound(samples.begin(), samples.end(), first_s,
                                 [](const FitSample& x, double value) { return x.s < value; });
  for (; sample != samples.end(); ++sample) {
    const double position = (sample->s - s_begin_) / spacing_;
    const int k = std::clamp(static_cast<int>(std::floor(position)), 0, interval_count() - 1);
    const auto weights = bspline::blend_weights<kDegree>(kCentrelineBasis, position - k);
    const Eigen::Map<const Eigen::Matrix<double, kOrder, 1>> basis(weights.data());
    const double weight = sample->weight * sample->boost;
    equations.add(k, weight * basis * basis.transpose(), weight * basis * sample->point.transpose());
  }

  const Eigen::MatrixX2d solution = equations.solve();
  if (!solution.allFinite()) throw InputError("centreline fit produced non-finite control points");
  for (Eigen::Index i = 0; i < solution.rows(); ++i) controls_[static_cast<std::size_t>(first_free + i)] = solution.row(i);
  rebuild_polys(first_interval);
}

void CentrelineSpline::rebuild_polys(int first_interval) {
  for (int k = std::max(0, first_interval); k < interval_count(); ++k) {
    Poly& poly = polys_[static_cast<std::size_t>(k)];
    double inverse_power = 1.0;
    for (int m = 0; m < kOrder; ++m) {
      Eigen::Vector2d coefficient = Eigen::Vector2d::Zero();
      for (int j = 0; j < kOrder; ++j) coefficient += kCentrelineBasis[j][m] * controls_[static_cast<std::size_t>(k + j)];
      poly[m] = coefficient * inverse_power;
      inverse_power /= spacing_;
    }
  }
}

void CentrelineSpline::drop_front(int intervals) {
  intervals = std::clamp(intervals, 0, interval_count() - 1);
  controls_.erase(controls_.begin(), controls_.begin() + intervals);
  polys_.erase(polys_.begin(), polys_.begin() + intervals);
  s_begin_ += intervals * spacing_;
}

CurvePoint CentrelineSpline::evaluate_in(int interval, double u) const {
  return horner(polys_[static_cast<std::size_t>(interval)], u);
}

CurvePoint CentrelineSpline::evaluate(double s) const {
  const double position = (s - s_begin_) / spacing_;
  // Not a clamp of the int: NaN must not reach the cast (it propagates through u).
  const int k = position > 0.0 ? std::min(static_cast<int>(position), interval_count() - 1) : 0;
  return evaluate_in(k, s - knot(k));
}

double CentrelineSpline::turn_rate_at_knot(int k) const {
  const int interval = std::clamp(k, 0, interval_count() - 1);
  const CurvePoint p = evaluate_in(interval, (k - interval) * spacing_);
  const double speed_squared = p.dr.squaredNorm();
  if (!(speed_squared > 1e-12)) return 0.0;
  return (p.dr.x() * p.ddr.y() - p.dr.y() * p.ddr.x()) / speed_squared;
}

}  // namespace advroad
