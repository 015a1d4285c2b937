#pragma once
// Ipopt adapter of the path-following OCP (ocp.hpp): sparse structure computed once
// (the rows Ipopt sees are that structure minus the screened-out road rows), exact
// Jacobian and Lagrangian Hessian assembled per stage from AutoDiff.
//
// Sparsity (per stage, ignoring the fixed x_0): Jacobian 37 entries (trapezoid 26,
// U(v) 3, road 8), Hessian lower triangle 16 entries per node (13 within the node,
// 3 coupling to the previous node: (v_k, delta_{k-1}) from the trapezoid and the two
// input-rate terms).
//
// Hessian strategy: the Lagrangian is a sum of small pieces; constant-Hessian pieces
// (quadratic costs) are differentiated once at construction and only scaled by the
// objective factor; the linear parts (x_{k+1} - x_k, -Ts a) contribute nothing; the
// nonlinear pieces are differentiated with nested AutoDiff over their own few
// variables: the trapezoid rates once per node over its state (s, d, mu, v) (4, both
// halves that touch the node at once) and once per half over (v, delta) (2), combined
// acceleration over (v, delta, a) (3), road over (d, mu) (2), Z_DD over (d, v) (2).
#include <coin/IpTNLP.hpp>

#include <memory>
#include <vector>

#include "mpc/ocp.hpp"
#include "mpc/terminal_function.hpp"

namespace advroad::mpc {

// What changes from one solve to the next. Speed limits and lane widths are piecewise
// constant in s (not differentiable), so they are evaluated at the warm start's
// predicted s_k and held fixed during the solve.
struct SolveData {
  PathState<double> x0{0, 0, 0, 0};
  Input<double> u_prev{0, 0};
  std::vector<double> speed_limit;  // per node
  std::vector<LaneWidths> lanes;    // per node
  TerminalMode terminal_mode = TerminalMode::none;
  double kmax = 0.0;    // Z_DD or network parameter
  double v_bar = 35.0;  // Z_DD speed cap
  double nn_cutoff = 0.25;
  // Radius of U(v) and a_max of Z_DD's speed rows in this solve [m/s^2]; 0: the car's
  // a_comb_max. The controller plans with a margin below the car's limit and uses the
  // full limit only to recover (see MpcConfig::planning_accel_fraction).
  double accel_limit = 0.0;
  const RoadView* road = nullptr;
};

// A primal-dual point in the full variable and row order (all road rows; rows that
// Ipopt did not see have zero multipliers).
struct PrimalDual {
  std::vector<double> x, z_lower, z_upper, lambda;
  bool has_duals = false;
};

class PathFollowingNlp final : public Ipopt::TNLP {
 public:
  // network may be null unless the variant is nndk-adaptive.
  PathFollowingNlp(int N, double ts, TerminalVariant variant, const VehicleParams& car, const MpcWeights& weights,
                   std::shared_ptr<const SmoothTerminalFunction> network);

  const OcpLayout& layout() const { return layout_; }
  // Mutable access invalidates the curvature cache (the road may have changed).
  SolveData& data() {
    curvature_valid_ = false;
    return data_;
  }
  const SolveData& data() const { return data_; }
  PrimalDual& start() { return start_; }
  const PrimalDual& solution() const { return solution_; }
  Ipopt::SolverReturn solver_return() const { return solver_return_; }
  double objective() const { return objective_; }
  // Largest absolute bound or constraint violation of the final point (inf if none).
  double max_violation() const { return max_violation_; }

  // Bounds for the current data, all rows (also used by the feasibility check).
  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const;
  // Largest violation of bounds and of all constraints (road rows that Ipopt does not
  // see included) at x.
  double violation(const double* x);

  // Road-row screening. The four road rows of a node far from the lane edges are not
  // active at the solution; leaving them out of what Ipopt sees is exact as long as
  // the solution satisfies them strictly (then it is a KKT point of the full problem
  // with zero multipliers for them), and makes every Ipopt iteration much cheaper
  // (measured: N = 280, 43 -> 24 ms per warm solve with no road rows at all).
  // screen_road_rows keeps the rows of nodes whose margin to the lane edge at x is
  // below `margin` (all nodes if margin <= 0); returns whether the set changed (then
  // Ipopt must rebuild its structure). activate_violated_road_rows adds the rows of
  // omitted nodes (and their neighbours) whose margin at x is below min_margin and
  // returns how many nodes it added (the solve must then be repeated).
  bool screen_road_rows(const double* x, double margin);
  int activate_violated_road_rows(const double* x, double min_margin);
  int active_road_nodes() const {
    int n = 0;
    for (std::size_t k = 1; k < road_active_.size(); ++k) n += road_active_[k];
    return n;
  }
  // Smallest distance of a car corner to the lane edge at node (> 0: inside).
  double road_margin(const double* x, int node) const;

  // Ipopt::TNLP
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  // Hessian slots (index into the values array) of the fixed lower-triangle pattern.
  int node_offset(int node) const;
  int intra_slot(int node, int i, int j) const;  // -1 where structurally zero
  int cross_v_delta_slot(int node) const;        // (v_node, delta_{node-1})
  int cross_rate_slot(int node, int input) const;  // (u_node, u_{node-1}), input kDelta/kA

  void build_structure();
  void update_active_rows();
  // All rows (full layout), whatever Ipopt sees.
  void full_constraints(const double* x, double* g);
  void full_jacobian(const double* x, double* values);
  void build_constant_hessian();
  void update_curvature(const double* x);
  HalfPoint half_point(const double* x, int node, int stage) const;
  double effective_dd_kmax() const;
  double accel_limit() const;  // data_.accel_limit or the car's a_comb_max
  double network_value(const double* terminal_node, Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) const;

  void add_node_rate_hessian(const double* x, int node, const double* lambda, double* values) const;

  OcpLayout layout_;
  double ts_;
  VehicleParams car_;
  MpcWeights weights_;
  std::shared_ptr<const SmoothTerminalFunction> network_;

  SolveData data_;
  PrimalDual start_;
  PrimalDual solution_;
  Ipopt::SolverReturn solver_return_ = Ipopt::INTERNAL_ERROR;
  double objective_ = 0.0;
  double max_violation_ = 0.0;

  std::vector<Ipopt::Index> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  std::vector<double> constant_hessian_;  // objective-factor-1 contribution of quadratic costs
  std::vector<CurvatureSample> curvature_;  // per node, at node_s_
  std::vector<double> node_s_;
  bool curvature_valid_ = false;
  std::vector<double> scratch_xl_, scratch_xu_, scratch_gl_, scratch_gu_, scratch_g_, scratch_lambda_, scratch_jac_;
  // Road screening: nodes whose road rows Ipopt sees; the rows it sees (full-layout
  // indices, in order) and the inverse map; the Jacobian entries it sees.
  std::vector<char> road_active_;
  std::vector<int> active_rows_, full_to_active_, active_jac_;
};

}  // namespace advroad::mpc
