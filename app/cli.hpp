// The casmf front end: subcommands register themselves here; main() only parses and dispatches.
// Each room adds files app/cmd_*.cpp (picked up by the build) that register
//   - a subcommand            (CommandRegistrar),
//   - a `casmf bench WHAT`    (BenchRegistrar),
//   - a `casmf reproduce` case (ReproduceRegistrar),
//   - a `casmf verify` case   (VerifyRegistrar).
#pragma once
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace casmf::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;  // --key value
  std::set<std::string> flags;                 // --flag
  bool flag(const std::string& f) const { return flags.count(f) > 0; }
  std::string option(const std::string& k, const std::string& fallback) const {
    auto it = options.find(k);
    return it == options.end() ? fallback : it->second;
  }
  // --k as a number or an integer (the whole value; `fallback` when absent); UsageError naming
  // the option otherwise.
  double number(const std::string& k, double fallback) const;
  long integer(const std::string& k, long fallback) const;
};
// Throws UsageError for unknown options, naming them.
Args parse(const std::vector<std::string>& argv, const std::set<std::string>& with_value,
           const std::set<std::string>& flags);
// --threads N (when given): the OpenMP threads of the run; UsageError unless N >= 1.
void apply_threads(const Args& a);
// The default output folder out/<command>/<input name without extension>.
std::string default_out(const std::string& command, const std::string& input);

using Runner = std::function<int(const std::vector<std::string>& argv)>;
struct Command {
  std::string name, usage, summary;
  Runner run;
};
std::map<std::string, Command>& commands();
struct CommandRegistrar {
  explicit CommandRegistrar(Command c);
};

// casmf bench WHAT [args]
std::map<std::string, Command>& bench_targets();
struct BenchRegistrar {
  explicit BenchRegistrar(Command c);
};

// One case of `casmf reproduce` / `casmf verify`: runs into out_dir and returns rows for the
// summary table; pass = false makes the command exit 1. A row with a tolerance > 0 is a check
// (it passes only with a finite error); one without (0 or NaN) is information. seconds: the
// wall time of the run behind the row; 0 on rows computed from the run of the row before
// (docs/reproduce-report.md).
struct CaseRow {
  std::string name;
  double error = 0.0, tolerance = 0.0, seconds = 0.0;
  bool pass = true;
  std::string note;
};
// A checked row: it passes when `pass` holds and the error is finite (a NaN never passes).
CaseRow check_row(std::string name, double error, double tolerance, double seconds, bool pass,
                  std::string note);
using CaseRunner = std::function<std::vector<CaseRow>(const std::string& out_dir, bool quick)>;
struct Case {
  std::string name;
  int order = 100;  // reproduce runs cases in this order
  CaseRunner run;
};
std::vector<Case>& reproduce_cases();
std::vector<Case>& verify_cases();
struct ReproduceRegistrar {
  explicit ReproduceRegistrar(Case c);
};
struct VerifyRegistrar {
  explicit VerifyRegistrar(Case c);
};

// Path of the repository's data/ folder (compiled in; CASMF_DATA overrides).
std::string data_dir();
// All arguments as strings, for provenance.
std::vector<std::string> argv_strings(const std::vector<std::string>& argv);

}  // namespace casmf::cli
