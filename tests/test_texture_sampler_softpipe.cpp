// Issue 19: softpipe's sampler and texture environment (ffshim::sample_quad_softpipe,
// ffshim::tex_env_softpipe) against Mesa 22.3's softpipe in process, bit for bit. Each probe draws one
// window-filling quad in an orthographic view whose texture coordinates are dyadic (s = a x + b y + c with a,
// b, c multiples of 2^-10), so that every fragment's coordinates are known exactly; the model samples each
// 2x2 quad from those coordinates and combines the texel with the flat colour, and the float buffer must
// match at 0 ulp, the RGBA8 buffer exactly.
#include "ffshim/raster.h"
#include "ffshim/texture.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

// Mesa's driver is chosen once per process: fix it before the first context.
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", "softpipe", 1);
    return true;
}();

template <class Fn> Fn entry(const char* name) {
    auto* p = reinterpret_cast<Fn>(OSMesaGetProcAddress(name));
    if (!p) FAIL("libOSMesa provides no " << name);
    return p;
}

// The GL calls the probes make, from the system libOSMesa.
struct Gl {
    decltype(&glEnable) Enable = entry<decltype(&glEnable)>("glEnable");
    decltype(&glDisable) Disable = entry<decltype(&glDisable)>("glDisable");
    decltype(&glShadeModel) ShadeModel = entry<decltype(&glShadeModel)>("glShadeModel");
    decltype(&glViewport) Viewport = entry<decltype(&glViewport)>("glViewport");
    decltype(&glClearColor) ClearColor = entry<decltype(&glClearColor)>("glClearColor");
    decltype(&glClear) Clear = entry<decltype(&glClear)>("glClear");
    decltype(&glMatrixMode) MatrixMode = entry<decltype(&glMatrixMode)>("glMatrixMode");
    decltype(&glLoadIdentity) LoadIdentity = entry<decltype(&glLoadIdentity)>("glLoadIdentity");
    decltype(&glOrtho) Ortho = entry<decltype(&glOrtho)>("glOrtho");
    decltype(&glBegin) Begin = entry<decltype(&glBegin)>("glBegin");
    decltype(&glEnd) End = entry<decltype(&glEnd)>("glEnd");
    decltype(&glColor4f) Color4f = entry<decltype(&glColor4f)>("glColor4f");
    decltype(&glTexCoord4f) TexCoord4f = entry<decltype(&glTexCoord4f)>("glTexCoord4f");
    decltype(&glVertex2f) Vertex2f = entry<decltype(&glVertex2f)>("glVertex2f");
    decltype(&glFinish) Finish = entry<decltype(&glFinish)>("glFinish");
    decltype(&glGetError) GetError = entry<decltype(&glGetError)>("glGetError");
    decltype(&glGetString) GetString = entry<decltype(&glGetString)>("glGetString");
    decltype(&glGenTextures) GenTextures = entry<decltype(&glGenTextures)>("glGenTextures");
    decltype(&glDeleteTextures) DeleteTextures = entry<decltype(&glDeleteTextures)>("glDeleteTextures");
    decltype(&glBindTexture) BindTexture = entry<decltype(&glBindTexture)>("glBindTexture");
    decltype(&glTexImage2D) TexImage2D = entry<decltype(&glTexImage2D)>("glTexImage2D");
    decltype(&glTexParameteri) TexParameteri = entry<decltype(&glTexParameteri)>("glTexParameteri");
    decltype(&glTexParameterf) TexParameterf = entry<decltype(&glTexParameterf)>("glTexParameterf");
    decltype(&glTexParameterfv) TexParameterfv = entry<decltype(&glTexParameterfv)>("glTexParameterfv");
    decltype(&glTexEnvi) TexEnvi = entry<decltype(&glTexEnvi)>("glTexEnvi");
    decltype(&glTexEnvf) TexEnvf = entry<decltype(&glTexEnvf)>("glTexEnvf");
    decltype(&glTexEnvfv) TexEnvfv = entry<decltype(&glTexEnvfv)>("glTexEnvfv");
    decltype(&glPixelStorei) PixelStorei = entry<decltype(&glPixelStorei)>("glPixelStorei");
    PFNGLGENPROGRAMSARBPROC GenPrograms = entry<PFNGLGENPROGRAMSARBPROC>("glGenProgramsARB");
    PFNGLBINDPROGRAMARBPROC BindProgram = entry<PFNGLBINDPROGRAMARBPROC>("glBindProgramARB");
    PFNGLPROGRAMSTRINGARBPROC ProgramString = entry<PFNGLPROGRAMSTRINGARBPROC>("glProgramStringARB");
};

