#include "engine/report/report.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "engine/outputs/output.h"

namespace swarm::engine {
namespace {

constexpr int kMaxPlotted = 16;

// report.gp's gnuplot function c(i, s, a): the column of signal s
// (SignalId), axis a of vehicle i (from 1) in timeseries.csv, and with i = 1
// in plot/full_<k>.bin. Each signal's index is a gnuplot variable too:
// sig_p = 0, sig_pd = 1, ... (for users' own figures; the report's name
// columns by number, PlotColumn).
std::string ColumnFunction() {
  std::string f = "c(i, s, a) = 2 + (i - 1) * " + std::to_string(kColumnsPerVehicle) + " + s * 3 + a\n";
  for (size_t k = 0; k < kSignalCount; ++k) f += "sig_" + std::string(kSignals[k].column) + " = " + std::to_string(k) + "\n";
  return f;
}

std::string Num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// The column of signal s, axis a in a plotted vehicle's file (the layout of
// both plot/full_<k>.bin and plot/steady_<k>.bin, with their own signals,
// and of vehicle 1 in timeseries.csv):
// gnuplot's c(1, s, a). Figures name it as a number: `using 1:8` is read
// straight from the parsed line, while `using 1:(column(c(1,2,0)))`
// evaluates an expression per point (and gnuplot arms its SIGFPE handler
// for each one), which was a quarter of the paper report's time.
int PlotColumn(size_t signal, int axis) { return 2 + static_cast<int>(signal) * 3 + axis; }

// Three stacked panels (x, y, z) of one signal for every vehicle. `file` is
// a gnuplot expression of i naming vehicle i's data file; `signal` the
// signal's index in that file's layout.
std::string AxisPanels(const std::string& png, const std::string& title, size_t signal, const std::string& ylabel,
                       int n, const std::string& file) {
  std::ostringstream g;
  g << "set output '" << png << "'\n"
    << "set multiplot layout 3,1 title '" << title << "'\n";
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    g << "set ylabel '" << ylabel << " " << axes[a] << "'\n"
      << (a == 2 ? "set xlabel 't [s]'\n" : "unset xlabel\n")
      << "plot for [i=1:" << n << "] " << file << " using 1:" << PlotColumn(signal, a)
      << " with lines lw 1.2 title (" << a << " == 0 ? sprintf('UAV %d', ids[i]) : '')\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

// Indices (0-based) of the vehicles the per-vehicle figures draw.
// Every vehicle up to kMaxPlotted, else kMaxPlotted spread evenly over the ids.
std::vector<int> SpreadVehicles(int n) {
  std::vector<int> shown;
  if (n <= kMaxPlotted) {
    for (int i = 0; i < n; ++i) shown.push_back(i);
    return shown;
  }
  for (int k = 0; k < kMaxPlotted; ++k) shown.push_back(static_cast<int>(std::lround(k * (n - 1.0) / (kMaxPlotted - 1))));
  return shown;
}

// The spread ones, and the vehicle of the largest tail error in place of a
// middle one if it is not among them.
std::vector<int> PlottedVehicles(const Summary& s, int n) {
  std::vector<int> shown = SpreadVehicles(n);
  if (n <= kMaxPlotted) return shown;
  int worst = -1;
  double worst_e = -1.0;
  for (const VehicleFigures& v : s.vehicles) {
    if (v.max_abs_e_tail_m > worst_e) {
      worst_e = v.max_abs_e_tail_m;
      worst = v.id - 1;
    }
  }
  if (worst >= 0 && std::find(shown.begin(), shown.end(), worst) == shown.end()) {
    shown[static_cast<size_t>(kMaxPlotted / 2)] = worst;  // in place of a middle one
    std::sort(shown.begin(), shown.end());
  }
  return shown;
}

// One vehicle's cells (WriteCsvRow's layout) from p, at the comma before
// its first one: the sample, and where its last cell ends; null at a cell
// that is not ",<number>" (*comma: whether its comma was there). to_chars
// writes NaN (a vehicle that does not control) as "nan" or "-nan", which
// from_chars reads back.
const char* ParseVehicleCells(const char* p, const char* end, VehicleSample* v, bool* comma) {
  double cells[kColumnsPerVehicle];
  for (size_t c = 0; c < kColumnsPerVehicle; ++c) {
    *comma = p < end && *p == ',';
    if (!*comma) return nullptr;
    const std::from_chars_result r = std::from_chars(p + 1, end, cells[c]);
    if (r.ec != std::errc()) return nullptr;
    p = r.ptr;
  }
  for (size_t k = 0; k < kSignalCount; ++k) SignalOf(*v, k) = core::Vec3(cells[3 * k], cells[3 * k + 1], cells[3 * k + 2]);
  return p;
}

// Vehicle index i's time and signals from every row of a timeseries.csv
// (WriteCsvRow's layout), reading no other vehicle's cells.
void ReadVehicleFromCsv(const std::string& path, int i, std::vector<double>* t, std::vector<VehicleSample>* samples) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("report: cannot read " + path);
  std::string line;
  std::getline(in, line);  // the header
  const size_t first = 1 + static_cast<size_t>(i) * kColumnsPerVehicle;  // its first cell's column
  for (long row = 2; std::getline(in, line); ++row) {
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    const auto where = [&] { return path + ":" + std::to_string(row); };
    double time = 0.0;
    const std::from_chars_result r = std::from_chars(p, end, time);
    if (r.ec != std::errc()) throw std::runtime_error(where() + ": expected a number for vehicle " + std::to_string(i + 1));
    p = r.ptr;
    // At the comma before column 1; on to the one before its first cell.
    for (size_t c = 1; c < first && p != nullptr; ++c) {
      p = p + 1 < end ? static_cast<const char*>(std::memchr(p + 1, ',', static_cast<size_t>(end - p - 1))) : nullptr;
    }
    if (p == nullptr) throw std::runtime_error(where() + ": too few columns");
    VehicleSample v;
    bool comma = false;
    if (ParseVehicleCells(p, end, &v, &comma) == nullptr) {
      throw std::runtime_error(where() + (comma ? ": expected a number for vehicle " + std::to_string(i + 1) : ": too few columns"));
    }
    t->push_back(time);
    samples->push_back(v);
  }
}

// The same from the rows' offsets that `index` noted as the file was
// written: vehicle i's cells alone, a few hundred bytes a row. The file's
// pages may have left the page cache (engine::OutputFile lets them go), so
// the kernel is first told every range that will be read (it fetches them
// together), then each is read. A row whose cells are not where the index
// says (the file changed since) is an error, not read from the wrong place.
void ReadVehicleCells(const std::string& path, const CsvIndex& index, int i, std::vector<double>* t,
                      std::vector<VehicleSample>* samples) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("report: cannot read " + path + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  const size_t rows = index.rows();
  for (size_t r = 0; r < rows; ++r) {
    const auto [first, last] = index.Cells(r, i);
    ::posix_fadvise(fd, static_cast<off_t>(first), static_cast<off_t>(last - first), POSIX_FADV_WILLNEED);  // a hint
  }
  t->reserve(rows);
  samples->reserve(rows);
  std::string buffer;
  for (size_t r = 0; r < rows; ++r) {
    const auto where = [&] { return path + ":" + std::to_string(r + 2); };  // line 1 is the header
    const auto [first, last] = index.Cells(r, i);
    buffer.resize(last - first);
    size_t got = 0;
    while (got < buffer.size()) {
      const ssize_t k = ::pread(fd, buffer.data() + got, buffer.size() - got, static_cast<off_t>(first + got));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) throw std::runtime_error(where() + ": cannot read vehicle " + std::to_string(i + 1) + "'s cells" +
                                           (k < 0 ? std::string(": ") + std::strerror(errno) : std::string(" (the file is shorter)")));
      got += static_cast<size_t>(k);
    }
    const char* const end = buffer.data() + buffer.size();
    VehicleSample v;
    bool comma = false;
    const char* const p = ParseVehicleCells(buffer.data(), end, &v, &comma);
    if (p == nullptr) {
      throw std::runtime_error(where() + ": expected a number for vehicle " + std::to_string(i + 1) +
                               " where the file was written (it changed since)");
    }
    if (p != end) {
      throw std::runtime_error(where() + ": vehicle " + std::to_string(i + 1) +
                               "'s cells do not end where the file was written (it changed since)");
    }
    t->push_back(index.t(r));
    samples->push_back(v);
  }
}

}  // namespace

