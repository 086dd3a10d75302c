// Issue 19: llvmpipe's sampler and texture environment (sample_quad_llvmpipe, tex_env_llvmpipe) against Mesa 22.3's
// llvmpipe in the same process. Each configuration draws one window-filling textured rectangle whose texture
// coordinates are dyadic, so that the coordinate at every pixel centre is exact in float and known in closed
// form; the model then samples each 2x2 quad of the rasterizer and combines with the flat colour, and the result
// must equal Mesa's float pixels at 0 ulp and its RGBA8 pixels exactly. Run under GALLIUM_OVERRIDE_CPU_CAPS=sse4.1
// too (4-wide vectors, no FMA).
#include "ffshim/cpu_caps.h"
#include "ffshim/raster.h"
#include "ffshim/texture.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    return true;
}();

bool mesa_fma() { return ffshim::detect_cpu_caps().llvmpipe_fma(); }

// The GL calls the probes make, from the system libOSMesa (OSMesaGetProcAddress knows every GL entry point).
struct Gl {
#define FFC_GL(ret, name, args) ret(*name) args = reinterpret_cast<ret(*) args>(get("gl" #name));
    static void* get(const char* n) {
        void* p = reinterpret_cast<void*>(OSMesaGetProcAddress(n));
        REQUIRE(p);
        return p;
    }
    FFC_GL(void, GenTextures, (GLsizei, GLuint*))
    FFC_GL(void, BindTexture, (GLenum, GLuint))
    FFC_GL(void, DeleteTextures, (GLsizei, const GLuint*))
    FFC_GL(void, TexImage2D, (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const void*))
    FFC_GL(void, TexParameteri, (GLenum, GLenum, GLint))
    FFC_GL(void, TexParameterf, (GLenum, GLenum, GLfloat))
    FFC_GL(void, TexParameterfv, (GLenum, GLenum, const GLfloat*))
    FFC_GL(void, TexEnvi, (GLenum, GLenum, GLint))
    FFC_GL(void, TexEnvf, (GLenum, GLenum, GLfloat))
    FFC_GL(void, TexEnvfv, (GLenum, GLenum, const GLfloat*))
    FFC_GL(void, TexCoord2f, (GLfloat, GLfloat))
    FFC_GL(void, Viewport, (GLint, GLint, GLsizei, GLsizei))
    FFC_GL(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))
    FFC_GL(void, Clear, (GLbitfield))
    FFC_GL(void, MatrixMode, (GLenum))
    FFC_GL(void, LoadIdentity, ())
    FFC_GL(void, PixelStorei, (GLenum, GLint))
    FFC_GL(void, Enable, (GLenum))
    FFC_GL(void, Disable, (GLenum))
    FFC_GL(void, ShadeModel, (GLenum))
    FFC_GL(void, Begin, (GLenum))
    FFC_GL(void, End, ())
    FFC_GL(void, Color4f, (GLfloat, GLfloat, GLfloat, GLfloat))
    FFC_GL(void, Vertex3f, (GLfloat, GLfloat, GLfloat))
    FFC_GL(GLenum, GetError, ())
    FFC_GL(void, Finish, ())
#undef FFC_GL
};

// An OSMesa context of Mesa's llvmpipe rendering into a w x h buffer of type (GL_FLOAT: the fragment's floats).
struct MesaWindow {
    GLenum type;
    int w, h;
    OSMesaContext ctx = nullptr;
    std::vector<std::uint8_t> rgba8;
    std::vector<float> rgba32f;
    MesaWindow(GLenum t, int width, int height) : type(t), w(width), h(height) {
        ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
        REQUIRE(ctx);
        if (type == GL_FLOAT) rgba32f.assign(std::size_t(w) * std::size_t(h) * 4, 0.0f);
        else rgba8.assign(std::size_t(w) * std::size_t(h) * 4, 0);
        bind();
    }
    ~MesaWindow() { OSMesaDestroyContext(ctx); }
    MesaWindow(const MesaWindow&) = delete;
    MesaWindow& operator=(const MesaWindow&) = delete;
    void bind() {
        void* b = type == GL_FLOAT ? static_cast<void*>(rgba32f.data()) : static_cast<void*>(rgba8.data());
        REQUIRE(OSMesaMakeCurrent(ctx, b, type, w, h));
    }
};