// One OSMesa context on softpipe and its buffer (GL_FLOAT: the fragment's exact floats; GL_UNSIGNED_BYTE:
// RGBA8), rows bottom to top.
struct Mesa {
    GLenum type;
    int w = 0, h = 0;
    OSMesaContext ctx = nullptr;
    std::vector<float> f32;
    std::vector<std::uint8_t> u8;
    explicit Mesa(GLenum t) : type(t) {
        ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
        REQUIRE(ctx);
    }
    ~Mesa() { OSMesaDestroyContext(ctx); }
    Mesa(const Mesa&) = delete;
    Mesa& operator=(const Mesa&) = delete;
    void bind(int width, int height) {
        w = width;
        h = height;
        const std::size_t n = std::size_t(w) * std::size_t(h) * 4;
        if (type == GL_FLOAT)
            f32.assign(n, -1.0f);
        else
            u8.assign(n, 0);
        void* b = type == GL_FLOAT ? static_cast<void*>(f32.data()) : static_cast<void*>(u8.data());
        REQUIRE(OSMesaMakeCurrent(ctx, b, type, w, h));
    }
};

Mesa& mesa(GLenum type) {
    static Mesa f(GL_FLOAT), u(GL_UNSIGNED_BYTE);
    return type == GL_FLOAT ? f : u;
}
const Gl& gl() {
    static Gl g;
    return g;
}

// s = a x + b y + c over window coordinates (GL's, y up), and q.
struct Plane {
    double a = 0, b = 0, c = 0;
    double at(double x, double y) const { return a * x + b * y + c; }
};

struct Probe {
    int w = 16, h = 16;
    ffshim::TextureObject tex;
    ffshim::TextureEnv env;
    Plane s, t;
    Plane q{0, 0, 1}; // the vertices' q: a fragment's coordinates are s / q and t / q
    float color[4] = {1, 1, 1, 1};
};

int components(GLenum f) {
    switch (f) {
    case GL_ALPHA:
    case GL_LUMINANCE:
    case GL_INTENSITY:
        return 1;
    case GL_LUMINANCE_ALPHA:
        return 2;
    case GL_RGB:
        return 3;
    default:
        return 4;
    }
}

// A level's texels in the base format's own components, and expanded to RGBA8 as ffshim::TextureLevel holds
// them.
ffshim::TextureLevel make_level(GLenum format, int w, int h, std::vector<std::uint8_t>& raw, std::mt19937& r,
                                int constant = -1) {
    ffshim::TextureLevel l;
    l.width = w;
    l.height = h;
    const int n = components(format);
    raw.resize(std::size_t(w) * std::size_t(h) * std::size_t(n));
    for (auto& v : raw)
        v = constant >= 0 ? std::uint8_t(constant) : std::uint8_t(r() & 0xff);
    l.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
    for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i) {
        const std::uint8_t* p = &raw[i * std::size_t(n)];
        std::uint8_t* q = &l.rgba[i * 4];
        switch (format) {
        case GL_ALPHA:
            q[0] = q[1] = q[2] = 0, q[3] = p[0];
            break;
        case GL_LUMINANCE:
            q[0] = q[1] = q[2] = p[0], q[3] = 255;
            break;
        case GL_INTENSITY:
            q[0] = q[1] = q[2] = q[3] = p[0];
            break;
        case GL_LUMINANCE_ALPHA:
            q[0] = q[1] = q[2] = p[0], q[3] = p[1];
            break;
        case GL_RGB:
            q[0] = p[0], q[1] = p[1], q[2] = p[2], q[3] = 255;
            break;
        default:
            std::memcpy(q, p, 4);
            break;
        }
    }
    return l;
}

constexpr int kK = 64; // the drawn quad's size, at least the window's

