// The scene reader (internal to casmf_sph's scene_io): the checked key readers shared by its
// parts, and SceneReader, which reads one block of a scene file per method into a Scene
// (docs/sph-scenes.md is the schema).
#pragma once
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "casmf/sph/scene.hpp"
#include "scene_io/readers.hpp"

namespace casmf::sph::scene_keys {

// Required keys: a missing one is reported with what was expected (JsonReader only says
// "missing").
void need(const JsonReader& r, const std::string& k, const std::string& what);
double req_number(const JsonReader& r, const std::string& k, const std::string& what);
double req_positive(const JsonReader& r, const std::string& k, const std::string& what);
std::string req_string(const JsonReader& r, const std::string& k, const std::string& what);
JsonReader req_object(const JsonReader& r, const std::string& k, const std::string& what);
const nlohmann::json& array_at(const JsonReader& r, const std::string& k, const std::string& what);
std::vector<double> numbers(const JsonReader& r, const std::string& k, const std::string& what,
                            std::size_t n = 0);
std::array<double, 2> point(const JsonReader& r, const std::string& k, const std::string& what);
std::array<double, 4> box(const JsonReader& r, const std::string& k);
HeatMaterial read_material(const JsonReader& r, const std::string& name, const std::string& dir,
                           bool advection);
Side read_side(const JsonReader& r);
bool sorted_increasing(const std::vector<double>& v);

}  // namespace casmf::sph::scene_keys

namespace casmf::sph {

struct SceneReader {
  SceneReader(const JsonReader& r_, const std::string& file_, const SceneOverrides& ov_, Scene& s_)
      : r(r_), file(file_), ov(ov_), s(s_) {}
  const JsonReader& r;
  const std::string& file;
  const SceneOverrides& ov;
  Scene& s;
  bool hydraulic = false, mechanical = false;
  std::map<std::string, int> mat_index, body_index;

  void physics();
  void thermal();
  void materials();
  int material_of(const JsonReader& b, const std::string& k) const;
  void bodies();
  void boundaries();
  void initial();
  void time();
  void outputs();
  void reference();
  void coupling();
  void integrator_checks();
};

}  // namespace casmf::sph
