#include "mpc/mpc_config.hpp"

#include <coin/IpIpoptApplication.hpp>

#include <cmath>
#include <sstream>

#include "model/config.hpp"
#include "model/data_dir.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"
#include "safeset/discriminating_domain.hpp"
#include "mpc/terminal_set.hpp"

namespace advroad {

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Ipopt's value of a numeric option: the configured one, else Ipopt's default.
double ipopt_number(const std::vector<std::pair<std::string, std::string>>& options, const std::string& name) {
  for (auto it = options.rbegin(); it != options.rend(); ++it)
    if (it->first == name) return std::stod(it->second);
  // The factory hands over ownership: held by a SmartPtr, or the application leaks.
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  return app->RegOptions()->GetOption(name)->DefaultNumber();
}

// [m] the longest path coordinate s a route is planned for: the scale of the bounds on s.
constexpr double kLongestPathM = 1e5;

// A point Ipopt calls optimal or acceptable is used only if it also passes the
// controller's feasibility check (mpc.feasibility_tol); a constraint tolerance above it
// lets Ipopt stop at points that check refuses, each one a fallback step.
void check_ipopt_feasibility(const MpcConfig& c, const std::string& origin) {
  for (const char* name : {"constr_viol_tol", "acceptable_constr_viol_tol"}) {
    const double tol = ipopt_number(c.ipopt_options, name);
    if (!(tol <= c.feasibility_tol)) {
      std::ostringstream msg;
      msg << origin << ": mpc.ipopt." << name << " = " << tol << " must be <= mpc.feasibility_tol ("
          << c.feasibility_tol << "): the controller refuses such points";
      throw InputError(msg.str());
    }
  }
  // Ipopt relaxes every bound by bound_relax_factor times its magnitude (Ipopt 3.11
  // does not cap that at constr_viol_tol), and moves the final point back inside the
  // variables' bounds, off the dynamics rows by as much. The bounds on s are path
  // coordinates: at the default 1e-8 a stop 1.2 km along the route is 1.2e-5 m, above
  // the check, and every solve that ends on it is refused.
  const double relax = ipopt_number(c.ipopt_options, "bound_relax_factor");
  if (!(relax * kLongestPathM <= c.feasibility_tol)) {
    std::ostringstream msg;
    msg << origin << ": mpc.ipopt.bound_relax_factor = " << relax << " must be <= mpc.feasibility_tol / "
        << kLongestPathM << " m (" << c.feasibility_tol / kLongestPathM
        << "): Ipopt relaxes a bound on s by that factor times s, and the controller refuses such points";
    throw InputError(msg.str());
  }
}

}  // namespace

std::vector<std::string> terminal_names() { return mpc::registered_terminal_sets(); }

TerminalVariant parse_terminal(const std::string& name) {
  if (const std::string* registered = mpc::find_terminal_set(name)) return TerminalVariant{*registered};
  throw InputError("unknown terminal constraint '" + name + "' (valid: " + join(terminal_names()) + ")");
}

std::string terminal_name(TerminalVariant variant) { return std::string(variant.name); }

LinearSolver parse_linear_solver(const std::string& name) {
  if (name == "ldlt") return LinearSolver::ldlt;
  if (name == "mumps") return LinearSolver::mumps;
  throw InputError("unknown linear solver '" + name + "' (valid: ldlt, mumps)");
}

std::string linear_solver_name(LinearSolver solver) { return solver == LinearSolver::ldlt ? "ldlt" : "mumps"; }

VehicleParams planning_car(const VehicleParams& car, const MpcConfig& config) {
  VehicleParams plan_car = car;
  plan_car.a_comb_max = car.a_comb_max * config.planning_accel_fraction;
  return plan_car;
}

int MpcConfig::horizon_steps() const { return static_cast<int>(std::lround(horizon_s / ts)); }

// Receding-horizon defaults; config/mpc.yaml documents each with measurements.
std::vector<std::pair<std::string, std::string>> MpcConfig::default_ipopt_options() {
  return {{"print_level", "0"},
          {"sb", "yes"},
          {"mumps_permuting_scaling", "0"},
          {"mumps_scaling", "0"},
          {"mumps_pivot_order", "2"},
          {"mumps_mem_percent", "100"},
          {"tol", "1e-5"},
          {"constr_viol_tol", "1e-8"},
          {"acceptable_constr_viol_tol", "1e-6"},
          {"bound_relax_factor", "0"},
          {"acceptable_tol", "1e-4"},
          {"acceptable_iter", "5"},
          {"max_iter", "100"},
          {"min_refinement_steps", "0"},
          {"mu_strategy", "monotone"},
          {"warm_start_bound_push", "1e-6"},
          {"warm_start_bound_frac", "1e-6"},
          {"warm_start_slack_bound_push", "1e-6"},
          {"warm_start_slack_bound_frac", "1e-6"},
          {"warm_start_mult_bound_push", "1e-6"},
          {"mu_init", "1e-6"}};
}