// Uploads the probe's texture and state to the current Mesa context, draws, and leaves the result in its
// buffer.
void draw_on_mesa(Mesa& m, const Probe& p, const std::vector<std::vector<std::uint8_t>>& raw,
                  const char* program = nullptr) {
    const Gl& g = gl();
    m.bind(p.w, p.h);
    // The viewport and the quad kK x kK, past the window's top and right: softpipe's triangle setup divides
    // by the triangle's area, exact only for a power of two.
    g.Viewport(0, 0, kK, kK);
    g.ClearColor(0, 0, 0, 0);
    g.Clear(GL_COLOR_BUFFER_BIT);
    g.MatrixMode(GL_PROJECTION);
    g.LoadIdentity();
    g.Ortho(0, kK, 0, kK, -1, 1);
    g.MatrixMode(GL_MODELVIEW);
    g.LoadIdentity();
    GLuint name = 0;
    g.GenTextures(1, &name);
    g.BindTexture(GL_TEXTURE_2D, name);
    g.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const ffshim::TextureObject& t = p.tex;
    for (std::size_t i = 0; i < t.levels.size(); ++i) {
        if (t.levels[i].width == 0) continue;
        g.TexImage2D(GL_TEXTURE_2D, GLint(i), GLint(t.base_format), t.levels[i].width, t.levels[i].height, 0,
                     t.base_format == GL_INTENSITY ? GL_LUMINANCE : t.base_format, GL_UNSIGNED_BYTE,
                     raw[i].data());
    }
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(t.min_filter));
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GLint(t.mag_filter));
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(t.wrap_s));
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(t.wrap_t));
    g.TexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, t.border_color);
    g.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, t.min_lod);
    g.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, t.max_lod);
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, t.base_level);
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, t.max_level);
    g.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GLint(p.env.mode));
    g.TexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, p.env.color);
    g.TexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, p.env.lod_bias);
    g.Enable(GL_TEXTURE_2D);
    GLuint prog = 0;
    if (program) {
        g.GenPrograms(1, &prog);
        g.BindProgram(GL_FRAGMENT_PROGRAM_ARB, prog);
        g.ProgramString(GL_FRAGMENT_PROGRAM_ARB, GL_PROGRAM_FORMAT_ASCII_ARB, GLsizei(std::strlen(program)),
                        program);
        g.Enable(GL_FRAGMENT_PROGRAM_ARB);
    }
    g.ShadeModel(GL_FLAT);
    g.Begin(GL_QUADS);
    const double xs[4] = {0, kK, kK, 0}, ys[4] = {0, 0, kK, kK};
    for (int v = 0; v < 4; ++v) {
        g.Color4f(p.color[0], p.color[1], p.color[2], p.color[3]);
        g.TexCoord4f(float(p.s.at(xs[v], ys[v])), float(p.t.at(xs[v], ys[v])), 0.0f,
                     float(p.q.at(xs[v], ys[v])));
        g.Vertex2f(float(xs[v]), float(ys[v]));
    }
    g.End();
    g.Finish();
    REQUIRE(g.GetError() == GL_NO_ERROR);
    if (program) g.Disable(GL_FRAGMENT_PROGRAM_ARB);
    g.Disable(GL_TEXTURE_2D);
    g.DeleteTextures(1, &name);
}

// The fragment program's division by q: one correctly rounded float division (measured: the product with a
// rounded reciprocal differs on 42 of 108 projective probes).
float project(float v, float q) {
    return v / q;
}

// The model's colour of every pixel (GL rows, bottom to top): the quads of the rasterizer's rows (y down from
// the window's top, quads at even x and even rows), fragment k at (x0 + (k & 1), y0 + (k >> 1)); rows below
// the window's bottom are the quads' helper fragments, their coordinates extended from the same plane.
std::vector<float> model_image(const Probe& p) {
    std::vector<float> img(std::size_t(p.w) * std::size_t(p.h) * 4, 0.0f);
    for (int y0 = 0; y0 < p.h; y0 += 2) {
        for (int x0 = 0; x0 < p.w; x0 += 2) {
            float s[4], t[4];
            for (int k = 0; k < 4; ++k) {
                const double x = x0 + (k & 1) + 0.5, y = (p.h - 1 - (y0 + (k >> 1))) + 0.5;
                s[k] = project(float(p.s.at(x, y)), float(p.q.at(x, y)));
                t[k] = project(float(p.t.at(x, y)), float(p.q.at(x, y)));
            }
            float texel[4][4];
            ffshim::sample_quad_softpipe(p.tex, p.env, s, t, texel);
            for (int k = 0; k < 4; ++k) {
                const int x = x0 + (k & 1), yr = y0 + (k >> 1);
                if (x >= p.w || yr >= p.h) continue;
                float out[4];
                ffshim::tex_env_softpipe(p.env, p.tex.base_format, p.color, texel[k], out);
                std::memcpy(&img[(std::size_t(p.h - 1 - yr) * std::size_t(p.w) + std::size_t(x)) * 4], out,
                            16);
            }
        }
    }
    return img;
}

struct Result {
    std::size_t pixels = 0, float_diffs = 0, byte_diffs = 0;
    std::string first;
};

// Draws the probe on Mesa (float and RGBA8 buffers) and counts the pixels that differ from the model.
Result compare(const Probe& p, const std::vector<std::vector<std::uint8_t>>& raw) {
    Result r;
    const std::vector<float> want = model_image(p);
    Mesa& f = mesa(GL_FLOAT);
    draw_on_mesa(f, p, raw);
    Mesa& u = mesa(GL_UNSIGNED_BYTE);
    draw_on_mesa(u, p, raw);
    for (int i = 0; i < p.w * p.h; ++i) {
        ++r.pixels;
        const bool fd = std::memcmp(&want[std::size_t(i) * 4], &f.f32[std::size_t(i) * 4], 16) != 0;
        bool bd = false;
        for (int c = 0; c < 4; ++c)
            bd |= ffshim::unorm8_from_float_gallium(want[std::size_t(i) * 4 + std::size_t(c)]) !=
                  u.u8[std::size_t(i) * 4 + std::size_t(c)];
        if ((fd || bd) && r.first.empty()) {
            char buf[300];
            const float* a = &want[std::size_t(i) * 4];
            const float* b = &f.f32[std::size_t(i) * 4];
            std::snprintf(buf, sizeof buf,
                          "pixel (%d, %d): model %.9g %.9g %.9g %.9g, Mesa %.9g %.9g %.9g %.9g", i % p.w,
                          i / p.w, double(a[0]), double(a[1]), double(a[2]), double(a[3]), double(b[0]),
                          double(b[1]), double(b[2]), double(b[3]));
            r.first = buf;
        }
        r.float_diffs += fd;
        r.byte_diffs += bd;
    }
    return r;
}