int components(GLenum f) {
    switch (f) {
    case GL_ALPHA:
    case GL_LUMINANCE:
    case GL_INTENSITY: return 1;
    case GL_LUMINANCE_ALPHA: return 2;
    case GL_RGB: return 3;
    default: return 4;
    }
}

// One level's client image (as glTexImage2D reads it) and its RGBA8 expansion (TextureLevel).
struct Image {
    std::vector<std::uint8_t> client;
    ffshim::TextureLevel level;
};

Image make_image(std::mt19937& r, GLenum format, int w, int h) {
    Image im;
    const int n = components(format);
    im.client.resize(std::size_t(w) * std::size_t(h) * std::size_t(n));
    for (auto& b : im.client) b = std::uint8_t(r() & 0xff);
    im.level.width = w;
    im.level.height = h;
    im.level.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
    for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i) {
        const std::uint8_t* c = &im.client[i * std::size_t(n)];
        std::uint8_t* o = &im.level.rgba[i * 4];
        switch (format) {
        case GL_ALPHA: o[0] = o[1] = o[2] = 0, o[3] = c[0]; break;
        case GL_LUMINANCE: o[0] = o[1] = o[2] = c[0], o[3] = 255; break;
        case GL_INTENSITY: o[0] = o[1] = o[2] = o[3] = c[0]; break;
        case GL_LUMINANCE_ALPHA: o[0] = o[1] = o[2] = c[0], o[3] = c[1]; break;
        case GL_RGB: o[0] = c[0], o[1] = c[1], o[2] = c[2], o[3] = 255; break;
        default: std::memcpy(o, c, 4); break;
        }
    }
    return im;
}

// A window-filling rectangle with s = a.x * X + a.y * Y + a.z at window position (X, Y), and t likewise.
struct Mapping {
    double s[3], t[3];
};

struct Config {
    ffshim::TextureObject tex;
    std::vector<Image> images; // by level
    ffshim::TextureEnv env;
    Mapping map;
    float color[4];
    int w = 64, h = 64;         // window
    int vy0 = 0, vh = 64;       // the rectangle's rows: [vy0, vy0 + vh)
};

struct Result {
    std::size_t pixels = 0, differing = 0;
    std::size_t first_x = 0, first_y = 0;
    float got[4]{}, want[4]{};
};

