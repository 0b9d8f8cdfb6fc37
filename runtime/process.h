// What every DDS process shares: command-line options, SIGINT/SIGTERM
// handling, the status board (swarm/status), and the top-level error mapping
// (exit 0 at the end of the scenario, 2 on bad input, 1 on a runtime failure).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds/participant.h"
#include "dds/reader.h"
#include "dds/writer.h"
#include "engine/scenario_loader.h"
#include "swarm_topicsPubSubTypes.h"

namespace swarm::runtime {

inline constexpr int kExitOk = 0, kExitRuntime = 1, kExitBadInput = 2;

enum class Role : uint32_t { kLeader = 0, kPlant = 1, kAgent = 2, kMonitor = 3 };
enum class RunState : uint32_t { kReady = 0, kRunning = 1, kDone = 2, kFailed = 3 };

// Status instance ids: agents use their vehicle id (1..n).
inline constexpr uint32_t kLeaderStatusId = 1000001;
inline constexpr uint32_t kPlantStatusId = 1000002;
inline constexpr uint32_t kMonitorStatusId = 1000003;
std::string StatusName(uint32_t status_id);  // "agent 3", "plant", ...

struct BadUsage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Options {
  std::string scenario;
  uint32_t domain = 0;             // --domain, else $SWARM_DDS_DOMAIN, else 0
  std::string profile;             // --profile, else $SWARM_DDS_PROFILE, else loopback
  double startup_timeout_s = 60.0; // waiting for the other processes
  double step_timeout_s = 10.0;    // lockstep: no progress for this long is a failure
  double realtime_factor = 0.0;    // 0: lockstep; F > 0: paced at F x real time
  uint32_t id = 0;                 // agent: vehicle id
  std::string out;                 // monitor: run folder
  long inject_nan_step = -1;       // agent, for tests: send a NaN command at this step
  bool with_monitor = true;        // plant/agents wait for the monitor
};

// Parses argv. Prints `usage` and exits 0 on --help; throws BadUsage otherwise.
Options ParseOptions(int argc, char** argv, const std::string& usage, bool wants_id, bool wants_out);

// SIGINT/SIGTERM set a flag (and wake waiters polling it).
void InstallStopHandlers();
bool StopRequested();

dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name);

// Publishes this process's status and follows everyone else's.
class StatusBoard {
 public:
  StatusBoard(dds::Participant& p, uint32_t my_id, Role role, std::function<void()> notify = {});
  void Publish(RunState state, const std::string& message = "");
  bool Seen(uint32_t id, RunState at_least) const;
  // A failure reported by another process, or "".
  std::string OtherFailure() const;

 private:
  uint32_t my_id_;
  Role role_;
  mutable std::mutex mu_;
  std::map<uint32_t, msg::Status> seen_;
  std::function<void()> notify_;
  dds::Writer<msg::Status, msg::StatusPubSubType> status_pub_;
  dds::Reader<msg::Status, msg::StatusPubSubType> status_sub_;
};

// Runs body(), mapping exceptions to exit codes with a one-line message.
int RunMain(const std::string& name, const std::function<int()>& body);

using Clock = std::chrono::steady_clock;
inline std::chrono::milliseconds Ms(double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000.0)); }

}  // namespace swarm::runtime
