#include "cli.hpp"

#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#ifndef CASMF_SOURCE_DATA_DIR
#define CASMF_SOURCE_DATA_DIR "data"
#endif

namespace casmf::cli {

Args parse(const std::vector<std::string>& argv, const std::set<std::string>& with_value,
           const std::set<std::string>& flags) {
  Args a;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& s = argv[i];
    if (s.size() > 2 && s.rfind("--", 0) == 0) {
      const std::string k = s.substr(2);
      if (with_value.count(k)) {
        if (i + 1 >= argv.size()) throw UsageError("option --" + k + " needs a value");
        a.options[k] = argv[++i];
      } else if (flags.count(k)) {
        a.flags.insert(k);
      } else {
        throw UsageError("unknown option --" + k);
      }
    } else if (s.size() > 1 && s[0] == '-' && !(s[1] >= '0' && s[1] <= '9')) {
      throw UsageError("unknown option " + s);
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

namespace {

// The whole of option k's value through `convert` (std::stod, std::stol), or fallback when absent.
template <class T, class Convert>
T converted(const Args& a, const std::string& k, T fallback, const char* what, Convert convert) {
  const auto it = a.options.find(k);
  if (it == a.options.end()) return fallback;
  try {
    std::size_t used = 0;
    const T x = convert(it->second, &used);
    if (used == it->second.size()) return x;
  } catch (const std::exception&) {
  }
  throw UsageError("--" + k + " expects " + what + ", got '" + it->second + "'");
}

}  // namespace

double Args::number(const std::string& k, double fallback) const {
  return converted(*this, k, fallback, "a number",
                   [](const std::string& v, std::size_t* used) { return std::stod(v, used); });
}

long Args::integer(const std::string& k, long fallback) const {
  return converted(*this, k, fallback, "an integer",
                   [](const std::string& v, std::size_t* used) { return std::stol(v, used); });
}

void apply_threads(const Args& a) {
  if (!a.options.count("threads")) return;
  const long n = a.integer("threads", 0);
  if (n < 1) throw UsageError("--threads: expected a positive integer");
  omp_set_num_threads(int(n));
}

std::string default_out(const std::string& command, const std::string& input) {
  return (std::filesystem::path("out") / command / std::filesystem::path(input).stem()).string();
}

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> m;
  return m;
}
CommandRegistrar::CommandRegistrar(Command c) {
  commands()[c.name] = std::move(c);
}

std::map<std::string, Command>& bench_targets() {
  static std::map<std::string, Command> m;
  return m;
}
BenchRegistrar::BenchRegistrar(Command c) {
  bench_targets()[c.name] = std::move(c);
}

CaseRow check_row(std::string name, double error, double tolerance, double seconds, bool pass,
                  std::string note) {
  CaseRow row;
  row.name = std::move(name);
  row.error = error;
  row.tolerance = tolerance;
  row.seconds = seconds;
  row.pass = pass && std::isfinite(error);
  row.note = std::move(note);
  return row;
}

std::vector<Case>& reproduce_cases() {
  static std::vector<Case> v;
  return v;
}
std::vector<Case>& verify_cases() {
  static std::vector<Case> v;
  return v;
}
ReproduceRegistrar::ReproduceRegistrar(Case c) {
  reproduce_cases().push_back(std::move(c));
}
VerifyRegistrar::VerifyRegistrar(Case c) {
  verify_cases().push_back(std::move(c));
}

std::string data_dir() {
  if (const char* d = std::getenv("CASMF_DATA")) return d;
  return CASMF_SOURCE_DATA_DIR;
}

std::vector<std::string> argv_strings(const std::vector<std::string>& argv) {
  return argv;
}

}  // namespace casmf::cli