// Mesa's pixels for the configuration, in a window of type (GL_FLOAT or GL_UNSIGNED_BYTE).
void draw_mesa(MesaWindow& m, const Gl& gl, const Config& c) {
    m.bind();
    gl.Viewport(0, 0, c.w, c.h);
    gl.ClearColor(0, 0, 0, 0);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.MatrixMode(GL_PROJECTION);
    gl.LoadIdentity();
    gl.MatrixMode(GL_MODELVIEW);
    gl.LoadIdentity();
    gl.Viewport(0, c.vy0, c.w, c.vh);
    GLuint name = 0;
    gl.GenTextures(1, &name);
    gl.BindTexture(GL_TEXTURE_2D, name);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const GLenum f = c.tex.base_format;
    for (std::size_t l = 0; l < c.images.size(); ++l) {
        const Image& im = c.images[l];
        if (im.level.width == 0) continue;
        gl.TexImage2D(GL_TEXTURE_2D, GLint(l), GLint(f), im.level.width, im.level.height, 0,
                      f == GL_INTENSITY ? GL_LUMINANCE : f, GL_UNSIGNED_BYTE,
                      im.client.data());
    }
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(c.tex.min_filter));
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GLint(c.tex.mag_filter));
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(c.tex.wrap_s));
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(c.tex.wrap_t));
    gl.TexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, c.tex.border_color);
    gl.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, c.tex.min_lod);
    gl.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, c.tex.max_lod);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, c.tex.base_level);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, c.tex.max_level);
    gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GLint(c.env.mode));
    gl.TexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, c.env.color);
    gl.TexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, c.env.lod_bias);
    gl.Enable(GL_TEXTURE_2D);
    gl.ShadeModel(GL_FLAT);
    // Clip-space corners -1 and 1 land on the viewport's edges exactly; the texture coordinate at a corner is
    // the mapping at that window position.
    const double X[4] = {0, double(c.w), double(c.w), 0}, Y[4] = {double(c.vy0), double(c.vy0), double(c.vy0 + c.vh),
                                                                  double(c.vy0 + c.vh)};
    const float cx[4] = {-1, 1, 1, -1}, cy[4] = {-1, -1, 1, 1};
    gl.Begin(GL_QUADS);
    for (int k = 0; k < 4; ++k) {
        gl.TexCoord2f(float(c.map.s[0] * X[k] + c.map.s[1] * Y[k] + c.map.s[2]),
                      float(c.map.t[0] * X[k] + c.map.t[1] * Y[k] + c.map.t[2]));
        gl.Color4f(c.color[0], c.color[1], c.color[2], c.color[3]);
        gl.Vertex3f(cx[k], cy[k], 0);
    }
    gl.End();
    REQUIRE(gl.GetError() == GL_NO_ERROR);
    gl.Finish();
    gl.Disable(GL_TEXTURE_2D);
    gl.DeleteTextures(1, &name);
}

// The model's colour at each pixel, by the rasterizer's quads: rows counted down from the window's top, quads at
// even rows and columns; fragment k of a quad at (x0 + (k & 1), row0 + (k >> 1)).
std::vector<float> model(const Config& c) {
    std::vector<float> out(std::size_t(c.w) * std::size_t(c.h) * 4, 0.0f);
    const bool fma = mesa_fma();
    for (int row0 = 0; row0 < c.h; row0 += 2) {
        for (int x0 = 0; x0 < c.w; x0 += 2) {
            float s[4], t[4];
            for (int k = 0; k < 4; ++k) {
                const double X = x0 + (k & 1) + 0.5, Y = (c.h - 1 - (row0 + (k >> 1))) + 0.5;
                s[k] = float(c.map.s[0] * X + c.map.s[1] * Y + c.map.s[2]);
                t[k] = float(c.map.t[0] * X + c.map.t[1] * Y + c.map.t[2]);
            }
            float texel[4][4];
            ffshim::sample_quad_llvmpipe(c.tex, c.env, s, t, texel, fma);
            for (int k = 0; k < 4; ++k) {
                const int x = x0 + (k & 1), y = c.h - 1 - (row0 + (k >> 1));
                if (x >= c.w || y < c.vy0 || y >= c.vy0 + c.vh) continue;
                ffshim::tex_env_llvmpipe(c.env, c.tex.base_format, c.color, texel[k],
                                         &out[(std::size_t(y) * std::size_t(c.w) + std::size_t(x)) * 4], fma);
            }
        }
    }
    return out;
}

Result compare(MesaWindow& m, const Gl& gl, const Config& c) {
    draw_mesa(m, gl, c);
    const std::vector<float> want = model(c);
    Result r;
    for (int y = c.vy0; y < c.vy0 + c.vh; ++y) {
        for (int x = 0; x < c.w; ++x) {
            const std::size_t i = (std::size_t(y) * std::size_t(c.w) + std::size_t(x)) * 4;
            bool same = true;
            float got[4];
            for (int k = 0; k < 4; ++k) {
                if (m.type == GL_FLOAT) {
                    got[k] = m.rgba32f[i + std::size_t(k)];
                    same &= std::memcmp(&got[k], &want[i + std::size_t(k)], 4) == 0;
                } else {
                    got[k] = m.rgba8[i + std::size_t(k)];
                    same &= m.rgba8[i + std::size_t(k)] == ffshim::unorm8_from_float_llvmpipe(want[i + std::size_t(k)]);
                }
            }
            ++r.pixels;
            if (!same && r.differing++ == 0) {
                r.first_x = std::size_t(x);
                r.first_y = std::size_t(y);
                std::memcpy(r.got, got, sizeof got);
                for (int k = 0; k < 4; ++k)
                    r.want[k] = m.type == GL_FLOAT ? want[i + std::size_t(k)]
                                                   : float(ffshim::unorm8_from_float_llvmpipe(want[i + std::size_t(k)]));
            }
        }
    }
    return r;
}