const GLenum kFormats[6] = {GL_RGBA, GL_RGB, GL_LUMINANCE, GL_ALPHA, GL_LUMINANCE_ALPHA, GL_INTENSITY};
const GLenum kMinFilters[6] = {GL_NEAREST,
                               GL_LINEAR,
                               GL_NEAREST_MIPMAP_NEAREST,
                               GL_LINEAR_MIPMAP_NEAREST,
                               GL_NEAREST_MIPMAP_LINEAR,
                               GL_LINEAR_MIPMAP_LINEAR};
const GLenum kWraps[3] = {GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE};
const GLenum kModes[5] = {GL_MODULATE, GL_REPLACE, GL_DECAL, GL_BLEND, GL_ADD};

// A full mipmap chain from a base size (each level halved, at least 1).
void fill_chain(Probe& p, std::vector<std::vector<std::uint8_t>>& raw, int w, int h, std::mt19937& r) {
    p.tex.levels.clear();
    raw.clear();
    for (;;) {
        raw.emplace_back();
        p.tex.levels.push_back(make_level(p.tex.base_format, w, h, raw.back(), r));
        if (w == 1 && h == 1) break;
        w = std::max(1, w / 2);
        h = std::max(1, h / 2);
    }
}

double dyadic(std::mt19937& r, int lo, int hi, int shift) {
    return std::ldexp(double(std::uniform_int_distribution<int>(lo, hi)(r)), -shift);
}

// A random probe: size, format, filters, wraps, LOD range and bias, environment, coordinates.
Probe random_probe(std::mt19937& r, std::vector<std::vector<std::uint8_t>>& raw, int index) {
    Probe p;
    auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(r); };
    p.w = 6 + pick(30);
    p.h = 5 + pick(31);
    p.tex.base_format = kFormats[index % 6];
    const int sizes[] = {1, 2, 3, 4, 5, 7, 8, 12, 16, 17, 32, 64};
    const int tw = sizes[pick(12)], th = pick(3) == 0 ? tw : sizes[pick(12)];
    fill_chain(p, raw, tw, th, r);
    p.tex.min_filter = kMinFilters[(index / 6) % 6];
    p.tex.mag_filter = pick(2) ? GL_LINEAR : GL_NEAREST;
    p.tex.wrap_s = kWraps[pick(3)];
    p.tex.wrap_t = pick(2) ? p.tex.wrap_s : kWraps[pick(3)];
    for (float& c : p.tex.border_color)
        c = float(dyadic(r, 0, 256, 8));
    if (pick(4) == 0) {
        p.tex.min_lod = float(dyadic(r, -8, 24, 3));
        p.tex.max_lod = float(dyadic(r, -4, 40, 3));
    }
    const int nlevels = int(p.tex.levels.size());
    if (pick(4) == 0) {
        p.tex.base_level = pick(std::min(nlevels, 3));
        p.tex.max_level = p.tex.base_level + pick(nlevels - p.tex.base_level);
    }
    if (pick(3) == 0) p.env.lod_bias = float(dyadic(r, -600, 600, 8));
    p.env.mode = kModes[pick(5)];
    for (float& c : p.env.color)
        c = float(dyadic(r, 0, 1024, 10));
    for (float& c : p.color)
        c = float(dyadic(r, 0, 1024, 10));
    // The scale: texels per pixel from 1/16 (magnified) to 16 (minified), either axis, with cross terms.
    const int base_w = p.tex.levels[std::size_t(p.tex.base_level)].width;
    const int base_h = p.tex.levels[std::size_t(p.tex.base_level)].height;
    auto scale = [&](int size) {
        const double texels = std::ldexp(1.0 + pick(16) / 16.0, pick(9) - 4); // texels per pixel
        double a = std::ldexp(std::round(std::ldexp(texels / size, 12)), -12);
        if (a == 0) a = std::ldexp(1.0, -12);
        return pick(4) == 0 ? -a : a;
    };
    p.s.a = scale(base_w);
    p.s.b = pick(3) == 0 ? scale(base_w) : 0.0;
    p.t.b = scale(base_h);
    p.t.a = pick(3) == 0 ? scale(base_h) : 0.0;
    if (pick(2)) std::swap(p.s, p.t);
    p.s.c = dyadic(r, -3072, 3072, 10);
    p.t.c = dyadic(r, -3072, 3072, 10);
    if (index % 4 == 3) p.q = {dyadic(r, 0, 16, 10), dyadic(r, 0, 16, 10), 1.0};
    return p;
}

} // namespace

