#pragma once
// One piece of the optimal control problem as data (acados-style): the variables it
// reads, its cost term and rows with their bounds, and their derivatives. The generic
// assembler (nlp.hpp) builds the NLP's sparsity and values from a list of pieces; a
// new stage constraint or terminal set is one new piece and its registration.
//
// A piece has instances: a stage piece one per stage k = 0..N (its variables are
// relative to node k: node offset 0 is x_k, u_k; 1 is x_{k+1}; -1 is u_{k-1}, which at
// k = 0 is the last applied input, data rather than a variable); a terminal piece one,
// at node N+1. Most pieces derive from SmoothPiece (one templated function, exact
// derivatives by AutoDiff); pieces with structure worth exploiting (the trapezoid
// dynamics) implement the derivative functions themselves.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "mpc/autodiff.hpp"
#include "mpc/ocp.hpp"
#include "mpc/solve_data.hpp"
#include "mpc/terminal_function.hpp"

namespace advroad::mpc {

// Beyond Ipopt's nlp_{lower,upper}_bound_inf: an absent bound.
constexpr double kInfBound = 2e19;

// A variable a piece reads: node offset from the instance's node, local index (kS..kA).
struct VarRef {
  int node = 0;
  int local = 0;
};

// What pieces read besides x during one evaluation.
struct PieceContext {
  const OcpLayout* layout = nullptr;
  const SolveData* data = nullptr;
  const VehicleParams* car = nullptr;  // the car the NLP plans with
  const MpcWeights* weights = nullptr;
  double ts = 0.0;
  const CurvatureSample* curvature = nullptr;  // per node, sampled at node_s
  const double* node_s = nullptr;
  double accel_limit = 0.0;  // radius of U(v) and a_max of Z_DD in this solve
  const SmoothTerminalFunction* network = nullptr;
};

// Where a piece's Hessian contributions go: (instance, entry of hessian_entries()).
class HessianSink {
 public:
  HessianSink(const int* slots, int entries, double* values) : slots_(slots), entries_(entries), values_(values) {}
  void add(int instance, int entry, double value) const {
    const int slot = slots_[instance * entries_ + entry];
    if (slot >= 0) values_[slot] += value;
  }

 private:
  const int* slots_;
  int entries_;
  double* values_;
};

// The multipliers of one piece's rows, per instance.
class RowMultipliers {
 public:
  RowMultipliers(const double* lambda, const int* first_row) : lambda_(lambda), first_row_(first_row) {}
  const double* of(int instance) const { return lambda_ + first_row_[instance]; }

 private:
  const double* lambda_;
  const int* first_row_;
};

class OcpPiece {
 public:
  virtual ~OcpPiece() = default;
  virtual const char* name() const = 0;
  virtual PieceKind kind() const { return PieceKind::stage; }
  // Rows of one instance, and the optional row group they belong to ("" = always in the
  // NLP). Rows of a named group may be screened out per instance by the assembler.
  virtual int rows() const { return 0; }
  virtual const char* row_group() const { return ""; }
  virtual bool has_cost() const { return false; }
  // The Hessian does not depend on x (quadratic cost, no rows): evaluated once.
  virtual bool constant_hessian() const { return false; }

  // Structure: the variables one instance reads; its Jacobian entries (row, index into
  // variables()) and lower-triangle Hessian entries (i >= j, indices into variables()),
  // in the order the value functions write them.
  virtual std::vector<VarRef> variables() const = 0;
  virtual std::vector<std::pair<int, int>> jacobian_entries() const = 0;
  virtual std::vector<std::pair<int, int>> hessian_entries() const = 0;

