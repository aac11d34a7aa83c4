// The stage types and what a stage controls: the mode (stress or strain) of each component, its
// start and change over the stage, and the temperature range (docs/path-files.md).
#include "casmf/driver/path.hpp"

namespace casmf::driver {

const char* stage_type_name(StageType t) {
  switch (t) {
    case StageType::temperature:
      return "temperature";
    case StageType::isotropic:
      return "isotropic";
    case StageType::pq:
      return "pq";
    case StageType::triaxial_drained:
      return "triaxial_drained";
    case StageType::triaxial_undrained:
      return "triaxial_undrained";
    case StageType::oedometric:
      return "oedometric";
    case StageType::simple_shear:
      return "simple_shear";
    case StageType::mixed:
      return "mixed";
  }
  return "?";
}

int StagePlan::n_stress() const {
  int n = 0;
  for (Mode m : mode) n += m == Mode::stress;
  return n;
}

StagePlan plan_stage(const Stage& st, const Vec6& sig_net, const Vec6& eps, double T) {
  StagePlan pl;
  pl.T_start = T;
  pl.T_end = st.has_T ? st.T_end : T;
  pl.mode.fill(Mode::stress);
  Vec6 end_net = sig_net;  // stress targets at the end of the stage
  Vec6 de = Vec6::Zero();  // strain increments of strain-controlled components
  auto strain_all = [&]() { pl.mode.fill(Mode::strain); };
  switch (st.type) {
    case StageType::temperature:
      break;
    case StageType::isotropic:
      end_net << -st.p, -st.p, -st.p, 0, 0, 0;
      break;
    case StageType::pq:
      end_net << -(st.p - st.q / 3.0), -(st.p - st.q / 3.0), -(st.p + 2.0 * st.q / 3.0), 0, 0, 0;
      break;
    case StageType::triaxial_drained:
      if (st.has_q) {
        end_net[2] = sig_net[0] - st.q;  // q = sigma_r - sigma_a (tension +)
      } else {
        pl.mode[2] = Mode::strain;
        de[2] = -st.axial_strain;
      }
      break;
    case StageType::triaxial_undrained:
      strain_all();
      de[2] = -st.axial_strain;
      de[0] = de[1] = 0.5 * st.axial_strain;
      pl.undrained = true;
      break;
    case StageType::oedometric:
      strain_all();
      if (st.has_axial_stress) {
        pl.mode[2] = Mode::stress;
        end_net[2] = -st.axial_stress;
      } else {
        de[2] = -st.axial_strain;
      }
      break;
    case StageType::simple_shear:
      strain_all();
      de[5] = 0.5 * st.shear_strain;  // eps_zx = gamma_zx / 2
      break;
    case StageType::mixed:
      for (int i = 0; i < 6; ++i) {
        pl.mode[i] = st.control[i].mode;
        if (pl.mode[i] == Mode::stress)
          end_net[i] = st.control[i].value;
        else
          de[i] = st.control[i].value;
      }
      break;
  }
  for (int i = 0; i < 6; ++i) {
    if (pl.mode[i] == Mode::stress) {
      pl.start[i] = sig_net[i];
      pl.delta[i] = end_net[i] - sig_net[i];
    } else {
      pl.start[i] = eps[i];
      pl.delta[i] = de[i];
    }
  }
  return pl;
}

std::vector<StageOutcome> not_run_outcomes(const PathSpec& spec) {
  std::vector<StageOutcome> v;
  for (size_t k = 0; k < spec.stages.size(); ++k) {
    StageOutcome so;
    so.index = int(k) + 1;
    so.type = stage_type_name(spec.stages[k].type);
    so.name = spec.stages[k].name;
    so.end = "not_run";
    v.push_back(so);
  }
  return v;
}

}  // namespace casmf::driver
