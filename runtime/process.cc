#include "runtime/process.h"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "dds/topics.h"
#include "engine/run_options.h"

namespace swarm::runtime {
namespace {

std::atomic<int> g_stop{0};

void OnSignal(int sig) { g_stop.store(sig); }

bool Primary(const std::string& message) { return message.rfind("stopping: ", 0) != 0; }

double ParseNumber(const std::string& opt, const std::string& v) {
  try {
    return engine::ParseNumberOption(opt, v);
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
}

}  // namespace

std::string StatusName(uint32_t id) {
  if (id == kLeaderStatusId) return "leader";
  if (id == kPlantStatusId) return "plant";
  if (id == kMonitorStatusId) return "monitor";
  return "agent " + std::to_string(id);
}

std::string CheckRunId(const std::string& opt, const std::string& id) {
  try {
    return engine::CheckRunId(opt, id);
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
}

std::string NewRunId() { return engine::NewRunId(); }

std::string RunPartition(const std::string& run_id) { return "swarm.run." + run_id; }

double ParseRealtimeFactor(const std::string& opt, const std::string& v) {
  try {
    return engine::ParseRealtimeFactor(opt, v);
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
}

double ParseTimeout(const std::string& opt, const std::string& v) {
  try {
    return engine::ParseTimeout(opt, v);
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
}

uint32_t ParseDomain(const std::string& opt, const std::string& v) {
  try {
    return engine::ParseDomain(opt, v);
  } catch (const std::invalid_argument& e) {
    throw BadUsage(e.what());
  }
}

std::vector<uint32_t> ParseIdList(const std::string& opt, const std::string& v) {
  const auto number = [&](const std::string& t) -> uint32_t {
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 9 || std::stoul(t) < 1) {
      throw BadUsage(opt + ": expected vehicle ids >= 1 such as 3, 1-5 or 1,4,7-9, got '" + v + "'");
    }
    return static_cast<uint32_t>(std::stoul(t));
  };
  std::vector<uint32_t> ids;
  size_t start = 0;
  for (;;) {
    const size_t comma = v.find(',', start);
    const std::string item = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t dash = item.find('-');
    const uint32_t from = number(item.substr(0, dash));
    const uint32_t to = dash == std::string::npos ? from : number(item.substr(dash + 1));
    if (to < from || (!ids.empty() && from <= ids.back())) {
      throw BadUsage(opt + ": ids must ascend without repeats, got '" + v + "'");
    }
    for (uint32_t i = from; i <= to; ++i) ids.push_back(i);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return ids;
}

Options ParseOptions(int argc, char** argv, const std::string& usage, bool wants_id, bool wants_out) {
  Options o;
  if (const char* d = std::getenv("SWARM_DDS_DOMAIN")) o.domain = ParseDomain("$SWARM_DDS_DOMAIN", d);
  if (const char* r = std::getenv("SWARM_RUN_ID")) o.run_id = CheckRunId("$SWARM_RUN_ID", r);
  bool has_id = false;
  const std::vector<std::string> all(argv, argv + argc);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (wants_out) {
      size_t k = static_cast<size_t>(i);
      try {
        if (engine::ParseSummaryOption(all, &k, &o.summary)) {
          i = static_cast<int>(k);
          continue;
        }
      } catch (const std::invalid_argument& e) {
        throw BadUsage(e.what());
      }
    }
    auto value = [&](const std::string& name) -> std::string {
      if (a.size() > name.size() && a.compare(0, name.size() + 1, name + "=") == 0) return a.substr(name.size() + 1);
      if (i + 1 >= argc) throw BadUsage(name + " needs a value");
      return argv[++i];
    };
    auto is = [&](const std::string& name) { return a == name || a.rfind(name + "=", 0) == 0; };
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      std::exit(kExitOk);
    } else if (is("--scenario")) {
      o.scenario = value("--scenario");
    } else if (is("--domain")) {
      o.domain = ParseDomain("--domain", value("--domain"));
    } else if (is("--run-id")) {
      o.run_id = CheckRunId("--run-id", value("--run-id"));
    } else if (is("--profile")) {
      o.profile = value("--profile");
    } else if (is("--startup-timeout")) {
      o.startup_timeout_s = ParseTimeout("--startup-timeout", value("--startup-timeout"));
    } else if (is("--step-timeout")) {
      o.step_timeout_s = ParseTimeout("--step-timeout", value("--step-timeout"));
    } else if (a == "--realtime") {
      o.realtime_factor = 1.0;
    } else if (is("--realtime")) {
      o.realtime_factor = ParseRealtimeFactor("--realtime", value("--realtime"));
    } else if (wants_out && a == "--allow-degraded") {
      o.allow_degraded = true;
    } else if (wants_id && is("--id")) {
      o.ids = ParseIdList("--id", value("--id"));
      has_id = true;
    } else if (wants_out && is("--out")) {
      o.out = value("--out");
      try {
        engine::CheckOutDir("--out", o.out);
      } catch (const std::invalid_argument& e) {
        throw BadUsage(e.what());
      }
    } else if (wants_id && is("--inject-nan-at")) {
      // STEP (every agent of this process) or ID:STEP.
      const std::string v = value("--inject-nan-at");
      const size_t colon = v.find(':');
      if (colon != std::string::npos) {
        const std::vector<uint32_t> one = ParseIdList("--inject-nan-at", v.substr(0, colon));
        if (one.size() != 1) throw BadUsage("--inject-nan-at: expected [ID:]STEP, got " + v);
        o.inject_nan_id = one.front();
      }
      const double k = ParseNumber("--inject-nan-at", v.substr(colon == std::string::npos ? 0 : colon + 1));
      if (k < 0 || k != static_cast<long>(k)) throw BadUsage("--inject-nan-at: expected a step >= 0, got " + v);
      o.inject_nan_step = static_cast<long>(k);
    } else if (is("--follow")) {
      o.follow_topic = value("--follow");
    } else if (a == "--without-monitor") {
      o.with_monitor = false;
    } else if (a.rfind("--", 0) == 0) {
      throw BadUsage("unknown option " + a);
    } else if (o.scenario.empty()) {
      o.scenario = a;
    } else {
      throw BadUsage("unexpected argument " + a);
    }
  }
  if (o.scenario.empty()) throw BadUsage("missing the scenario file");
  if (o.run_id.empty()) {
    throw BadUsage("missing --run-id ID (or $SWARM_RUN_ID): every process of one run takes the same id "
                   "(`swarm run` makes one; `swarm run-id` prints a new one)");
  }
  if (wants_id && !has_id) throw BadUsage("missing --id");
  if (wants_out && o.out.empty()) throw BadUsage("missing --out DIR");
  return o;
}

void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool StopRequested() { return g_stop.load() != 0; }
int StopSignal() { return g_stop.load(); }

void ThrowStopped(const std::string& me) {
  const int sig = StopSignal();
  throw StopRequest(me + ": stopped by " + (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"));
}

dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name) {
  dds::ParticipantConfig c;
  c.domain_id = o.domain;
  c.profile = o.profile;
  c.name = name;
  c.partition = RunPartition(o.run_id);
  return c;
}

Identity MakeIdentity(const engine::LoadedScenario& s, const Options& o) {
  Identity id;
  id.run_id = o.run_id;
  id.scenario_hash = s.hash;
  id.scenario_file = std::filesystem::path(s.path).filename().string().substr(0, 127);
  id.version = SWARM_VERSION;
  return id;
}

StatusBoard::StatusBoard(dds::Participant& p, uint32_t my_id, Role role, Identity identity,
                         std::function<void(const msg::Status&)> notify)
    : my_id_(my_id),
      role_(role),
      identity_(std::move(identity)),
      notify_(std::move(notify)),
      status_pub_(p, dds::StatusTopic(), dds::kStatusWriterProfile),
      status_sub_(
          p, dds::StatusTopic(),
          [this](const msg::Status& s) {
            {
              std::lock_guard<std::mutex> lock(mu_);
              if (s.run_id().to_string() != identity_.run_id) {
                ++foreign_;  // another run's process (a partition set up by hand?): never taken as ours
                return;
              }
              seen_[s.id()] = {s, Clock::now()};
            }
            if (notify_) notify_(s);
          },
          dds::kStatusReaderProfile) {
  Write(RunState::kStarting, "");
  beat_thread_ = std::thread([this] { BeatLoop(); });
}

StatusBoard::~StatusBoard() {
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    stop_beat_ = true;
  }
  beat_cv_.notify_all();
  if (beat_thread_.joinable()) beat_thread_.join();
}

void StatusBoard::BeatLoop() {
  std::unique_lock<std::mutex> lock(beat_mu_);
  for (;;) {
    if (beat_cv_.wait_for(lock, kBeatPeriod, [this] { return stop_beat_; })) return;
    const RunState state = last_state_;
    const std::string message = last_message_;
    lock.unlock();
    Write(state, message);
    lock.lock();
  }
}

void StatusBoard::Publish(RunState state, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    last_state_ = state;
    last_message_ = message;
  }
  Write(state, message);
  if (state == RunState::kDone || state == RunState::kFailed) {
    // The last words must reach the others before this process leaves (a
    // lost "failed" would make them name it gone instead); returns at once
    // when every reader has acknowledged.
    status_pub_.WaitForAcknowledgments(std::chrono::seconds(2));
  }
}

std::optional<Clock::time_point> StatusBoard::LastHeard(uint32_t id) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  if (it == seen_.end()) return std::nullopt;
  return it->second.at;
}

void StatusBoard::Write(RunState state, const std::string& message) {
  msg::Status s;
  s.id(my_id_);
  s.role(static_cast<uint32_t>(role_));
  s.state(static_cast<uint32_t>(state));
  s.message(message.substr(0, 511));
  s.run_id(identity_.run_id.substr(0, 64));
  s.scenario_hash(identity_.scenario_hash.substr(0, 16));
  s.scenario_file(identity_.scenario_file.substr(0, 128));
  s.version(identity_.version.substr(0, 32));
  status_pub_.write(s);
}

bool StatusBoard::Seen(uint32_t id, RunState at_least) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = seen_.find(id);
  return it != seen_.end() && it->second.status.state() >= static_cast<uint32_t>(at_least) &&
         it->second.status.state() != static_cast<uint32_t>(RunState::kFailed);
}