  // Values. `row_lower/upper`, `g`, `jacobian` point to this instance's rows/entries.
  virtual void bounds(const PieceContext&, int /*instance*/, double* /*row_lower*/, double* /*row_upper*/) const {}
  virtual double cost(const PieceContext&, int /*instance*/, const double* /*x*/) const { return 0.0; }
  virtual void cost_gradient(const PieceContext&, int /*instance*/, const double* /*x*/, double* /*grad*/) const {}
  virtual void residuals(const PieceContext&, int /*instance*/, const double* /*x*/, double* /*g*/) const {}
  virtual void jacobian(const PieceContext&, int /*instance*/, const double* /*x*/, double* /*values*/) const {}
  // The same for all instances at once, as the assembler calls them (one virtual call
  // per piece and evaluation instead of one per instance): `costs` gets one value per
  // instance, `gradients` variables() and `values` jacobian_entries() per instance,
  // instance after instance; the residuals of instance i go to g + first_row[i].
  virtual void all_costs(const PieceContext& ctx, const double* x, double* costs) const {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i) costs[i] = cost(ctx, i, x);
  }
  virtual void all_cost_gradients(const PieceContext& ctx, const double* x, int vars, double* gradients) const {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i) cost_gradient(ctx, i, x, gradients + i * vars);
  }
  virtual void all_residuals(const PieceContext& ctx, const double* x, const int* first_row, double* g) const {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i) residuals(ctx, i, x, g + first_row[i]);
  }
  virtual void all_jacobians(const PieceContext& ctx, const double* x, int entries, double* values) const {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i) jacobian(ctx, i, x, values + i * entries);
  }
  // Adds obj_factor * cost + lambda^T rows to the Hessian, for every instance with
  // active[instance] (null: all).
  virtual void add_hessian(const PieceContext& ctx, const double* x, double obj_factor, const RowMultipliers& lambda,
                           const char* active, const HessianSink& sink) const = 0;

  // The instance's node: k for a stage piece, N+1 for a terminal piece.
  int base_node(const PieceContext& ctx, int instance) const {
    return kind() == PieceKind::terminal ? ctx.layout->N + 1 : instance;
  }
};

// A piece written once as templated functions of its NV variables; exact derivatives
// by AutoDiff (autodiff.hpp). Derived provides
//   static constexpr std::array<VarRef, NV> kVariables;
//   template <class T> T cost_of(const PieceContext&, int instance, const std::array<T, NV>&) const;
//       (when has_cost())
//   template <class T> std::array<T, NR> residuals_of(const PieceContext&, int instance,
//       const std::array<T, NV>&) const;   (when NR > 0)
//   static constexpr std::array<std::pair<int, int>, NH> kHessianEntries;
// The Jacobian is dense over the variables, row-major.
template <class Derived, int NV, int NR>
class SmoothPiece : public OcpPiece {
 public:
  int rows() const override { return NR; }
  bool has_cost() const override { return Derived::kHasCost; }
  std::vector<VarRef> variables() const override {
    return {Derived::kVariables.begin(), Derived::kVariables.end()};
  }
  std::vector<std::pair<int, int>> jacobian_entries() const override {
    std::vector<std::pair<int, int>> entries;
    for (int r = 0; r < NR; ++r)
      for (int i = 0; i < NV; ++i) entries.push_back({r, i});
    return entries;
  }
  std::vector<std::pair<int, int>> hessian_entries() const override {
    return {Derived::kHessianEntries.begin(), Derived::kHessianEntries.end()};
  }

  std::array<double, NV> gather(const PieceContext& ctx, int instance, const double* x) const {
    const int base = base_node(ctx, instance);
    std::array<double, NV> y;
    for (int i = 0; i < NV; ++i) {
      const VarRef& ref = Derived::kVariables[i];
      const int node = base + ref.node;
      y[i] = node >= 0 ? x[ctx.layout->var(node, ref.local)]
                       : (ref.local == kDelta ? ctx.data->u_prev.delta : ctx.data->u_prev.a);
    }
    return y;
  }

