#include "consolidation_compare.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "casmf/relations/suction.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

namespace {
[[noreturn]] void bad(const Scene& s, const std::string& what) {
  throw std::runtime_error(s.file + ": coupling.reference: " + what);
}
}  // namespace

ConsolidationComparison::ConsolidationComparison(const Model& m) {
  const Scene& s = m.scene;
  if (!s.coupling || !s.coupling->reference) return;
  const ConsolidationReferenceSpec& r = *s.coupling->reference;
  active_ = true;
  type_ = r.type;
  profile_ = r.profile;
  bool found = false;
  for (std::size_t p = 0; p < s.profiles.size(); ++p)
    if (s.profiles[p].name == r.profile) profile_index_ = p, found = true;
  if (!found) bad(s, "no profile named \"" + r.profile + "\" in outputs.profiles");
  if (s.bodies.size() != 1) bad(s, "expected one body (the column)");
  const BodySpec& b = s.bodies[0];
  const MechanicalSpec& ms = *s.mechanical;
  const MechMaterialSpec& mm = ms.materials[b.material];
  if (mm.type != MechMaterialSpec::Type::elastic) bad(s, "the column must be \"elastic\"");
  if (!s.hydraulic) bad(s, "needs the hydraulic physics");
  if (!(ms.surcharge > 0.0)) bad(s, "expected mechanical.surcharge_Pa > 0 (the load)");
  const HydraulicSpec& hs = *s.hydraulic;
  const double L = b.box[3] - b.box[1], q = ms.surcharge;
  y0_ = b.box[1];
  T0_C_ = s.T0_C;
  auto common = [&](auto& t) {  // the parameters both closed forms share, from the scene
    t.L = L;
    t.q = q;
    t.E = mm.E;
    t.nu = mm.nu;
    t.k = hs.materials[b.material].k_unfrozen;
    t.gamma_w = hs.gamma_w();
    t.n = s.materials[b.material].porosity;
  };
  if (type_ == "terzaghi") {
    TerzaghiSpec t;
    common(t);
    t.Kl = hs.Kl;
    terzaghi_ = std::make_unique<Terzaghi>(t);
    scale_u_ = std::abs(terzaghi_->uy(b.box[3], terzaghi_->time_for_Tv(50.0)) -
                        terzaghi_->uy(b.box[3], 0.0));
  } else {
    if (!s.thermal) bad(s, "thermoelastic_consolidation needs the thermal physics");
    const HeatMaterial& hm = s.materials[b.material];
    if (hm.mixture || hm.law.type != ConductivityLaw::Type::constant)
      bad(s,
          "thermoelastic_consolidation needs a constant-capacity, constant-conductivity material");
    double T_top = NAN;
    for (const BoundarySpec& bs : s.boundaries)
      if (bs.side == Side::y_max && bs.type == BoundarySpec::Type::temperature) T_top = bs.T_C;
    if (std::isnan(T_top)) bad(s, "thermoelastic_consolidation needs a temperature on the top");
    ThermoelasticSpec t;
    common(t);
    t.lambda = hm.law.a;
    t.C = hm.rho_c;
    t.beta = mm.alpha_T;
    t.Kl = hs.Kl;
    t.dT0 = T_top - s.T0_C;
    thermo_ = std::make_unique<Thermoelastic>(t);
    thermal_ = true;
    // the largest top displacement over the run, from t = 0+ (the undrained step with storage)
    double umax = 0.0;
    const double u0 = thermo_->uy(b.box[3], 0.0);
    for (int k = 1; k <= 400; ++k)
      umax = std::max(umax, std::abs(thermo_->uy(b.box[3], s.end_s * k / 400.0) - u0));
    scale_u_ = umax;
    scale_T_ = std::abs(t.dT0);
  }
  scale_pl_ = q;
  if (r.scale_pl_Pa > 0.0) scale_pl_ = r.scale_pl_Pa;
  if (r.scale_u_m > 0.0) scale_u_ = r.scale_u_m;
  if (r.scale_T_K > 0.0) scale_T_ = r.scale_T_K;
}

double ConsolidationComparison::ref_pl(double y, double t) const {
  return terzaghi_ ? terzaghi_->pl(y - y0_, t) : thermo_->pl(y - y0_, t);
}
double ConsolidationComparison::ref_uy(double y, double t) const {
  if (terzaghi_) return terzaghi_->uy(y - y0_, t) - terzaghi_->uy(y - y0_, 0.0);
  return thermo_->uy(y - y0_, t) - thermo_->uy(y - y0_, 0.0);
}
double ConsolidationComparison::ref_T(double y, double t) const {
  return thermo_ ? T0_C_ + thermo_->theta(y - y0_, t) : T0_C_;
}

