// The implicit steps' linear solver, a scene choice (time.linear_solver for the heat step,
// hydraulic.linear_solver for the pore water; docs/sph-scenes.md): BiCGSTAB preconditioned by
// ILU(0) (the default) or by the diagonal (sparse_solve.hpp).
#pragma once
#include <string>

namespace casmf::sph {

enum class LinearSolver { bicgstab_diagonal, bicgstab_ilu0 };

const char* name(LinearSolver s);                      // "bicgstab_diagonal", "bicgstab_ilu0"
bool parse(const std::string& text, LinearSolver& s);  // false: not one of the names

}  // namespace casmf::sph