template <class T> T pick(std::mt19937& r, std::initializer_list<T> v) {
    return *(v.begin() + std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(r));
}
int irand(std::mt19937& r, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(r); }
double dyadic(std::mt19937& r, int lo, int hi, int shift) { return std::ldexp(double(irand(r, lo, hi)), -shift); }
float frand(std::mt19937& r) { return std::uniform_real_distribution<float>(0.0f, 1.0f)(r); }

// A random configuration: texture, filters, wraps, levels, LOD range and bias, mapping, environment.
Config random_config(std::mt19937& r) {
    Config c;
    c.tex.base_format =
        pick<GLenum>(r, {GL_ALPHA, GL_LUMINANCE, GL_LUMINANCE_ALPHA, GL_INTENSITY, GL_RGB, GL_RGBA, GL_RGBA});
    const int tw = pick(r, {1, 2, 3, 4, 5, 7, 8, 12, 16, 17, 32, 64}), th = pick(r, {1, 2, 3, 4, 6, 8, 11, 16, 32});
    c.tex.min_filter = pick<GLenum>(r, {GL_NEAREST, GL_LINEAR, GL_NEAREST_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_NEAREST,
                                        GL_NEAREST_MIPMAP_LINEAR, GL_LINEAR_MIPMAP_LINEAR});
    c.tex.mag_filter = pick<GLenum>(r, {GL_NEAREST, GL_LINEAR});
    c.tex.wrap_s = pick<GLenum>(r, {GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE});
    c.tex.wrap_t = pick<GLenum>(r, {GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE});
    for (float& b : c.tex.border_color) b = irand(r, 0, 3) == 0 ? frand(r) : float(dyadic(r, 0, 256, 8));
    // The levels: the full pyramid, from base level 0, or from base level 1 with level 0 left out.
    c.tex.base_level = irand(r, 0, 4) == 0 ? 1 : 0;
    {
        int w = tw, h = th, l = c.tex.base_level;
        c.images.resize(std::size_t(l));
        while (true) {
            c.images.push_back(make_image(r, c.tex.base_format, w, h));
            if (w == 1 && h == 1) break;
            w = std::max(1, w / 2);
            h = std::max(1, h / 2);
            ++l;
        }
        if (irand(r, 0, 3) == 0) c.tex.max_level = c.tex.base_level + irand(r, 0, 3);
    }
    for (const Image& im : c.images) c.tex.levels.push_back(im.level);
    switch (irand(r, 0, 5)) {
    case 0: c.tex.min_lod = float(dyadic(r, -16, 24, 3)); break;
    case 1: c.tex.max_lod = float(dyadic(r, -8, 40, 3)); break;
    case 2:
        c.tex.min_lod = float(dyadic(r, -16, 16, 3));
        c.tex.max_lod = c.tex.min_lod + float(dyadic(r, 0, 24, 3));
        break;
    default: break;
    }
    if (irand(r, 0, 2) == 0) c.env.lod_bias = irand(r, 0, 1) ? float(dyadic(r, -24, 24, 3)) : 6 * frand(r) - 3;
    c.env.mode = pick<GLenum>(r, {GL_MODULATE, GL_REPLACE, GL_DECAL, GL_BLEND, GL_ADD});
    for (float& e : c.env.color) e = irand(r, 0, 1) ? frand(r) : float(dyadic(r, 0, 256, 8));
    for (float& k : c.color) k = irand(r, 0, 1) ? frand(r) : float(dyadic(r, 0, 256, 8));
    // Texels per pixel from 1/16 to 16 along each axis, sometimes sheared. Every coefficient and the offsets are
    // multiples of one power of two g, at most 2^9 g each, so that the coordinate at each pixel centre (a multiple
    // of g/2 below 2^11) is exact in float, and so is every step of the driver's interpolation.
    const double scale_s = std::ldexp(1.0, irand(r, -4, 4)) / tw, scale_t = std::ldexp(1.0, irand(r, -4, 4)) / th;
    const double g = std::ldexp(1.0, int(std::floor(std::log2(1.5 * std::max(scale_s, scale_t)))) - 8);
    auto coef = [&](double scale) {
        return std::round(scale * (0.5 + frand(r)) / g) * g * (irand(r, 0, 3) == 0 ? -1 : 1);
    };
    c.map.s[0] = coef(scale_s);
    c.map.s[1] = irand(r, 0, 2) == 0 ? coef(scale_s) : 0.0;
    c.map.s[2] = std::round(std::ldexp(irand(r, -4096, 4096), -11) / g) * g;
    c.map.t[0] = irand(r, 0, 2) == 0 ? coef(scale_t) : 0.0;
    c.map.t[1] = coef(scale_t);
    c.map.t[2] = std::round(std::ldexp(irand(r, -4096, 4096), -11) / g) * g;
    return c;
}

