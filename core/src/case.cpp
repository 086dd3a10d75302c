// Case construction (case.h).
#include "ffconform/case.h"

#include <utility>

namespace ffc {

Case make_case(std::shared_ptr<const Scene> scene, std::string id, std::string source) {
    Case c;
    c.id = std::move(id);
    c.source = std::move(source);
    c.canonical = scene::canonical_text(*scene);
    c.tolerance = scene->tolerance;
    c.width = scene->width;
    c.height = scene->height;
    c.scene = std::move(scene);
    return c;
}

} // namespace ffc
