// summary.json of a run (internal to casmf_sph): counts, the integrators' counters, energy,
// the coupled loop's statistics and the sections monitors added.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/sparse_solve.hpp"

namespace casmf::sph {

// The summary as JSON text (two-space indent, final newline).
std::string summary_json(const Model& m, const RunResult& res, const nlohmann::json& provenance);

// A linear solver's counters in summary.json.
nlohmann::json linear_summary(const LinearCounters& c, LinearSolver method);

}  // namespace casmf::sph