std::string describe(const Config& c) {
    std::ostringstream o;
    o << "format 0x" << std::hex << c.tex.base_format << " min 0x" << c.tex.min_filter << " mag 0x"
      << c.tex.mag_filter << " wrap 0x" << c.tex.wrap_s << "/0x" << c.tex.wrap_t << " mode 0x" << c.env.mode
      << std::dec << " size " << c.images[std::size_t(c.tex.base_level)].level.width << "x"
      << c.images[std::size_t(c.tex.base_level)].level.height << " base " << c.tex.base_level << " max_level "
      << c.tex.max_level << " lod [" << c.tex.min_lod << ", " << c.tex.max_lod << "] bias " << c.env.lod_bias
      << " s " << c.map.s[0] << " " << c.map.s[1] << " " << c.map.s[2] << " t " << c.map.t[0] << " "
      << c.map.t[1] << " " << c.map.t[2] << " window " << c.w << "x" << c.h << " rows " << c.vy0 << "+" << c.vh;
    return o.str();
}

void check(MesaWindow& m, const Gl& gl, const Config& c, std::size_t& pixels) {
    const Result res = compare(m, gl, c);
    CAPTURE(describe(c), m.type, res.first_x, res.first_y, res.got[0], res.got[1], res.got[2], res.got[3],
            res.want[0], res.want[1], res.want[2], res.want[3]);
    CHECK(res.differing == 0);
    pixels += res.pixels;
}

} // namespace

TEST_CASE("Random textures, filters, wraps, levels and environments sample as llvmpipe does, bit for bit",
          "[texture][llvmpipe]") {
    MesaWindow f(GL_FLOAT, 64, 64), b(GL_UNSIGNED_BYTE, 64, 64);
    const Gl gl;
    std::mt19937 r(std::getenv("FFC_TEX_SEED") ? unsigned(std::atoi(std::getenv("FFC_TEX_SEED"))) : 19u);
    std::size_t pixels = 0;
    const int n = std::getenv("FFC_TEX_N") ? std::atoi(std::getenv("FFC_TEX_N")) : 300;
    for (int i = 0; i < n; ++i) {
        const Config c = random_config(r);
        CAPTURE(i);
        check(i % 2 ? b : f, gl, c, pixels);
    }
    CHECK(pixels == std::size_t(n) * 64 * 64);
}

