#include "engine/sweep/sweep.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/loop/engine.h"
#include "engine/outputs/output.h"
#include "engine/outputs/summary.h"
#include "engine/report/report.h"
#include "engine/scenario/describe.h"

namespace swarm::engine {
namespace {

namespace pb = google::protobuf;
using pb::FieldDescriptor;

constexpr int kMaxSeeds = 1000000;
constexpr long kMaxRuns = 10000000;

std::string Num(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A leaf of a field path in one message: a scalar (or message) field, and
// its element for a repeated field.
struct Leaf {
  pb::Message* msg = nullptr;
  const FieldDescriptor* field = nullptr;
  int index = -1;     // repeated: the element
  std::string path;   // concrete: vehicle[2].zeta
};

struct Token {
  std::string name;
  bool all = false;   // [*]
  int index = -1;     // [i]; -1: none
};

std::vector<Token> Tokens(const std::string& path) {
  std::vector<Token> out;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    Token t;
    const size_t b = part.find('[');
    t.name = part.substr(0, b);
    if (b != std::string::npos) {
      if (part.back() != ']') throw std::invalid_argument("'" + part + "': expected NAME[INDEX] or NAME[*]");
      const std::string idx = part.substr(b + 1, part.size() - b - 2);
      if (idx == "*") {
        t.all = true;
      } else {
        int i = -1;
        const auto r = std::from_chars(idx.data(), idx.data() + idx.size(), i);
        if (r.ec != std::errc() || r.ptr != idx.data() + idx.size() || i < 0) {
          throw std::invalid_argument("'" + part + "': expected an index >= 0 or *");
        }
        t.index = i;
      }
    }
    if (t.name.empty()) throw std::invalid_argument("empty name in the field path");
    out.push_back(t);
  }
  if (out.empty()) throw std::invalid_argument("empty field path");
  return out;
}

// Every leaf `path` names in msg. With create, messages on the way are
// created (a oneof member then replaces the others); without, a path through
// an absent message names no leaf. Throws std::invalid_argument.
void Resolve(pb::Message* msg, const std::vector<Token>& tokens, size_t k, const std::string& prefix, bool create,
             std::vector<Leaf>* out) {
  const Token& t = tokens[k];
  const pb::Descriptor* d = msg->GetDescriptor();
  const FieldDescriptor* f = d->FindFieldByName(t.name);
  if (!f) throw std::invalid_argument("no field '" + t.name + "' in " + d->name());
  const pb::Reflection* r = msg->GetReflection();
  std::vector<int> indices;
  if (f->is_repeated()) {
    const int size = r->FieldSize(*msg, f);
    if (t.all) {
      for (int i = 0; i < size; ++i) indices.push_back(i);
    } else if (t.index >= 0) {
      if (t.index >= size) {
        throw std::invalid_argument(t.name + "[" + std::to_string(t.index) + "]: the base scenario has " +
                                    std::to_string(size) + " element(s)");
      }
      indices.push_back(t.index);
    } else {
      throw std::invalid_argument(t.name + " is repeated: name an element, " + t.name + "[0], or all, " + t.name +
                                  "[*]");
    }
    if (indices.empty()) throw std::invalid_argument(t.name + ": the base scenario has no element");
  } else {
    if (t.all || t.index >= 0) throw std::invalid_argument(t.name + " is not repeated: no [ ] expected");
    indices.push_back(-1);
  }
  const bool last = k + 1 == tokens.size();
  for (int i : indices) {
    const std::string p = prefix + (prefix.empty() ? "" : ".") + t.name + (i >= 0 ? "[" + std::to_string(i) + "]" : "");
    if (last) {
      out->push_back({msg, f, i, p});
      continue;
    }
    if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
      throw std::invalid_argument(t.name + " is of type " + f->cpp_type_name() + ", not a message: nothing below it");
    }
    if (!create && i < 0 && !r->HasField(*msg, f)) continue;
    pb::Message* sub = i >= 0 ? r->MutableRepeatedMessage(msg, f, i) : r->MutableMessage(msg, f);
    Resolve(sub, tokens, k + 1, p, create, out);
  }
}

std::vector<Leaf> ResolvePath(pb::Message* msg, const std::string& path, bool create = true) {
  std::vector<Leaf> out;
  Resolve(msg, Tokens(path), 0, "", create, &out);
  return out;
}

template <typename T>
T ParseNumber(const std::string& text, const char* what) {
  T v{};
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw std::invalid_argument("'" + text + "': expected " + what);
  }
  return v;
}

