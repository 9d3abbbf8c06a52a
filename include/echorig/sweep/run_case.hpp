// echorig sweep: one case in-process. The World and the control core run
// the lockstep loop of echorig-sim and echorig-controller, and every message
// those programs would exchange carries the values its receiver decodes
// (wire_values.hpp: the codec's float rounding and checks; the sensor
// parts are joined by the bridge's TickAssembler) and is fed to a
// report::RunRecorder. So the summary and trajectory.csv equal
// what `echorig run` writes for the same scenario file, without processes.
// Pure: no files, no clocks, no LCM transport.
#pragma once

#include <map>

#include "echorig/report/report.hpp"
#include "echorig/scenario.hpp"

namespace echorig::sweep {

struct CaseRun {
  report::Summary summary;                  // as summary.json of `echorig run`
  std::map<int64_t, report::TickRow> rows;  // as trajectory.csv (if kept)
};

// Runs `sc` (validated by the scenario loader) to its end: target reached
// (with sim.stop_at_target) or sim.duration. Keeps the per-tick rows only
// when keep_rows. Throws std::exception only for a scenario the core refuses.
CaseRun run_case(const Scenario& sc, bool keep_rows);

}  // namespace echorig::sweep
