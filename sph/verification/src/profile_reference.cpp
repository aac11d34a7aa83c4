#include "casmf/sph/verification/profile_reference.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "casmf/io/output.hpp"
#include "casmf/sph/boundary.hpp"
#include "casmf/sph/verification/hydraulic_reference.hpp"
#include "consolidation_compare.hpp"

namespace casmf::sph {

Reference::Reference(const Scene& s, double y) : s_(s) {
  if (!s.reference) return;
  const double L = s.reference->length_m;
  std::set<double> cuts{0.0, L};
  for (const InitialRegion& r : s.regions)
    for (double c : {r.box[0], r.box[2]})
      if (c > 0 && c < L) cuts.insert(c);
  for (auto it = cuts.begin(); std::next(it) != cuts.end(); ++it) {
    const double a = *it, b = *std::next(it);
    init_.push_back({a, b, initial_T_C(s, 0.5 * (a + b), y)});
  }
  if (s.reference->type == "neumann") {
    const HeatMaterial& M = s.materials[0];
    const FreezingCurve& c = M.curve;
    const double Tfrozen = c.type == SfccType::linear ? c.Tm - 1.0 : c.cc.Tf - 20.0;
    const double Sr_f = c.from_temperature(Tfrozen).Sr;
    neumann_.Ts = s.reference->T_boundary_C;
    neumann_.T0 = s.T0_C;
    neumann_.Tf = front_temperature_C();
    neumann_.lambda_f = M.props.conductivity(M.porosity, Sr_f);
    neumann_.C_f = M.props.heat_capacity(M.porosity, Sr_f);
    neumann_.lambda_u = M.props.conductivity(M.porosity, 1.0);
    neumann_.C_u = M.props.heat_capacity(M.porosity, 1.0);
    // latent heat per volume: Lf times the integral of eps dSr from Sr_f to 1 (closed form)
    const double rl = M.props.rho_l, ri = M.props.rho_i, n = M.porosity;
    auto phi = [&](double Sr) {
      return n * rl * ri / (rl - ri) * std::log(rl * Sr + ri * (1.0 - Sr));
    };
    neumann_.L_v = c.cc.Lf * (phi(1.0) - phi(Sr_f));
    neumann_.solve();
  }
}

double Reference::front_temperature_C() const {
  const FreezingCurve& c = s_.materials[0].curve;
  const double Tm = c.type == SfccType::linear ? c.Tm : c.cc.Tf;
  return 0.5 * (c.cc.Tf + Tm) - kZeroCelsius;
}

double Reference::front(double t) const {
  return neumann_.front(t);
}

double Reference::operator()(double x, double t) {
  if (!s_.reference) return NAN;
  const ReferenceSpec& r = *s_.reference;
  const HeatMaterial& M = s_.materials[0];
  if (r.type == "conduction_series")
    return conduction_series(init_, r.length_m, M.law.a / M.rho_c, x, t);
  if (r.type == "fv_1d") {
    if (t != cached_t_) {
      fv_ = fv_conduction(init_, r.length_m, M.rho_c, M.law, r.cells, t, t / 2000.0);
      cached_t_ = t;
    }
    return fv_sample(fv_, r.length_m, x);
  }
  if (r.type == "advection_vga") {
    const bool darcy = s_.advection_flux == Scene::AdvectionFlux::darcy;
    const double w = M.rho_c_adv * (darcy ? darcy_qx_ : s_.q[0]);
    return s_.T0_C + advection_vga(x, t, M.rho_c, w, M.law.a, r.length_m, r.T_boundary_C - s_.T0_C);
  }
  if (r.type == "neumann") return neumann_.T(x, t);
  return NAN;
}

namespace {

// The scene's profiles against scene.reference: the run's temperatures are kept at the output
// times, the errors computed after the timed loop.
class ProfileMonitor : public RunMonitor {
 public:
  explicit ProfileMonitor(const Scene& s) {
    for (const ProfileSpec& p : s.profiles)
      refs_.push_back(std::make_unique<Reference>(s, p.from[1]));
  }
  void output(const Model& m, double t) override {
    const Scene& s = m.scene;
    const auto& P = m.P();
    std::vector<double> TC(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) TC[i] = P.T[i] - kZeroCelsius;
    for (std::size_t p = 0; p < s.profiles.size(); ++p) {
      const ProfileSpec& ps = s.profiles[p];
      std::vector<double> T(ps.points);
      for (int q = 0; q < ps.points; ++q) {
        const double f_ = double(q) / (ps.points - 1);
        T[q] = interpolate(m, TC, ps.from[0] + f_ * (ps.to[0] - ps.from[0]),
                           ps.from[1] + f_ * (ps.to[1] - ps.from[1]));
      }
      kept_.push_back({p, t, std::move(T), mean_darcy_qx(m)});
    }
  }
  void finish(const Model& m, RunResult& res, const std::string& out_dir) override;

