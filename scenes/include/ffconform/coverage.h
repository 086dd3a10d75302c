// Coverage: which GL lighting parameters, and which classes of their values, a case exercises. The
// table `ffconform list --coverage` prints: one row per (parameter, value class), counted over cases.
#pragma once

#include "ffconform/error.h"
#include "ffconform/scene.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ffc {

// One row: a parameter ("GL_LIGHT3.spot_cutoff", "material.front.shininess", "shade_model") and a
// class of its values ("0", "(0,90)", "90", "180 (no spot)"). Classes are the legal boundary values
// and the open ranges between them; colours are classed by their largest RGB component.
struct CoverageClass {
    std::string parameter;
    std::string value_class;
};

// Every row, in table order: lighting, shade model, normal handling, the light model, the front and
// back materials, colour material, then GL_LIGHT0..7. Fixed: it does not depend on any scene.
const std::vector<CoverageClass>& coverage_classes();

// The rows (indices into coverage_classes(), ascending, each once) that a case exercises: a parameter
// counts only where it can change the image (no lighting parameter with lighting off, no spot or
// attenuation parameter of a directional light, no spot exponent or direction with cutoff 180, no back
// material without two-sided lighting).
Result<std::vector<std::size_t>> classes_exercised(const scene::Scene& scene);

} // namespace ffc