void RunGnuplot(const std::string& dir, const std::string& script, int parts) {
  const pid_t parent = getpid();
  std::vector<pid_t> pids;
  for (int part = 1; part <= parts; ++part) {
    // parts > 1: `gnuplot -e part=K` draws the K-th part of the figures,
    // all parts at once (report.gp has one per core).
    const std::string define = "part=" + std::to_string(parts > 1 ? part : 0);
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      // gnuplot dies with us: a monitor stopped mid-report leaves no orphan.
      if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(125);
      if (chdir(dir.c_str()) != 0) _exit(126);
      execlp("gnuplot", "gnuplot", "-e", define.c_str(), script.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    pids.push_back(pid);
  }
  int worst = 0;
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) worst = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  if (worst != 0) {
    throw std::runtime_error("gnuplot " + dir + "/" + script + " failed (exit " + std::to_string(worst) +
                             "; is gnuplot installed? tools/setup.sh installs gnuplot-nox)");
  }
}

ReportTrace::ReportTrace(int vehicles) : ReportTrace(vehicles, SpreadVehicles(vehicles)) {}

ReportTrace::ReportTrace(int vehicles, std::vector<int> kept)
    : n_(vehicles), kept_(std::move(kept)), samples_(kept_.size()) {
  SWARM_ASSERT(std::is_sorted(kept_.begin(), kept_.end()));
}

