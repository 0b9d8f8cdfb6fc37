// Reads a scenario file (Protobuf text format, idl/scenario.proto) and turns it
// into a checked core::Scenario. Every problem is reported before anything
// runs, as one message "FILE:LINE: FIELD: what was expected".
#pragma once

#include <stdexcept>
#include <string>

#include <google/protobuf/text_format.h>

#include "core/scenario.h"
#include "scenario.pb.h"

namespace swarm::engine {

class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LoadedScenario {
  core::Scenario scenario;
  config::Scenario proto;
  std::string path;
  std::string text;
  std::string hash;  // FNV-1a 64 of the file's bytes, hex
};

LoadedScenario LoadScenarioFile(const std::string& path);
LoadedScenario LoadScenarioText(const std::string& text, const std::string& name);

// Overrides the controller type (e.g. from --controller); throws ScenarioError
// if the scenario lacks the parameters of that controller.
void OverrideController(LoadedScenario* s, core::ControllerType type);

std::string Fnv1aHex(const std::string& bytes);

// Parses Protobuf text format into msg (and the fields' locations into tree,
// if given); throws ScenarioError "NAME:LINE:COLUMN: the parser's message"
// naming the first error.
void ParseTextFormat(const std::string& text, const std::string& name, google::protobuf::Message* msg,
                     google::protobuf::TextFormat::ParseInfoTree* tree = nullptr);

}  // namespace swarm::engine
