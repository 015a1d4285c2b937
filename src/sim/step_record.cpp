#include "sim/step_record.hpp"

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "model/error.hpp"

namespace advroad {

namespace {

constexpr const char* kHeader =
    "t,s,d,mu,v,delta,a,a_lat,a_long,kappa,kmax_used,kmax_ahead,speed_limit,lane_left,lane_right,"
    "edge_margin,solve_time_s,iterations,status,fallback,x,y,yaw,lane_id";

Fallback parse_fallback(const std::string& name) {
  if (name == "shifted-plan") return Fallback::shifted_plan;
  if (name == "failsafe") return Fallback::failsafe;
  return Fallback::none;
}

}  // namespace

std::vector<StepRecord> read_log_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) throw InputError(path + ": not an advroad log (unexpected header)");
  std::vector<StepRecord> records;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) f.push_back(cell);
    if (line.back() == ',') f.emplace_back();
    if (f.size() != 24) throw InputError(path + ":" + std::to_string(number) + ": expected 24 fields, got " + std::to_string(f.size()));
    try {
      StepRecord r;
      double* numbers[] = {&r.t, &r.s, &r.d, &r.mu, &r.v, &r.delta, &r.a, &r.a_lat, &r.a_long, &r.kappa, &r.kmax_used,
                           &r.kmax_ahead, &r.speed_limit, &r.lane_left, &r.lane_right, &r.edge_margin, &r.solve_time_s};
      for (std::size_t i = 0; i < std::size(numbers); ++i) *numbers[i] = std::stod(f[i]);
      r.iterations = std::stoi(f[17]);
      r.status = f[18];
      r.fallback = parse_fallback(f[19]);
      r.x = std::stod(f[20]);
      r.y = std::stod(f[21]);
      r.yaw = std::stod(f[22]);
      r.lane_id = f[23];
      records.push_back(std::move(r));
    } catch (const std::logic_error&) {
      throw InputError(path + ":" + std::to_string(number) + ": malformed number");
    }
  }
  return records;
}

void write_log_csv(const std::string& path, const std::vector<StepRecord>& records) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!file) throw InputError(path + ": cannot be written");
  std::FILE* f = file.get();
  std::fprintf(f, "%s\n", kHeader);
  for (const StepRecord& r : records) {
    std::fprintf(f, "%.3f,%.4f,%.5f,%.6f,%.4f,%.6f,%.5f,%.5f,%.5f,%.7g,%.7g,%.7g,%.3f,%.3f,%.3f,%.5f,%.6f,%d,%s,%s,%.4f,%.4f,%.6f,%s\n",
                 r.t, r.s, r.d, r.mu, r.v, r.delta, r.a, r.a_lat, r.a_long, r.kappa, r.kmax_used, r.kmax_ahead, r.speed_limit,
                 r.lane_left, r.lane_right, r.edge_margin, r.solve_time_s, r.iterations, r.status.c_str(),
                 fallback_name(r.fallback).c_str(), r.x, r.y, r.yaw, r.lane_id.c_str());
  }
  if (std::ferror(f)) throw InputError(path + ": write failed");
}

}  // namespace advroad
