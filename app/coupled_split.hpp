// The time split of a coupled SPH run as summary.json reports it (coupled.time_s), for the
// benches that tabulate it.
#pragma once
#include <nlohmann/json.hpp>

namespace casmf::cli {

struct CoupledSplit {
  double heat = 0, water = 0, mechanics = 0, geometry = 0;          // s, the macro step's parts
  double m_nbr = 0, m_grad = 0, m_const = 0, m_mom = 0, m_upd = 0;  // s, within the mechanics
  // from summary["coupled"]
  void read(const nlohmann::json& coupled) {
    const nlohmann::json& ts = coupled.at("time_s");
    const nlohmann::json& ms = ts.at("mechanics_split");
    heat = ts.at("heat").get<double>();
    water = ts.at("water").get<double>();
    mechanics = ts.at("mechanics").get<double>();
    geometry = ts.at("geometry").get<double>();
    m_nbr = ms.at("neighbours").get<double>();
    m_grad = ms.at("velocity_gradient").get<double>();
    m_const = ms.at("constitutive").get<double>();
    m_mom = ms.at("momentum").get<double>();
    m_upd = ms.at("update").get<double>();
  }
};

}  // namespace casmf::cli
