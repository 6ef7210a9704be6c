#pragma once
// `handeye bench`, step 2: the paper's experiments (Tables 1-5, Figs. 7-8) on the simulator, many
// seeded trials on the same captures for every method, scored against the simulator's ground
// truth, the Cramér-Rao bound (hand_eye_crlb.hpp) and OpenCV's classical AX = XB methods.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace handeye::experiment {

struct BenchOptions {
  int trials = 40;
  std::uint64_t seed = 1;
  bool quick = false;
  int peach_trials = 10;  // trials that also render the picking pose and locate the peaches
  double far_extra_mm = 350.0;
  std::filesystem::path out = "docs";
  std::string command;  // the command line, printed into results.md
};

// A generated table: markdown and CSV share it.
struct Table {
  std::string id;     // file stem of the CSV ("table1")
  std::string title;  // markdown heading
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // markdown paragraph under the table
};

struct BenchReport {
  std::vector<Table> tables;
  std::map<std::string, double> summary;    // the --summary JSON's numbers
  std::vector<std::string> notes;           // findings, targets met or missed, with numbers
  std::map<std::string, std::string> svgs;  // file name -> SVG text
  double seconds = 0.0;
};

// Runs everything; progress lines go to `progress` (may be null).
BenchReport run_bench(const BenchOptions& options, std::FILE* progress);

// Writes results.md, results/*.csv and results/*.svg under options.out.
void write_bench_report(const BenchReport& report, const BenchOptions& options);

}  // namespace handeye::experiment
