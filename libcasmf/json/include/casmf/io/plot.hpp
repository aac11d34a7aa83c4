// The one way the project starts a plotting script: `/usr/bin/python3 SCRIPT ARGS...` with every
// word quoted for the shell and the script's standard output discarded. The first call checks
// that the interpreter and matplotlib are there; if not, one note on stderr for the whole
// process, and every call returns false. A script that fails prints its name and exit code.
// Numerical code never calls this: the commands do, after a run has written its files.
#pragma once
#include <string>
#include <vector>

namespace casmf {

// True when the script ran and exited with 0.
bool run_plot(const std::string& script_path, const std::vector<std::string>& args);

// s in single quotes for a POSIX shell ('\'' for each quote inside).
std::string shell_quote(const std::string& s);

}  // namespace casmf