namespace {

// A 16 x 16 RGBA texture with its full pyramid of random texels, REPEAT, the filters given.
Config pyramid(std::mt19937& r, GLenum min_filter, GLenum mag_filter) {
    Config c;
    c.tex.min_filter = min_filter;
    c.tex.mag_filter = mag_filter;
    for (int w = 16; w >= 1; w /= 2) c.images.push_back(make_image(r, GL_RGBA, w, w));
    for (const Image& im : c.images) c.tex.levels.push_back(im.level);
    c.env.mode = GL_REPLACE;
    for (float& k : c.color) k = 1.0f;
    return c;
}

} // namespace

TEST_CASE("A level of detail of exactly one half picks the level as llvmpipe rounds it: up from the exponent "
          "without bias or LOD clamp, to even otherwise",
          "[texture][llvmpipe]") {
    MesaWindow f(GL_FLOAT, 64, 64);
    const Gl gl;
    std::mt19937 r(5);
    std::size_t pixels = 0;
    // ds/dx = dt/dx = 1 texel per pixel: rho^2 = 2, lambda = 0.5 exactly; then 1.5 (rho^2 = 8) and 2.5 (32).
    for (double step : {1.0, 2.0, 4.0}) {
        for (float bias : {0.0f, 1.0f / 1024, 1.0f / 256}) { // 2^-10 is 0 once the state tracker rounds it
            for (float max_lod : {1000.0f, 13.0f}) {
                Config c = pyramid(r, GL_NEAREST_MIPMAP_NEAREST, GL_NEAREST);
                c.env.lod_bias = bias;
                c.tex.max_lod = max_lod;
                c.map = {{step / 16, 0, 0.125}, {step / 16, 1.0 / 1024, 0.25}};
                CAPTURE(step, bias, max_lod);
                check(f, gl, c, pixels);
            }
        }
    }
    CHECK(pixels == 18 * 64 * 64);
}

TEST_CASE("GL_TEXTURE_LOD_BIAS reaches llvmpipe rounded to a multiple of 1/256", "[texture][llvmpipe]") {
    MesaWindow f(GL_FLOAT, 64, 64);
    const Gl gl;
    std::mt19937 r(6);
    std::size_t pixels = 0;
    for (GLenum wrap : {GL_REPEAT, GL_CLAMP}) { // the 8-bit sampler and the float one
        for (float bias : {0.3f, -0.3f, 0.7f, 1.0f / 3, 0.5f / 256, 1.5f / 256, 20.0f, -20.0f}) {
            Config c = pyramid(r, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR);
            c.tex.wrap_s = c.tex.wrap_t = wrap;
            c.env.lod_bias = bias;
            c.map = {{1.0 / 8, 0, 0.0625}, {0, 1.0 / 8, 0.1875}}; // lambda = 1 before the bias
            CAPTURE(wrap, bias);
            check(f, gl, c, pixels);
        }
    }
    CHECK(pixels == 16 * 64 * 64);
}

TEST_CASE("In a window of odd height the quads pair the rows counted from the top, the bottom row with a row "
          "outside the window",
          "[texture][llvmpipe]") {
    MesaWindow f(GL_FLOAT, 64, 33), b(GL_UNSIGNED_BYTE, 64, 33);
    const Gl gl;
    std::mt19937 r(7);
    std::size_t pixels = 0;
    for (int i = 0; i < 24; ++i) {
        Config c = random_config(r);
        c.w = 64;
        c.h = 33;
        c.vy0 = i % 2; // the rectangle on rows 0-31 or 1-32
        c.vh = 32;
        CAPTURE(i);
        check(i % 4 < 2 ? f : b, gl, c, pixels);
    }
    CHECK(pixels == 24 * 64 * 32);
}

