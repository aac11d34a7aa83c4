// Material files: a flat JSON object keyed by the paper's symbols, SI units (README, "Material
// files"). One file serves the element driver and SPH alike.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "casmf/io/json_reader.hpp"
#include "casmf/parameters.hpp"
#include "casmf/relations/permeability.hpp"
#include "casmf/relations/thermal.hpp"

namespace casmf {

struct InitialStateDefaults {
  std::optional<double> p0, s0, e0, OCR;  // Pa, Pa, -, -
};

struct Material {
  std::string model = "casm-f";
  std::string name, source, file;
  CasmfParams params;
  std::optional<ThermalProperties> thermal;
  std::optional<Permeability> permeability;
  double n_over_Kl = 0.0;  // 1/Pa, with the hydraulic object
  InitialStateDefaults initial;
  nlohmann::json json;  // the object as read (for copies and overrides)
};

// Parses and validates; `file` names the origin in messages. Throws InputError.
Material material_from_json(const nlohmann::json& j, const std::string& file);
Material load_material(const std::string& path);
// The `sfcc` object of a material file (also used by SPH scenes); cc gives Tf, Lf and rho_i.
FreezingCurve freezing_curve_from_json(const JsonReader& r, const ClausiusClapeyron& cc);
// A material's "thermal" object (conductivities, heat capacities, densities, mixing law).
ThermalProperties thermal_from_json(const JsonReader& t, double rho_i);
// The inverse, for calibrated files: a complete material file.
nlohmann::json material_to_json(const Material& m);

}  // namespace casmf
