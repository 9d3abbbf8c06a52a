// echorig-cosim: command line and program (see cosim_app.hpp).
#include "cosim_app.hpp"

#include "echorig/bridge/lcm_shell.hpp"
#include "echorig/cli.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "cosim.hpp"
#include "echorig/report/report.hpp"
#include "echorig/scenario_io.hpp"

namespace echorig::avr {
namespace {

void add_flags(CLI::App& app, CosimOptions& o, std::string& scenario, std::string& sentence) {
  app.add_option("FIRMWARE.elf", o.elf, "the robot-mode firmware (echorig-fw-robot.elf)")
      ->required();
  app.add_option("SCENARIO.yaml", scenario, "scenario file (default: the built-in paper scenario)");
  app.add_option("--out", o.out_dir, "write summary.json, trajectory.csv, trajectory.svg here");
  app.add_option("--lcm-url", o.lcm_url, "also publish the run's messages on this LCM URL");
  app.add_option("--run-id", o.run_id, "run id the published messages carry (> 0)")
      ->check(CLI::Validator(echorig::cli::check_run_id, "ID", "run id"))
      ->check(CLI::Range(int64_t{1}, INT64_MAX));
  app.add_option("--compass-sentence", sentence, "HDG|HDM|HDT: the compass's NMEA sentence (default HDG)")
      ->check(CLI::IsMember({"HDG", "HDM", "HDT"}));
  app.add_option("--compass-decimals", o.compass.decimals,
                 "decimals of the heading (default 1 = 0.1 degree)")
      ->check(CLI::Range(0, 3));
  app.add_option("--compass-baud", o.compass.baud, "compass baud rate, 8N1 (default 9600)")
      ->check(CLI::Range(300.0, 115200.0));
  app.add_flag("--quiet", o.quiet, "only errors on stderr");
}

bool mkdir_p(const std::string& dir) {
  std::string cur;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!cur.empty() && ::mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) return false;
    }
    if (i < dir.size()) cur += dir[i];
  }
  struct stat st;
  return ::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

template <typename Write>
bool write_file(const std::string& path, Write&& w) {
  std::ofstream f(path);
  w(f);
  return f.good();
}

bool write_outputs(const std::string& d, const Scenario& sc, const CoSim& cs) {
  namespace rp = echorig::report;
  const rp::Summary s = cs.summary();
  bool ok = write_file(d + "/summary.json", [&](std::ostream& f) { rp::write_summary_json(f, s); });
  ok = write_file(d + "/trajectory.csv",
                  [&](std::ostream& f) { rp::write_trajectory_csv(f, cs.recorder().rows()); }) && ok;
  ok = write_file(d + "/trajectory.svg", [&](std::ostream& f) {
         rp::write_trajectory_svg(f, sc, cs.recorder().rows(), s);
       }) && ok;
  return ok;
}

// The scenario, validated; "" or why not.
std::string load(const CosimOptions& o, Scenario& sc) {
  if (!o.scenario) {
    sc = default_scenario();
    return {};
  }
  struct stat st;
  if (::stat(o.scenario->c_str(), &st) != 0) return *o.scenario + ": no such file";
  try {
    sc = load_scenario_file(*o.scenario);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

CosimCommandLine parse_cosim_command_line(int argc, const char* const* argv) {
  CosimCommandLine r;
  CLI::App app{"The robot's own firmware in the emulated ATmega162, closed-loop against the World "
               "at pin level (deterministic, emulated time only).",
               "echorig-cosim"};
  std::string scenario, sentence = "HDG";
  add_flags(app, r.options, scenario, sentence);
  r.usage = app.help();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    r.action = CosimAction::Help;
    return r;
  } catch (const CLI::ParseError& e) {
    r.action = CosimAction::Error;
    r.error = e.what();
    return r;
  }
  if (!scenario.empty()) r.options.scenario = scenario;
  r.options.compass.type = sentence;
  if (!r.options.lcm_url.empty() && r.options.lcm_url.find("://") == std::string::npos) {
    r.action = CosimAction::Error;
    r.error = "--lcm-url: not an LCM URL: " + r.options.lcm_url;
  }
  return r;
}

int run_cosim(const CosimOptions& o) {
  Scenario sc;
  if (const std::string e = load(o, sc); !e.empty()) {
    std::fprintf(stderr, "echorig-cosim: %s\n", e.c_str());
    return 2;
  }
  if (!o.out_dir.empty() && !mkdir_p(o.out_dir)) {
    std::fprintf(stderr, "echorig-cosim: --out: cannot create directory '%s'\n", o.out_dir.c_str());
    return 2;
  }
  std::unique_ptr<lcm::LCM> lcm;
  CoSim::Options co;
  co.elf = o.elf;
  co.scenario = sc;
  co.compass = o.compass;
  co.quiet = o.quiet;
  co.run_id = o.run_id;
  if (!o.lcm_url.empty()) {
    if (const std::string why = echorig::bridge::lcm_open_problem(o.lcm_url); !why.empty()) {
      std::fprintf(stderr, "echorig-cosim: cannot open LCM URL '%s': %s\n", o.lcm_url.c_str(),
                   why.c_str());
      return 2;
    }
    lcm = std::make_unique<lcm::LCM>(o.lcm_url);
    if (!lcm->good()) {
      std::fprintf(stderr, "echorig-cosim: cannot open LCM URL '%s'\n", o.lcm_url.c_str());
      return 2;
    }
    co.publish = [&lcm](const char* ch, const std::string& b) {
      lcm->publish(ch, b.data(), static_cast<unsigned>(b.size()));
    };
  }
  std::string err;
  std::unique_ptr<CoSim> cs = CoSim::create(co, &err);
  if (!cs) {
    std::fprintf(stderr, "echorig-cosim: %s\n", err.c_str());
    return 2;
  }
  int rc = cs->run(&err);
  if (rc != 0) std::fprintf(stderr, "echorig-cosim: %s\n", err.c_str());
  if (!o.out_dir.empty() && !write_outputs(o.out_dir, sc, *cs)) {
    std::fprintf(stderr, "echorig-cosim: cannot write the outputs in %s\n", o.out_dir.c_str());
    if (rc == 0) rc = 1;
  }
  if (!o.quiet) std::fputs(report::format_summary(cs->summary()).c_str(), stdout);
  return rc;
}

}  // namespace echorig::avr
