// log.csv: written with a header, read by the header's column names (so that a
// reordered or extended log still reads, and a missing column is named).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/error.hpp"
#include "sim/metrics.hpp"
#include "sim/step_record.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

StepRecord sample(double t) {
  StepRecord r;
  r.t = t;
  r.s = 10 + t;
  r.d = -0.125;
  r.v = 12.5;
  r.kappa = 0.0123456;
  r.edge_margin = 0.4;
  r.solve_time_s = 0.012;
  r.iterations = 7;
  r.status = "Solve_Succeeded";
  r.fallback = Fallback::plan_backup;
  r.network_fallback = "narrower-lane";
  r.lane_id = "k1_0";
  r.terminal_relaxed = 1;
  r.kmax_gap = 0.0125;
  r.candidate = "road";
  r.candidate_violation = 0.0625;
  r.leader_id = "car_3";
  r.leader_gap = 12.25;
  r.leader_speed = 7.5;
  r.signal = "y";
  r.signal_dist = 31.5;
  r.cut_in = 1;
  r.ref_offset = -0.25;
  r.solve_cpu_s = 0.001875;
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

class LogCsv : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("advroad-log-csv-" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
};

TEST_F(LogCsv, RoundTripKeepsEveryColumn) {
  const fs::path log = dir / "log.csv";
  write_log_csv(log.string(), {sample(0.0), sample(0.05)});
  const std::string text = read_text(log);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t,s,d,mu,v,delta,a,a_lat,a_long,kappa,kmax_used,kmax_ahead,speed_limit,lane_left,lane_right,edge_margin,"
            "solve_time_s,iterations,status,fallback,x,y,yaw,lane_id,terminal_relaxed,kmax_gap,candidate,candidate_violation,"
            "solver_failure,network_fallback,leader_id,leader_gap,leader_speed,signal,signal_dist,cut_in,ref_offset,"
            "solve_cpu_s");
  const std::vector<StepRecord> back = read_log_csv(log.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[1].t, 0.05);
  EXPECT_DOUBLE_EQ(back[1].d, -0.125);
  EXPECT_DOUBLE_EQ(back[1].kappa, 0.0123456);
  EXPECT_DOUBLE_EQ(back[1].ref_offset, -0.25);
  EXPECT_EQ(back[1].iterations, 7);
  EXPECT_EQ(back[1].status, "Solve_Succeeded");
  EXPECT_EQ(back[1].fallback, Fallback::plan_backup);
  EXPECT_EQ(back[1].network_fallback, "narrower-lane");
  EXPECT_EQ(back[1].lane_id, "k1_0");
  EXPECT_EQ(back[1].terminal_relaxed, 1);
  EXPECT_DOUBLE_EQ(back[1].kmax_gap, 0.0125);
  EXPECT_EQ(back[1].candidate, "road");
  EXPECT_DOUBLE_EQ(back[1].candidate_violation, 0.0625);
  EXPECT_EQ(back[1].solver_failure, 0);
  EXPECT_EQ(back[1].leader_id, "car_3");
  EXPECT_DOUBLE_EQ(back[1].leader_gap, 12.25);
  EXPECT_DOUBLE_EQ(back[1].leader_speed, 7.5);
  EXPECT_EQ(back[1].signal, "y");
  EXPECT_DOUBLE_EQ(back[1].signal_dist, 31.5);
  EXPECT_EQ(back[1].cut_in, 1);
  EXPECT_DOUBLE_EQ(back[1].solve_cpu_s, 0.001875);
}

// No leader and no signal: empty ids and NaN gaps, written as "nan" and read back.
TEST_F(LogCsv, NoTrafficAheadRoundTripsAsEmptyAndNaN) {
  const fs::path log = dir / "log.csv";
  const std::vector<StepRecord> back = (write_log_csv(log.string(), {StepRecord{}}), read_log_csv(log.string()));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].leader_id, "");
  EXPECT_TRUE(std::isnan(back[0].leader_gap));
  EXPECT_TRUE(std::isnan(back[0].leader_speed));
  EXPECT_EQ(back[0].signal, "");
  EXPECT_TRUE(std::isnan(back[0].signal_dist));
  EXPECT_EQ(back[0].cut_in, 0);
}