 private:
  struct Kept {
    std::size_t profile;
    double t;
    std::vector<double> T;
    double qx;  // the mean computed Darcy flux (thermal.advection "darcy"), m/s
  };
  // the mean x flux of the real particles (NaN without the computed flux)
  static double mean_darcy_qx(const Model& m) {
    if (m.scene.advection_flux != Scene::AdvectionFlux::darcy) return NAN;
    const auto& q = m.hydro->q_darcy;
    double s = 0.0;
    for (std::size_t i = 0; i < q.size(); i += 2) s += q[i];
    return s / double(q.size() / 2);
  }
  ProfileError error(const Scene& s, const Kept& k, std::ostream& csv) const;
  std::vector<std::unique_ptr<Reference>> refs_;
  std::vector<Kept> kept_;
};

ProfileError ProfileMonitor::error(const Scene& s, const Kept& k, std::ostream& refcsv) const {
  const ProfileSpec& ps = s.profiles[k.profile];
  ProfileError e;
  e.profile = ps.name;
  e.time = k.t;
  double sq = 0.0, ref_hi = -INFINITY, ref_lo = INFINITY, hi = -INFINITY, lo = INFINITY;
  const bool neumann = s.reference->type == "neumann";
  const double Tfront = neumann ? refs_[k.profile]->front_temperature_C() : 0.0;
  refs_[k.profile]->set_darcy_flux(k.qx);
  for (int q = 0; q < ps.points; ++q) {
    const double f_ = double(q) / (ps.points - 1);
    const double x = ps.from[0] + f_ * (ps.to[0] - ps.from[0]);
    const double ref = (*refs_[k.profile])(x, k.t);
    refcsv << ps.name << "," << k.t << "," << x << "," << ps.from[1] + f_ * (ps.to[1] - ps.from[1])
           << "," << ref << "\n";
    const double d = (k.T[q] - ref) / s.reference->scale_K;
    ref_hi = std::max(ref_hi, ref);
    ref_lo = std::min(ref_lo, ref);
    hi = std::max(hi, k.T[q]);
    lo = std::min(lo, k.T[q]);
    e.e_inf = std::max(e.e_inf, std::abs(d));
    sq += d * d;
    if (neumann && std::isnan(e.front) && q > 0 && (k.T[q - 1] - Tfront) * (k.T[q] - Tfront) <= 0 &&
        k.T[q - 1] != k.T[q]) {
      const double xp = x - (ps.to[0] - ps.from[0]) / (ps.points - 1);
      e.front = xp + (Tfront - k.T[q - 1]) / (k.T[q] - k.T[q - 1]) * (x - xp);
    }
  }
  e.e_2 = std::sqrt(sq / ps.points);
  e.overshoot = std::max(0.0, hi - ref_hi) / s.reference->scale_K;
  e.undershoot = std::max(0.0, ref_lo - lo) / s.reference->scale_K;
  if (neumann) e.front_ref = refs_[k.profile]->front(k.t);
  return e;
}

void ProfileMonitor::finish(const Model& m, RunResult& res, const std::string& out_dir) {
  const Scene& s = m.scene;
  std::ostringstream refcsv;
  refcsv.precision(10);
  refcsv << "profile,time,x,y,T_C\n";
  nlohmann::json errs = nlohmann::json::array();
  for (const Kept& k : kept_) {
    const ProfileError e = error(s, k, refcsv);
    res.max_e_inf = std::max(res.max_e_inf, e.e_inf);
    res.max_e_2 = std::max(res.max_e_2, e.e_2);
    res.errors.push_back(e);
    nlohmann::json x = {{"profile", e.profile},     {"time_s", e.time},
                        {"e_inf", e.e_inf},         {"e_2", e.e_2},
                        {"overshoot", e.overshoot}, {"undershoot", e.undershoot}};
    if (!std::isnan(e.front_ref)) {
      x["front_m"] = std::isnan(e.front) ? nlohmann::json() : nlohmann::json(e.front);
      x["front_ref_m"] = e.front_ref;
    }
    errs.push_back(x);
  }
  const nlohmann::json j = {{"type", s.reference->type},
                            {"scale_K", s.reference->scale_K},
                            {"errors", errs},
                            {"max_e_inf", res.max_e_inf},
                            {"max_e_2", res.max_e_2}};
  res.summary_sections.emplace_back("/reference", j.dump());
  if (!out_dir.empty())
    write_file_atomic((std::filesystem::path(out_dir) / "reference.csv").string(), refcsv.str());
}

// A rigid thermal-hydraulic column against its finite-volume solution (summary
// "hydraulic.reference_errors").
class HydraulicMonitor : public RunMonitor {
 public:
  // coupled scenes have no column reference; their summary lists no errors
  void output(const Model& m, double t) override {
    if (!m.mech) cmp_.record(m, t);
  }
  void finish(const Model& m, RunResult& res, const std::string&) override {
    res.summary_sections.emplace_back("/hydraulic/reference_errors", cmp_.finish(m).dump());
  }

 private:
  HydraulicComparison cmp_;
};

// A coupled column against its closed form.
class ConsolidationMonitor : public RunMonitor {
 public:
  explicit ConsolidationMonitor(const Model& m) : cmp_(m) {}
  bool active() const { return cmp_.active(); }
  void start(const Model& m) override { cmp_.record_probes(m, 0.0); }
  void output(const Model& m, double t) override { cmp_.record(m, t); }
  void probes(const Model& m, double t) override { cmp_.record_probes(m, t); }
  void finish(const Model&, RunResult& res, const std::string& out_dir) override {
    res.summary_sections.emplace_back("/consolidation_reference", cmp_.finish().dump());
    if (!out_dir.empty())
      write_file_atomic((std::filesystem::path(out_dir) / "consolidation_reference.csv").string(),
                        cmp_.csv());
  }

 private:
  ConsolidationComparison cmp_;
};

}  // namespace

ReferenceMonitors::ReferenceMonitors(const Model& m) {
  if (m.scene.reference) list_.push_back(std::make_unique<ProfileMonitor>(m.scene));
  if (m.hydro) list_.push_back(std::make_unique<HydraulicMonitor>());
  auto c = std::make_unique<ConsolidationMonitor>(m);
  if (c->active()) list_.push_back(std::move(c));
}

ReferenceMonitors::~ReferenceMonitors() = default;

void ReferenceMonitors::attach(RunOptions& o) const {
  for (const auto& p : list_) o.monitors.push_back(p.get());
}

RunResult run_with_references(Model& m, RunOptions o) {
  const ReferenceMonitors mons(m);
  mons.attach(o);
  return run(m, o);
}

}  // namespace casmf::sph