ConsolidationComparison::Fields ConsolidationComparison::fields(const Model& m) const {
  const Particles<2>& P = m.P();
  const MechFields& F = m.mech->fields();
  Fields f{std::vector<double>(P.size(), 0.0), std::vector<double>(P.size())};
  for (std::size_t i = 0; i < P.size(); ++i) {
    // mirrors carry their source's displacement, dummies none
    const std::int64_t j = i < P.n_real                ? std::int64_t(i)
                           : P.kind[i] == Kind::mirror ? P.source[i]
                                                       : -1;
    if (j >= 0) f.uy[i] = F.u[1][std::size_t(j)];
    f.T[i] = P.T[i] - kZeroCelsius;
  }
  return f;
}

ConsolidationComparison::Row ConsolidationComparison::sample(const Model& m, const Fields& f,
                                                             double t, double x, double y) const {
  return {t,
          y,
          interpolate(m, m.hydro->pl, x, y),
          ref_pl(y, t),
          interpolate(m, f.uy, x, y),
          ref_uy(y, t),
          interpolate(m, f.T, x, y),
          ref_T(y, t)};
}

void ConsolidationComparison::record(const Model& m, double t) {
  if (!active_ || t <= 0.0) return;
  const Fields f = fields(m);
  const ProfileSpec& ps = m.scene.profiles[profile_index_];
  for (int k = 0; k < ps.points; ++k) {
    const double a = ps.points > 1 ? double(k) / (ps.points - 1) : 0.0;
    rows_.push_back(sample(m, f, t, ps.from[0] + a * (ps.to[0] - ps.from[0]),
                           ps.from[1] + a * (ps.to[1] - ps.from[1])));
  }
}

void ConsolidationComparison::record_probes(const Model& m, double t) {
  if (!active_) return;
  const Fields f = fields(m);
  for (const ProbeSpec& p : m.scene.probes) {
    Row r = sample(m, f, t, p.at[0], p.at[1]);
    if (t <= 0.0) r.pl_ref = r.pl;  // the closed form's t = 0+ is the drained state at the top
    probe_rows_.emplace_back(p.name, r);
  }
}

nlohmann::json ConsolidationComparison::finish() const {
  nlohmann::json e = nlohmann::json::array();
  double mpl = 0.0, mu = 0.0, mT = 0.0;
  for (std::size_t a = 0; a < rows_.size();) {
    std::size_t b = a;
    double epl = 0.0, eu = 0.0, eT = 0.0;
    for (; b < rows_.size() && rows_[b].t == rows_[a].t; ++b) {
      epl = std::max(epl, std::abs(rows_[b].pl - rows_[b].pl_ref) / scale_pl_);
      eu = std::max(eu, std::abs(rows_[b].uy - rows_[b].uy_ref) / scale_u_);
      eT = std::max(eT, std::abs(rows_[b].T - rows_[b].T_ref) / scale_T_);
    }
    const double t = rows_[a].t;
    nlohmann::json x = {{"time_s", t},
                        {"Tv", terzaghi_ ? terzaghi_->Tv(t) : thermo_->Tv(t)},
                        {"e_pl", epl},
                        {"e_uy", eu}};
    if (thermal_) x["e_T"] = eT;
    e.push_back(x);
    mpl = std::max(mpl, epl);
    mu = std::max(mu, eu);
    mT = std::max(mT, eT);
    a = b;
  }
  nlohmann::json j = {{"type", type_},
                      {"profile", profile_},
                      {"scales", {{"pl_Pa", scale_pl_}, {"u_m", scale_u_}, {"T_K", scale_T_}}},
                      {"c_v_m2_s", terzaghi_ ? terzaghi_->c_v() : thermo_->c_v()},
                      {"errors", e},
                      {"max_e_pl", mpl},
                      {"max_e_uy", mu}};
  if (thermal_) j["max_e_T"] = mT;
  return j;
}

std::string ConsolidationComparison::csv() const {
  std::ostringstream o;
  o.precision(10);
  o << "profile,time_s,y_m,pl_Pa,pl_ref_Pa,uy_m,uy_ref_m,T_C,T_ref_C\n";
  auto row = [&](const std::string& name, const Row& r) {
    o << name << "," << r.t << "," << r.y << "," << r.pl << "," << r.pl_ref << "," << r.uy << ","
      << r.uy_ref << "," << r.T << "," << r.T_ref << "\n";
  };
  for (const Row& r : rows_) row(profile_, r);
  for (const auto& [name, r] : probe_rows_) row("probe:" + name, r);
  return o.str();
}

}  // namespace casmf::sph
