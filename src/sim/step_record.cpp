#include "sim/step_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include "model/error.hpp"

namespace advroad {

namespace {

// The columns of log.csv, in the order written: its header names them, and a
// reader finds each by that name (not by position).
struct Column {
  const char* name;
  const char* format = nullptr;             // fmt format of a number
  double StepRecord::*number = nullptr;
  int StepRecord::*integer = nullptr;
  std::string StepRecord::*text = nullptr;  // none of the three: the fallback
  bool optional = false;                    // older logs lack it: the default stays
};

Column number(const char* name, const char* format, double StepRecord::*member) { return {name, format, member}; }
Column integer(const char* name, int StepRecord::*member) { return {name, nullptr, nullptr, member}; }
Column text(const char* name, std::string StepRecord::*member) { return {name, nullptr, nullptr, nullptr, member}; }
Column added(Column c) {
  c.optional = true;
  return c;
}

const std::vector<Column>& columns() {
  static const std::vector<Column> all = {
      number("t", "{:.3f}", &StepRecord::t),
      number("s", "{:.4f}", &StepRecord::s),
      number("d", "{:.5f}", &StepRecord::d),
      number("mu", "{:.6f}", &StepRecord::mu),
      number("v", "{:.4f}", &StepRecord::v),
      number("delta", "{:.6f}", &StepRecord::delta),
      number("a", "{:.5f}", &StepRecord::a),
      number("a_lat", "{:.5f}", &StepRecord::a_lat),
      number("a_long", "{:.5f}", &StepRecord::a_long),
      number("kappa", "{:.7g}", &StepRecord::kappa),
      number("kmax_used", "{:.7g}", &StepRecord::kmax_used),
      number("kmax_ahead", "{:.7g}", &StepRecord::kmax_ahead),
      number("speed_limit", "{:.3f}", &StepRecord::speed_limit),
      number("lane_left", "{:.3f}", &StepRecord::lane_left),
      number("lane_right", "{:.3f}", &StepRecord::lane_right),
      number("edge_margin", "{:.5f}", &StepRecord::edge_margin),
      number("solve_time_s", "{:.6f}", &StepRecord::solve_time_s),
      integer("iterations", &StepRecord::iterations),
      text("status", &StepRecord::status),
      {"fallback"},
      number("x", "{:.4f}", &StepRecord::x),
      number("y", "{:.4f}", &StepRecord::y),
      number("yaw", "{:.6f}", &StepRecord::yaw),
      text("lane_id", &StepRecord::lane_id),
      added(integer("terminal_relaxed", &StepRecord::terminal_relaxed)),
      added(number("kmax_gap", "{:.7g}", &StepRecord::kmax_gap)),
      added(text("candidate", &StepRecord::candidate)),
      added(number("candidate_violation", "{:.3g}", &StepRecord::candidate_violation)),
      added(integer("solver_failure", &StepRecord::solver_failure)),
      added(text("network_fallback", &StepRecord::network_fallback)),
      added(text("leader_id", &StepRecord::leader_id)),
      added(number("leader_gap", "{:.3f}", &StepRecord::leader_gap)),
      added(number("leader_speed", "{:.3f}", &StepRecord::leader_speed)),
      added(text("signal", &StepRecord::signal)),
      added(number("signal_dist", "{:.3f}", &StepRecord::signal_dist)),
      added(integer("cut_in", &StepRecord::cut_in)),
      added(number("ref_offset", "{:.4f}", &StepRecord::ref_offset)),
      added(number("solve_cpu_s", "{:.6f}", &StepRecord::solve_cpu_s)),
  };
  return all;
}

Fallback parse_fallback(const std::string& name) {
  // "shifted-plan": the name logs gave these steps when the fallback drove the
  // previous plan's inputs open loop.
  if (name == "plan-backup" || name == "shifted-plan") return Fallback::plan_backup;
  if (name == "failsafe") return Fallback::failsafe;
  return Fallback::none;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream fields(line);
  for (std::string cell; std::getline(fields, cell, ',');) f.push_back(cell);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

void write_field(std::string& out, const Column& c, const StepRecord& r) {
  if (c.number) fmt::format_to(std::back_inserter(out), fmt::runtime(c.format), r.*c.number);
  else if (c.integer) out += std::to_string(r.*c.integer);
  else if (c.text) out += r.*c.text;
  else out += fallback_name(r.fallback);
}

void read_field(const Column& c, const std::string& field, StepRecord& r) {
  if (c.number) r.*c.number = std::stod(field);
  else if (c.integer) r.*c.integer = std::stoi(field);
  else if (c.text) r.*c.text = field;
  else r.fallback = parse_fallback(field);
}

}  // namespace

std::vector<StepRecord> read_log_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": not an advroad log (no header)");
  const std::vector<std::string> header = split_fields(line);
  // The field of each column, found by its name in the header.
  constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  std::vector<std::size_t> field_of;
  for (const Column& c : columns()) {
    const auto it = std::find(header.begin(), header.end(), c.name);
    if (it == header.end() && !c.optional)
      throw InputError(path + ": not an advroad log: its header has no column '" + c.name + "'");
    field_of.push_back(it == header.end() ? kAbsent : static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<StepRecord> records;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_fields(line);
    if (f.size() != header.size())
      throw InputError(path + ":" + std::to_string(number) + ": expected " + std::to_string(header.size()) + " fields, got " +
                       std::to_string(f.size()));
    StepRecord r;
    for (std::size_t i = 0; i < columns().size(); ++i) {
      if (field_of[i] == kAbsent) continue;
      try {
        read_field(columns()[i], f[field_of[i]], r);
      } catch (const std::logic_error&) {
        throw InputError(path + ":" + std::to_string(number) + ": column " + columns()[i].name + ": malformed number '" +
                         f[field_of[i]] + "'");
      }
    }
    records.push_back(std::move(r));
  }
  return records;
}

void write_log_csv(const std::string& path, const std::vector<StepRecord>& records) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot be written");
  std::string line;
  for (const Column& c : columns()) {
    if (!line.empty()) line += ',';
    line += c.name;
  }
  out << line << '\n';
  for (const StepRecord& r : records) {
    line.clear();
    for (const Column& c : columns()) {
      if (&c != &columns().front()) line += ',';
      write_field(line, c, r);
    }
    out << line << '\n';
  }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace advroad
