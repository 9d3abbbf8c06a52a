// `echorig sweep` and `echorig sweep merge`: flags (CLI11) and wiring.
#include "echorig/sweep/command.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "echorig/scenario_io.hpp"
#include "echorig/sweep/results.hpp"
#include "echorig/sweep/runner.hpp"
#include "echorig/sweep/spec.hpp"

namespace echorig::sweep {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

void install_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

struct Flags {
  std::string spec, out, shard = "1/1", controller = "native";
  int jobs = 0;
  int64_t export_case = -1;
  bool keep_trajectories = false, quiet = false;
  std::vector<std::string> merge_dirs;
};

const char* const kFooter =
    "\nOutputs in DIR: results.csv (one row per case), summary.json (success rate with a\n"
    "Wilson 95 % interval, per family and per value), report.html (tables, plots, the\n"
    "failing runs), sweep.json (what the directory holds, for merge), failures/<case>.yaml\n"
    "(`echorig run` reproduces it) and failures/<case>.svg.\n"
    "Scale-out: parallel echorig sweep SPEC --shard {}/8 --out out/s{} ::: 1 2 3 4 5 6 7 8\n"
    "then: echorig sweep merge out/s* --out out/all   (Slurm: scripts/slurm/sweep.sbatch)\n"
    "Exit status: 0 done (failing runs are results, not errors), 1 a case could not\n"
    "be run or an output not written, 2 bad input, 130 interrupted\n"
    "(the partial results are written and merge accepts them).\n";

// This executable, for `echorig run` children (--controller firmware).
std::string self_exe() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("echorig");
}

bool parse_shard(const std::string& s, int& k, int& n) {
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d/%d%c", &k, &n, &tail) != 2) return false;
  return n >= 1 && n <= 100000 && k >= 1 && k <= n;
}

int export_case(const SweepSpec& spec, const Flags& f) {
  const Case c = spec.make_case(f.export_case);
  ::mkdir(f.out.c_str(), 0777);
  const std::string path = f.out + "/" + case_name(spec.name(), c.index) + ".yaml";
  std::ofstream out(path, std::ios::binary);
  out << c.yaml;
  if (!out) {
    std::cerr << "echorig sweep: cannot write " << path << "\n";
    return 1;
  }
  std::cout << path << "\n";
  return 0;
}

int run(const Flags& f) {
  int k = 1, n = 1;
  if (!parse_shard(f.shard, k, n)) {
    std::cerr << "echorig sweep: --shard: expected K/N with 1 <= K <= N, got \"" << f.shard << "\"\n";
    return 2;
  }
  if (f.controller != "native" && f.controller != "firmware") {
    std::cerr << "echorig sweep: --controller: expected native or firmware, got \"" << f.controller
              << "\"\n";
    return 2;
  }
  SweepSpec spec;
  try {
    spec = SweepSpec::load(f.spec);
  } catch (const ScenarioError& e) {
    std::cerr << "echorig sweep: bad spec: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "echorig sweep: bad spec: " << f.spec << ": " << e.what() << "\n";
    return 2;
  }
  Flags g = f;
  if (g.out.empty())
    g.out = "out/" + spec.name() + (n > 1 ? "-shard" + std::to_string(k) : std::string());
  try {
    if (g.export_case >= 0) return export_case(spec, g);
  } catch (const ScenarioError& e) {
    std::cerr << "echorig sweep: " << e.what() << "\n";
    return 2;
  }
  RunnerOptions o;
  o.out_dir = g.out;
  o.jobs = g.jobs > 0 ? g.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.shard_k = k;
  o.shard_n = n;
  o.keep_trajectories = g.keep_trajectories;
  o.controller = g.controller;
  o.echorig_bin = self_exe();
  o.quiet = g.quiet;
  o.tty = ::isatty(STDERR_FILENO) == 1;
  o.stop = &g_stop;
  install_handlers();
  const RunnerResult r = run_sweep(spec, o);
  const Manifest& m = r.manifest;
  if (!g.quiet)
    std::cout << "echorig sweep: " << spec.name() << ": " << m.completed << " cases run"
              << (n > 1 ? " (shard " + g.shard + " of " + std::to_string(m.cases) + ")" : "") << ", "
              << m.completed - r.failures << " passed, " << r.failures << " failed; " << g.out
              << "/{results.csv,summary.json,report.html}\n";
  if (g_stop.load()) {
    std::cerr << "echorig sweep: interrupted: partial results written (" << m.completed << " cases)\n";
    return 130;
  }
  if (!r.io_ok) std::cerr << "echorig sweep: cannot write the outputs in " << g.out << "\n";
  return r.io_ok && r.errors == 0 ? 0 : 1;
}

int merge(const Flags& f) {
  try {
    const Manifest m = merge_dirs(f.merge_dirs, f.out);
    if (!f.quiet)
      std::cout << "echorig sweep merge: " << m.sweep << ": " << m.completed << " of " << m.cases
                << " cases" << (m.complete ? "" : " (incomplete)") << " -> " << f.out << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "echorig sweep merge: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int sweep_main(int argc, char** argv) {
  Flags f;
  CLI::App app{"echorig sweep: many runs in-process, from a sweep spec", "echorig sweep"};
  app.footer(kFooter);
  app.add_option("spec", f.spec, "sweep spec (YAML; see scenarios/sweeps/)");
  app.add_option("--out", f.out, "output directory (default out/<spec name>[-shardK])");
  app.add_option("--jobs,-j", f.jobs, "worker threads (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--shard", f.shard, "run only cases i with i % N == K - 1 (K/N, default 1/1)");
  app.add_option("--controller", f.controller,
                 "native: the control core in-process (default); firmware: each case through "
                 "`echorig run --controller firmware` (the firmware in the emulated ATmega162, "
                 "a child process per case, about 1 s each)");
  app.add_option("--export-case", f.export_case, "write case I as DIR/<case>.yaml and exit")
      ->check(CLI::Validator(
          [](const std::string& v) {
            // (CLI11's NonNegativeNumber names its range up to DBL_MAX in 300 digits.)
            return !v.empty() && v.find_first_not_of("0123456789") == std::string::npos
                       ? std::string()
                       : "expected a case index 0, 1, 2, ..., got \"" + v + "\"";
          },
          "I"));
  app.add_flag("--keep-trajectories", f.keep_trajectories,
               "also write DIR/trajectories/<case>.csv for every case");
  app.add_flag("--quiet,-q", f.quiet, "no progress, no summary line");
  CLI::App* mg = app.add_subcommand("merge", "combine shard directories into one");
  mg->add_option("dirs", f.merge_dirs, "shard output directories")->required();
  mg->add_option("--out", f.out, "merged output directory")->required();
  mg->add_flag("--quiet,-q", f.quiet, "no summary line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (mg->parsed()) return merge(f);
  if (f.spec.empty()) {
    std::cerr << "echorig sweep: no spec given\n" << app.help();
    return 2;
  }
  return run(f);
}

}  // namespace echorig::sweep
