// Internal interfaces between the raster stage's files: clip-space vertices, the per-profile
// triangle setups and the fragment operations they share.
#pragma once

#include "ffshim/raster.h"

#include <glm/glm.hpp>

#include <cstdint>

namespace ffshim::raster {

inline constexpr int kVaryings = 10;

// A vertex between the vertex stage and triangle setup (draw module's vertex_header).
struct ClipVertex {
    glm::vec4 clip{0, 0, 0, 1};  // clip coordinates
    glm::vec4 win{0, 0, 0, 1};   // window x, y (y down, as llvmpipe's tiles), z, and 1/w
    glm::vec4 color[2][2]{};     // [face][primary, secondary], as VertexOut
    unsigned clipmask = 0;       // draw's bits: 0 x>w, 1 x<-w, 2 y>w, 3 y<-w, 4 z<-w, 5 z>w
    // Per-pixel lighting's varyings (RasterState::fragment set): eye position xyz, eye normal xyz, colour rgba.
    float varying[kVaryings]{};
};

// The varyings in a fragment's interpolated form.
inline FragmentIn fragment_in(const float* v, bool front) {
    FragmentIn f;
    f.eye_position = {v[0], v[1], v[2]};
    f.eye_normal = {v[3], v[4], v[5]};
    f.color = {v[6], v[7], v[8], v[9]};
    f.front = front;
    return f;
}

// The viewport transform in gallium terms (st_atom_viewport.c with Y_0_TOP framebuffers).
struct ViewportXform {
    float scale[3];
    float translate[3];
};

ViewportXform viewport_xform(const Viewport& vp, int fb_height);

// Everything a triangle setup needs besides the vertices.
struct DrawContext {
    Framebuffer& fb;
    const RasterState& state;
    const Arithmetic& arithmetic;
    ViewportXform xform;
    bool softpipe;
    int clip_x0, clip_y0, clip_x1, clip_y1; // pixel rectangle (y down), exclusive max
};

// Triangle setup and rasterization; v2 is the provoking vertex.
void setup_triangle_llvmpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                             const ClipVertex& v2);
void setup_triangle_softpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                             const ClipVertex& v2);

// Per-fragment operations at pixel (x, y_down): stencil test, depth test against the unorm24
// value z24, stencil update, colour write.
void write_fragment(const DrawContext& dc, int x, int y_down, std::uint32_t z24, const glm::vec4& color);

// Whether a triangle of GL-space orientation ccw (counter-clockwise in window y-up) faces front.
inline bool is_front(const RasterState& st, bool ccw) { return ccw == (st.front_face == GL_CCW); }
inline bool is_culled(const RasterState& st, bool front) {
    if (!st.cull) return false;
    if (st.cull_face == GL_FRONT_AND_BACK) return true;
    return front ? st.cull_face == GL_FRONT : st.cull_face == GL_BACK;
}

} // namespace ffshim::raster
