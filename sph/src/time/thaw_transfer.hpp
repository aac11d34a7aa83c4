// The transfer of the overburden at thaw for thaw-elastic materials (internal to casmf_sph;
// docs/thaw-mechanism.md section 13.1, item 4). The stage runs after the heat (and its hand-off
// to the water, which sets the frozen predicate) and before the water and the mechanics.
#pragma once
#include <cstdint>
#include <vector>

#include "casmf/sph/mechanics.hpp"
#include "time/stage.hpp"

namespace casmf::sph {

struct ThawTransferStats {
  long count = 0;               // particles transferred
  double overburden_N_m = 0.0;  // sum (sigma'_nn - sigma'_0) V, N per metre of depth
};

// One pass over the first n particles: sigma0 by material (NaN: not thaw-elastic), frozen the
// water's predicate after the heat step, V the particle areas (m^2 per metre of depth).
ThawTransferStats transfer_at_thaw(MechFields& F, std::vector<double>& pl,
                                   const std::vector<std::uint8_t>& frozen,
                                   const std::vector<double>& V, const std::vector<double>& sigma0,
                                   const std::vector<std::int32_t>& material, std::size_t n);

bool has_thaw_elastic(const Scene& s);
StagePtr thaw_transfer_stage(SolidLink& l);

}  // namespace casmf::sph
