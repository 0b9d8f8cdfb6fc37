// The command line of every DDS process and what it says about the run:
// options with checked ranges, the run identity, the participant's
// configuration, exit codes.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds/participant.h"
#include "engine/cmdline/run_options.h"
#include "engine/outputs/summary.h"
#include "engine/scenario/scenario_loader.h"

namespace swarm::runtime {

// Exit codes: engine/cmdline/run_options.h (0 ok, 1 failure, 2 bad input, 3 degraded,
// 128 + N stopped by signal N).
using engine::kExitBadInput;
using engine::kExitDegraded;
using engine::kExitOk;
using engine::kExitRuntime;

struct BadUsage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// What a process announces on swarm/status, and what must agree between the
// processes of one run.
struct Identity {
  std::string run_id;         // --run-id / $SWARM_RUN_ID; also the DDS partition
  std::string scenario_hash;  // FNV-1a 64 of the scenario file (engine::LoadedScenario::hash)
  std::string scenario_file;  // its file name, for messages
  std::string version;        // SWARM_VERSION
  std::string layout_hash;    // runtime::Layout::Hash() of --layout: the agent groups
  std::string layout;         // its canonical text, for messages
  // The status ids of the agent processes (the groups' names, Layout::Name):
  // with DDS-Security, whose status topics to read (runtime::StatusHub).
  std::vector<uint32_t> agent_status_ids;
};

// A run id: 1..64 characters of [A-Za-z0-9._-]. Throws BadUsage.
std::string CheckRunId(const std::string& opt, const std::string& id);
// The DDS partition of run `run_id`: every entity of a run's processes is in it.
std::string RunPartition(const std::string& run_id);

// Lockstep: the plant knows which vehicles a stalled step waits on, and
// says so when the step timeout passes (PlantApp::MissingCommands). The
// processes that wait on it (leader, agents, monitor) give it this much
// longer, so that the cause, not "no clock from the plant", ends the run.
inline constexpr double kPlantSpeaksFirst_s = 1.0;

struct Options {
  std::string scenario;
  std::string run_id;              // --run-id, else $SWARM_RUN_ID; required
  uint32_t domain = 0;             // --domain, else $SWARM_DDS_DOMAIN, else 0
  std::string profile;             // --profile, else $SWARM_DDS_PROFILE, else loopback
  std::string security;            // --security DIR, else $SWARM_DDS_SECURITY, else none
  double startup_timeout_s = 60.0; // waiting for the other processes (engine::ParseTimeout)
  double step_timeout_s = 10.0;    // lockstep: no progress for this long is a failure (engine::ParseTimeout)
  double realtime_factor = 0.0;    // 0: lockstep; F > 0: paced at F x real time (engine::ParseRealtimeFactor)
  bool allow_degraded = false;     // monitor: exit 0 (not kExitDegraded) on a degraded run
  std::vector<uint32_t> ids;       // agent: the vehicle ids of --id LIST ("3", "1-5", "1,4,7-9")
  std::string layout;              // --layout SPEC: the agent processes' groups (runtime/layout.h)
  std::string out;                 // monitor: run folder
  long inject_nan_step = -1;       // agent, for tests: send a NaN command at this step
  uint32_t inject_nan_id = 0;      // ...from this vehicle only (0: every agent of the process)
  bool with_monitor = true;        // plant/agents wait for the monitor
  bool fatal_loss = false;         // real time: a lost agent ends the run (docs/network.md)
  std::string follow_topic;        // leader: forward a real vehicle's VehicleState topic
  engine::SummaryOptions summary;  // monitor: --steady-from, --tail-from, --band
};

// Lockstep: how long the leader, the agents and the monitor wait without
// progress before they fail (the step timeout plus kPlantSpeaksFirst_s).
inline double WaiterStepTimeout_s(const Options& o) { return o.step_timeout_s + kPlantSpeaksFirst_s; }

// The checks of engine/cmdline/run_options.h, throwing BadUsage.
// --realtime's value: a number in [kRealtimeMin, kRealtimeMax]; throws BadUsage.
double ParseRealtimeFactor(const std::string& opt, const std::string& v);
// A timeout in [kTimeoutMin_s, kTimeoutMax_s]; throws BadUsage.
double ParseTimeout(const std::string& opt, const std::string& v);
// A DDS domain id, 0..232; throws BadUsage.
uint32_t ParseDomain(const std::string& opt, const std::string& v);

// "3", "1-5", "1,4,7-9": ascending order, no repeats; throws BadUsage.
std::vector<uint32_t> ParseIdList(const std::string& opt, const std::string& v);

// Parses argv (CLI11: engine/cmdline/command_line.h). --help prints the generated
// help (name, about, the options) and exits 0; bad usage throws BadUsage.
// wants_id: the agent's --id and test hook; wants_out: the monitor's --out,
// --allow-degraded and summary windows.
Options ParseOptions(int argc, char** argv, const std::string& name, const std::string& about, bool wants_id,
                     bool wants_out);

// Domain, profile, name, the run's partition (RunPartition(o.run_id)) and,
// with a key folder, the DDS-Security identity (runtime/security_grants.h).
dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name,
                                             const std::string& identity);

// The identity a process of run `o` announces for scenario `s`.
Identity MakeIdentity(const engine::LoadedScenario& s, const Options& o);

inline std::chrono::milliseconds Ms(double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000.0)); }

// Real time (docs/network.md): the plant counts a vehicle's agent as lost
// when no command of it has come for this long, and holds its inputs; it is
// back with its next command. 0.3 s, or 5 control periods at a slow pace.
double LossSilenceS(const Options& o, double period_s);
// An agent stops waiting for a neighbour's errors after this long without
// one: 50 ms, or 3 control periods at a slow pace.
double NeighbourSilenceS(const Options& o, double period_s);
// Real time: how long ago, in wall seconds, the plant's last step (`last_step`)
// was due by the clock, for a process that heard the plant's first state
// (of step `first_step`) `since_first_s` ago; negative while the run is
// still on. The plant paces its steps by the wall clock whoever lags, so
// past that the run is over, or ending (a plant that lagged may still be
// at its last steps: the caller also asks whether the others have left).
double PastTheEndS(const Options& o, double period_s, uint64_t first_step, uint64_t last_step, double since_first_s);
// How long a write may be retried (Writer::WriteReliably): in lockstep 5 s (a
// lost sample stalls the step); in real time one control period of wall
// time, at least 2 ms (a reader that died may hold a shared-memory buffer
// until it is found gone: the pace must not wait for it).
std::chrono::milliseconds WritePatience(const Options& o, double period_s);
// How often each controller's thread of an agent process of `controllers`
// looks at the others (AgentApp::Run): in real time every 50 ms (silent
// neighbours, the clock); in lockstep, where it looks only for a stall or
// another process's failure, 250 ms for a small process and longer for a
// large one, so that the process looks some 400 times a second whatever its
// size (500 controllers at 250 ms woke 2000 times a second), but above 250 ms
// at most a tenth of the stall timeout.
std::chrono::milliseconds WatchPeriod(const Options& o, size_t controllers);

}  // namespace swarm::runtime
