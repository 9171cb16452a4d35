#pragma once
// The pure part of `ecodrive sweep` (no processes, no signals): the cross product of runs and their
// folders, the child command line, reading the summary.json a run writes, resume detection, results.csv,
// and the table by density and controller, the runs a --collect finds and the sweep's plan. The process
// pool is in sweep_runner.hpp, the Slurm engine in sweep_slurm.hpp, the runs' manifests in sweep_manifest.hpp.
//
// Folder layout (one self-contained folder per (corridor, density, seed), the layout of `ecodrive compare`
// so the plot scripts read it as they read a compare):
//   OUT/<corridor label>/<density>/seed<S>/<controller>/{summary.json, trace.csv, run.log, ...}
// `ecodrive run --out OUT/<label>/<density>/seed<S> --controller X` writes the X/ subfolder itself.
//
// Summary keys relied on (written by cosim/runner/scenario.cpp): controller, complete,
// fuel_g, fuel_corrected_g, travel_time_s, stops, soc_start, soc_end, red_light_violations, collisions,
// teleports, overrides, infeasible_horizons, solver_ms_mean, solver_ms_var, solver_ms_max. results.csv
// carries every other scalar key a summary has as well.
//
// Saving (percent) of controller X on (corridor, density, seed) = 100 (1 - F_X / F_baseline), F the
// SoC-corrected fuel (fuel_corrected_g) of two complete runs on the same corridor, density and seed (paired
// by seed: both see the same background traffic, so the traffic's draw cancels in the difference).
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace eco::sweep {

// One co-simulation of the sweep.
struct RunKey {
  std::string corridor;  // as `ecodrive run --corridor` takes it: a built corridor name or a PATH.sumocfg
  std::string label;     // its folder and results.csv name: the name, or the .sumocfg file's stem
  std::string density;
  int seed = 0;
  std::string controller;
};

// "a,b,c" -> {a, b, c}; blanks around items are dropped. Throws std::invalid_argument naming `option` when
// the list is empty, has an empty item or repeats one.
std::vector<std::string> splitList(const std::string& text, const std::string& option);
// Seeds: "1,2,3", ranges "1-5" or both ("1-3,7"), integers >= 0. Throws std::invalid_argument naming the item.
std::vector<int> parseSeeds(const std::string& text);
// Folder name of a corridor: "urban" -> "urban", "/x/my_net.sumocfg" -> "my_net".
std::string corridorLabel(const std::string& corridor);

// All runs, ordered corridor, density, seed, controller (the controllers of one seed run close together,
// so the pairs of the table complete early). Throws std::invalid_argument when two corridors share a label.
std::vector<RunKey> crossProduct(const std::vector<std::string>& corridors, const std::vector<std::string>& densities,
                                 const std::vector<int>& seeds, const std::vector<std::string>& controllers);

std::filesystem::path runFolder(const std::filesystem::path& out_dir, const RunKey& k);  // .../seed<S>
std::filesystem::path controllerFolder(const std::filesystem::path& out_dir, const RunKey& k);
std::filesystem::path summaryPath(const std::filesystem::path& out_dir, const RunKey& k);
std::filesystem::path logPath(const std::filesystem::path& out_dir, const RunKey& k);  // the run's stdout+stderr
std::string describe(const RunKey& k);                                                 // "urban/medium/seed2/dp-mpc"

// argv of the child (argv[0] = "ecodrive"): run --corridor C --controller X --density D --seed S
// --out OUT/label/D/seedS, then extra_args as they are.
std::vector<std::string> childArgv(const std::filesystem::path& out_dir, const RunKey& k,
                                   const std::vector<std::string>& extra_args);

// A JSON value as a run writes it. Numbers keep their text (results.csv copies it, no rounding).
struct JsonValue {
  enum class Kind { kString, kNumber, kBool, kNull };
  Kind kind = Kind::kNull;
  std::string text;     // kString: the unescaped string; kNumber: the number as written
  double number = 0.0;  // kNumber
  bool flag = false;    // kBool
};

// A strict reader for the flat objects the runs write (nlohmann-json's parser): one object whose values are
// strings, numbers, true, false, null or objects of those (flattened as "outer.inner"); no arrays, no key
// twice. Keys keep their order.
class FlatJson {
 public:
  // Throws std::runtime_error "<source>: offset N: <the parser's message>" on text that is not JSON (trailing
  // text included), "<source>: expected ..." on JSON of another shape.
  static FlatJson parse(const std::string& text, const std::string& source);
  static FlatJson readFile(const std::filesystem::path& path);  // throws naming the file

  const std::vector<std::pair<std::string, JsonValue>>& entries() const { return entries_; }
  const JsonValue* find(const std::string& key) const;  // nullptr when absent
  // Typed access; throw std::runtime_error "<source>: key \"k\": expected a number" (or is missing).
  double number(const std::string& key) const;
  bool flag(const std::string& key) const;
  std::string string(const std::string& key) const;
  const std::string& source() const { return source_; }

 private:
  const JsonValue& get(const std::string& key, JsonValue::Kind kind, const char* expected) const;
  std::string source_;
  std::vector<std::pair<std::string, JsonValue>> entries_;
};

// What a run's folder says about it. Complete: summary.json reads, "complete" is true and "controller" is
// the run's. A run killed midway has no summary.json (the run removes it first and writes it by rename),
// and an unreadable one cannot come from a finished run, so both mean "run it again", not an error.
enum class RunState { kMissing, kIncomplete, kComplete };
RunState runState(const std::filesystem::path& out_dir, const RunKey& k);

// Why a run is not complete, in one line: the error its summary.json gives (or that it says complete: false,
// or that there is none), then the last line of its run.log when that says more.
// The "error" text of the run's summary.json: nullopt without a summary.json, "" when it names none, the read
// error's text when it cannot be read.
std::optional<std::string> summaryError(const std::filesystem::path& out_dir, const RunKey& k);

std::string failureDetail(const std::filesystem::path& out_dir, const RunKey& k);

struct RunResult {
  RunKey key;
  std::optional<FlatJson> summary;  // none: no readable summary.json
  std::string config_hash;          // from the run's run.json (sweep_manifest.hpp); "" without one
  bool complete() const;
};
// Reads every run's summary.json and run.json (missing or unreadable summaries give a result without
// summary; an unreadable run.json throws, naming it).
std::vector<RunResult> collectResults(const std::filesystem::path& out_dir, const std::vector<RunKey>& keys);

// The contract keys above, in results.csv's column order (after corridor, density, seed, controller).
const std::vector<std::string>& summaryKeys();
// results.csv: corridor,density,seed,controller,config_hash,complete, the other contract keys, then every further
// scalar key of the summaries in the order first seen. One row per run; a run without summary has
// complete = false and empty cells. Strings are quoted when they hold a comma, quote or line break.
void writeResultsCsv(std::ostream& os, const std::vector<RunResult>& results);
// One CSV cell: the text, quoted (its quotes doubled) when it holds a comma, quote or line break.
std::string csvCell(const std::string& s);

// Mean and spread of a sample. std is the sample standard deviation (n - 1); NaN when n < 2. All NaN for n = 0.
struct Spread {
  int n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};
Spread spreadOf(const std::vector<double>& xs);

// One row of the table: one (corridor, density, controller).
struct TableRow {
  std::string corridor, density, controller;
  int runs = 0;       // complete runs
  int failed = 0;     // runs without a complete summary
  Spread saving_pct;  // paired by seed with baseline (n = pairs); empty for baseline and without baseline runs
  Spread travel_time_s;
  Spread stops;
};
// Rows in the order the (corridor, density, controller) first appear in results. Throws std::runtime_error
// naming the summary file when a complete summary lacks a key the table needs, or a baseline's
// fuel_corrected_g is not > 0.
std::vector<TableRow> summarize(const std::vector<RunResult>& results);

// "| corridor | density | controller | runs | failed | paired | saving vs baseline % | travel time s | stops |",
// each spread cell "mean ± std (min – max)".
std::string tableMarkdown(const std::vector<TableRow>& rows);
// Same rows, one column per number: saving_pct_{mean,std,min,max}, travel_time_s_..., stops_...; NaN empty.
std::string tableCsv(const std::vector<TableRow>& rows);

// The runs found under out_dir (OUT/<label>/<density>/seed<S>/<controller>/ holding a summary.json, run.json
// or run.log), for `ecodrive sweep --collect`: first those of `plan` in its order, then the others ordered by
// label, density (none, light, medium, heavy), seed and controller (baseline, glosa, dp-mpc). The corridor
// of a run found is its label.
std::vector<RunKey> runsInFolder(const std::filesystem::path& out_dir, const std::vector<RunKey>& plan);

// OUT/sweep.json: the lists a sweep was given (corridors, densities, seeds, controllers), so that --collect
// orders results.csv as the sweep does. readPlan: {} when there is none; throws naming the file when it is
// not one.
struct SweepPlan {
  std::vector<std::string> corridors, densities, controllers;
  std::vector<int> seeds;
};
void writePlan(const std::filesystem::path& out_dir, const SweepPlan& plan);
std::optional<SweepPlan> readPlan(const std::filesystem::path& out_dir);

// Writes results.csv, table.md (title, then the table) and table.csv into out_dir from the results; returns
// table.md's text.
std::string writeResultFiles(const std::filesystem::path& out_dir, const std::vector<RunResult>& results,
                             const std::string& title);

// Writes text to path through a temporary file of this process and a rename, so a reader never sees half a
// file (and two processes writing the same file do not share the temporary one).
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace eco::sweep
