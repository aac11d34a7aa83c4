// The registry of the solid's laws: the parsed material's type picks its class.
#include "mechanics/materials/solid_material.hpp"

namespace casmf::sph {

std::unique_ptr<SolidMaterial> make_solid_material(const MechMaterialSpec& spec) {
  switch (spec.type) {
    case MechMaterialSpec::Type::elastic:
      return make_elastic_material(spec);
    case MechMaterialSpec::Type::casmf:
      return make_casmf_material(spec);
    case MechMaterialSpec::Type::thaw_elastic:
      return make_thaw_elastic_material(spec);
  }
  return nullptr;
}

}  // namespace casmf::sph
