#include "casmf/sph/boundary.hpp"

#include <cmath>
#include <set>
#include <utility>

#include "casmf/io/input_error.hpp"

#include "casmf/relations/suction.hpp"

namespace casmf::sph {

namespace {

bool inside_polygon(const std::vector<std::array<double, 2>>& v, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i][1] > y) != (v[j][1] > y) &&
        x < (v[j][0] - v[i][0]) * (y - v[i][1]) / (v[j][1] - v[i][1]) + v[i][0])
      in = !in;
  }
  return in;
}

// The coordinate of a side of the body's box (box order: x_min, y_min, x_max, y_max).
double plane_of(const BodySpec& b, Side s) {
  switch (s) {
    case Side::x_min:
      return b.box[0];
    case Side::x_max:
      return b.box[2];
    case Side::y_min:
      return b.box[1];
    case Side::y_max:
      return b.box[3];
  }
  return 0.0;
}

}  // namespace

double initial_T_C(const Scene& s, double x, double y) {
  double T = s.T0_C;
  for (const InitialRegion& r : s.regions)  // later regions win
    if (x >= r.box[0] && x <= r.box[2] && y >= r.box[1] && y <= r.box[3]) T = r.T_C;
  return T;
}

namespace {

// The real particles of every body on the dx lattice (polygons: the cells whose centre is
// inside), with their layer's material and the initial temperature.
void add_body_particles(const Scene& s, Particles<2>& P, std::vector<int>& body_of) {
  const double dx = s.dx, vol = dx * dx;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const BodySpec& body = s.bodies[b];
    const long nx = std::lround((body.box[2] - body.box[0]) / dx);
    const long ny = std::lround((body.box[3] - body.box[1]) / dx);
    if (!body.polygon && (std::abs(nx * dx - (body.box[2] - body.box[0])) > 1e-6 * dx ||
                          std::abs(ny * dx - (body.box[3] - body.box[1])) > 1e-6 * dx))
      throw InputError(
          s.file, "bodies[" + std::to_string(b) + "].rectangle_m",
          "expected sides that are whole multiples of dx = " + std::to_string(dx) + " m");
    for (long iy = 0; iy < std::max(1L, ny); ++iy)
      for (long ix = 0; ix < std::max(1L, nx); ++ix) {
        const double x = body.box[0] + (ix + 0.5) * dx, y = body.box[1] + (iy + 0.5) * dx;
        if (body.polygon && !inside_polygon(body.vertices, x, y)) continue;
        int mat = body.material;
        for (const Layer& l : body.layers)
          if (y >= l.y_min && y < l.y_max) mat = l.material;
        const std::size_t i = P.add({x, y}, vol, Kind::real, -1, mat);
        P.T[i] = kZeroCelsius + initial_T_C(s, x, y);
        body_of.push_back(int(b));
      }
  }
}

// Dummy layers on prescribed-temperature faces, along the face and past its corners.
void add_dummy_layers(const Scene& s, BuiltParticles& B, std::vector<int>& body_of) {
  Particles<2>& P = B.P;
  const double dx = s.dx, vol = dx * dx, h = s.h_ratio * dx, reach = 2.0 * h;
  const int layers = int(std::ceil(reach / dx - 1e-9));
  for (const BoundarySpec& bc : s.boundaries) {
    if (bc.type != BoundarySpec::Type::temperature || !bc.dummy_layers) continue;
    const BodySpec& body = s.bodies[bc.body];
    const bool along_y = bc.side == Side::x_min || bc.side == Side::x_max;
    const double a0 = along_y ? body.box[1] : body.box[0];
    const double a1 = along_y ? body.box[3] : body.box[2];
    const long n = std::lround((a1 - a0) / dx);
    for (int l = 0; l < layers; ++l)
      for (long k = 0; k < n; ++k) {
        const double a = a0 + (k + 0.5) * dx;
        double x = 0, y = 0;
        switch (bc.side) {
          case Side::x_min:
            x = body.box[0] - (l + 0.5) * dx, y = a;
            break;
          case Side::x_max:
            x = body.box[2] + (l + 0.5) * dx, y = a;
            break;
          case Side::y_min:
            x = a, y = body.box[1] - (l + 0.5) * dx;
            break;
          case Side::y_max:
            x = a, y = body.box[3] + (l + 0.5) * dx;
            break;
        }
        const std::size_t i = P.add({x, y}, vol, Kind::dummy, -1, body.material);
        P.T[i] = kZeroCelsius + bc.T_C;
        P.fixed_T[i] = 1;
        body_of.push_back(bc.body);
        ++B.n_dummy;
      }
  }
}