void ReportTrace::Add(const StepRecord& r) {
  SWARM_ASSERT(static_cast<int>(r.vehicles.size()) == n_);
  t_.push_back(r.t_s);
  for (size_t k = 0; k < kept_.size(); ++k) samples_[k].push_back(r.vehicles[static_cast<size_t>(kept_[k])]);
}

const std::vector<VehicleSample>* ReportTrace::Of(int i) const {
  const auto it = std::lower_bound(kept_.begin(), kept_.end(), i);
  return it == kept_.end() || *it != i ? nullptr : &samples_[static_cast<size_t>(it - kept_.begin())];
}

void WriteReport(const std::string& dir, const std::string& title, const std::string& description,
                 const Summary& s, const std::vector<StepRecord>& records) {
  if (records.empty()) throw std::invalid_argument("report: no records");
  const int n = static_cast<int>(records.front().vehicles.size());
  ReportTrace trace(n, PlottedVehicles(s, n));
  for (const StepRecord& r : records) trace.Add(r);
  WriteReport(dir, title, description, s, trace);
}

void WriteReport(const std::string& dir, const std::string& title, const std::string& description,
                 const Summary& s, const ReportTrace& trace, const CsvIndex* csv) {
  if (trace.t().empty()) throw std::invalid_argument("report: no records");
  const int n = trace.vehicles();
  // gnuplot reads a file once per curve, so one wide file made a 50-vehicle
  // report take minutes: each plotted vehicle gets its own small files,
  // plot/full_<k>.bin (the whole run at about 1000 rows: t and the signals of
  // timeseries.csv) and plot/steady_<k>.bin (the steady window at every
  // control step: t, e, tau), as little-endian doubles, which gnuplot reads
  // without parsing text (a third of the report's time with 16 vehicles
  // when they were CSV).
  MakeDirectories(dir + "/plot");
  // A figure with a hundred curves shows nothing and takes gnuplot seconds
  // per figure: the per-vehicle figures draw at most kMaxPlotted vehicles,
  // evenly spread over the ids, the one with the largest tail error always
  // among them (the metrics table below has every vehicle).
  const std::vector<int> shown = PlottedVehicles(s, n);
  const int m = static_cast<int>(shown.size());
  const auto number = [](std::string& out, double x) {
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    char bytes[8];
    for (int b = 0; b < 8; ++b) bytes[b] = static_cast<char>((bits >> (8 * b)) & 0xff);
    out.append(bytes, 8);
  };
  const auto cells = [&number](std::string& out, const core::Vec3& x) {
    for (int a = 0; a < 3; ++a) number(out, x[a]);
  };
  std::string read_back;  // the vehicles drawn from timeseries.csv
  size_t full_rows = 0, steady_rows = 0;  // of the plotted vehicles' files, at most
  for (int k = 0; k < m; ++k) {
    const int i = shown[static_cast<size_t>(k)];
    const std::vector<double>* t = &trace.t();
    const std::vector<VehicleSample>* samples = trace.Of(i);
    std::vector<double> csv_t;
    std::vector<VehicleSample> csv_samples;
    if (samples == nullptr) {
      if (csv != nullptr && csv->vehicles() == n) {
        ReadVehicleCells(dir + "/timeseries.csv", *csv, i, &csv_t, &csv_samples);
      } else {
        ReadVehicleFromCsv(dir + "/timeseries.csv", i, &csv_t, &csv_samples);
      }
      t = &csv_t;
      samples = &csv_samples;
      read_back += " " + std::to_string(i + 1);
    }
    const size_t rows = t->size();
    const size_t stride = std::max<size_t>(1, rows / 1000);
    size_t steady_rows_k = 0;
    std::string full, window;
    for (size_t r = 0; r < rows; ++r) {
      const VehicleSample& v = (*samples)[r];
      if (r % stride == 0 || r + 1 == rows) {
        number(full, (*t)[r]);
        for (const SignalInfo& sig : kSignals) cells(full, v.*sig.field);
      }
      if ((*t)[r] < s.steady_from_s - 1e-9) continue;
      ++steady_rows_k;
      number(window, (*t)[r]);
      cells(window, v.e_m);
      cells(window, v.tau_mps2);
    }
    WriteFileAtomically(dir + "/plot/full_" + std::to_string(k + 1) + ".bin", full);
    WriteFileAtomically(dir + "/plot/steady_" + std::to_string(k + 1) + ".bin", window);
    full_rows = std::max(full_rows, (rows + stride - 1) / stride);
    steady_rows = std::max(steady_rows, steady_rows_k);
  }
  // A file's records: its columns (docs/output-format.md), native to gnuplot.
  const std::string full_format = " binary format='%" + std::to_string(1 + kColumnsPerVehicle) + "double' endian=little";
  const std::string file = "full(i)" + full_format, steady = "steady(i) binary format='%7double' endian=little";
  const double horizon = s.horizon_s;
  std::ostringstream g;
  g << "# Figures of the run, from plot/full_<k>.bin and plot/steady_<k>.bin of the k-th plotted vehicle,\n"
    << "# vehicle ids[k] (columns: docs/output-format.md).\n"
    << "set datafile separator ','\n"
    << "set key outside right top\n"
    << "set grid\n"
    << ColumnFunction()
    << "full(i) = sprintf('plot/full_%d.bin', i)\n"
    << "steady(i) = sprintf('plot/steady_%d.bin', i)\n"
    << "set terminal pngcairo size 1100,800 font ',10'\n"
    << "array ids[" << m << "] = [";
  for (int k = 0; k < m; ++k) g << (k ? "," : "") << shown[static_cast<size_t>(k)] + 1;
  g << "]\n";
  // One part per core, drawn by that many gnuplot processes at once
  // (RunGnuplot; a process per figure cost more than it saved: each one
  // loads its fonts), the figures spread over them by their points: which
  // figure is largest depends on the horizon and the vehicles (a fixed split
  // of the paper scenario's figures in two gave one part twice the other's
  // time with 16 vehicles). `gnuplot report.gp` alone draws them all.
  std::vector<std::pair<double, std::string>> figures;  // (points, gnuplot commands)
  const double fm = static_cast<double>(m), fr = static_cast<double>(full_rows), sr = static_cast<double>(steady_rows);
  g << "if (!exists(\"part\")) part = 0\n"
    // Fig. 4's markers: every tenth of the run.
    << "stats full(1)" << full_format << " using 1 nooutput\n"
    << "m = int(STATS_records / 10)\nm = m < 1 ? 1 : m\n";
  // Fig. 4: desired (black) and achieved trajectories, markers every tenth of the run.
  std::ostringstream f3, top;
  // Columns of north, east and down of p and p^d (altitude is -down).
  const auto xyz = [](SignalId sig, bool three_d) {
    const size_t k = Index(sig);
    std::string u = std::to_string(PlotColumn(k, 0)) + ":" + std::to_string(PlotColumn(k, 1));
    return three_d ? u + ":(-$" + std::to_string(PlotColumn(k, 2)) + ")" : u;
  };
  const std::string pd3 = xyz(SignalId::pd_m, true), p3 = xyz(SignalId::p_m, true);
  const std::string pd2 = xyz(SignalId::pd_m, false), p2 = xyz(SignalId::p_m, false);
  f3 << "set output 'fig4_trajectory_3d.png'\n"
     << "set title 'Fig. 4: desired (black, squares) and achieved (colour, *) trajectories'\n"
     << "set xlabel 'north [m]'\nset ylabel 'east [m]'\nset zlabel 'altitude [m]' rotate\n"
     << "set view 60, 30\n"
     << "splot for [i=1:" << m << "] " << file << " using " << pd3 << " with lines lc black notitle, \\\n"
     << "      for [i=1:" << m << "] " << file << " using " << p3 << " with lines lw 1.5 lc i title sprintf('UAV %d', ids[i]), \\\n"
     << "      for [i=1:" << m << "] " << file << " every m using " << pd3 << " with points pt 4 ps 1.5 lc black notitle, \\\n"
     << "      for [i=1:" << m << "] " << file << " every m using " << p3 << " with points pt 3 ps 1.5 lc i notitle\n"
     << "unset title\n";
  top << "set output 'fig4_trajectory_top.png'\n"
      << "set title 'Fig. 4 (top view): desired (black, squares) and achieved (colour, *)'\n"
      << "set xlabel 'north [m]'\nset ylabel 'east [m]'\n"
      << "plot for [i=1:" << m << "] " << file << " using " << pd2 << " with lines lc black notitle, \\\n"
      << "     for [i=1:" << m << "] " << file << " using " << p2 << " with lines lw 1.5 lc i title sprintf('UAV %d', ids[i]), \\\n"
      << "     for [i=1:" << m << "] " << file << " every m using " << pd2 << " with points pt 4 ps 1.5 lc black notitle, \\\n"
      << "     for [i=1:" << m << "] " << file << " every m using " << p2 << " with points pt 3 ps 1.5 lc i notitle\n"
      << "unset title\n";
  figures.push_back({2.0 * fm * fr, f3.str()});
  figures.push_back({2.0 * fm * fr, top.str()});
  figures.push_back({3.0 * fm * fr, AxisPanels("fig5_errors.png", "Fig. 5: position errors e = p - p^d", Index(SignalId::e_m), "e [m]", m, file)});
  figures.push_back({3.0 * fm * fr, AxisPanels("fig6_coupled_errors.png", "Fig. 6: coupled errors e^c (Eq. 46)", Index(SignalId::ec_m), "e^c [m]", m, file)});
  figures.push_back({3.0 * fm * fr, AxisPanels("fig7_control.png", "Fig. 7: controller output tau = tau_s + tau_f", Index(SignalId::tau_mps2), "tau [m/s^2]", m, file)});
  figures.push_back({3.0 * fm * fr, AxisPanels("sliding.png", "Sliding variable s", Index(SignalId::s), "s", m, file)});
  figures.push_back({3.0 * fm * sr, AxisPanels("fig5_errors_steady.png", "Position errors in the steady window", 0, "e [m]", m, steady)});
  figures.push_back({3.0 * fm * sr, AxisPanels("fig7_control_steady.png", "Controller output in the steady window (every control step)", 1,
                                               "tau [m/s^2]", m, steady)});
  const NetworkFigures& nf = s.network;
  if (nf.impaired) {
    // The live graph over time (step lines) and the timeline of events.
    std::ostringstream graph, events;
    graph << "t,vehicles,live_edges,algebraic_connectivity,min_eig_h_sym,cut_off\n";
    for (const LiveGraphPoint& p : nf.live_graph) {
      graph << p.t_s << "," << p.vehicles << "," << p.live_edges << "," << p.algebraic_connectivity << ","
            << p.min_eig_h_sym << "," << p.cut_off << "\n";
    }
    graph << horizon << "," << nf.live_graph.back().vehicles << "," << nf.live_graph.back().live_edges << ","
          << nf.live_graph.back().algebraic_connectivity << "," << nf.live_graph.back().min_eig_h_sym << ","
          << nf.live_graph.back().cut_off << "\n";
    // Event codes: 1 failed, 2 frozen, 3 no leader, 4 running again, 5 edge dropped, 6 edge back, 7 leader lost, 8 leader back.
    const std::vector<std::string> kinds = {"failed", "frozen", "no leader", "running", "edge dropped", "edge back", "leader lost", "leader back", "lost"};
    events << "t,vehicle,code\n";
    for (const NetworkEvent& e : nf.events) {
      const auto it = std::find(kinds.begin(), kinds.end(), e.event);
      events << e.t_s << "," << e.vehicle << "," << (it - kinds.begin()) + 1 << "\n";
    }
    WriteFileAtomically(dir + "/plot/network_graph.csv", graph.str());
    WriteFileAtomically(dir + "/plot/network_events.csv", events.str());
    std::ostringstream net;  // the network figure's part
    net << "stats 'plot/network_events.csv' using 1 nooutput\nevents = STATS_records\n"
      << "set output 'fig8_network.png'\n"
      << "set multiplot layout 3,1 title 'Network and faults (docs/network.md)'\n"
      << "set xrange [0:" << horizon << "]\nset yrange [*:*]\nset autoscale y\nset key outside right top\n"
      << "set ylabel 'connectivity'\n"
      << "plot 'plot/network_graph.csv' using 1:4 with steps lw 1.5 title 'lambda_2 (edges heard both ways)', \\\n"
      << "     '' using 1:5 with steps lw 1.5 title 'min eig (H_{live}+H_{live}^T)/2'\n"
      << "set ylabel 'count'\n"
      << "plot 'plot/network_graph.csv' using 1:3 with steps lw 1.5 title 'live edges (directed)', \\\n"
      << "     '' using 1:2 with steps lw 1.5 title 'vehicles controlling', '' using 1:6 with steps lw 1.5 title 'cut off from the leader'\n"
      << "set ylabel 'vehicle'\nset xlabel 't [s]'\nset yrange [0.5:" << n + 0.5 << "]\nset ytics 1\n"
      << "if (events > 0) { plot for [c=1:9] 'plot/network_events.csv' using 1:(column(3) == c ? column(2) : NaN) "
         "with points pt c ps 1.2 title word('failed frozen no-leader running edge-dropped edge-back leader-lost leader-back lost', c) } "
         "else { plot NaN notitle }\n"
      << "unset multiplot\nset yrange [*:*]\nset ytics autofreq\nset xrange [*:*]\n";
    figures.push_back({static_cast<double>(nf.live_graph.size() + nf.events.size()), net.str()});
  }
  // Largest first, each to the part with the least work so far; a part's
  // work is its figures' points and, per figure, some 25000 points' worth
  // of fixed cost (about 0.1 s of a 0.15-0.5 s figure, estimated from the
  // times of single figures of the paper scenario and of 1000 vehicles).
  std::stable_sort(figures.begin(), figures.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const size_t parts = std::max<size_t>(1, std::min<size_t>(figures.size(), std::max(1u, std::thread::hardware_concurrency())));
  std::vector<double> work(parts, 0.0);
  std::vector<std::string> part_text(parts);
  for (const auto& [points, text] : figures) {
    const size_t p = static_cast<size_t>(std::min_element(work.begin(), work.end()) - work.begin());
    work[p] += points + 25000.0;
    part_text[p] += text;
  }
  for (size_t p = 0; p < parts; ++p) g << "if (part == 0 || part == " << p + 1 << ") {\n" << part_text[p] << "}\n";
  WriteFileAtomically(dir + "/report.gp", g.str());
  RunGnuplot(dir, "report.gp", static_cast<int>(parts));

  std::ostringstream md;
  md << "# " << title << "\n\n" << description << "\n\n";
  md << "## Figures\n\n";
  if (m < n) {
    md << "The per-vehicle figures show " << m << " of the " << n << " vehicles (UAV";
    for (int k = 0; k < m; ++k) md << (k ? ", " : " ") << shown[static_cast<size_t>(k)] + 1;
    md << "): evenly spread over the ids, with the one of the largest tail error; the table below has all.";
    if (!read_back.empty()) {
      md << " The curves of UAV" << read_back
         << " are drawn from timeseries.csv, at the rows it has (every `--csv-every`-th step).";
    }
    md << "\n\n";
  }
  md
     << "![Fig. 4, 3D](fig4_trajectory_3d.png)\n\n![Fig. 4, top view](fig4_trajectory_top.png)\n\n"
     << "![Fig. 5](fig5_errors.png)\n\n![Fig. 5, steady window](fig5_errors_steady.png)\n\n"
     << "![Fig. 6](fig6_coupled_errors.png)\n\n![Fig. 7](fig7_control.png)\n\n"
     << "![Fig. 7, steady window](fig7_control_steady.png)\n\n![Sliding variable](sliding.png)\n\n";
  if (nf.impaired) {
    md << "![Network and faults](fig8_network.png)\n\n## Network and faults\n\n"
       << "Messages delivered " << nf.delivered << ", lost " << nf.lost << ", late " << nf.late << "; edges dropped "
       << nf.edge_drops << " times (back " << nf.edge_recoveries << "), leader lost " << nf.leader_losses
       << " times. The fleet's figures below are those of the survivors (vehicles that control throughout the steady window):";
    for (int id : nf.survivors) md << " " << id;
    md << (nf.survivors.empty() ? " none" : "") << ". Live graph: smallest algebraic connectivity "
       << Num(nf.min_algebraic_connectivity) << ", smallest eigenvalue of H's symmetric part " << Num(nf.min_eig_h_sym) << ".\n\n";
    for (const std::string& w : nf.warnings) md << "- **Warning:** " << w << "\n";
    if (!nf.faults.empty()) {
      md << "\n| fault | vehicle | t [s] | all neighbours dropped it after [s] | back within the band after [s] |\n|---|---|---|---|---|\n";
      for (const FaultFigures& f : nf.faults) {
        md << "| " << f.kind << " | " << f.vehicle << " | " << Num(f.t_s) << " | "
           << (f.kind == "rejoin" ? "" : (f.detect_s < 0 ? "not all" : Num(f.detect_s))) << " | "
           << (f.kind == "fail" ? "" : (f.reconverge_s < 0 ? "not by the end" : Num(f.reconverge_s))) << " |\n";
      }
    }
    md << "\nEvery event and live-graph change: network.csv.\n\n";
  }
  md << "## Metrics\n\nSteady window " << Num(s.steady_from_s) << "-" << Num(horizon) << " s, tail window "
     << Num(s.tail_from_s) << "-" << Num(horizon) << " s, band " << Num(s.band_m) << " m.\n\n";
  md << "| | max \\|e\\| tail [m] | RMS e steady [m] | settles at [s] | peak \\|tau\\| [m/s^2] | TV(tau) [m/s^2/s] | sign changes/s | ripple RMS | HF fraction | TV(tau_a) [m/s^2/s] | saturated [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  md << "| fleet | " << Num(s.max_abs_e_tail_m) << " | " << Num(s.rms_e_steady_m) << " | "
     << (s.settle_time_s < 0 ? "never" : Num(s.settle_time_s)) << " | " << Num(s.peak_abs_tau_mps2) << " | "
     << Num(s.mean_tv_tau_per_s) << " | " << Num(s.mean_sign_changes_tau_per_s) << " | " << Num(s.mean_ripple_tau)
     << " | " << Num(s.mean_hf_fraction_tau) << " | " << Num(s.mean_tv_tau_a_per_s) << " | "
     << Num(s.mean_saturated_s) << " |\n";
  for (const VehicleFigures& v : s.vehicles) {
    double tv = 0, sc = 0, rip = 0, hf = 0, tva = 0;
    for (int a = 0; a < 3; ++a) {
      tva += v.tau_a[a].total_variation_per_s / 3;
      tv += v.tau[a].total_variation_per_s / 3;
      sc += v.tau[a].sign_changes_per_s / 3;
      rip += v.tau[a].ripple_rms / 3;
      hf += v.tau[a].high_frequency_fraction / 3;
    }
    md << "| UAV " << v.id << " | " << Num(v.max_abs_e_tail_m) << " | " << Num(v.rms_e_steady_m) << " | "
       << (v.settle_time_s < 0 ? "never" : Num(v.settle_time_s)) << " | " << Num(v.peak_abs_tau_mps2) << " | "
       << Num(tv) << " | " << Num(sc) << " | " << Num(rip) << " | " << Num(hf) << " | " << Num(tva) << " | "
       << Num(v.saturated_s) << " |\n";
  }
  if (!s.edges.empty()) {
    md << "\nFormation error Delta e_ij = e_i - e_j over the graph's edges (Eq. 27): max "
       << Num(s.max_formation_error_tail_m) << " m over the tail, RMS " << Num(s.rms_formation_error_steady_m)
       << " m over the steady window.\n\n| edge | max \\|Delta e\\| tail [m] | RMS steady [m] |\n|---|---|---|\n";
    for (const EdgeFigures& e : s.edges) {
      md << "| " << e.a << "-" << e.b << " | " << Num(e.max_abs_tail_m) << " | " << Num(e.rms_steady_m) << " |\n";
    }
  }
  md << "\nChattering metrics of tau are means over the three axes (per vehicle) or over vehicles and axes (fleet); "
        "definitions in docs/output-format.md.\n";
  WriteFileAtomically(dir + "/report.md", md.str());
}

void WriteComparison(const std::string& out, const std::vector<ComparedRun>& runs) {
  if (runs.empty()) throw std::invalid_argument("compare: no runs");
  MakeDirectories(out);
  std::ostringstream g;
  g << "# Overlay of runs, drawn from their timeseries.csv.\n"
    << "set datafile separator ','\nset grid\nset key outside right top\n" << ColumnFunction()
    << "set terminal pngcairo size 1100,800 font ',10'\n";
  const auto files = [&](SignalId signal, int axis) {
    std::ostringstream p;
    p << "plot ";
    for (size_t k = 0; k < runs.size(); ++k) {
      const std::string csv = std::filesystem::absolute(runs[k].dir + "/timeseries.csv").string();
      p << (k ? ", \\\n     " : "") << "'" << csv << "' using 1:" << PlotColumn(Index(signal), axis)
        << " with lines lw 1.2 title '" << runs[k].label << "'";
    }
    return p.str() + "\n";
  };
  g << "set output 'compare_error.png'\nset multiplot layout 3,1 title 'UAV 1 position error e'\n";
  for (int a = 0; a < 3; ++a) g << "set ylabel 'e " << "xyz"[a] << " [m]'\n" << files(SignalId::e_m, a);
  g << "unset multiplot\n"
    << "set output 'compare_control.png'\nset multiplot layout 3,1 title 'UAV 1 controller output tau'\n";
  for (int a = 0; a < 3; ++a) g << "set ylabel 'tau " << "xyz"[a] << " [m/s^2]'\n" << files(SignalId::tau_mps2, a);
  g << "unset multiplot\n"
    << "set output 'compare_control_steady.png'\nset xrange [" << runs.front().summary.steady_from_s << ":"
    << runs.front().summary.horizon_s << "]\nset multiplot layout 3,1 title 'UAV 1 tau in the steady window'\n";
  for (int a = 0; a < 3; ++a) g << "set ylabel 'tau " << "xyz"[a] << " [m/s^2]'\n" << files(SignalId::tau_mps2, a);
  g << "unset multiplot\n";
  WriteFileAtomically(out + "/compare.gp", g.str());
  RunGnuplot(out, "compare.gp");

  std::ostringstream md;
  md << "# Comparison of " << runs.size() << " runs\n\nRatios are to the first run ("
     << runs.front().label << ").\n\n| metric |";
  for (const ComparedRun& r : runs) md << " " << r.label << " |";
  md << "\n|---|";
  for (size_t k = 0; k < runs.size(); ++k) md << "---|";
  md << "\n";
  struct Row {
    const char* name;
    double (*get)(const Summary&);
  };
  const Row rows[] = {
      {"max \\|e\\| tail [m]", [](const Summary& s) { return s.max_abs_e_tail_m; }},
      {"RMS e steady [m]", [](const Summary& s) { return s.rms_e_steady_m; }},
      {"settles at [s]", [](const Summary& s) { return s.settle_time_s; }},
      {"peak \\|tau\\| [m/s^2]", [](const Summary& s) { return s.peak_abs_tau_mps2; }},
      {"TV(tau) [m/s^2/s]", [](const Summary& s) { return s.mean_tv_tau_per_s; }},
      {"TV(u) [m/s^2/s]", [](const Summary& s) { return s.mean_tv_u_per_s; }},
      {"sign changes of tau/s", [](const Summary& s) { return s.mean_sign_changes_tau_per_s; }},
      {"ripple RMS of tau", [](const Summary& s) { return s.mean_ripple_tau; }},
      {"HF fraction of tau", [](const Summary& s) { return s.mean_hf_fraction_tau; }},
      {"TV(tau_a) [m/s^2/s]", [](const Summary& s) { return s.mean_tv_tau_a_per_s; }},
      {"saturated [s]", [](const Summary& s) { return s.mean_saturated_s; }},
      {"formation error RMS [m]", [](const Summary& s) { return s.rms_formation_error_steady_m; }},
  };
  for (const Row& row : rows) {
    md << "| " << row.name << " |";
    const double base = row.get(runs.front().summary);
    for (const ComparedRun& r : runs) {
      const double v = row.get(r.summary);
      md << " " << (v < 0 && std::string(row.name).rfind("settles", 0) == 0 ? "never" : Num(v));
      if (&r != &runs.front() && base != 0.0 && v >= 0) md << " (" << Num(v / base, 3) << "x)";
      md << " |";
    }
    md << "\n";
  }
  md << "\n![UAV 1 error](compare_error.png)\n\n![UAV 1 control](compare_control.png)\n\n"
        "![UAV 1 control, steady window](compare_control_steady.png)\n";
  WriteFileAtomically(out + "/compare.md", md.str());
}

}  // namespace swarm::engine
