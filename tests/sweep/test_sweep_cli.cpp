// `echorig sweep` end to end: every case equals `echorig run` on its
// exported file (trajectory byte for byte, summary values as in results.csv);
// results do not depend on --jobs; shards merged equal the unsharded sweep;
// Ctrl-C leaves a partial result merge accepts; bad input exits 2.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "echorig/sweep/results.hpp"

using echorig::sweep::read_csv;
using echorig::sweep::Table;

namespace {

const std::string kBin = ECHORIG_BIN;
const std::string kSpecs = ECHORIG_SWEEP_SPECS;

std::string tmpdir(const std::string& tag) {
  std::string t = ::testing::TempDir() + "/echorig_sweep_" + tag + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + t + "' && mkdir -p '" + t + "'").c_str());
  return t;
}

int sh(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// summary.json's number, formatted as results.csv writes it ("" for null).
std::string num(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v.get<double>());
  std::string s(buf);
  while (s.size() > s.find('.') + 2 && s.back() == '0') s.pop_back();
  return s == "-0.0" ? "0.0" : s;
}

void expect_row_equals_run(const Table& t, size_t r, const std::string& run_dir) {
  std::ifstream in(run_dir + "/summary.json");
  ASSERT_TRUE(in) << run_dir;
  const nlohmann::json j = nlohmann::json::parse(in);
  const std::string c = t.cell(r, "case");
  EXPECT_EQ(t.cell(r, "run_success"), num(j["success"])) << c;
  EXPECT_EQ(t.cell(r, "finish_reason"), j["finish_reason"].get<std::string>()) << c;
  EXPECT_EQ(t.cell(r, "reached_target_area"), num(j["reached_target_area"])) << c;
  EXPECT_EQ(t.cell(r, "collisions"), num(j["collisions"])) << c;
  EXPECT_EQ(t.cell(r, "sim_time_s"), num(j["sim_time_s"])) << c;
  EXPECT_EQ(t.cell(r, "path_length_m"), num(j["path_length_m"])) << c;
  EXPECT_EQ(t.cell(r, "ticks"), num(j["ticks"])) << c;
  const auto& w = j["wall_distance_m"];
  EXPECT_EQ(t.cell(r, "wall_distance_samples"), num(w["samples"])) << c;
  EXPECT_EQ(t.cell(r, "wall_distance_mean_m"), num(w["mean"])) << c;
  EXPECT_EQ(t.cell(r, "wall_distance_min_m"), num(w["min"])) << c;
  EXPECT_EQ(t.cell(r, "wall_distance_max_m"), num(w["max"])) << c;
  EXPECT_EQ(t.cell(r, "wall_distance_rms_error_m"), num(w["rms_error"])) << c;
  const auto pt = [&](const char* k, size_t i) { return j[k].is_null() ? std::string() : num(j[k][i]); };
  EXPECT_EQ(t.cell(r, "hit_x_m"), pt("hit_point", 0)) << c;
  EXPECT_EQ(t.cell(r, "hit_y_m"), pt("hit_point", 1)) << c;
  EXPECT_EQ(t.cell(r, "leave_x_m"), pt("leave_point", 0)) << c;
  EXPECT_EQ(t.cell(r, "leave_y_m"), pt("leave_point", 1)) << c;
  EXPECT_EQ(t.cell(r, "final_x_m"), pt("final_position", 0)) << c;
  EXPECT_EQ(t.cell(r, "final_y_m"), pt("final_position", 1)) << c;
}

}  // namespace