// Mirror planes: every particle of the body within reach of a plane (real, dummy, earlier
// mirrors) is reflected; rounds repeat until nothing new appears, which fills corners and
// strips narrower than the kernel support. Positions are deduplicated on a quarter lattice.
void add_mirrors(const Scene& s, BuiltParticles& B, std::vector<int>& body_of) {
  Particles<2>& P = B.P;
  const double dx = s.dx, h = s.h_ratio * dx, reach = 2.0 * h;
  std::set<std::pair<long long, long long>> taken;
  auto key = [&](double x, double y) {
    return std::make_pair(std::llround(4.0 * x / dx), std::llround(4.0 * y / dx));
  };
  for (std::size_t i = 0; i < P.size(); ++i) taken.insert(key(P.x[0][i], P.x[1][i]));
  for (int round = 0; round < 8; ++round) {
    bool added = false;
    for (const BoundarySpec& bc : s.boundaries) {
      if (bc.type == BoundarySpec::Type::temperature && bc.dummy_layers) continue;
      const bool anti = bc.type == BoundarySpec::Type::temperature;
      const double Tb = kZeroCelsius + bc.T_C;
      const BodySpec& body = s.bodies[bc.body];
      const int axis = (bc.side == Side::x_min || bc.side == Side::x_max) ? 0 : 1;
      const double plane = plane_of(body, bc.side);
      const double sign = (bc.side == Side::x_min || bc.side == Side::y_min) ? 1.0 : -1.0;
      const std::size_t n0 = P.size();
      for (std::size_t i = 0; i < n0; ++i) {
        if (body_of[i] != bc.body) continue;
        const double d = sign * (P.x[axis][i] - plane);
        if (!(d > 0.0 && d < reach)) continue;
        std::array<double, 2> p = P.pos(i);
        p[axis] = plane - sign * d;
        if (!taken.insert(key(p[0], p[1])).second) continue;
        const bool dummy = P.kind[i] == Kind::dummy;
        const int src = dummy ? -1 : (P.kind[i] == Kind::real ? int(i) : P.source[i]);
        const std::size_t m =
            P.add(p, P.V[i], dummy ? Kind::dummy : Kind::mirror, src, P.material[i]);
        P.fixed_T[m] = P.fixed_T[i];
        if (dummy) {
          P.T[m] = P.T[i];
        } else {
          const int sg = P.kind[i] == Kind::real ? 1 : P.mirror_sign[i];
          const double off = P.kind[i] == Kind::real ? 0.0 : P.mirror_offset[i];
          P.mirror_sign[m] = std::int8_t(anti ? -sg : sg);
          P.mirror_offset[m] = anti ? 2.0 * Tb - off : off;
          P.T[m] = P.mirror_sign[m] * P.T[src] + P.mirror_offset[m];
        }
        body_of.push_back(bc.body);
        ++(dummy ? B.n_dummy : B.n_mirror);
        added = true;
      }
    }
    if (!added) break;
  }
}

// The face sources of flux and Robin boundaries: the real particles within dx of the face.
void add_face_sources(const Scene& s, BuiltParticles& B, const std::vector<int>& body_of) {
  const Particles<2>& P = B.P;
  const double dx = s.dx;
  for (const BoundarySpec& bc : s.boundaries) {
    const BodySpec& body = s.bodies[bc.body];
    const int axis = (bc.side == Side::x_min || bc.side == Side::x_max) ? 0 : 1;
    const double plane = plane_of(body, bc.side);
    const double sign = (bc.side == Side::x_min || bc.side == Side::y_min) ? 1.0 : -1.0;
    if (bc.type == BoundarySpec::Type::flux || bc.type == BoundarySpec::Type::robin) {
      for (std::size_t i = 0; i < P.n_real; ++i) {
        if (body_of[i] != bc.body) continue;
        const double d = sign * (P.x[axis][i] - plane);
        if (!(d > 0.0 && d < dx)) continue;
        HeatSource hs;
        hs.i = std::int32_t(i);
        hs.area_over_volume = 1.0 / dx;  // face length dx over volume dx^2
        hs.robin = bc.type == BoundarySpec::Type::robin;
        hs.q = bc.q;
        hs.h_c = bc.h_c;
        hs.T_env = kZeroCelsius + bc.T_env_C;
        B.sources.push_back(hs);
      }
    }
  }
}

}  // namespace

BuiltParticles build_particles(const Scene& s) {
  BuiltParticles B;
  Particles<2>& P = B.P;
  P.allocate_thermal();
  P.period_x = s.periodic_L, P.period_x0 = s.periodic_x0;
  std::vector<int> body_of;
  add_body_particles(s, P, body_of);
  P.n_real = P.size();
  add_dummy_layers(s, B, body_of);
  add_mirrors(s, B, body_of);
  add_face_sources(s, B, body_of);
  return B;
}

}  // namespace casmf::sph