TEST_CASE("softpipe's sampler and environment match Mesa bit for bit over random probes",
          "[texture][softpipe]") {
    std::mt19937 r(1919);
    std::size_t pixels = 0, failed = 0;
    std::ostringstream report;
    for (int i = 0; i < 864; ++i) {
        std::vector<std::vector<std::uint8_t>> raw;
        const Probe p = random_probe(r, raw, i);
        const Result res = compare(p, raw);
        pixels += res.pixels;
        if (res.float_diffs || res.byte_diffs) {
            ++failed;
            const auto& t = p.tex;
            if (failed <= 12)
                report << "probe " << i << ": " << res.float_diffs << " float and " << res.byte_diffs
                       << " RGBA8 pixels of " << res.pixels << " differ; fmt 0x" << std::hex << t.base_format
                       << " min 0x" << t.min_filter << " mag 0x" << t.mag_filter << " wrap 0x" << t.wrap_s
                       << "/0x" << t.wrap_t << " mode 0x" << p.env.mode << std::dec << " tex "
                       << t.levels[0].width << "x" << t.levels[0].height << " win " << p.w << "x" << p.h
                       << " base " << t.base_level << " max " << t.max_level << " lod [" << t.min_lod << ", "
                       << t.max_lod << "] bias " << p.env.lod_bias << " s " << p.s.a << " " << p.s.b << " "
                       << p.s.c << " t " << p.t.a << " " << p.t.b << " " << p.t.c << "; " << res.first
                       << "\n";
        }
    }
    INFO(report.str());
    CHECK(failed == 0);
    CHECK(pixels > 250000);
}

// The quad layout: which fragments form a quad and which differences give its level of detail. Under a
// projective q the coordinates' differences change from row to row, so that the level each fragment shows
// (one constant colour per level) tells which rows were paired: quads at even rows from the window's top (the
// odd height makes that differ from even rows from its bottom), the differences those of fragment 2 (x: 3 -
// 2, y: 0 - 2).
TEST_CASE("softpipe's quads are 2x2 from the window's top left, their level of detail from the bottom-left "
          "fragment's differences",
          "[texture][softpipe]") {
    Probe p;
    p.w = 22;
    p.h = 23;
    p.tex.base_format = GL_LUMINANCE;
    p.tex.min_filter = GL_NEAREST_MIPMAP_NEAREST;
    p.tex.mag_filter = GL_NEAREST;
    std::vector<std::vector<std::uint8_t>> raw;
    std::mt19937 r(5);
    for (int l = 0, size = 256; size >= 1; ++l, size /= 2) {
        raw.emplace_back();
        p.tex.levels.push_back(make_level(GL_LUMINANCE, size, size, raw.back(), r, 20 * l));
    }
    p.env.mode = GL_REPLACE;
    // s / q and t / q with q from 1 to 17 over the 64 rows: s's x differences shrink from row to row.
    p.q = {0, 1.0 / 4, 1.0};
    p.s = {1.0 / 8, 0, 0};
    p.t = {0, 1.0 / 256, 0};
    Mesa& f = mesa(GL_FLOAT);
    draw_on_mesa(f, p, raw);
    // The level of a quad whose fragments' coordinates are given, rows r0 and r0 + 1 counted from the top, or
    // -1 where the level of detail is within 0.05 of a rounding boundary.
    auto coord = [&](double x, double yr, double& s, double& t) {
        const double y = p.h - yr; // pixel centre: yr is a row index + 0.5
        s = p.s.at(x, y) / p.q.at(x, y);
        t = p.t.at(x, y) / p.q.at(x, y);
    };
    auto level = [&](double dsdx, double dsdy, double dtdx, double dtdy) {
        const double rho =
            std::max(std::max(std::fabs(dsdx), std::fabs(dsdy)), std::max(std::fabs(dtdx), std::fabs(dtdy))) *
            256;
        const double lod = std::log2(rho);
        if (lod <= 0) return 0;
        const double f = lod - std::floor(lod);
        if (std::fabs(f - 0.5) < 0.05) return -1;
        return std::min(8, int(lod + 0.5));
    };
    // Candidate layouts: rows paired from the top or the bottom; the differences at fragment 2 or fragment 0.
    int agree[4] = {}, decided[4] = {};
    for (int yr = 0; yr < p.h; ++yr) {
        for (int x = 0; x < p.w; ++x) {
            const double got = f.f32[(std::size_t(p.h - 1 - yr) * std::size_t(p.w) + std::size_t(x)) * 4];
            for (int c = 0; c < 4; ++c) {
                const int top =
                    (c & 1) ? ((yr + (p.h & 1)) & ~1) - (p.h & 1) : yr & ~1; // the quad's upper row
                const int left = x & ~1;
                double s0, t0, s1, t1, s2, t2, s3, t3;
                coord(left + 0.5, top + 0.5, s0, t0);
                coord(left + 1.5, top + 0.5, s1, t1);
                coord(left + 0.5, top + 1.5, s2, t2);
                coord(left + 1.5, top + 1.5, s3, t3);
                const int lv = (c & 2) ? level(s1 - s0, s0 - s2, t1 - t0, t0 - t2)
                                       : level(s3 - s2, s0 - s2, t3 - t2, t0 - t2);
                if (lv < 0) continue;
                ++decided[c];
                agree[c] += got == float(20 * lv) * (1.0f / 255.0f);
            }
        }
    }
    CAPTURE(agree[0], decided[0], agree[1], decided[1], agree[2], decided[2], agree[3], decided[3]);
    CHECK(agree[0] == decided[0]);
    CHECK(decided[0] > 400);
    // The alternatives are told apart: each predicts another level than Mesa's somewhere.
    for (int c = 1; c < 4; ++c) {
        CAPTURE(c);
        CHECK(decided[c] - agree[c] >= 10);
    }
}