TEST(SweepCli, EveryCaseEqualsEchorigRunOnItsExportedFile) {
  const std::string d = tmpdir("equiv");
  ASSERT_EQ(sh(kBin + " sweep " + kSpecs + "/equivalence.yaml --out " + d + "/s --jobs 2 "
               "--keep-trajectories --quiet"), 0);
  const Table t = read_csv(d + "/s/results.csv");
  ASSERT_EQ(t.rows.size(), 24u);
  int failing = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::string idx = t.cell(r, "index"), c = t.cell(r, "case");
    ASSERT_EQ(sh(kBin + " sweep " + kSpecs + "/equivalence.yaml --export-case " + idx + " --out " +
                 d + "/x > /dev/null"), 0);
    const int rc = sh(kBin + " run " + d + "/x/" + c + ".yaml --out " + d + "/r" + idx + " --quiet");
    EXPECT_EQ(rc, t.cell(r, "run_success") == "1" ? 0 : 1) << c;
    const std::string traj = slurp(d + "/r" + idx + "/trajectory.csv");
    EXPECT_GT(traj.size(), 100u) << c;
    EXPECT_TRUE(traj == slurp(d + "/s/trajectories/" + c + ".csv")) << c << ": trajectory differs";
    expect_row_equals_run(t, r, d + "/r" + idx);
    if (t.cell(r, "success") != "1") {
      ++failing;
      // The failure file is the exported case.
      EXPECT_EQ(slurp(d + "/s/failures/" + c + ".yaml"), slurp(d + "/x/" + c + ".yaml")) << c;
    }
  }
  EXPECT_GT(failing, 0) << "the spec should have failing cases (v2_limit 0.3, short duration)";
  sh("rm -rf '" + d + "'");
}

