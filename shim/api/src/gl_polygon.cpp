// Issue 17: glPolygonMode and glPolygonOffset as Mesa 22.3 keeps them (polygon.c) and its drivers draw them
// (docs/mesa-facts.md, "Polygon mode and offset"; the drawing is rs_pipeline.cpp's pipeline_setup).
#include "gl_common.h"

namespace ffshim::gl {

// _mesa_PolygonMode: GL_FRONT, GL_BACK or GL_FRONT_AND_BACK, and GL_POINT, GL_LINE or GL_FILL; anything else is
// GL_INVALID_ENUM with no change.
void PolygonMode(GLenum face, GLenum mode) {
    FF_CTX();
    FF_SAVE(PolygonMode(face, mode));
    FF_OUTSIDE_BEGIN_END();
    if (mode != GL_POINT && mode != GL_LINE && mode != GL_FILL) FF_ERROR(GL_INVALID_ENUM);
    RasterState& r = c->st.raster;
    switch (face) {
    case GL_FRONT: r.polygon_front = mode; break;
    case GL_BACK: r.polygon_back = mode; break;
    case GL_FRONT_AND_BACK: r.polygon_front = r.polygon_back = mode; break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

// _mesa_PolygonOffset: factor and units kept as given (Mesa 22.3 scales the units by the depth buffer's resolvable
// difference when drawing, not here).
void PolygonOffset(GLfloat factor, GLfloat units) {
    FF_CTX();
    FF_SAVE(PolygonOffset(factor, units));
    FF_OUTSIDE_BEGIN_END();
    c->st.raster.offset_factor = factor;
    c->st.raster.offset_units = units;
}

} // namespace ffshim::gl
