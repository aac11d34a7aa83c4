// Particles as a structure of arrays: the one store of per-particle state of the heat/water set.
// Geometry is always present; physics fields come in blocks allocated only when a scene
// activates the physics that needs them (allocate_thermal; the heat kernel's material
// properties, allocate_heat_properties; the pore water's, allocate_hydraulic), so memory follows
// the scene. The kernels borrow these blocks and own no particle state (docs/sph-map.md).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace casmf::sph {

// real: carries the equations; mirror: a virtual copy of a real particle reflected across a
// zero-flux plane; dummy: a fixed boundary-layer particle with prescribed values.
// Loops over fewer items than this run on one thread: on a loaded machine, a barrier per
// step costs more than the work.
inline std::int64_t parallel_threshold = 8192;  // tests set 0 to force threads

enum class Kind : std::uint8_t { real = 0, mirror = 1, dummy = 2 };

template <int D>
struct Particles {
  std::array<std::vector<double>, D> x;  // positions, m
  std::vector<double> V;                 // volumes, m^D
  std::vector<Kind> kind;
  std::vector<std::int32_t> source;    // mirror: the real particle copied; else -1
  std::vector<std::int32_t> material;  // index into the scene's materials

  // thermal fields
  std::vector<double> T;              // temperature, K
  std::vector<double> lambda;         // conductivity at T, W/m/K
  std::vector<std::uint8_t> fixed_T;  // 1: prescribed temperature (dummy or free surface)
  // mirror value map T_j = sign_j T_source + offset_j: +1, 0 across zero-flux planes; across a
  // prescribed-temperature plane T_b the image is antisymmetric, -1 and 2 T_b (second order)
  std::vector<std::int8_t> mirror_sign;
  std::vector<double> mirror_offset;

  // heat properties at T (the heat kernel's properties() evaluates them on every particle)
  std::vector<double> C_eff, C_app;  // effective and apparent heat capacity, J/m^3/K
  std::vector<double> Sr;            // liquid saturation, -

  // hydraulic fields (the pore-water kernel updates them)
  std::vector<double> pl;            // pore-water pressure, Pa
  std::vector<double> k;             // hydraulic conductivity, m/s
  std::vector<std::uint8_t> frozen;  // 1: T < Tf - dT_tol (the one frozen/thawed predicate)

  std::size_t size() const { return V.size(); }
  std::size_t n_real = 0;  // real particles come first: indices [0, n_real)

  std::size_t add(const std::array<double, D>& p, double vol, Kind k, int src, int mat) {
    for (int m = 0; m < D; ++m) x[m].push_back(p[m]);
    V.push_back(vol);
    kind.push_back(k);
    source.push_back(src);
    material.push_back(mat);
    if (!T.empty() || thermal_) {
      T.push_back(0.0);
      lambda.push_back(0.0);
      fixed_T.push_back(0);
      mirror_sign.push_back(1);
      mirror_offset.push_back(0.0);
    }
    return V.size() - 1;
  }
  std::array<double, D> pos(std::size_t i) const {
    std::array<double, D> p;
    for (int m = 0; m < D; ++m) p[m] = x[m][i];
    return p;
  }
  void allocate_thermal() {
    thermal_ = true;
    T.assign(size(), 0.0);
    lambda.assign(size(), 0.0);
    fixed_T.assign(size(), 0);
    mirror_sign.assign(size(), 1);
    mirror_offset.assign(size(), 0.0);
  }
  bool thermal() const { return thermal_; }
  // Blocks sized to the particles present; allocated by the kernel that evaluates them, after
  // the last particle is added.
  void allocate_heat_properties() {
    C_eff.assign(size(), 0.0);
    C_app.assign(size(), 0.0);
    Sr.assign(size(), 1.0);
  }
  void allocate_hydraulic() {
    pl.assign(size(), 0.0);
    k.assign(size(), 0.0);
    frozen.assign(size(), 0);
  }
  // Bytes held per particle by the geometry and thermal-state arrays (capacity ignored; the
  // property and hydraulic blocks are not counted, as before they moved here).
  double bytes_per_particle() const {
    double b = D * 8.0 + 8.0 + 1.0 + 4.0 + 4.0;
    if (thermal_) b += 8.0 + 8.0 + 1.0 + 1.0 + 8.0;
    return b;
  }

 private:
  bool thermal_ = false;
};

}  // namespace casmf::sph
