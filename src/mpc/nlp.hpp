#pragma once
// Ipopt adapter of the path-following OCP: a generic assembler of its pieces
// (ocp_piece.hpp; stage_pieces.hpp, terminal_pieces.hpp). The structure is derived once
// from what the pieces declare: rows stage by stage in the pieces' order, then the
// terminal pieces' rows; the Jacobian pattern in the same order; the Lagrangian
// Hessian's lower triangle as the union of the pieces' entries, ordered node by node
// (within a node first, then its coupling to the previous node), each piece's entries
// mapped to their slots once. The rows Ipopt sees are that structure minus the
// screened-out instances of optional row groups (the road rows).
//
// Hessian strategy: constant-Hessian pieces (quadratic costs) are differentiated once
// at construction and only scaled by the objective factor; the others add their
// contributions in the pieces' order (the trapezoid per node, see stage_pieces.cpp).
#include <coin/IpTNLP.hpp>

#include <memory>
#include <vector>

#include "mpc/ocp.hpp"
#include "mpc/ocp_piece.hpp"
#include "mpc/solve_data.hpp"
#include "mpc/terminal_function.hpp"

namespace advroad::mpc {

// A primal-dual point in the full variable and row order (all road rows; rows that
// Ipopt did not see have zero multipliers).
struct PrimalDual {
  std::vector<double> x, z_lower, z_upper, lambda;
  bool has_duals = false;
};

class PathFollowingNlp final : public Ipopt::TNLP {
 public:
  // The path-following stage pieces, the terminal cost and the given terminal
  // constraint pieces. network may be null unless a piece evaluates it.
  PathFollowingNlp(int N, double ts, const VehicleParams& car, const MpcWeights& weights,
                   std::vector<std::unique_ptr<OcpPiece>> terminal_constraints,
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
  // All rows (full layout, screened-out road rows included) at x, into g.
  void full_constraints(const double* x, double* g);

  // Road-row screening. The four road rows of a node far from the lane edges are not
  // active at the solution; leaving them out of what Ipopt sees is exact as long as
  // the solution satisfies them strictly (then it is a KKT point of the full problem
  // with zero multipliers for them), and makes every Ipopt iteration much cheaper
  // (measured: N = 280, 43 -> 24 ms per warm solve with no road rows at all).
  // screen_road_rows keeps the rows of nodes whose margin to the lane edge at x is
  // below `margin` (all nodes if margin <= 0); returns whether the set changed (then
  // Ipopt must rebuild its structure). activate_violated_road_rows adds the rows of
  // omitted nodes (and their neighbours) whose margin at x is below min_margin and
  // returns how many nodes it added (the solve must then be repeated). Only the road
  // group's rows are affected; every other row stays in the NLP.
  bool screen_road_rows(const double* x, double margin);
  int activate_violated_road_rows(const double* x, double min_margin);
  int active_road_nodes() const;
  // Path-limit screening (the traffic's rows, path_limit_piece.hpp): keeps the rows of
  // the nodes whose limit lies within reach from data().x0 (reachable_s) and below the
  // terminal bound on s; exact, as a row out of reach cannot be active and one beyond
  // the terminal bound is implied by it (s does not decrease along a plan). Without a
  // limit no row is in the NLP. Returns whether the set changed.
  bool screen_path_limit_rows();
  // dd-envelope's stop-line rows (envelope_stop_piece.hpp) in the NLP only where the
  // node's speed bound at the horizon's reach could meet the line; whether the rows
  // changed. Exact: a row left out is implied by the bounds.
  bool screen_envelope_stop_rows();
  int active_path_limit_nodes() const;
  // Smallest distance of a car corner to the lane edge at node (> 0: inside).
  double road_margin(const double* x, int node) const;

  // The pieces, in assembly order, and the owner of a row of the full layout.
  int num_pieces() const { return static_cast<int>(pieces_.size()); }
  const OcpPiece& piece(int p) const { return *pieces_[p].piece; }
  struct RowOwner {
    int piece = -1, instance = -1, local_row = -1;
  };
  RowOwner row_owner(int row) const;
  // Whether the row (full layout) is in what Ipopt sees.
  bool row_active(int row) const { return full_to_active_[row] >= 0; }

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
  // One piece and where its instances' rows, Jacobian entries, variables and Hessian
  // entries go (flattened per instance).
  struct Assembled {
    std::unique_ptr<OcpPiece> piece;
    int instances = 0, rows = 0, vars = 0, jac_entries = 0, hess_entries = 0;
    bool stage = true, has_cost = false, constant_hessian = false;  // the piece's, cached
    std::vector<int> first_row;  // per instance, full layout
    std::vector<int> var_index;  // global variable or -1 (data)
    std::vector<int> jac_index;  // index into the full Jacobian pattern or -1
    std::vector<int> hess_slot;  // Hessian slot or -1
    std::vector<char> active;    // per instance, pieces of an optional row group only
  };

  void add_pieces(std::vector<std::unique_ptr<OcpPiece>> pieces);
  void build_structure();
  void update_active_rows();
  PieceContext context() const;
  void full_jacobian(const double* x, double* values);
  void build_constant_hessian();
  void update_curvature(const double* x);
  double accel_limit() const;  // data_.accel_limit or the car's a_comb_max
  template <class Keep>
  bool set_group(const char* group, const Keep& keep);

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

  std::vector<Assembled> pieces_;
  std::vector<Ipopt::Index> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  std::vector<double> constant_hessian_;  // objective-factor-1 contribution of quadratic costs
  std::vector<CurvatureSample> curvature_;  // per node, at node_s_
  std::vector<double> node_s_;
  bool curvature_valid_ = false;
  std::vector<double> scratch_xl_, scratch_xu_, scratch_gl_, scratch_gu_, scratch_g_, scratch_lambda_, scratch_jac_;
  std::vector<double> scratch_piece_;  // one piece's Jacobian values or cost gradients, all instances
  std::vector<double> scratch_costs_;  // per piece, its instances' costs
  // The rows Ipopt sees (full-layout indices, in order) and the inverse map; the
  // Jacobian entries it sees.
  std::vector<int> active_rows_, full_to_active_, active_jac_;
};

}  // namespace advroad::mpc