TEST(SweepCli, SameSpecTwiceAndAnyJobsGiveIdenticalResults) {
  const std::string d = tmpdir("det");
  const std::string spec = kSpecs + "/small.yaml";
  ASSERT_EQ(sh(kBin + " sweep " + spec + " --out " + d + "/a --jobs 1 --quiet"), 0);
  ASSERT_EQ(sh(kBin + " sweep " + spec + " --out " + d + "/b --jobs 2 --quiet"), 0);
  ASSERT_EQ(sh(kBin + " sweep " + spec + " --out " + d + "/c --jobs 3 --quiet"), 0);
  const std::string a = slurp(d + "/a/results.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 17);
  EXPECT_EQ(a, slurp(d + "/b/results.csv"));
  EXPECT_EQ(a, slurp(d + "/c/results.csv"));
  EXPECT_EQ(slurp(d + "/a/summary.json"), slurp(d + "/b/summary.json"));
  EXPECT_EQ(slurp(d + "/a/report.html"), slurp(d + "/c/report.html"));
  sh("rm -rf '" + d + "'");
}

TEST(SweepCli, ShardsMergedEqualTheUnshardedSweep) {
  const std::string d = tmpdir("shard");
  const std::string spec = kSpecs + "/small.yaml";
  ASSERT_EQ(sh(kBin + " sweep " + spec + " --out " + d + "/all --jobs 2 --quiet"), 0);
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(sh(kBin + " sweep " + spec + " --shard " + std::to_string(k) + "/3 --out " + d +
                 "/s" + std::to_string(k) + " --jobs 1 --quiet"), 0);
  // A shard alone is incomplete but valid.
  EXPECT_EQ(read_csv(d + "/s2/results.csv").rows.size(), 5u);
  ASSERT_EQ(sh(kBin + " sweep merge " + d + "/s3 " + d + "/s1 " + d + "/s2 --out " + d + "/m --quiet"), 0);
  EXPECT_EQ(slurp(d + "/all/results.csv"), slurp(d + "/m/results.csv"));
  EXPECT_EQ(slurp(d + "/all/summary.json"), slurp(d + "/m/summary.json"));
  EXPECT_EQ(slurp(d + "/all/report.html"), slurp(d + "/m/report.html"));
  // A directory of another sweep is refused.
  ASSERT_EQ(sh(kBin + " sweep " + kSpecs + "/equivalence.yaml --shard 1/24 --out " + d + "/other --quiet"), 0);
  EXPECT_EQ(sh(kBin + " sweep merge " + d + "/s1 " + d + "/other --out " + d + "/bad 2>/dev/null"), 2);
  sh("rm -rf '" + d + "'");
}

TEST(SweepCli, InterruptLeavesAPartialResultThatMergeAccepts) {
  const std::string d = tmpdir("int");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string spec = ECHORIG_SOURCE_DIR "/scenarios/sweeps/paper-seeds.yaml";
    const std::string out = d + "/p";
    ::execl(kBin.c_str(), kBin.c_str(), "sweep", spec.c_str(), "--out", out.c_str(), "--jobs", "1",
            "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The output directory appears once the spec is loaded and the signal
  // handlers are in place; then let some cases finish.
  struct stat st_dir {};
  for (int i = 0; i < 600 && ::stat((d + "/p/failures").c_str(), &st_dir) != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(pid, SIGINT);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  const Table t = read_csv(d + "/p/results.csv");
  EXPECT_LT(t.rows.size(), 1000u);
  const std::string manifest = slurp(d + "/p/sweep.json");
  EXPECT_NE(manifest.find("\"interrupted\": true"), std::string::npos) << manifest;
  ASSERT_EQ(sh(kBin + " sweep merge " + d + "/p --out " + d + "/m --quiet"), 0);
  EXPECT_EQ(slurp(d + "/p/results.csv"), slurp(d + "/m/results.csv"));
  sh("rm -rf '" + d + "'");
}

// Runs that fail are the sweep's results: exit 0, as --help says (1 is for
// a case that could not be run or an output that could not be written).
TEST(SweepCli, FailingRunsAreResultsNotErrors) {
  const std::string d = tmpdir("failing");
  {
    std::ofstream f(d + "/short.yaml");
    f << "name: short\nseeds: [1, 2]\nset:\n  sim.duration: 1\n";
  }
  ASSERT_EQ(sh(kBin + " sweep " + d + "/short.yaml --out " + d + "/o --quiet"), 0);
  const Table t = read_csv(d + "/o/results.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(sh(kBin + " sweep --help > " + d + "/help"), 0);
  EXPECT_NE(slurp(d + "/help").find("failing runs are results"), std::string::npos)
      << slurp(d + "/help");
  sh("rm -rf '" + d + "'");
}

TEST(SweepCli, BadInputExits2WithFileKeyAndLine) {
  const std::string d = tmpdir("bad");
  {
    std::ofstream f(d + "/bad.yaml");
    f << "name: bad\ngrid:\n  controller.v2_limit: [0.2, nope]\n";
  }
  EXPECT_EQ(sh(kBin + " sweep " + d + "/bad.yaml --out " + d + "/o 2> " + d + "/err"), 2);
  const std::string err = slurp(d + "/err");
  EXPECT_NE(err.find("bad.yaml: grid.controller.v2_limit[1]"), std::string::npos) << err;
  EXPECT_NE(err.find("line 3"), std::string::npos) << err;
  EXPECT_EQ(sh(kBin + " sweep " + d + "/missing.yaml 2>/dev/null"), 2);
  EXPECT_EQ(sh(kBin + " sweep " + kSpecs + "/small.yaml --shard 4/3 2>/dev/null"), 2);
  EXPECT_EQ(sh(kBin + " sweep " + kSpecs + "/small.yaml --jobs 0 2>/dev/null"), 2);
  EXPECT_EQ(sh(kBin + " sweep " + kSpecs + "/small.yaml --export-case 99 --out " + d + " 2>/dev/null"), 2);
  for (const char* bad : {"-1", "1.5", "x"}) {
    EXPECT_EQ(sh(kBin + " sweep " + kSpecs + "/small.yaml --export-case " + bad + " --out " + d +
                 " 2> " + d + "/err"),
              2)
        << bad;
    const std::string e = slurp(d + "/err");
    EXPECT_NE(e.find("expected a case index"), std::string::npos) << e;
  }
  EXPECT_EQ(sh(kBin + " sweep merge --out " + d + "/m 2>/dev/null"), 2);
  EXPECT_EQ(sh(kBin + " sweep merge " + d + " --out " + d + "/m 2>/dev/null"), 2);
  // A FIFO where sweep.json should be: refused, not opened (it would wait
  // for a writer for ever).
  sh("mkdir -p '" + d + "/fifo' && mkfifo '" + d + "/fifo/sweep.json'");
  EXPECT_EQ(sh("timeout 20 " + kBin + " sweep merge " + d + "/fifo --out " + d + "/m 2> " + d +
               "/err"),
            2);
  EXPECT_NE(slurp(d + "/err").find("not a regular file"), std::string::npos) << slurp(d + "/err");
  EXPECT_EQ(sh(kBin + " sweep --help > /dev/null"), 0);
  sh("rm -rf '" + d + "'");
}