std::string StatusBoard::OtherFailure() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string secondary;
  for (const auto& [id, heard] : seen_) {
    if (id == my_id_ || heard.status.state() != static_cast<uint32_t>(RunState::kFailed)) continue;
    const std::string message = heard.status.message().to_string();
    if (Primary(message)) return StatusName(id) + " failed: " + message;
    // A relay ("stopping: X failed: ...") is passed on as its cause, never
    // nested ("stopping: leader failed: stopping: X failed: ...").
    if (secondary.empty()) secondary = message.substr(std::string("stopping: ").size());
  }
  return secondary;
}

std::string StatusBoard::Mismatch() const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::string me = StatusName(my_id_);
  const auto describe = [](const std::string& who, const std::string& file, const std::string& hash,
                           const std::string& version) {
    return who + " loaded " + file + " (FNV-1a " + hash + ", v" + version + ")";
  };
  // The plant first: it is the run's reference when several differ.
  std::vector<uint32_t> order;
  if (seen_.count(kPlantStatusId)) order.push_back(kPlantStatusId);
  for (const auto& [id, heard] : seen_) {
    if (id != kPlantStatusId) order.push_back(id);
  }
  for (uint32_t id : order) {
    if (id == my_id_) continue;
    const msg::Status& st = seen_.at(id).status;
    if (st.scenario_hash().to_string() == identity_.scenario_hash && st.version().to_string() == identity_.version) {
      continue;
    }
    const bool version = st.version().to_string() != identity_.version;
    // Short enough to travel whole in a Status message when relayed.
    return std::string(version ? "software version" : "scenario") + " mismatch: " +
           describe(StatusName(id), st.scenario_file().to_string(), st.scenario_hash().to_string(),
                    st.version().to_string()) +
           ", but " + describe(me, identity_.scenario_file, identity_.scenario_hash, identity_.version) +
           ": refused, nothing runs";
  }
  return "";
}

