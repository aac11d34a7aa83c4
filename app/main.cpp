// casmf: one executable, subcommands registered by the rooms (see cli.hpp).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "casmf/io/input_error.hpp"
#include "casmf/parameters.hpp"
#include "cli.hpp"

using namespace casmf;

namespace {
void print_help() {
  std::printf(
      "casmf: CASM-F constitutive model and THM-SPH for freezing and thawing soils\n\n"
      "usage: casmf <command> [arguments] [--out DIR]\n\ncommands:\n");
  for (const auto& [name, c] : cli::commands())
    std::printf("  %-40s %s\n", c.usage.c_str(), c.summary.c_str());
  std::printf(
      "\nexit codes: 0 success, 1 numerical failure or tolerance missed, 2 usage error,\n"
      "            3 bad input (the message names the file, the key and what was expected)\n"
      "'casmf <command> --help' describes one command.\n");
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_help();
    return args.empty() ? kExitUsage : kExitOk;
  }
  if (args[0] == "--version") {
    std::printf("casmf %s\n", CASMF_VERSION_STRING);
    return kExitOk;
  }
  auto it = cli::commands().find(args[0]);
  if (it == cli::commands().end()) {
    std::fprintf(stderr, "casmf: unknown command '%s' (see 'casmf --help')\n", args[0].c_str());
    return kExitUsage;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const auto& a : rest)
    if (a == "--help" || a == "-h") {
      std::printf("usage: casmf %s\n\n%s\n", it->second.usage.c_str(), it->second.summary.c_str());
      return kExitOk;
    }
  try {
    return it->second.run(rest);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "casmf %s: %s\nusage: casmf %s\n", args[0].c_str(), e.what(),
                 it->second.usage.c_str());
    return kExitUsage;
  } catch (const InputError& e) {
    std::fprintf(stderr, "casmf %s: bad input: %s\n", args[0].c_str(), e.what());
    return kExitBadInput;
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "casmf %s: bad input: %s\n", args[0].c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "casmf %s: failed: %s\n", args[0].c_str(), e.what());
    return kExitNumerical;
  }
}
