// The reference's lighting beyond GL 1.x on a GL 2.0 library (Mesa): the GLSL programs of phong_program.cpp,
// compiled, linked, kept and switched on around a case's geometry. What the OSMesa backend's GlExtensions do
// for a library without the shim's own extensions, and what tests use to run those programs on Mesa directly.
#pragma once

#include "ffconform/gl_resolve.h"
#include "ffconform/replay.h"

#include <memory>
#include <string>
#include <unordered_map>

namespace ffc {

class GlslLighting {
  public:
    // Resolves the GL 2.0 calls the programs need through `lookup`; nullptr when any is missing (a GL 1.x
    // library, which renders no phong case). `gl` is the same context's table and must outlive this;
    // `name` prefixes compile and link diagnostics on stderr.
    static std::unique_ptr<GlslLighting> open(const GlLookup& lookup, const GlTable& gl, std::string name);
    ~GlslLighting();
    GlslLighting(const GlslLighting&) = delete;
    GlslLighting& operator=(const GlslLighting&) = delete;

    // shade_model "phong": phong_vertex_shader and phong_fragment_shader for `lighting` (its specular model
    // included), in use until end(). False when the program cannot be built (GL state untouched).
    bool begin_per_pixel(const PerPixelLighting& lighting);
    // Per vertex with lighting.specular_model (specular_vertex_shader: Mesa's fixed-function vertex program in
    // GLSL; with blinn it is GL's own term), fragments fixed function, until end(). Two-sided lighting enables
    // GL_VERTEX_PROGRAM_TWO_SIDE, which a vertex program's back colours need. Unlit or per pixel: nothing to
    // change (begin_per_pixel follows with the model). False when the program cannot be built.
    bool begin_per_vertex(const PerPixelLighting& lighting);
    // Back to fixed function (glUseProgram(0) is not in glPushAttrib's state). No effect when none is in use.
    void end();
    bool in_use() const { return program_ != 0; }

    // The entries replay_case calls for shade_model and specular_model "phong", on this object.
    GlExtensions extensions();

  private:
    struct EntryPoints;
    GlslLighting() = default;
    bool use_program(std::string vertex, std::string fragment);
    GLuint link(const std::string& vertex, const std::string& fragment);
    GLuint compile(GLenum kind, const std::string& source);

    std::unique_ptr<EntryPoints> glsl_;
    const GlTable* gl_ = nullptr;
    std::string name_;
    GLuint program_ = 0;                               // in use until end()
    bool two_side_ = false;                            // GL_VERTEX_PROGRAM_TWO_SIDE enabled with program_
    // Programs are kept per configuration (their source text) for the object's life: compiling and linking one
    // costs llvmpipe ~100 ms, and a suite's phong cases share a few configurations. Values (colours, positions)
    // are GL state the program reads, so a kept program serves every case of its configuration.
    std::unordered_map<std::string, GLuint> programs_;
};

} // namespace ffc