void StatusBoard::Watch(std::vector<uint32_t> ids) {
  std::lock_guard<std::mutex> lock(mu_);
  watched_ = std::move(ids);
}

std::string StatusBoard::Gone(Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string gone;
  for (uint32_t id : watched_) {
    const auto it = seen_.find(id);
    if (it == seen_.end() || it->second.status.state() == static_cast<uint32_t>(RunState::kDone)) continue;
    if (now - it->second.at > kSilentLimit) {
      gone += (gone.empty() ? "" : ", ") + std::string(id >= kLeaderStatusId ? "the " : "") + StatusName(id);
    }
  }
  return gone;
}

std::string StatusBoard::Trouble() const {
  const std::string other = OtherFailure();
  if (!other.empty()) return "stopping: " + other;
  const std::string mismatch = Mismatch();
  if (!mismatch.empty()) return StatusName(my_id_) + ": " + mismatch;
  // One fault (a host cut off, say) takes several processes, whose last beats
  // lie up to a beat period apart: once the first has been silent for the
  // limit, wait kGoneGrace more, so that the message names all of them.
  const auto now = Clock::now();
  if (Gone(now - kGoneGrace).empty()) return "";
  const std::string gone = Gone(now);
  const bool several = gone.find(", ") != std::string::npos;
  return StatusName(my_id_) + ": " + gone + (several ? " are" : " is") + " gone (no status for " +
         std::to_string(kSilentLimit.count()) + " s: killed, frozen or cut off)";
}

