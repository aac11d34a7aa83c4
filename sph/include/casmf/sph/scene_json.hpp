// The scene from a JSON document already in memory (tests and benches that build or edit a
// scene before reading it). The one public door of the scene reader that needs nlohmann-json;
// scene.hpp itself is plain data.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "casmf/sph/scene.hpp"

namespace casmf::sph {

// Validates like load_scene; file names the document in messages and anchors relative paths.
Scene scene_from_json(const nlohmann::json& j, const std::string& file, const SceneOverrides& o);

}  // namespace casmf::sph
