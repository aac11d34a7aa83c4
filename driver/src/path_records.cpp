// What a path run records: the rows of path.csv and the summary.json of the run.
#include <cstdio>
#include <sstream>

#include "casmf/driver/path.hpp"

namespace casmf::driver {

double Row::p_net() const {
  return mean_pressure(net_from_star(state.sig, Sr, si));
}

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> c = {
      "stage",       "step",        "T_C",         "si",          "Sr",          "e",
      "p_star",      "p_net",       "q",           "ea",          "ev",          "eq",
      "ea_stage",    "ev_stage",    "eq_p",        "p0",          "pc",          "s0",
      "R",           "u_exc",       "sig_star_xx", "sig_star_yy", "sig_star_zz", "sig_star_xy",
      "sig_star_yz", "sig_star_zx", "eps_xx",      "eps_yy",      "eps_zz",      "eps_xy",
      "eps_yz",      "eps_zx",      "iters",       "status"};
  return c;
}

std::string rows_csv(const std::vector<Row>& rows) {
  std::ostringstream o;
  const auto& c = csv_columns();
  for (size_t i = 0; i < c.size(); ++i) o << (i ? "," : "") << c[i];
  o << "\n";
  char b[64];
  auto num = [&](double x) {
    std::snprintf(b, sizeof b, "%.12g,", x);
    o << b;
  };
  for (const Row& w : rows) {
    o << w.stage << "," << w.step << ",";
    num(w.T - kZeroCelsius);
    num(w.si);
    num(w.Sr);
    num(w.state.e);
    num(w.p_star());
    num(w.p_net());
    num(w.q());
    num(w.ea());
    num(w.ev());
    num(w.eq());
    num(w.ea_stage);
    num(w.ev_stage);
    num(w.state.eq_p);
    num(w.state.p0);
    num(w.pc);
    num(w.state.s0);
    num(w.state.R);
    if (w.has_u)
      num(w.u_exc);
    else
      o << ",";
    for (int i = 0; i < 6; ++i) num(w.state.sig[i]);
    for (int i = 0; i < 6; ++i) num(w.eps[i]);
    o << w.iters << "," << w.status << "\n";
  }
  return o.str();
}

nlohmann::json summary_json(const PathSpec& spec, const PathResult& r) {
  nlohmann::json j;
  j["path_file"] = spec.file;
  j["material"] = spec.material.name;
  nlohmann::json st = nlohmann::json::array();
  for (const StageOutcome& s : r.stages) {
    nlohmann::json x = {{"index", s.index},           {"type", s.type},           {"name", s.name},
                        {"first_step", s.first_step}, {"last_step", s.last_step}, {"end", s.end}};
    if (!s.message.empty()) x["message"] = s.message;
    st.push_back(x);
  }
  j["stages"] = st;
  j["failed"] = r.failed;
  if (r.failed) {
    j["failure"] = {{"stage", r.failure_stage},
                    {"suction_Pa", r.failure_si},
                    {"temperature_C", r.failure_T - kZeroCelsius},
                    {"axial_strain", r.failure_ea},
                    {"deviatoric_strain", r.failure_eq},
                    {"expected", !r.failure_is_error},
                    {"reason", r.failure_reason}};
  }
  j["increments"] = r.rows.empty() ? 0 : r.rows.back().step;
  j["newton_iterations"] = r.newton_iterations;
  j["sub_increments"] = r.sub_increments;
  j["wall_time_s"] = r.seconds;
  if (!r.rows.empty()) {
    const Row& w = r.rows.back();
    j["final"] = {{"p_star", w.p_star()}, {"p_net", w.p_net()}, {"q", w.q()},   {"e", w.state.e},
                  {"si", w.si},           {"ea", w.ea()},       {"ev", w.ev()}, {"p0", w.state.p0},
                  {"s0", w.state.s0},     {"R", w.state.R}};
  }
  return j;
}

}  // namespace casmf::driver
