#include "engine/cmdline/command_line.h"

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "engine/cmdline/run_options.h"

namespace swarm::engine {

CLI::Validator detail::Checked(const std::string& option,
                               std::function<void(const std::string&, const std::string&)> check) {
  return CLI::Validator(
      [option, check](std::string& value) -> std::string {
        try {
          check(option, value);
        } catch (const std::invalid_argument& e) {
          // CLI11 puts "<option>: " in front; the check's message has it already.
          std::string m = e.what();
          if (m.rfind(option + ": ", 0) == 0) m = m.substr(option.size() + 2);
          if (m.rfind(option + " ", 0) == 0) m = m.substr(option.size() + 1);
          return m;
        }
        return "";
      },
      "", "");
}

bool ParseCommandLine(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return false;
  } catch (const CLI::ParseError& e) {
    std::string m = e.what();
    if (m.empty()) m = e.get_name();
    throw std::invalid_argument(m + " (--help lists the options)");
  }
  return true;
}

void AddSummaryOptions(CLI::App& app, SummaryOptions* o, std::vector<std::string>* raw) {
  const auto add = [&](const std::string& name, double* target, bool positive, const std::string& what) {
    app.add_option_function<std::string>(
           name,
           [=](const std::string& v) {
             *target = ParseNumberOption(name, v);
             if (raw != nullptr) {
               raw->push_back(name);
               raw->push_back(v);
             }
           },
           what)
        ->type_name(positive ? "M" : "S")
        ->check(Checked(name, [positive](const std::string& opt, const std::string& v) {
          const double d = ParseNumberOption(opt, v);
          if (!(d >= 0.0) || (positive && !(d > 0.0))) {
            throw std::invalid_argument(opt + ": expected a number " + (positive ? "> 0" : ">= 0") + ", got '" + v +
                                        "'");
          }
        }));
  };
  add("--steady-from", &o->steady_from_s, false, "steady-state window from S s (default 0.6 x horizon)");
  add("--tail-from", &o->tail_from_s, false, "tail window for max |e| from S s (default 0.8 x horizon)");
  add("--band", &o->band_m, true, "convergence band [m] (default 0.1)");
  app.add_option_function<std::string>(
         "--csv-every",
         [=](const std::string& v) {
           o->csv_every = static_cast<long>(ParseNumberOption("--csv-every", v));
           if (raw != nullptr) {
             raw->push_back("--csv-every");
             raw->push_back(v);
           }
         },
         "timeseries.csv keeps every N-th step and the last (default 1: all); summary.json still uses every step")
      ->type_name("N")
      ->check(Checked("--csv-every", [](const std::string& opt, const std::string& v) {
        const double d = ParseNumberOption(opt, v);
        if (!(d >= 1.0 && d <= 1e6) || d != static_cast<double>(static_cast<long>(d))) {
          throw std::invalid_argument(opt + ": expected a whole N in 1..1000000, got '" + v + "'");
        }
      }));
}

CLI::Option* AddOutOption(CLI::App& app, std::string* dir, const std::string& what) {
  return app.add_option("--out", *dir, what)->type_name("DIR")->check(Checked("--out", CheckOutDir));
}

std::string ExitCodesHelp(bool degraded) {
  return std::string("Exit: 0 success, 1 runtime failure, 2 bad input") +
         (degraded ? ", 3 completed but degraded, 143/130 stopped by SIGTERM/SIGINT" : "") + ".";
}

}  // namespace swarm::engine