  double cost(const PieceContext& ctx, int instance, const double* x) const override {
    if constexpr (requires_cost()) {
      return self().cost_of(ctx, instance, gather(ctx, instance, x));
    } else {
      return 0.0;
    }
  }
  void cost_gradient(const PieceContext& ctx, int instance, const double* x, double* grad) const override {
    if constexpr (requires_cost()) {
      Gradient<NV> g;
      value_and_gradient<NV>([&](const auto& y) { return self().cost_of(ctx, instance, y); },
                             gather(ctx, instance, x), g);
      for (int i = 0; i < NV; ++i) grad[i] = g(i);
    }
  }
  void residuals(const PieceContext& ctx, int instance, const double* x, double* g) const override {
    if constexpr (NR > 0) {
      const std::array<double, NR> r = self().residuals_of(ctx, instance, gather(ctx, instance, x));
      for (int q = 0; q < NR; ++q) g[q] = r[q];
    }
  }
  void jacobian(const PieceContext& ctx, int instance, const double* x, double* values) const override {
    if constexpr (NR == 1) {
      Gradient<NV> g;
      value_and_gradient<NV>([&](const auto& y) { return self().residuals_of(ctx, instance, y)[0]; },
                             gather(ctx, instance, x), g);
      for (int i = 0; i < NV; ++i) values[i] = g(i);
    } else if constexpr (NR > 1) {
      std::array<double, NR> r;
      Eigen::Matrix<double, NR, NV> J;
      value_and_jacobian<NV, NR>([&](const auto& y) { return self().residuals_of(ctx, instance, y); },
                                 gather(ctx, instance, x), r, J);
      for (int q = 0; q < NR; ++q)
        for (int i = 0; i < NV; ++i) values[q * NV + i] = J(q, i);
    }
  }

  // The batched forms call the functions above directly (not virtually), so that they
  // are inlined into the loop over the instances.
  void all_costs(const PieceContext& ctx, const double* x, double* costs) const override {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i) costs[i] = SmoothPiece::cost(ctx, i, x);
  }
  void all_cost_gradients(const PieceContext& ctx, const double* x, int, double* gradients) const override {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i)
      SmoothPiece::cost_gradient(ctx, i, x, gradients + i * NV);
  }
  void all_residuals(const PieceContext& ctx, const double* x, const int* first_row, double* g) const override {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i) SmoothPiece::residuals(ctx, i, x, g + first_row[i]);
  }
  void all_jacobians(const PieceContext& ctx, const double* x, int, double* values) const override {
    for (int i = 0, n = ctx.layout->instances(kind()); i < n; ++i)
      SmoothPiece::jacobian(ctx, i, x, values + i * NR * NV);
  }

  // Hessian of obj_factor * cost + sum_r lambda_r g_r over the NV variables.
  void add_hessian(const PieceContext& ctx, const double* x, double obj_factor, const RowMultipliers& lambda,
                   const char* active, const HessianSink& sink) const override {
    const int instances = ctx.layout->instances(kind());
    for (int instance = 0; instance < instances; ++instance) {
      if (active && !active[instance]) continue;
      const double* lam = NR > 0 ? lambda.of(instance) : nullptr;
      HessianMatrix<NV> H;
      hessian<NV>(
          [&](const auto& y) -> ScalarOf<decltype(y)> {
            using T = ScalarOf<decltype(y)>;
            if constexpr (requires_cost() && NR > 0) {
              const std::array<T, NR> r = self().residuals_of(ctx, instance, y);
              T sum = obj_factor * self().cost_of(ctx, instance, y) + lam[0] * r[0];
              for (int q = 1; q < NR; ++q) sum = sum + lam[q] * r[q];
              return sum;
            } else if constexpr (requires_cost()) {
              return obj_factor * self().cost_of(ctx, instance, y);
            } else {
              const std::array<T, NR> r = self().residuals_of(ctx, instance, y);
              T sum = lam[0] * r[0];
              for (int q = 1; q < NR; ++q) sum = sum + lam[q] * r[q];
              return sum;
            }
          },
          gather(ctx, instance, x), H);
      for (std::size_t e = 0; e < Derived::kHessianEntries.size(); ++e)
        sink.add(instance, static_cast<int>(e), H(Derived::kHessianEntries[e].first, Derived::kHessianEntries[e].second));
    }
  }

 private:
  static constexpr bool requires_cost() { return Derived::kHasCost; }
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace advroad::mpc