// Sets a leaf from the text of a value: a number, true/false, an enum value's
// name, a string, or a message in text format.
void SetFromText(const Leaf& l, const std::string& text) {
  const pb::Reflection* r = l.msg->GetReflection();
  const FieldDescriptor* f = l.field;
  const bool rep = l.index >= 0;
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE: {
      const double v = ParseNumber<double>(text, "a number");
      rep ? r->SetRepeatedDouble(l.msg, f, l.index, v) : r->SetDouble(l.msg, f, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_FLOAT: {
      const float v = ParseNumber<float>(text, "a number");
      rep ? r->SetRepeatedFloat(l.msg, f, l.index, v) : r->SetFloat(l.msg, f, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_INT32: {
      const auto v = ParseNumber<int32_t>(text, "an integer");
      rep ? r->SetRepeatedInt32(l.msg, f, l.index, v) : r->SetInt32(l.msg, f, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_INT64: {
      const auto v = ParseNumber<int64_t>(text, "an integer");
      rep ? r->SetRepeatedInt64(l.msg, f, l.index, v) : r->SetInt64(l.msg, f, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_UINT32: {
      const auto v = ParseNumber<uint32_t>(text, "an integer >= 0");
      rep ? r->SetRepeatedUInt32(l.msg, f, l.index, v) : r->SetUInt32(l.msg, f, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_UINT64: {
      const auto v = ParseNumber<uint64_t>(text, "an integer >= 0");
      rep ? r->SetRepeatedUInt64(l.msg, f, l.index, v) : r->SetUInt64(l.msg, f, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_BOOL: {
      if (text != "true" && text != "false") throw std::invalid_argument("'" + text + "': expected true or false");
      rep ? r->SetRepeatedBool(l.msg, f, l.index, text == "true") : r->SetBool(l.msg, f, text == "true");
      return;
    }
    case FieldDescriptor::CPPTYPE_ENUM: {
      const pb::EnumValueDescriptor* e = f->enum_type()->FindValueByName(text);
      if (!e) {
        std::string names;
        for (int i = 0; i < f->enum_type()->value_count(); ++i) {
          names += (i ? ", " : "") + f->enum_type()->value(i)->name();
        }
        throw std::invalid_argument("'" + text + "': expected one of " + names);
      }
      rep ? r->SetRepeatedEnum(l.msg, f, l.index, e) : r->SetEnum(l.msg, f, e);
      return;
    }
    case FieldDescriptor::CPPTYPE_STRING:
      rep ? r->SetRepeatedString(l.msg, f, l.index, text) : r->SetString(l.msg, f, text);
      return;
    case FieldDescriptor::CPPTYPE_MESSAGE: {
      pb::Message* sub = rep ? r->MutableRepeatedMessage(l.msg, f, l.index) : r->MutableMessage(l.msg, f);
      sub->Clear();
      try {
        ParseTextFormat(text, "value", sub);
      } catch (const ScenarioError& e) {
        throw std::invalid_argument("'" + text + "': not a " + f->message_type()->name() + " in text format (" +
                                    e.what() + ")");
      }
      return;
    }
  }
}

double GetDouble(const Leaf& l) {
  const pb::Reflection* r = l.msg->GetReflection();
  return l.index >= 0 ? r->GetRepeatedDouble(*l.msg, l.field, l.index) : r->GetDouble(*l.msg, l.field);
}

void SetDouble(const Leaf& l, double v) {
  const pb::Reflection* r = l.msg->GetReflection();
  l.index >= 0 ? r->SetRepeatedDouble(l.msg, l.field, l.index, v) : r->SetDouble(l.msg, l.field, v);
}


// The campaign file's line of field `name` (element index) of msg.
int LineOf(const pb::TextFormat::ParseInfoTree& tree, const pb::Message& msg, const std::string& name, int index) {
  const FieldDescriptor* f = msg.GetDescriptor()->FindFieldByName(name);
  if (!f) return 1;
  const pb::TextFormat::ParseLocation loc = tree.GetLocation(f, f->is_repeated() ? index : -1);
  return loc.line >= 0 ? loc.line + 1 : 1;
}

// Which values the draws take: random (a run), or every draw at its min or
// its max (the load-time checks of the range's ends).
enum class DrawAt { kRandom, kMin, kMax };

// Applies case and seed index of run r to a copy of the base; fills values.
// Draws, like seed fields, only set fields whose message the case has.
config::Scenario Apply(const LoadedCampaign& c, long run, std::vector<std::string>* values,
                       DrawAt at = DrawAt::kRandom, std::vector<std::string>* columns = nullptr) {
  config::Scenario s = c.base.proto;
  const auto& p = c.proto;
  long case_index = run / c.seeds;
  const int j = static_cast<int>(run % c.seeds);
  values->clear();
  // Grids: the last varies fastest.
  std::vector<int> pick(p.grid_size());
  for (int g = p.grid_size() - 1; g >= 0; --g) {
    pick[g] = static_cast<int>(case_index % p.grid(g).value_size());
    case_index /= p.grid(g).value_size();
  }
  for (int g = 0; g < p.grid_size(); ++g) {
    const std::string& v = p.grid(g).value(pick[g]);
    for (const Leaf& l : ResolvePath(&s, p.grid(g).field())) SetFromText(l, v);
    values->push_back(v);
    if (columns) columns->push_back(p.grid(g).field());
  }
  // The draws of seed index j: SplitMix64 (Steele, Lea & Flood 2014) seeded
  // with the campaign's seed and j, in a fixed order.
  core::SplitMix64Stream rng{p.seed() * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(j) + 1};
  for (const auto& d : p.draw()) {
    for (const Leaf& l : ResolvePath(&s, d.field(), false)) {
      const double r = rng.Uniform01();  // drawn in every mode: the sequence stays the same
      const double u = at == DrawAt::kMin ? d.min() : at == DrawAt::kMax ? d.max() : d.min() + (d.max() - d.min()) * r;
      const double v = d.add() ? GetDouble(l) + u : u;
      SetDouble(l, v);
      values->push_back(Num(v));
      if (columns) columns->push_back(l.path);
    }
  }
  // Seed fields only where the case has their message (a calm case has no
  // dryden block to seed).
  for (const std::string& f : p.seed_field()) {  // seed + j fits: checked at load
    for (const Leaf& l : ResolvePath(&s, f, false)) SetFromText(l, std::to_string(p.seed() + j));
  }
  if (p.has_horizon_s()) s.mutable_timing()->set_horizon_s(p.horizon_s());
  return s;
}

// A scenario in text format, for the loader (doubles print in their shortest
// round-trip form).
std::string PrintScenario(const config::Scenario& s) {
  std::string text;
  pb::TextFormat::Printer printer;
  printer.SetUseShortRepeatedPrimitives(true);
  if (!printer.PrintToString(s, &text)) throw std::runtime_error("cannot print a campaign run's scenario");
  return text;
}

std::string ScenarioName(const LoadedCampaign& c, long run) {
  return c.path + " run " + std::to_string(run) + " (case " + std::to_string(run / c.seeds) + ", seed index " +
         std::to_string(run % c.seeds) + ")";
}

// A run without figures (invalid, diverged): every figure but the settle
// time NaN.
void SetFiguresNan(CampaignRow* row) {
  for (const CampaignFigure& f : kCampaignFigures) {
    if (f.field != &CampaignRow::settle_time_s) row->*f.field = std::nan("");
  }
}

CampaignRow RunOne(const LoadedCampaign& c, long run) {
  CampaignRow row;
  row.run = run;
  row.case_index = run / c.seeds;
  row.seed_index = static_cast<int>(run % c.seeds);
  LoadedScenario s;
  try {
    s = LoadScenarioText(RunScenarioText(c, run, &row.values), ScenarioName(c, run));
  } catch (const std::invalid_argument& e) {  // ScenarioError, or a value SetFromText refused
    row.status = "invalid";
    row.message = e.what();
    SetFiguresNan(&row);
    return row;
  }
  std::vector<StepRecord> records;
  records.reserve(s.scenario.timing.control_steps() + 1);
  Engine engine(s.scenario);
  try {
    engine.Run([&](const StepRecord& r) { records.push_back(r); });
  } catch (const std::runtime_error& e) {
    row.status = "diverged";
    row.message = e.what();
    SetFiguresNan(&row);
    return row;
  }
  SummaryOptions options;
  options.network = &s.scenario.network;
  options.graph = s.scenario.graph.get();
  const Summary sum = Summarize(records, s.scenario.timing.control_period_s, GraphEdges(s.scenario), options);
  row.rms_e_steady_m = sum.rms_e_steady_m;
  row.max_abs_e_tail_m = sum.max_abs_e_tail_m;
  row.settle_time_s = sum.settle_time_s;
  row.peak_abs_tau_mps2 = sum.peak_abs_tau_mps2;
  row.mean_tv_tau_per_s = sum.mean_tv_tau_per_s;
  row.rms_formation_error_steady_m = sum.rms_formation_error_steady_m;
  row.mean_saturated_s = sum.mean_saturated_s;
  row.mean_tv_tau_a_per_s = sum.mean_tv_tau_a_per_s;
  const core::AssumptionFigures a = engine.assumptions();
  row.worst_assumption_ratio = a.checked ? a.worst_ratio() : std::numeric_limits<double>::quiet_NaN();
  row.status = sum.settle_time_s >= 0.0 ? "converged" : "not_converged";
  return row;
}

// CSV cell: quoted when it holds a comma, quote or newline.
std::string Cell(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

std::string RunsCsv(const std::vector<std::string>& columns, const std::vector<CampaignRow>& rows) {
  std::ostringstream o;
  o << "run,case,seed_index";
  for (const std::string& c : columns) o << "," << Cell(c);
  o << ",status";
  for (const CampaignFigure& f : kCampaignFigures) o << "," << f.column;
  o << ",message\n";
  for (const CampaignRow& r : rows) {
    o << r.run << "," << r.case_index << "," << r.seed_index;
    for (const std::string& v : r.values) o << "," << Cell(v);
    o << "," << r.status;
    for (const CampaignFigure& f : kCampaignFigures) o << "," << Num(r.*f.field);
    o << "," << Cell(r.message) << "\n";
  }
  return o.str();
}

}  // namespace

std::vector<CampaignRow> ParseRunsCsv(const std::string& path, size_t n_columns) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  std::string line;
  std::getline(in, line);
  const size_t want = 3 + n_columns + 1 + kCampaignFigureCount + 1;
  if (SplitCsvLine(line).size() != want) {
    throw std::invalid_argument(path + ":1: expected " + std::to_string(want) + " columns");
  }
  std::vector<CampaignRow> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    const std::vector<std::string> cells = SplitCsvLine(line);
    const std::string where = path + ":" + std::to_string(lineno);
    if (cells.size() != want) {
      throw std::invalid_argument(where + ": expected " + std::to_string(want) + " cells, got " +
                                  std::to_string(cells.size()));
    }
    CampaignRow r;
    try {
      r.run = ParseNumber<long>(cells[0], "a run index");
      r.case_index = ParseNumber<long>(cells[1], "a case index");
      r.seed_index = ParseNumber<int>(cells[2], "a seed index");
      for (size_t k = 0; k < n_columns; ++k) r.values.push_back(cells[3 + k]);
      r.status = cells[3 + n_columns];
      for (size_t k = 0; k < kCampaignFigureCount; ++k) {
        const std::string& cell = cells[4 + n_columns + k];
        r.*kCampaignFigures[k].field = cell == "nan" ? std::nan("") : ParseNumber<double>(cell, "a number or nan");
      }
      r.message = cells.back();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    if (r.status != "converged" && r.status != "not_converged" && r.status != "diverged" && r.status != "invalid") {
      throw std::invalid_argument(where + ": status '" + r.status +
                                  "': expected converged, not_converged, diverged or invalid");
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

bool Ran(const CampaignRow& r) { return r.status != "diverged" && r.status != "invalid"; }

// One case's rows counted by status, and each figure's values over the runs
// that ran (neither diverged nor invalid; the settle time over those that
// settled). cases.csv and report.md are both made from these.
struct CaseStats {
  std::vector<const CampaignRow*> rows;
  long converged = 0, not_converged = 0, diverged = 0, invalid = 0;
  std::vector<double> figures[kCampaignFigureCount];
};

std::map<long, CaseStats> ByCase(const std::vector<CampaignRow>& rows) {
  std::map<long, CaseStats> out;
  for (const CampaignRow& r : rows) {
    CaseStats& s = out[r.case_index];
    s.rows.push_back(&r);
    (r.status == "converged" ? s.converged
     : r.status == "diverged" ? s.diverged
     : r.status == "invalid"  ? s.invalid
                              : s.not_converged)++;
    if (!Ran(r)) continue;
    for (size_t k = 0; k < kCampaignFigureCount; ++k) {
      const double x = r.*kCampaignFigures[k].field;
      if (kCampaignFigures[k].field == &CampaignRow::settle_time_s && x < 0.0) continue;  // never settled
      s.figures[k].push_back(x);
    }
  }
  return out;
}

// Per case: its values, runs, counts, and p5/median/p95 of each figure.
std::string CasesCsv(const LoadedCampaign& c, const std::vector<CampaignRow>& rows) {
  std::ostringstream o;
  o << "case";
  for (int g = 0; g < c.proto.grid_size(); ++g) o << "," << Cell(c.columns[g]);
  o << ",runs,converged,not_converged,diverged,invalid";
  for (const CampaignFigure& f : kCampaignFigures) {
    o << "," << f.column << "_p05," << f.column << "_median," << f.column << "_p95";
  }
  o << "\n";
  for (const auto& [ci, s] : ByCase(rows)) {
    o << ci;
    for (int g = 0; g < c.proto.grid_size(); ++g) o << "," << Cell(s.rows.front()->values[g]);
    o << "," << s.rows.size() << "," << s.converged << "," << s.not_converged << "," << s.diverged << "," << s.invalid;
    for (const std::vector<double>& v : s.figures) {
      o << "," << Num(Quantile(v, 0.05)) << "," << Num(Quantile(v, 0.5)) << "," << Num(Quantile(v, 0.95));
    }
    o << "\n";
  }
  return o.str();
}

nlohmann::ordered_json CampaignJson(const LoadedCampaign& c, Shard shard, size_t rows) {
  nlohmann::ordered_json j;
  j["software"] = std::string("swarm ") + SWARM_VERSION;
  j["campaign"] = std::filesystem::absolute(c.path).lexically_normal().string();
  j["campaign_hash"] = c.hash;
  j["base"] = c.base.path;
  j["cases"] = c.cases;
  j["seeds"] = c.seeds;
  j["runs_total"] = c.runs();
  j["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  j["runs"] = rows;
  j["columns"] = c.columns;
  return j;
}

// A case's label on the figures: its grid values, each cut to 24 characters.
std::string CaseLabel(const LoadedCampaign& c, const CampaignRow& r) {
  std::string label = std::to_string(r.case_index) + ":";
  for (int g = 0; g < c.proto.grid_size(); ++g) {
    std::string v = r.values[g];
    if (v.size() > 24) v = v.substr(0, 23) + "~";
    label += " " + v;
  }
  return label;
}

std::string GnuplotString(std::string s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

// report.md with a table per case and box plots of the steady RMS error and
// of TV(tau) per case (gnuplot), from the rows that did not diverge.
void WriteReport(const std::string& dir, const LoadedCampaign& c, Shard shard, const std::vector<CampaignRow>& rows) {
  const std::map<long, CaseStats> by_case = ByCase(rows);
  MakeRunDirectories(dir, dir + "/plot");
  std::ostringstream md, gp, xtics;
  md << "# Campaign `" << c.path << "`\n\n"
     << "Base scenario `" << c.base.path << "`; " << c.cases << " case(s) x " << c.seeds << " seed(s) = " << c.runs()
     << " runs" << (shard.count > 1 ? ", shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) : "")
     << ", " << rows.size() << " here. Seed index j draws the same values in every case. Converged: every |e_l| "
        "within 0.1 m from some time on; diverged: a vehicle left the plant's domain (figures over the others).\n\n"
     << "| case |";
  for (int g = 0; g < c.proto.grid_size(); ++g) md << " " << c.columns[g] << " |";
  md << " runs | converged | not | diverged | RMS e, steady [m]: median (p05-p95) | max \\|e\\|, tail [m]: median | "
        "TV(tau) [1/s]: median (p05-p95) | settle [s]: median | saturated [s]: median |\n|---|";
  for (int g = 0; g < c.proto.grid_size(); ++g) md << "---|";
  md << "---|---|---|---|---|---|---|---|---|\n";
  auto q = [](const std::vector<double>& v, double p) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", Quantile(v, p));
    return std::string(b);
  };
  std::string plots_rms, plots_tv;
  for (const auto& [ci, s] : by_case) {
    const std::vector<double>&rms = s.figures[0], &tail = s.figures[1], &settle = s.figures[2], &tv = s.figures[4],
                              &saturated = s.figures[6];
    static_assert(kCampaignFigures[0].field == &CampaignRow::rms_e_steady_m &&
                  kCampaignFigures[1].field == &CampaignRow::max_abs_e_tail_m &&
                  kCampaignFigures[2].field == &CampaignRow::settle_time_s &&
                  kCampaignFigures[4].field == &CampaignRow::mean_tv_tau_per_s &&
                  kCampaignFigures[6].field == &CampaignRow::mean_saturated_s);
    // invalid runs (none unless the campaign changed under us) are counted with the diverged
    const long div = s.diverged + s.invalid;
    md << "| " << ci << " |";
    for (int g = 0; g < c.proto.grid_size(); ++g) md << " `" << s.rows.front()->values[g] << "` |";
    md << " " << s.rows.size() << " | " << s.converged << " | " << s.not_converged << " | " << div << " | "
       << q(rms, 0.5) << " (" << q(rms, 0.05) << "-" << q(rms, 0.95) << ") | " << q(tail, 0.5) << " | " << q(tv, 0.5)
       << " (" << q(tv, 0.05) << "-" << q(tv, 0.95) << ") | " << (settle.empty() ? std::string("never") : q(settle, 0.5))
       << " | " << q(saturated, 0.5) << " |\n";
    xtics << (xtics.tellp() ? ", " : "") << GnuplotString(CaseLabel(c, *s.rows.front())) << " " << ci;
    if (rms.empty()) continue;
    std::ostringstream dat;  // one line per run that ran: RMS e, TV(tau)
    for (const CampaignRow* r : s.rows) {
      if (Ran(*r)) dat << Num(r->rms_e_steady_m) << " " << Num(r->mean_tv_tau_per_s) << "\n";
    }
    const std::string file = "plot/case_" + std::to_string(ci) + ".dat";
    WriteFileAtomically(dir + "/" + file, dat.str());
    const std::string x = "(" + std::to_string(ci) + ")";
    plots_rms += (plots_rms.empty() ? "" : ", ") + GnuplotString(file) + " using " + x + ":($1 > 0 ? $1 : NaN) lc " +
                 std::to_string(ci % 8 + 1);
    plots_tv += (plots_tv.empty() ? "" : ", ") + GnuplotString(file) + " using " + x + ":($2 > 0 ? $2 : NaN) lc " +
                std::to_string(ci % 8 + 1);
  }
  md << "\n![RMS e over the steady window, per case](box_rms_e.png)\n\n"
     << "![TV(tau) per case](box_tv_tau.png)\n\n"
     << "Per-run figures: `runs.csv`; per-case quantiles: `cases.csv` (docs/campaigns.md).\n";
  if (!plots_rms.empty()) {
    gp << "set terminal pngcairo size 1300,800 font ',10' noenhanced\n"
       << "set style data boxplot\nset style boxplot outliers pointtype 7\nset pointsize 0.5\nset style fill solid 0.3\n"
       << "set logscale y\nunset key\nset grid ytics\nset bmargin 17\n"
       << "set xtics (" << xtics.str() << ") rotate by -35 left\n"
       << "set xrange [-0.6:" << (by_case.rbegin()->first + 0.6) << "]\n"
       << "set output 'box_rms_e.png'\nset ylabel 'RMS e over the steady window [m]'\nplot " << plots_rms << "\n"
       << "set output 'box_tv_tau.png'\nset ylabel 'mean TV(tau) over the steady window [m/s^2 per s]'\nplot "
       << plots_tv << "\n";
    WriteFileAtomically(dir + "/report.gp", gp.str());
    RunGnuplot(dir, "report.gp");
  }
  WriteFileAtomically(dir + "/report.md", md.str());
}

void WriteAll(const std::string& dir, const LoadedCampaign& c, Shard shard, const std::vector<CampaignRow>& rows,
              const nlohmann::ordered_json& meta, bool report) {
  MakeRunDirectories(dir, dir);
  WriteFileAtomically(dir + "/runs.csv", RunsCsv(c.columns, rows));
  WriteFileAtomically(dir + "/cases.csv", CasesCsv(c, rows));
  WriteFileAtomically(dir + "/campaign.json", meta.dump(2) + "\n");
  if (report) WriteReport(dir, c, shard, rows);
}

}  // namespace

LoadedCampaign LoadCampaignFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) throw ScenarioError(path + ": cannot open the campaign file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  LoadedCampaign c;
  c.path = path;
  pb::TextFormat::ParseInfoTree tree;
  ParseTextFormat(text, path, &c.proto, &tree);
  const config::Campaign& p = c.proto;
  auto fail = [&](const std::string& name, int index, const std::string& field, const std::string& what) -> void {
    throw ScenarioError(path + ":" + std::to_string(LineOf(tree, p, name, index)) + ": " + field + ": " + what);
  };
  if (!p.has_base() || p.base().empty()) fail("base", -1, "base", "missing; expected base: \"SCENARIO.pbtxt\"");
  if (!p.has_seeds() || p.seeds() < 1 || p.seeds() > kMaxSeeds) {
    fail("seeds", -1, "seeds", "expected an integer in [1, " + std::to_string(kMaxSeeds) + "]");
  }
  c.seeds = p.seeds();
  if (!p.has_seed()) c.proto.set_seed(1);
  const std::filesystem::path base = std::filesystem::path(path).parent_path() / p.base();
  try {
    c.base = LoadScenarioFile(base.string());
  } catch (const ScenarioError& e) {
    fail("base", -1, "base", e.what());
  }
  c.hash = Fnv1aHex(text + "\n" + c.base.hash);
  // Every path must resolve on the base, and every value set.
  for (int g = 0; g < p.grid_size(); ++g) {
    const std::string field = "grid[" + std::to_string(g) + "]";
    const auto& gr = p.grid(g);
    if (gr.value_size() == 0) fail("grid", g, field + ".value", "missing; expected at least one value");
    config::Scenario probe = c.base.proto;
    try {
      for (const std::string& v : gr.value()) {
        // runs.csv keeps one run per line
        if (v.find_first_of("\r\n") != std::string::npos) throw std::invalid_argument("'" + v + "': expected one line");
        for (const Leaf& l : ResolvePath(&probe, gr.field())) SetFromText(l, v);
      }
    } catch (const std::invalid_argument& e) {
      fail("grid", g, field + ".field '" + gr.field() + "'", e.what());
    }
    if (c.cases > kMaxRuns / gr.value_size()) fail("grid", g, field, "too many cases");
    c.cases *= gr.value_size();
  }
  for (int d = 0; d < p.draw_size(); ++d) {
    const std::string field = "draw[" + std::to_string(d) + "]";
    const auto& dr = p.draw(d);
    if (!dr.has_min() || !dr.has_max()) fail("draw", d, field, "expected both min and max");
    if (!(std::isfinite(dr.min()) && std::isfinite(dr.max()) && dr.min() <= dr.max())) {
      fail("draw", d, field, "expected finite min <= max");
    }
    config::Scenario probe = c.base.proto;
    try {
      for (const Leaf& l : ResolvePath(&probe, dr.field())) {  // the path and its type, in the schema
        if (l.field->cpp_type() != FieldDescriptor::CPPTYPE_DOUBLE) {
          throw std::invalid_argument(l.path + " is of type " + l.field->cpp_type_name() + "; draws set doubles only");
        }
      }
    } catch (const std::invalid_argument& e) {
      fail("draw", d, field + ".field '" + dr.field() + "'", e.what());
    }
  }
  for (int f = 0; f < p.seed_field_size(); ++f) {
    config::Scenario probe = c.base.proto;
    try {
      for (const Leaf& l : ResolvePath(&probe, p.seed_field(f))) {  // the path must exist in the schema
        const auto t = l.field->cpp_type();
        if (t != FieldDescriptor::CPPTYPE_UINT64 && t != FieldDescriptor::CPPTYPE_INT64 &&
            t != FieldDescriptor::CPPTYPE_UINT32 && t != FieldDescriptor::CPPTYPE_INT32) {
          throw std::invalid_argument(l.path + " is not an integer");
        }
      }
    } catch (const std::invalid_argument& e) {
      fail("seed_field", f, "seed_field[" + std::to_string(f) + "] '" + p.seed_field(f) + "'", e.what());
    }
  }
  if (p.has_horizon_s() && !(p.horizon_s() > 0.0)) fail("horizon_s", -1, "horizon_s", "expected > 0");
  if (c.cases > kMaxRuns / c.seeds) fail("seeds", -1, "seeds", "cases x seeds exceeds " + std::to_string(kMaxRuns));
  // Every case through the scenario loader's checks, at its first and last
  // seed index (seed fields: seed + j must fit) with every draw at the min
  // and at the max of its range; and every case must draw the same leaves
  // (the columns), so that seed index j draws the same values in all of them.
  std::vector<std::string> values;
  std::vector<int> seeded(p.seed_field_size(), 0);
  for (long k = 0; k < c.cases; ++k) {
    for (const int j : {0, c.seeds - 1}) {
      for (const DrawAt at : {DrawAt::kMin, DrawAt::kMax}) {
        const long run = k * c.seeds + j;
        std::string what = "case " + std::to_string(k);
        std::vector<std::string> columns;
        try {
          values.clear();
          const config::Scenario s = Apply(c, run, &values, at, &columns);
          if (k == 0 && j == 0 && at == DrawAt::kMin) c.columns = columns;
          what = "case " + std::to_string(k);
          for (int g = 0; g < p.grid_size(); ++g) {
            what += std::string(g ? ", " : " (") + p.grid(g).field() + " = " + values[g] + (g + 1 == p.grid_size() ? ")" : "");
          }
          what += ", seed index " + std::to_string(j) +
                  (p.draw_size() ? std::string(", every draw at its ") + (at == DrawAt::kMin ? "min" : "max") : "");
          if (columns != c.columns) {
            throw ScenarioError("its draws set " + std::to_string(columns.size() - p.grid_size()) + " field(s), case 0's " +
                                std::to_string(c.columns.size() - p.grid_size()) +
                                "; every case must have the fields a draw names");
          }
          for (int f = 0; f < p.seed_field_size(); ++f) {
            config::Scenario copy = s;
            seeded[f] += !ResolvePath(&copy, p.seed_field(f), false).empty();
          }
          const std::string name = ScenarioName(c, run);
          try {
            LoadScenarioText(PrintScenario(s), name);
          } catch (const ScenarioError& e) {
            // The loader names a line of the generated text: keep its field and message.
            std::string m = e.what();
            if (m.rfind(name + ":", 0) == 0) {
              m = m.substr(name.size() + 1);
              const size_t colon = m.find(": ");
              if (colon != std::string::npos && m.find_first_not_of("0123456789:") >= colon) m = m.substr(colon + 2);
            }
            throw ScenarioError(m);
          }
        } catch (const std::invalid_argument& e) {  // ScenarioError, or a value out of its type's range
          const int line = p.grid_size() ? LineOf(tree, p, "grid", 0) : 1;
          throw ScenarioError(path + ":" + std::to_string(line) + ": " + what + " is not a valid scenario: " + e.what());
        }
      }
    }
  }
  for (int f = 0; f < p.seed_field_size(); ++f) {
    if (!seeded[f]) {
      fail("seed_field", f, "seed_field[" + std::to_string(f) + "] '" + p.seed_field(f) + "'",
           "no case has this field's block; nothing would be seeded");
    }
  }
  return c;
}

std::string RunScenarioText(const LoadedCampaign& c, long run, std::vector<std::string>* values) {
  return PrintScenario(Apply(c, run, values));
}

Shard ParseShard(const std::string& text, const std::string& label) {
  const size_t slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    s.index = ParseNumber<int>(text.substr(0, slash), "");
    s.count = ParseNumber<int>(text.substr(slash + 1), "");
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(label + " '" + text + "': expected I/N with 1 <= I <= N");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument(label + " '" + text + "': expected I/N with 1 <= I <= N");
  }
  return s;
}

std::vector<CampaignRow> RunCampaign(const LoadedCampaign& c, Shard shard, int jobs,
                                     const std::function<void(long, long)>& progress) {
  std::vector<long> runs;
  for (long r = shard.index - 1; r < c.runs(); r += shard.count) runs.push_back(r);
  std::vector<CampaignRow> rows(runs.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::string error;
  auto work = [&] {
    for (size_t i = next++; i < runs.size(); i = next++) {
      try {
        rows[i] = RunOne(c, runs[i]);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = ScenarioName(c, runs[i]) + ": " + e.what();
        next = runs.size();  // stop the others
      }
      ++done;
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(runs.size())));
  std::vector<std::thread> workers;
  // Whatever happens here (a thread that cannot start, a throwing progress),
  // the workers are stopped and joined before the rows go out of scope.
  struct Joiner {
    std::vector<std::thread>* threads;
    std::atomic<size_t>* next;
    size_t end;
    ~Joiner() {
      *next = end;
      for (std::thread& t : *threads) {
        if (t.joinable()) t.join();
      }
    }
  } joiner{&workers, &next, runs.size()};
  for (int k = 0; k < n; ++k) workers.emplace_back(work);
  while (done < runs.size()) {
    {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error.empty()) break;
    }
    if (progress) progress(static_cast<long>(done), static_cast<long>(runs.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& t : workers) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  if (progress) progress(static_cast<long>(runs.size()), static_cast<long>(runs.size()));
  return rows;
}

void WriteCampaignResults(const std::string& dir, const LoadedCampaign& c, Shard shard,
                          const std::vector<CampaignRow>& rows, bool report) {
  WriteAll(dir, c, shard, rows, CampaignJson(c, shard, rows.size()), report);
}

void MergeCampaignResults(const std::string& dir, const std::vector<std::string>& shard_dirs,
                          const std::string& campaign, bool report) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: expected the folders of the shards");
  std::vector<CampaignRow> rows;
  std::set<int> seen;
  std::string hash, campaign_path, software;
  int count = 0;
  long total = 0;
  std::vector<std::string> columns;
  for (const std::string& d : shard_dirs) {
    std::ifstream in(d + "/campaign.json");
    if (!in) throw std::invalid_argument(d + "/campaign.json: cannot open (not a `swarm sweep` folder?)");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const std::exception& e) {
      throw std::invalid_argument(d + "/campaign.json: " + e.what());
    }
    const std::string where = d + "/campaign.json";
    std::string shard_text, this_hash, this_software, this_campaign;
    long this_total = 0;
    std::vector<std::string> this_columns;
    try {
      shard_text = j.at("shard").get<std::string>();
      this_hash = j.at("campaign_hash").get<std::string>();
      this_software = j.at("software").get<std::string>();
      this_campaign = j.at("campaign").get<std::string>();
      this_total = j.at("runs_total").get<long>();
      this_columns = j.at("columns").get<std::vector<std::string>>();
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(where + ": expected software, campaign, campaign_hash, shard, columns and "
                                  "runs_total as `swarm sweep` writes them (" + e.what() + ")");
    }
    const Shard s = ParseShard(shard_text, where + ": shard");
    if (hash.empty()) {
      hash = this_hash;
      campaign_path = this_campaign;
      software = this_software;
      count = s.count;
      total = this_total;
      columns = this_columns;
    } else if (this_software != software) {
      throw std::invalid_argument(where + ": written by " + this_software + ", the first folder by " + software);
    } else if (this_hash != hash) {
      throw std::invalid_argument(where + ": another campaign (campaign_hash " + this_hash +
                                  ", the first folder's is " + hash + ")");
    } else if (s.count != count) {
      throw std::invalid_argument(where + ": shard " + shard_text + " of another split (the first is of " +
                                  std::to_string(count) + ")");
    }
    if (!seen.insert(s.index).second) throw std::invalid_argument(where + ": shard " + std::to_string(s.index) + " given twice");
    std::vector<CampaignRow> part = ParseRunsCsv(d + "/runs.csv", columns.size());
    for (const CampaignRow& r : part) {
      if (r.run % count != s.index - 1 || r.run < 0 || r.run >= total) {
        throw std::invalid_argument(d + "/runs.csv: run " + std::to_string(r.run) + " is not in shard " +
                                    std::to_string(s.index) + "/" + std::to_string(count));
      }
    }
    rows.insert(rows.end(), part.begin(), part.end());
  }
  if (static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int i = 1; i <= count; ++i) {
      if (!seen.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    }
    throw std::invalid_argument("merge: shards missing: " + missing + " of " + std::to_string(count));
  }
  std::sort(rows.begin(), rows.end(), [](const CampaignRow& a, const CampaignRow& b) { return a.run < b.run; });
  for (long r = 0; r < total; ++r) {
    if (r >= static_cast<long>(rows.size()) || rows[r].run != r) {
      throw std::invalid_argument("merge: run " + std::to_string(r) + " is missing or repeated");
    }
  }
  if (static_cast<long>(rows.size()) != total) throw std::invalid_argument("merge: more rows than runs");
  // The campaign itself, for cases.csv and campaign.json: loaded again, and
  // it must be the one the shards ran.
  if (!campaign.empty()) campaign_path = campaign;
  LoadedCampaign c = LoadCampaignFile(campaign_path);
  if (c.hash != hash) {
    throw std::invalid_argument(campaign_path + ": changed since the shards ran (campaign_hash " + c.hash + ", theirs " +
                                hash + ")");
  }
  // Each row must be the run it says: its case, seed index and varied values
  // as the campaign gives them for its run index.
  for (const CampaignRow& r : rows) {
    std::vector<std::string> values;
    Apply(c, r.run, &values);  // the values alone: no need to print the scenario
    if (r.case_index != r.run / c.seeds || r.seed_index != r.run % c.seeds || r.values != values) {
      throw std::invalid_argument("merge: run " + std::to_string(r.run) +
                                  ": its case, seed index or values are not what the campaign gives for that run");
    }
  }
  WriteAll(dir, c, Shard{}, rows, CampaignJson(c, Shard{1, 1}, rows.size()), report);
}

}  // namespace swarm::engine
