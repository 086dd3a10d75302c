// Replay: a case becomes one sequence of GL 1.x calls on a GlTable, identical for every backend.
#pragma once

#include "ffconform/error.h"
#include "ffconform/gl_table.h"
#include "ffconform/scene.h"

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace ffc {

// The specular term of the lighting equation: GL's Blinn-Phong (n.h)^s with h = normalize(l + v), or the
// Phong reflection model (r.v)^s with r = 2(n.l)n - l (scene key "specular_model"; beyond GL 1.x). v is the
// unit vector towards the eye: (0, 0, 1) for an infinite viewer, -normalize(eye position) for a local one.
enum class SpecularModel : std::uint8_t { blinn, phong };

// What lighting beyond GL 1.x must evaluate -- per-pixel lighting (shade_model "phong") and/or the Phong
// reflection model (specular_model "phong") -- resolved from the scene so a backend can specialise its
// program. The values themselves (colours, positions, attenuation factors) are GL state set through the
// table before this is asked for; the backend reads them from GL.
struct PerPixelLighting {
    bool lighting = false;             // GL_LIGHTING; when false the fragment colour is the interpolated colour
    std::uint8_t light_mask = 0;       // bit i: GL_LIGHTi is enabled
    // GL_LIGHTi's class (ffshim/light_class.h, as scene::light_class gives it)
    std::array<bool, 8> positional{};
    std::array<bool, 8> spot{};
    std::array<bool, 8> attenuated{};
    bool local_viewer = false;
    bool two_side = false;
    bool separate_specular = false;
    bool color_material = false;
    GLenum color_material_face = GL_FRONT_AND_BACK;
    GLenum color_material_mode = GL_AMBIENT_AND_DIFFUSE;
    SpecularModel specular_model = SpecularModel::blinn;
    // Per vertex (shade_model smooth or flat: the colours are interpolated) rather than per fragment; then
    // GL_NORMALIZE and GL_RESCALE_NORMAL apply to the eye-space normal as in fixed function.
    bool per_vertex = false;
    bool normalize = false;
    bool rescale_normal = false;
};

// The per-pixel lighting a scene asks for (its lights classified by scene::light_class).
PerPixelLighting per_pixel_lighting_of(const scene::Scene& scene);

// Calls beyond GL 1.x a backend may offer; absent entries are null.
struct GlExtensions {
    void* backend = nullptr;
    // Switches the following geometry to per-pixel lighting of the interpolated eye-space normal and
    // position; state must already be set. Returns false (with GL state untouched) when it cannot.
    bool (*begin_per_pixel_lighting)(void* backend, const PerPixelLighting& lighting) = nullptr;
    void (*end_per_pixel_lighting)(void* backend) = nullptr;
    // Switches the following geometry's lighting to lighting.specular_model (only ever phong): per vertex when
    // lighting.per_vertex, else per fragment together with begin_per_pixel_lighting, which is called after it
    // with the same lighting. State must already be set. Returns false (GL state untouched) when it cannot.
    bool (*begin_specular_model)(void* backend, const PerPixelLighting& lighting) = nullptr;
    void (*end_specular_model)(void* backend) = nullptr;
};

// Issues the whole frame of one case on `gl`: viewport, clear (colour, depth, stencil), coverage
// marking (stencil test ALWAYS/REPLACE with 1, so the stencil buffer holds exactly the pixels a
// fragment reached), every piece of state the scene sets, the geometry, and glFinish.
// Preconditions: a context is current on `gl` with a framebuffer of the case's size that has
// 24 depth bits and 8 stencil bits.
// shade_model "phong" needs extensions->begin_per_pixel_lighting, specular_model "phong"
// extensions->begin_specular_model; specular_model "blinn" (the default) calls no extension.
// Returns an Error when the case cannot be replayed on this table (e.g. shade_model "phong" without
// per-pixel lighting) or when GL reported an error (the GL error is named).
Status replay_case(const scene::Scene& scene, const GlTable& gl, const GlExtensions* extensions = nullptr);

// ffconform explain (replay_points, below). One vertex of a case's geometry drawn alone: vertex `vertex` (0-based, three per triangle) of object `object`, as
// replay_case submits it; negate_normal: with its normal negated (explain's back-face colours).
struct LitPoint {
    std::uint32_t object = 0;
    std::uint32_t vertex = 0;
    bool negate_normal = false;
};

// A case parsed and its geometry generated once, to be replayed any number of times (a backend replays
// each case twice, for the RGBA8 and the float buffer). Move-only.
class PreparedCase {
  public:
    PreparedCase();
    ~PreparedCase();
    PreparedCase(PreparedCase&&) noexcept;
    PreparedCase& operator=(PreparedCase&&) noexcept;
    const scene::Scene& scene() const; // the scene it was prepared from

  private:
    struct Parts;
    std::unique_ptr<Parts> parts_;
    friend Result<PreparedCase> prepare_case(const scene::Scene& scene);
    friend Status replay_case(const PreparedCase& prepared, const GlTable& gl, const GlExtensions* extensions);
    friend Result<std::vector<std::array<float, 10>>> prepared_vertices(const PreparedCase&, std::size_t);
    friend Status replay_points(const PreparedCase&, const GlTable&, const GlExtensions*, std::span<const LitPoint>);
};

// Copies the scene and generates its geometry; an Error names what is wrong.
Result<PreparedCase> prepare_case(const scene::Scene& scene);

// replay_case on a prepared case: the same GL calls as replay_case(scene, ...).
Status replay_case(const PreparedCase& prepared, const GlTable& gl, const GlExtensions* extensions = nullptr);

// ---- ffconform explain (evaluate/include/ffconform/explain.h) -----------------------------------------------

// Object `object`'s vertices as replay_case submits them: normal xyz, position xyz, colour rgba (all -1 where the
// object has no per-vertex colours). An Error for an object the case does not have.
Result<std::vector<std::array<float, 10>>> prepared_vertices(const PreparedCase& prepared, std::size_t object);

// The case's frame and state as replay_case issues them, then, in place of its triangles, points[j] drawn lit as a
// single GL_POINTS point at the centre of pixel (j % width, j / width) of the case's frame (rows bottom-up): the
// modelview and object transforms are the case's, the projection sends the vertex to its pixel (lighting never reads
// it), the depth test is off, and the glColor calls colour material follows are those of replay_case up to that
// vertex. Reading the float buffer at pixel j gives the driver's own lit colour of that vertex (primary plus
// secondary where separate specular is on). Needs an eye-space w > 0 (an affine modelview gives 1).
Status replay_points(const PreparedCase& prepared, const GlTable& gl, const GlExtensions* extensions,
                     std::span<const LitPoint> points);

} // namespace ffc