namespace {

// One uniform probe: a 2x2 texture of black whose 1x1 level is white, LINEAR_MIPMAP_LINEAR, s = a x and t = b
// y: every fragment shows lerp(frac(lod), 0, 1) = frac(lod) for a level of detail in (0, 1), so that the
// float buffer reads softpipe's level of detail. Returns pixel (1, 1)'s red.
float blend_of(double a, double b, double dsdy = 0, float bias = 0, GLenum min = GL_LINEAR_MIPMAP_LINEAR,
               GLenum mag = GL_LINEAR, float* model = nullptr) {
    Probe p;
    p.w = p.h = 4;
    p.tex.base_format = GL_LUMINANCE;
    p.tex.min_filter = min;
    p.tex.mag_filter = mag;
    std::vector<std::vector<std::uint8_t>> raw(2);
    std::mt19937 r(1);
    p.tex.levels.push_back(make_level(GL_LUMINANCE, 2, 2, raw[0], r, 0));
    p.tex.levels.push_back(make_level(GL_LUMINANCE, 1, 1, raw[1], r, 255));
    p.env.mode = GL_REPLACE;
    p.env.lod_bias = bias;
    p.s = {a, dsdy, 0};
    p.t = {0, b, 0};
    Mesa& f = mesa(GL_FLOAT);
    draw_on_mesa(f, p, raw);
    if (model) *model = model_image(p)[(1 * 4 + 1) * 4];
    return f.f32[(1 * 4 + 1) * 4];
}

} // namespace

TEST_CASE("Texels read as ubyte times the float 1/255 (not ubyte / 255)", "[texture][softpipe]") {
    Probe p;
    p.w = p.h = 16;
    p.tex.base_format = GL_LUMINANCE;
    std::vector<std::vector<std::uint8_t>> raw(1);
    std::mt19937 r(1);
    p.tex.levels.push_back(make_level(GL_LUMINANCE, 16, 16, raw[0], r));
    for (int i = 0; i < 256; ++i)
        raw[0][std::size_t(i)] = std::uint8_t(i), p.tex.levels[0].rgba[std::size_t(i) * 4] = std::uint8_t(i);
    p.tex.min_filter = GL_NEAREST;
    p.tex.mag_filter = GL_NEAREST;
    p.env.mode = GL_REPLACE;
    p.s = {1.0 / 16, 0, 0};
    p.t = {0, 1.0 / 16, 0};
    Mesa& f = mesa(GL_FLOAT);
    draw_on_mesa(f, p, raw);
    int product = 0, quotient = 0;
    for (int i = 0; i < 256; ++i) {
        const float v = f.f32[std::size_t(i) * 4];
        product += v == float(i) * (1.0f / 255.0f);
        quotient += v == float(i) / 255.0f;
    }
    CHECK(product == 256);
    CHECK(quotient == 130); // the other 126 values differ from i / 255 in the last bit
}

TEST_CASE("The probes' texture coordinates reach the fragments exactly, projective ones too",
          "[texture][softpipe]") {
    // The premise of every probe here: the texcoord Mesa interpolates at each pixel centre is the plane's
    // value.
    std::mt19937 r(1919);
    std::size_t bad = 0, pixels = 0;
    for (int i = 0; i < 120; ++i) {
        std::vector<std::vector<std::uint8_t>> raw;
        const Probe p = random_probe(r, raw, i);
        Mesa& f = mesa(GL_FLOAT);
        draw_on_mesa(f, p, raw, "!!ARBfp1.0\nMOV result.color, fragment.texcoord[0];\nEND\n");
        for (int y = 0; y < p.h; ++y)
            for (int x = 0; x < p.w; ++x) {
                const float* v = &f.f32[(std::size_t(y) * std::size_t(p.w) + std::size_t(x)) * 4];
                ++pixels;
                bad += v[0] != float(p.s.at(x + 0.5, y + 0.5)) || v[1] != float(p.t.at(x + 0.5, y + 0.5)) ||
                       v[3] != float(p.q.at(x + 0.5, y + 0.5));
            }
    }
    CHECK(bad == 0);
    CHECK(pixels > 20000);
}