// A log written before the guarantee's columns existed still reads, with their
// defaults (no relaxation, no candidate).
TEST_F(LogCsv, AnOlderLogWithoutTheGuaranteeColumnsReads) {
  const fs::path log = dir / "log.csv", old = dir / "old.csv";
  write_log_csv(log.string(), {sample(0.0)});
  std::ifstream in(log);
  std::ofstream out(old);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f = split(line);
    f.resize(24);  // up to lane_id
    std::string joined;
    for (const std::string& x : f) joined += (joined.empty() ? "" : ",") + x;
    out << joined << '\n';
  }
  out.close();
  const std::vector<StepRecord> back = read_log_csv(old.string());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].lane_id, "k1_0");
  EXPECT_EQ(back[0].terminal_relaxed, 0);
  EXPECT_EQ(back[0].candidate, "none");
  EXPECT_EQ(back[0].solver_failure, 0);
  EXPECT_EQ(back[0].leader_id, "");
  EXPECT_TRUE(std::isnan(back[0].leader_gap));
  EXPECT_EQ(back[0].cut_in, 0);
}

// The columns reversed and one added: the same records.
TEST_F(LogCsv, ColumnsAreFoundByName) {
  const fs::path log = dir / "log.csv", shuffled = dir / "shuffled.csv";
  write_log_csv(log.string(), {sample(0.0), sample(0.05)});
  std::ifstream in(log);
  std::ofstream out(shuffled);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f = split(line);
    std::reverse(f.begin(), f.end());
    f.push_back(f.back() == "t" ? "extra" : "1");
    std::string joined;
    for (const std::string& x : f) joined += (joined.empty() ? "" : ",") + x;
    out << joined << '\n';
  }
  out.close();
  const std::vector<StepRecord> a = read_log_csv(log.string()), b = read_log_csv(shuffled.string());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].t, b[i].t);
    EXPECT_DOUBLE_EQ(a[i].s, b[i].s);
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].fallback, b[i].fallback);
    EXPECT_EQ(a[i].lane_id, b[i].lane_id);
  }
}

TEST_F(LogCsv, AMissingColumnIsNamed) {
  const fs::path log = dir / "log.csv";
  std::ofstream(log) << "t,s,d\n0,1,2\n";
  try {
    read_log_csv(log.string());
    FAIL() << "a log without most columns was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(log.string() + ": not an advroad log: its header has no column 'mu'"), std::string::npos)
        << e.what();
  }
}

// The guarantee's counts of a run: relaxed steps, the largest kmax gap, candidate-
// infeasible steps and the solver's failures (fallbacks with a feasible candidate or
// none), disjoint from the candidate-infeasible fallbacks.
TEST(RunMetricsOfTheGuarantee, CountsEachStepOnce) {
  std::vector<StepRecord> rs(6, sample(0.0));
  for (StepRecord& r : rs) {
    r.fallback = Fallback::none;
    r.terminal_relaxed = 0;
    r.kmax_gap = 0.0;
    r.candidate = "ok";
  }
  rs[0].candidate = "none";
  rs[1].terminal_relaxed = 1;
  rs[1].kmax_gap = 0.02;
  rs[2].kmax_gap = 0.005;
  rs[3].candidate = "speed:v";                      // infeasible, solved
  rs[4].candidate = "terminal:envelope-row";        // infeasible, fell back
  rs[4].fallback = Fallback::plan_backup;
  rs[5].fallback = Fallback::plan_backup;          // feasible candidate, fell back
  rs[5].solver_failure = 1;
  const RunMetrics m = compute_metrics(rs, true);
  EXPECT_EQ(m.terminal_relaxed_steps, 1);
  EXPECT_DOUBLE_EQ(m.max_kmax_gap, 0.02);
  EXPECT_EQ(m.candidate_infeasible_steps, 2);
  EXPECT_EQ(m.solver_failure_steps, 1);
  EXPECT_EQ(m.fallback_steps, 2);
}

}  // namespace
}  // namespace advroad