TEST_CASE("The sampler's scalar path (CPUs without AVX2 and FMA) gives its SIMD lanes' texels bit for bit, quad pairs "
          "in rows as planes too, and the environment over channel planes gives tex_env_llvmpipe's colours",
          "[texture][llvmpipe]") {
    // Where this CPU has AVX2 and FMA the lanes are the path the Mesa comparisons above check; the scalar path must
    // agree with them on any coordinate, in range or far outside, for quads and quad pairs, fused and not.
    std::mt19937 r(23);
    std::size_t compared = 0;
    for (int i = 0; i < 400; ++i) {
        const Config c = random_config(r);
        for (bool fma : {false, true}) {
            ffshim::SamplerLlvmpipe lanes(c.tex, c.env, fma), scalar(c.tex, c.env, fma);
            scalar.lanes = false;
            for (int q = 0; q < 8; ++q) {
                // A pair of quads at a random pixel of the mapping, sometimes far out or with coarse steps.
                const double X = irand(r, -64, 128), Y = irand(r, -64, 128), k = std::ldexp(1.0, irand(r, -2, 3));
                float s[8], t[8];
                for (int f = 0; f < 8; ++f) {
                    const double x = X + k * ((f & 1) + (f >> 2) * 2) + 0.5, y = Y + k * ((f >> 1) & 1) + 0.5;
                    s[f] = float(c.map.s[0] * x + c.map.s[1] * y + c.map.s[2]);
                    t[f] = float(c.map.t[0] * x + c.map.t[1] * y + c.map.t[2]);
                    if (irand(r, 0, 15) == 0) s[f] = -s[f] * 3.0f - 0.25f;
                }
                float a[8][4], b[8][4];
                std::memset(a, 0, sizeof a);
                std::memset(b, 0, sizeof b);
                lanes.quad_pair(s, t, a);
                scalar.quad_pair(s, t, b);
                CAPTURE(describe(c), fma, i, q);
                CHECK(std::memcmp(a, b, sizeof a) == 0);
                // The same pair in rows (the span's order), as planes: quad_pair's texels, lanes and scalar.
                float sr[8], tr[8];
                for (int f = 0; f < 8; ++f) {
                    const int lane = (f & 1) + (f >> 2) * 2 + ((f >> 1) & 1) * 4;
                    sr[lane] = s[f], tr[lane] = t[f];
                }
                for (const ffshim::SamplerLlvmpipe* sampler : {&lanes, &scalar}) {
                    float top[4][4], bottom[4][4];
                    float* const tp[4] = {top[0], top[1], top[2], top[3]};
                    float* const bp[4] = {bottom[0], bottom[1], bottom[2], bottom[3]};
                    sampler->rows(sr, tr, tp, bp);
                    for (int f = 0; f < 8; ++f) {
                        const int column = (f & 1) + (f >> 2) * 2;
                        for (int ch = 0; ch < 4; ++ch) {
                            const float got = (f >> 1) & 1 ? bottom[ch][column] : top[ch][column];
                            CHECK(std::memcmp(&got, &b[f][ch], 4) == 0);
                        }
                    }
                }
                lanes.quad(s, t, a);
                scalar.quad(s, t, b);
                CHECK(std::memcmp(a, b, sizeof a) == 0);
                // The environment of these texels with random colours, as planes and fragment by fragment.
                float color[4][8], texel[4][8], planes[4][8];
                for (int f = 0; f < 8; ++f)
                    for (int ch = 0; ch < 4; ++ch) color[ch][f] = frand(r), texel[ch][f] = a[f][ch];
                const float* const cp[4] = {color[0], color[1], color[2], color[3]};
                const float* const tp[4] = {texel[0], texel[1], texel[2], texel[3]};
                float* const op[4] = {planes[0], planes[1], planes[2], planes[3]};
                ffshim::tex_env_llvmpipe_planes(c.env, c.tex.base_format, 8, cp, tp, op);
                for (int f = 0; f < 8; ++f) {
                    const float col[4] = {color[0][f], color[1][f], color[2][f], color[3][f]};
                    float want[4];
                    ffshim::tex_env_llvmpipe(c.env, c.tex.base_format, col, a[f], want, fma);
                    for (int ch = 0; ch < 4; ++ch) CHECK(std::memcmp(&planes[ch][f], &want[ch], 4) == 0);
                }
                ++compared;
            }
        }
    }
    CHECK(compared == 400u * 2 * 8);
}