TEST_CASE("Lambda is util_fast_log2 of rho, the largest of the four scaled differences",
          "[texture][softpipe]") {
    // rho from 1 to 2 in 256 steps on a 2-texel-wide base level: the level blend shows frac(lambda).
    double worst = 0;
    int off_exact = 0;
    for (int i = 0; i < 256; ++i) {
        const double a = 0.5 + (i + 0.25) / 512.0; // rho = 2a, away from the table's rounding points
        float model = -1;
        const float got = blend_of(a, 1.0 / 8, 0, 0, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, &model);
        CAPTURE(i, got, model);
        REQUIRE(got == model);
        const double exact = std::log2(2 * a);
        worst = std::max(worst, std::fabs(got - exact));
        off_exact += got != float(exact);
    }
    // GL 2.1's log2: util_fast_log2's 1/256 table steps are off by up to log2(1 + 1/512).
    CHECK(off_exact > 200);
    CHECK(worst > 0.001); // at a quarter of the table's step: 0.0014 measured
    CHECK(worst < 0.0029);
    // rho is max(|ds/dx|, |ds/dy|) w, not the length of (ds/dx, dt/dx) w: a diagonal gradient of length
    // sqrt(2) a gives lambda log2(a w), half a level below GL 2.1's.
    float model = -1;
    const float diag = blend_of(0.75, 1.0 / 8, 0.75, 0, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, &model);
    CHECK(diag == model);
    CHECK(std::fabs(diag - (std::log2(1.5))) < 0.003);
}

TEST_CASE("The state tracker's LOD rules: bias in 1/256 steps, min_lod at least 0, min and max not swapped",
          "[texture][softpipe]") {
    float model = -1;
    // A bias of 0.3 acts as 77/256: lambda 0.3 + 1/4096 on rho = 1 + ... read as frac(lod).
    const float b = blend_of(0.5, 1.0 / 8, 0, 0.3f, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, &model);
    CHECK(b == model);
    CHECK(b == 77.0f / 256.0f);
    // min_lod -0.5 on a magnified power-of-two repeat texture: softpipe's linear-repeat fast path would blend
    // levels 0 and 1 at lod -0.5 by frac(-0.5) = 0.5; it shows level 0 alone, so min_lod went to 0.
    {
        Probe p;
        p.w = p.h = 4;
        p.tex.base_format = GL_LUMINANCE;
        p.tex.min_filter = GL_LINEAR_MIPMAP_LINEAR;
        p.tex.mag_filter = GL_LINEAR;
        p.tex.min_lod = -0.5f;
        std::vector<std::vector<std::uint8_t>> raw(2);
        std::mt19937 r(1);
        p.tex.levels.push_back(make_level(GL_LUMINANCE, 2, 2, raw[0], r, 0));
        p.tex.levels.push_back(make_level(GL_LUMINANCE, 1, 1, raw[1], r, 255));
        p.env.mode = GL_REPLACE;
        p.s = {1.0 / 64, 0, 0};
        p.t = {0, 1.0 / 64, 0};
        draw_on_mesa(mesa(GL_FLOAT), p, raw);
        CHECK(mesa(GL_FLOAT).f32[0] == 0.0f);
        CHECK(model_image(p)[0] == 0.0f);
    }
    // min_lod 0.75 above max_lod 0.25: gallium's clamp returns max_lod above min_lod and min_lod below it.
    {
        Probe p;
        p.w = p.h = 4;
        p.tex.base_format = GL_LUMINANCE;
        p.tex.min_filter = GL_LINEAR_MIPMAP_LINEAR;
        p.tex.mag_filter = GL_LINEAR;
        p.tex.min_lod = 0.75f;
        p.tex.max_lod = 0.25f;
        std::vector<std::vector<std::uint8_t>> raw(2);
        std::mt19937 r(1);
        p.tex.levels.push_back(make_level(GL_LUMINANCE, 2, 2, raw[0], r, 0));
        p.tex.levels.push_back(make_level(GL_LUMINANCE, 1, 1, raw[1], r, 255));
        p.env.mode = GL_REPLACE;
        for (double a : {0.5 / 8, 0.75, 1.5}) { // lambda below min_lod, between, above
            p.s = {a, 0, 0};
            p.t = {0, 1.0 / 64, 0};
            draw_on_mesa(mesa(GL_FLOAT), p, raw);
            const float got = mesa(GL_FLOAT).f32[0];
            CAPTURE(a, got);
            CHECK(got == model_image(p)[0]);
            CHECK(got == (std::log2(2 * a) > 0.75 ? 0.25f : 0.75f));
        }
    }
}

