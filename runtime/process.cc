#include "runtime/process.h"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <iostream>

#include "dds/topics.h"

namespace swarm::runtime {
namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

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
  if (const char* d = std::getenv("SWARM_DDS_DOMAIN")) o.domain = static_cast<uint32_t>(std::atoi(d));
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
      const double d = ParseNumber("--domain", value("--domain"));
      if (d < 0 || d > 232 || d != static_cast<uint32_t>(d)) throw BadUsage("--domain: expected 0..232");
      o.domain = static_cast<uint32_t>(d);
    } else if (is("--profile")) {
      o.profile = value("--profile");
    } else if (is("--startup-timeout")) {
      o.startup_timeout_s = ParseNumber("--startup-timeout", value("--startup-timeout"));
    } else if (is("--step-timeout")) {
      o.step_timeout_s = ParseNumber("--step-timeout", value("--step-timeout"));
    } else if (a == "--realtime") {
      o.realtime_factor = 1.0;
    } else if (is("--realtime")) {
      o.realtime_factor = ParseNumber("--realtime", value("--realtime"));
      if (!(o.realtime_factor > 0.0)) throw BadUsage("--realtime: expected a factor > 0");
    } else if (wants_id && is("--id")) {
      o.ids = ParseIdList("--id", value("--id"));
      has_id = true;
    } else if (wants_out && is("--out")) {
      o.out = value("--out");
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

bool StopRequested() { return g_stop.load(); }

dds::ParticipantConfig MakeParticipantConfig(const Options& o, const std::string& name) {
  dds::ParticipantConfig c;
  c.domain_id = o.domain;
  c.profile = o.profile;
  c.name = name;
  return c;
}

StatusBoard::StatusBoard(dds::Participant& p, uint32_t my_id, Role role,
                         std::function<void(const msg::Status&)> notify)
    : my_id_(my_id),
      role_(role),
      notify_(std::move(notify)),
      status_pub_(p, dds::StatusTopic(), dds::kStatusWriterProfile),
      status_sub_(
          p, dds::StatusTopic(),
          [this](const msg::Status& s) {
            {
              std::lock_guard<std::mutex> lock(mu_);
              seen_[s.id()] = {s, Clock::now()};
            }
            if (notify_) notify_(s);
          },
          dds::kStatusReaderProfile) {}

void StatusBoard::Publish(RunState state, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    last_state_ = state;
    last_message_ = message;
    published_ = true;
    last_write_ = Clock::now();
  }
  Write(state, message);
  if (state == RunState::kDone || state == RunState::kFailed) {
    status_pub_.WaitForAcknowledgments(std::chrono::milliseconds(500));
  }
}

void StatusBoard::Beat() {
  RunState state;
  std::string message;
  {
    std::lock_guard<std::mutex> lock(beat_mu_);
    const auto now = Clock::now();
    if (!published_ || now - last_write_ < kBeatPeriod) return;
    last_write_ = now;
    state = last_state_;
    message = last_message_;
  }
  Write(state, message);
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
  s.message(message.substr(0, 255));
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
  for (const auto& [id, heard] : seen_) {
    if (id != my_id_ && heard.status.state() == static_cast<uint32_t>(RunState::kFailed)) {
      return StatusName(id) + " failed: " + heard.status.message().to_string();
    }
  }
  return "";
}

bool Silent(const StatusBoard& status, uint32_t id, Clock::time_point last_sample, Clock::time_point now) {
  const std::optional<Clock::time_point> heard = status.LastHeard(id);
  const Clock::time_point last = heard ? std::max(last_sample, *heard) : last_sample;
  return now - last > kSilentLimit;
}

int RunMain(const std::string& name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const BadUsage& e) {
    std::cerr << name << ": " << e.what() << " (see --help)\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitRuntime;
  }
}

void Fail(StatusBoard& status, const std::string& message) {
  status.Publish(RunState::kFailed, message);
  throw std::runtime_error(message);
}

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
    if (missing.empty()) return true;
    if (StopRequested()) return false;
    const std::string other = status.OtherFailure();
    if (!other.empty()) throw std::runtime_error("stopping: " + other);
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
    if (StopRequested()) return false;
    const std::string other = status.OtherFailure();
    if (!other.empty()) {
      // Where this process stood, for the post-mortem: it may be the cause.
      std::cerr << "(at the stop: " << stalled() << ")" << std::endl;
      throw std::runtime_error("stopping: " + other);
    }
    if (Clock::now() - last_progress > Ms(limit_s())) Fail(status, stalled());
  }
  return true;
}

int ProcessMain(int argc, char** argv, const std::string& name, const std::string& synopsis, const std::string& about,
                const std::string& extra, bool wants_id, bool wants_out,
                const std::function<int(const engine::LoadedScenario&, const Options&)>& body) {
  return RunMain(name, [&] {
    const std::string usage = "usage: " + name + " " + synopsis + "\n" + about + CommonOptionsHelp() + extra +
                              "Exit: 0 at the end of the scenario, 2 bad input, 1 runtime failure.\n";
    const Options o = ParseOptions(argc, argv, usage, wants_id, wants_out);
    InstallStopHandlers();
    const engine::LoadedScenario s = engine::LoadScenarioFile(o.scenario);
    return body(s, o);
  });
}

std::string CommonOptionsHelp() {
  return "  --domain N            DDS domain id (default $SWARM_DDS_DOMAIN or 0)\n"
         "  --profile NAME        DDS participant profile (default swarm_loopback)\n"
         "  --startup-timeout S   wait at most S s for the other processes (default 60)\n"
         "  --step-timeout S      fail if the run makes no progress for S s (default 10)\n"
         "  --realtime[=F]        real-time mode: the plant paces at F x real time\n";
}

}  // namespace swarm::runtime