void validate(const MpcConfig& c, const std::string& origin) {
  auto fail = [&](const std::string& field, double value, const std::string& rule) {
    std::ostringstream msg;
    msg << origin << ": mpc." << field << " = " << value << " " << rule;
    throw InputError(msg.str());
  };
  if (!(c.ts > 0) || !std::isfinite(c.ts)) fail("ts", c.ts, "must be > 0");
  if (!(c.horizon_s > 0) || !std::isfinite(c.horizon_s)) fail("horizon_s", c.horizon_s, "must be > 0");
  if (c.horizon_steps() < 1) fail("horizon_s", c.horizon_s, "must be at least one step ts");
  if (std::abs(c.horizon_steps() * c.ts - c.horizon_s) > 1e-9 * c.horizon_s)
    fail("horizon_s", c.horizon_s, "must be a whole number of steps ts");
  const MpcWeights& w = c.weights;
  const std::pair<const char*, double> weights[] = {
      {"weights.q_d", w.q_d},         {"weights.q_mu", w.q_mu},         {"weights.q_lat", w.q_lat},
      {"weights.q_long", w.q_long},   {"weights.q_ddelta", w.q_ddelta}, {"weights.q_da", w.q_da},
      {"weights.q_progress", w.q_progress}, {"weights.q_d_terminal", w.q_d_terminal},
      {"weights.q_mu_terminal", w.q_mu_terminal}};
  for (const auto& [name, value] : weights)
    if (!(value >= 0)) fail(name, value, "must be >= 0");
  const double lambda = c.adaptive_kmax.lambda;
  if (!(lambda > 0 && lambda <= 1)) fail("adaptive_kmax.lambda", lambda, "must be in (0, 1]");
  if (!(c.adaptive_kmax.decay_quantum >= 0 && c.adaptive_kmax.decay_quantum < 1))
    fail("adaptive_kmax.decay_quantum", c.adaptive_kmax.decay_quantum, "must be in [0, 1)");
  if (!(c.adaptive_kmax.stop_distance_factor >= 1))
    fail("adaptive_kmax.stop_distance_factor", c.adaptive_kmax.stop_distance_factor, "must be >= 1");
  if (!(c.speed_limit_sample_step > 0)) fail("speed_limit_sample_step", c.speed_limit_sample_step, "must be > 0");
  // The steering-limit bound of SPEC section 4 for the default car and the kernel
  // grid's d_max (1.25 - W_c / 2); the terminal set checks it for the car it drives.
  const double kmax_unknown = c.envelope.kmax_unknown;
  if (!(kmax_unknown > 0)) fail("envelope.kmax_unknown", kmax_unknown, "must be > 0");
  if (kmax_unknown > dd_kmax_bound(VehicleParams{}, LaneWidths{1.25, 1.25}))
    fail("envelope.kmax_unknown", kmax_unknown,
         "is above the steering-limit bound tan(delta_max) / (L + d_max tan(delta_max)) of SPEC 4");
  if (!(c.envelope.grid_spacing_m > 0 && c.envelope.grid_spacing_m <= 1))
    fail("envelope.grid_spacing_m", c.envelope.grid_spacing_m, "must be in (0, 1]");
  if (!(c.envelope.inner_from_s >= 0 && std::isfinite(c.envelope.inner_from_s)))
    fail("envelope.inner_from_s", c.envelope.inner_from_s, "must be >= 0 (0: off)");
  if (!(c.envelope.inner_brake_from_s >= 0 && std::isfinite(c.envelope.inner_brake_from_s)))
    fail("envelope.inner_brake_from_s", c.envelope.inner_brake_from_s, "must be >= 0 (0: off)");
  if (!(c.envelope.rest_progress_penalty >= 0 && std::isfinite(c.envelope.rest_progress_penalty)))
    fail("envelope.rest_progress_penalty", c.envelope.rest_progress_penalty, "must be >= 0 (0: off)");
  if (!(c.feasibility_tol > 0)) fail("feasibility_tol", c.feasibility_tol, "must be > 0");
  if (!(c.road_screening_margin >= 0))
    fail("road_screening_margin", c.road_screening_margin, "must be >= 0 (0: keep all road rows)");
  if (c.malloc_top_pad_mb < 0 || c.malloc_top_pad_mb > 4096)
    fail("malloc_top_pad_mb", c.malloc_top_pad_mb, "must be in [0, 4096]");
  if (!(c.cold_start_mu_init > 0 && std::isfinite(c.cold_start_mu_init)))
    fail("cold_start_mu_init", c.cold_start_mu_init, "must be > 0");
  if (!(c.warm_start_insertion_max_horizon_s >= 0))
    fail("warm_start_insertion_max_horizon_s", c.warm_start_insertion_max_horizon_s, "must be >= 0");
  if (!(c.feasibility_brake_fraction > 0 && c.feasibility_brake_fraction <= 1))
    fail("feasibility_brake_fraction", c.feasibility_brake_fraction, "must be in (0, 1]");
  if (!(c.planning_accel_fraction > 0 && c.planning_accel_fraction <= 1))
    fail("planning_accel_fraction", c.planning_accel_fraction, "must be in (0, 1]");
  if (!(c.recovery_brake_fraction >= 0 && c.recovery_brake_fraction <= 1))
    fail("recovery_brake_fraction", c.recovery_brake_fraction, "must be in [0, 1]");
  if (!(c.backup.natural_frequency > 0 && c.backup.natural_frequency <= 0.2 / c.ts))
    fail("backup.natural_frequency", c.backup.natural_frequency, "must be in (0, 0.2 / ts]");
  if (!(c.backup.damping >= 0.3 && c.backup.damping <= 3))
    fail("backup.damping", c.backup.damping, "must be in [0.3, 3]");
  if (!(c.backup.min_speed > 0) || !std::isfinite(c.backup.min_speed))
    fail("backup.min_speed", c.backup.min_speed, "must be > 0");
  for (const auto& [name, value] : c.ipopt_options)
    if (name == "linear_solver")
      throw InputError(origin + ": mpc.ipopt.linear_solver = '" + value +
                       "': choose the solver with mpc.linear_solver (valid: ldlt, mumps)");
  check_ipopt_options(c.ipopt_options, origin);
  check_ipopt_feasibility(c, origin);
}