TEST_CASE("Where softpipe's level selection departs from GL 2.1", "[texture][softpipe]") {
    float model = -1;
    // Magnification only at lambda <= 0: with GL_LINEAR magnification and a NEAREST_MIPMAP_NEAREST
    // minification, GL 2.1's c = 0.5 keeps magnifying up to lambda 0.5; softpipe minifies (nearest, level 0)
    // from just above 0.
    {
        Probe p;
        p.w = p.h = 8;
        p.tex.base_format = GL_LUMINANCE;
        p.tex.min_filter = GL_NEAREST_MIPMAP_NEAREST;
        p.tex.mag_filter = GL_LINEAR;
        std::vector<std::vector<std::uint8_t>> raw(1);
        std::mt19937 r(3);
        p.tex.levels.push_back(make_level(GL_LUMINANCE, 8, 8, raw[0], r));
        p.tex.max_level = 0;
        p.env.mode = GL_REPLACE;
        p.s = {1.25 / 8, 0, 1.0 / 64}; // 1.25 texels per pixel: lambda 0.32
        p.t = {0, 1.25 / 8, 1.0 / 64};
        draw_on_mesa(mesa(GL_FLOAT), p, raw);
        const std::vector<float> want = model_image(p);
        int single_texel = 0;
        for (int i = 0; i < 64; ++i) {
            const float v = mesa(GL_FLOAT).f32[std::size_t(i) * 4];
            CHECK(v == want[std::size_t(i) * 4]);
            bool found = false;
            for (std::uint8_t b : raw[0])
                found |= v == float(b) * (1.0f / 255.0f);
            single_texel += found;
        }
        CHECK(single_texel == 64); // every pixel one texel, where GL 2.1 asks for a blend of four
    }
    // NEAREST_MIPMAP_*: the level is (int)(lambda + 0.5): lambda exactly 0.5 (bias 0.5 on rho = 1) takes
    // level 1, where GL 2.1's ceil(lambda + 0.5) - 1 takes level 0.
    const float half = blend_of(0.5, 1.0 / 8, 0, 0.5f, GL_NEAREST_MIPMAP_NEAREST, GL_NEAREST, &model);
    CHECK(half == model);
    CHECK(half == 1.0f);
}

TEST_CASE("The environment's mix is a + t (b - a) unfused, for DECAL and BLEND of every format",
          "[texture][softpipe]") {
    // One texel per pixel (NEAREST, s = x / 16), a random flat colour per draw; the mix of GL_DECAL and
    // GL_BLEND told apart from a (1 - t) + b t and from a fused t (b - a) + a.
    std::mt19937 r(23);
    std::size_t pixels = 0, mismatches = 0, off_two_products = 0, off_fused = 0;
    for (GLenum mode : {GL_DECAL, GL_BLEND, GL_MODULATE, GL_ADD, GL_REPLACE}) {
        for (GLenum format : kFormats) {
            for (int draw = 0; draw < 3; ++draw) {
                Probe p;
                p.w = p.h = 16;
                p.tex.base_format = format;
                p.tex.min_filter = GL_NEAREST;
                p.tex.mag_filter = GL_NEAREST;
                std::vector<std::vector<std::uint8_t>> raw(1);
                p.tex.levels.push_back(make_level(format, 16, 16, raw[0], r));
                p.env.mode = mode;
                for (float& c : p.env.color)
                    c = std::uniform_real_distribution<float>(0, 1)(r);
                for (float& c : p.color)
                    c = std::uniform_real_distribution<float>(0, 1)(r);
                p.s = {1.0 / 16, 0, 0};
                p.t = {0, 1.0 / 16, 0};
                Mesa& f = mesa(GL_FLOAT);
                draw_on_mesa(f, p, raw);
                const std::vector<float> want = model_image(p);
                for (int i = 0; i < 256; ++i) {
                    ++pixels;
                    const float* got = &f.f32[std::size_t(i) * 4];
                    mismatches += std::memcmp(got, &want[std::size_t(i) * 4], 16) != 0;
                    if (mode != GL_DECAL && mode != GL_BLEND) continue;
                    const std::uint8_t* texel = &p.tex.levels[0].rgba[std::size_t(i) * 4];
                    for (int c = 0; c < 3; ++c) {
                        const float x = float(texel[c]) * (1.0f / 255.0f),
                                    a = float(texel[3]) * (1.0f / 255.0f);
                        const float t = mode == GL_DECAL ? a : x, lo = p.color[c],
                                    hi = mode == GL_DECAL ? x : p.env.color[c];
                        if (mode == GL_DECAL && format != GL_RGBA) continue;
                        if (mode == GL_BLEND && format == GL_ALPHA) continue;
                        const float one_minus = 1.0f - t, pa = lo * one_minus, pb = hi * t;
                        off_two_products += got[c] != pa + pb;
                        off_fused += got[c] != std::fma(t, hi - lo, lo);
                    }
                }
            }
        }
    }
    CHECK(mismatches == 0);
    CHECK(pixels == 5 * 6 * 3 * 256);
    CHECK(off_two_products > 100);
    CHECK(off_fused > 100);
    CAPTURE(off_two_products, off_fused);
}