uint64_t StatusBoard::foreign() const {
  std::lock_guard<std::mutex> lock(mu_);
  return foreign_;
}

std::vector<uint32_t> StatusBoard::Agreeing() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<uint32_t> ids{my_id_};
  for (const auto& [id, heard] : seen_) {
    if (id != my_id_ && heard.status.scenario_hash().to_string() == identity_.scenario_hash &&
        heard.status.version().to_string() == identity_.version) {
      ids.push_back(id);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool Silent(const StatusBoard& status, uint32_t id, Clock::time_point last_sample, Clock::time_point now) {
  const std::optional<Clock::time_point> heard = status.LastHeard(id);
  const Clock::time_point last = heard ? std::max(last_sample, *heard) : last_sample;
  return now - last > kSilentLimit;
}

int RunMain(const std::string& name, const std::function<int()>& body) {
  // The last words, one write each (the launcher appends to the same log):
  // "<name>: bad input: ...", "<name>: failed: ...", "<name>: stopped by ...".
  const auto say = [&](const std::string& kind, const std::string& what) {
    std::cerr << (name + ": " + kind + what + "\n") << std::flush;
  };
  try {
    return body();
  } catch (const BadUsage& e) {
    say("bad input: ", std::string(e.what()) + " (see --help)");
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    say("bad input: ", e.what());
    return kExitBadInput;
  } catch (const StopRequest& e) {
    say("", e.what());
    return 128 + (StopSignal() != 0 ? StopSignal() : SIGTERM);
  } catch (const std::exception& e) {
    say("failed: ", e.what());
    return kExitRuntime;
  }
}

void Fail(StatusBoard& status, const std::string& message) {
  status.Publish(RunState::kFailed, message);
  throw std::runtime_error(message);
}

namespace {
// A stop was requested: say so to the others, then throw StopRequest.
[[noreturn]] void Stopped(StatusBoard& status, const std::string& me) {
  try {
    ThrowStopped(me);
  } catch (const StopRequest& e) {
    status.Publish(RunState::kFailed, e.what());
    throw;
  }
}
}  // namespace

Party MatchedAtLeast(std::function<int()> matched, int want, std::string who) {
  return [matched = std::move(matched), want, who = std::move(who)]() -> std::string {
    const int got = matched();
    if (got >= want) return "";
    return want > 1 ? who + " (" + std::to_string(got) + " of " + std::to_string(want) + " matched)" : who;
  };
}

Party ReadyParty(const StatusBoard& status, uint32_t id) {
  return [&status, id]() -> std::string { return status.Seen(id, RunState::kReady) ? "" : StatusName(id); };
}

bool WaitForParties(const std::vector<Party>& parties, StatusBoard& status, const std::string& me,
                    double timeout_s) {
  const auto deadline = Clock::now() + Ms(timeout_s);
  for (;;) {
    std::string missing;
    for (const Party& p : parties) {
      const std::string who = p();
      if (!who.empty()) missing += (missing.empty() ? "" : ", ") + who;
    }
    // Trouble before success: a mismatch heard with the last "ready" refuses the run.
    if (StopRequested()) Stopped(status, me);
    const std::string trouble = status.Trouble();
    if (!trouble.empty()) Fail(status, trouble);
    if (missing.empty()) return true;
    if (Clock::now() > deadline) {
      Fail(status, me + ": timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s waiting for " + missing);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool Watch(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, StatusBoard& status,
           const std::function<bool()>& done, const std::function<double()>& limit_s,
           const Clock::time_point& last_progress, const std::function<std::string()>& stalled,
           const std::function<void()>& tick) {
  while (!done()) {
    cv.wait_for(lock, std::chrono::milliseconds(50));
    if (done()) break;
    if (tick) tick();
    if (StopRequested()) {
      std::cerr << ("(at the stop: " + stalled() + ")\n") << std::flush;
      Stopped(status, status.name());
    }
    const std::string trouble = status.Trouble();
    if (!trouble.empty()) {
      // Where this process stood, for the post-mortem: it may be the cause.
      std::cerr << ("(at the stop: " + stalled() + ")\n") << std::flush;
      Fail(status, trouble);
    }
    if (Clock::now() - last_progress > Ms(limit_s())) Fail(status, stalled());
  }
  return true;
}

void AwaitMonitor(StatusBoard& status, const std::string& me) {
  for (;;) {
    if (status.Seen(kMonitorStatusId, RunState::kDone)) return;
    if (StopRequested()) Stopped(status, me);
    const std::string trouble = status.Trouble();
    if (!trouble.empty()) Fail(status, trouble + "; the run's outputs are incomplete");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int ProcessMain(int argc, char** argv, const std::string& name, const std::string& synopsis, const std::string& about,
                const std::string& extra, bool wants_id, bool wants_out,
                const std::function<int(const engine::LoadedScenario&, const Options&)>& body) {
  return RunMain(name, [&] {
    const std::string usage = "usage: " + name + " " + synopsis + "\n" + about + CommonOptionsHelp() + extra +
                              "Exit: 0 at the end of the scenario, 1 runtime failure, 2 bad input, 3 (monitor)\n"
                              "a degraded run, 143/130 stopped by SIGTERM/SIGINT.\n";
    const Options o = ParseOptions(argc, argv, usage, wants_id, wants_out);
    InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    return body(s, o);
  });
}

std::string CommonOptionsHelp() {
  return "  --run-id ID           the run's identity, the same for all its processes (default\n"
         "                        $SWARM_RUN_ID; required; `swarm run` makes one)\n"
         "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
         "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
         "  --startup-timeout S   wait at most S s for the other processes (default 60)\n"
         "  --step-timeout S      fail if the run makes no progress for S s (default 10)\n"
         "  --realtime[=F]        real-time mode: the plant paces at F x real time (0.001..10000)\n";
}

}  // namespace swarm::runtime