void check_ipopt_options(const std::vector<std::pair<std::string, std::string>>& options, const std::string& origin) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::RegisteredOptions> reg = app->RegOptions();
  std::vector<std::string> known;
  for (const auto& [name, option] : reg->RegisteredOptionsList()) known.push_back(name);
  for (const auto& [name, value] : options) {
    Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = reg->GetOption(name);
    if (!Ipopt::IsValid(option))
      throw InputError(origin + ": unknown Ipopt option '" + name + "' (did you mean '" + closest_name(name, known) +
                       "'?)");
    bool ok = true;
    std::istringstream in(value);
    switch (option->Type()) {
      case Ipopt::OT_Number: {
        double x;
        ok = static_cast<bool>(in >> x) && in.eof() && option->IsValidNumberSetting(x);
        break;
      }
      case Ipopt::OT_Integer: {
        long x;
        ok = static_cast<bool>(in >> x) && in.eof() && option->IsValidIntegerSetting(static_cast<Ipopt::Index>(x));
        break;
      }
      case Ipopt::OT_String:
        ok = option->IsValidStringSetting(value);
        break;
      default:
        ok = false;
    }
    if (!ok) throw InputError(origin + ": Ipopt option '" + name + "' does not accept the value '" + value + "'");
  }
}

MpcConfig load_mpc_config(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  FieldReader top(root, path);
  top.section("mpc");
  top.reject_unknown();
  const YAML::Node mpc = root["mpc"];
  MpcConfig c;
  std::string terminal = terminal_name(c.terminal);
  std::string linear_solver = linear_solver_name(c.linear_solver);
  FieldReader(mpc, path + ": mpc")
      .number("horizon_s", c.horizon_s)
      .number("ts", c.ts)
      .text("terminal", terminal)
      .text("linear_solver", linear_solver)
      .boolean("terminal_speed_from_limits", c.terminal_speed_from_limits)
      .number("speed_limit_sample_step", c.speed_limit_sample_step)
      .number("feasibility_tol", c.feasibility_tol)
      .number("feasibility_brake_fraction", c.feasibility_brake_fraction)
      .number("planning_accel_fraction", c.planning_accel_fraction)
      .number("recovery_brake_fraction", c.recovery_brake_fraction)
      .number("warm_start_insertion_max_horizon_s", c.warm_start_insertion_max_horizon_s)
      .number("cold_start_mu_init", c.cold_start_mu_init)
      .integer("malloc_top_pad_mb", c.malloc_top_pad_mb)
      .number("road_screening_margin", c.road_screening_margin)
      .section("weights")
      .section("adaptive_kmax")
      .section("nndk")
      .section("envelope")
      .section("backup")
      .section("ipopt")
      .reject_unknown();
  try {
    c.terminal = parse_terminal(terminal);
  } catch (const InputError& e) {
    throw InputError(path + ": mpc.terminal: " + e.what());
  }
  try {
    c.linear_solver = parse_linear_solver(linear_solver);
  } catch (const InputError& e) {
    throw InputError(path + ": mpc.linear_solver: " + e.what());
  }
  MpcWeights& w = c.weights;
  FieldReader(mpc["weights"], path + ": mpc.weights")
      .number("q_d", w.q_d)
      .number("q_mu", w.q_mu)
      .number("q_lat", w.q_lat)
      .number("q_long", w.q_long)
      .number("q_ddelta", w.q_ddelta)
      .number("q_da", w.q_da)
      .number("q_progress", w.q_progress)
      .number("q_d_terminal", w.q_d_terminal)
      .number("q_mu_terminal", w.q_mu_terminal)
      .reject_unknown();
  std::string smoothing = c.adaptive_kmax.smoothing == KmaxSmoothing::one_sided ? "one-sided" : "paper";
  FieldReader(mpc["adaptive_kmax"], path + ": mpc.adaptive_kmax")
      .number("lambda", c.adaptive_kmax.lambda)
      .number("stop_distance_factor", c.adaptive_kmax.stop_distance_factor)
      .text("smoothing", smoothing)
      .number("decay_quantum", c.adaptive_kmax.decay_quantum)
      .reject_unknown();
  if (smoothing == "one-sided")
    c.adaptive_kmax.smoothing = KmaxSmoothing::one_sided;
  else if (smoothing == "paper")
    c.adaptive_kmax.smoothing = KmaxSmoothing::paper;
  else
    throw InputError(path + ": mpc.adaptive_kmax.smoothing '" + smoothing + "' (valid: one-sided, paper)");
  FieldReader(mpc["nndk"], path + ": mpc.nndk")
      .text("network_file", c.nndk.network_file)
      .reject_unknown();
  std::string beyond = c.envelope.beyond_known == BeyondKnown::adversarial_road ? "adversarial-road" : "stop";
  FieldReader(mpc["envelope"], path + ": mpc.envelope")
      .text("beyond_known", beyond)
      .number("kmax_unknown", c.envelope.kmax_unknown)
      .number("grid_spacing_m", c.envelope.grid_spacing_m)
      .boolean("inner_stop_line", c.envelope.inner_stop_line)
      .number("inner_from_s", c.envelope.inner_from_s)
      .number("inner_brake_from_s", c.envelope.inner_brake_from_s)
      .number("rest_progress_penalty", c.envelope.rest_progress_penalty)
      .reject_unknown();
  FieldReader(mpc["backup"], path + ": mpc.backup")
      .number("natural_frequency", c.backup.natural_frequency)
      .number("damping", c.backup.damping)
      .number("min_speed", c.backup.min_speed)
      .reject_unknown();
  if (beyond == "stop")
    c.envelope.beyond_known = BeyondKnown::stop;
  else if (beyond == "adversarial-road")
    c.envelope.beyond_known = BeyondKnown::adversarial_road;
  else
    throw InputError(path + ": mpc.envelope.beyond_known '" + beyond + "' (valid: stop, adversarial-road)");
  const YAML::Node ipopt = mpc["ipopt"];
  if (ipopt.IsDefined() && !ipopt.IsNull()) {
    if (!ipopt.IsMap()) throw InputError(path + ": mpc.ipopt must be a mapping of option: value");
    for (const auto& kv : ipopt) {
      const std::string name = kv.first.Scalar();
      if (!kv.second.IsScalar()) throw InputError(path + ": mpc.ipopt." + name + " must be a scalar");
      const std::string value = kv.second.Scalar();
      bool replaced = false;
      for (auto& [n, v] : c.ipopt_options)
        if (n == name) v = value, replaced = true;
      if (!replaced) c.ipopt_options.emplace_back(name, value);
    }
  }
  validate(c, path);
  return c;
}

std::string default_mpc_file() { return default_data_file("config/mpc.yaml"); }

}  // namespace advroad
