#include "casmf/sph/verification/driver_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace casmf::sph {

DriverComparison compare_with_driver(const std::vector<MechRunResult::ProbeRow>& sph_rows,
                                     const std::vector<driver::Row>& driver_rows, double gdot) {
  std::vector<double> g, p, q, tau;
  double pm = 0, qm = 0, tm = 0;
  for (const driver::Row& row : driver_rows) {
    g.push_back(2.0 * row.eps[5]);
    p.push_back(row.p_star());
    q.push_back(row.q());
    tau.push_back(row.state.sig[5]);
    pm = std::max(pm, std::abs(p.back()));
    qm = std::max(qm, std::abs(q.back()));
    tm = std::max(tm, std::abs(tau.back()));
  }
  auto at = [&](const std::vector<double>& f, double x) {
    const auto it = std::upper_bound(g.begin(), g.end(), x);
    const std::size_t i = std::clamp<std::size_t>(std::size_t(it - g.begin()), 1, g.size() - 1);
    const double t = (x - g[i - 1]) / (g[i] - g[i - 1]);
    return (1 - t) * f[i - 1] + t * f[i];
  };
  double ep = 0, eq = 0, et = 0;
  std::ostringstream csv;
  csv.precision(10);
  csv << "gamma,p_star_sph,p_star_driver,q_sph,q_driver,tau_sph,tau_driver\n";
  for (const auto& pr : sph_rows) {
    const double x = gdot * pr.t;
    const double pr_ = at(p, x), qr = at(q, x), tr = at(tau, x);
    ep = std::max(ep, std::abs(pr.p_star - pr_) / pm);
    eq = std::max(eq, std::abs(pr.q - qr) / qm);
    et = std::max(et, std::abs(pr.sxy - tr) / tm);
    csv << x << "," << pr.p_star << "," << pr_ << "," << pr.q << "," << qr << "," << pr.sxy << ","
        << tr << "\n";
  }
  return {ep, eq, et, csv.str()};
}

}  // namespace casmf::sph
