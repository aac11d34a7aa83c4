// The readers of the scene's physics blocks, called by scene_from_json (internal to casmf_sph;
// the only place past scene_io/ that would see JsonReader).
#pragma once
#include <map>
#include <memory>
#include <string>

#include "casmf/io/json_reader.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/hydraulic_scene.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene.hpp"

namespace casmf::sph {

// The two hooks of scene.cpp. A mechanical-only scene takes its material names (and placeholder
// heat materials) from mechanical.materials; the rest of "mechanical" is read after the bodies.
void mechanical_materials(const JsonReader& scene, Scene& s, std::map<std::string, int>& index);
std::shared_ptr<const MechanicalSpec> read_mechanical_scene(
    const JsonReader& scene, const Scene& s, const std::map<std::string, int>& index);

// Reads r["hydraulic"] into s.hydraulic (materials and boundaries must have been read).
void read_hydraulic(const JsonReader& r, Scene& s);

// Reads r["coupling"] (absent: real time, one mechanical step per macro step).
std::shared_ptr<const CouplingSpec> read_coupling(const JsonReader& r);

}  // namespace casmf::sph
