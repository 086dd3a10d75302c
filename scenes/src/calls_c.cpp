// write_c_program (calls.h): a call stream as a standalone C program, what a user attaches to a driver bug
// report. Generated from the stream, so the program cannot drift from the calls ffconform issues.
#include "ffconform/calls.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace ffc::calls {

namespace {

bool is_vertex_call(CallId id) {
    return id == CallId::Color4f || id == CallId::Normal3f || id == CallId::Vertex3f || id == CallId::Vertex4f ||
           id == CallId::TexCoord2f; // issue 19
}

// A run of per-vertex calls this long or longer becomes a table the program walks (the same calls in the same
// order): a mesh's thousands of calls compile in a fraction of the time as data than as statements.
constexpr std::size_t kTableRun = 8;
constexpr std::size_t kMaxRun = 4000;

std::string c_float(float v) {
    const std::string t = float_text(v);
    if (t == "nan") return "NAN";
    if (t == "inf") return "INFINITY";
    if (t == "-inf") return "-INFINITY";
    const bool has_point = t.find_first_of(".e") != std::string::npos;
    return t + (has_point ? "f" : ".0f");
}

std::string c_double(double v) {
    const std::string t = double_text(v);
    if (t == "nan") return "NAN";
    if (t == "inf") return "INFINITY";
    if (t == "-inf") return "-INFINITY";
    return t + (t.find_first_of(".e") != std::string::npos ? "" : ".0");
}

std::string c_int(std::int64_t v) {
    if (v == -2147483648LL) return "(-2147483647 - 1)";
    return std::to_string(v);
}

std::string c_enum(CallId call, std::int64_t v) {
    if (call == CallId::Begin && v == 0) return "GL_POINTS";
    if (call == CallId::Begin && v == 1) return "GL_LINES";
    if (call == CallId::StencilOp && v == 0) return "GL_ZERO";
    std::string name = enum_name(v);
    if (!name.empty()) return name;
    char buf[32];
    std::snprintf(buf, sizeof buf, "(GLenum)0x%llX", static_cast<unsigned long long>(v));
    return buf;
}

std::string c_bitfield(std::int64_t v) {
    static const std::pair<std::int64_t, const char*> bits[] = {{0x4000, "GL_COLOR_BUFFER_BIT"},
                                                                {0x100, "GL_DEPTH_BUFFER_BIT"},
                                                                {0x400, "GL_STENCIL_BUFFER_BIT"},
                                                                {0x200, "GL_ACCUM_BUFFER_BIT"}};
    std::string text;
    std::int64_t rest = v;
    for (auto [bit, name] : bits)
        if (v & bit) {
            text += (text.empty() ? "" : " | ") + std::string(name);
            rest &= ~bit;
        }
    if (rest || text.empty()) return "(GLbitfield)" + std::to_string(v) + "u";
    return text;
}

// A C string literal of `s`, one source line per literal line.
std::string c_string(const std::string& s, const char* indent) {
    std::string out = "\"";
    for (std::size_t k = 0; k < s.size(); ++k) {
        const unsigned char c = static_cast<unsigned char>(s[k]);
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        case '\n':
            out += "\\n\"";
            if (k + 1 < s.size()) out += std::string("\n") + indent + "\"";
            else return out;
            break;
        default:
            if (c < 0x20 || c >= 0x7f) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\%03o", c);
                out += buf;
            } else {
                out += static_cast<char>(c);
            }
        }
    }
    return out + "\"";
}

// The most floats GL reads through a call's pointer (the C array is this long, zero-filled past the stream's).
std::size_t pointer_floats(CallId id) { return id == CallId::LoadMatrixf || id == CallId::MultMatrixf ? 16 : 4; }

std::string comment_text(const std::string& s) {
    std::string out;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k] == '*' && k + 1 < s.size() && s[k + 1] == '/') {
            out += "* /";
            ++k;
        } else if (s[k] == '\n') {
            out += ' ';
        } else {
            out += s[k];
        }
    }
    return out;
}

class CWriter {
  public:
    CWriter(const Stream& stream, const std::string& default_ppm) : s_(stream), ppm_(default_ppm) {
        if (ppm_.empty()) ppm_ = "frame.ppm";
        for (const Call& c : s_.calls) {
            if (is_gl20_call(c.id)) gl2_.insert(call_info(c.id).name);
            if (c.ret) max_object_ = std::max<std::uint64_t>(max_object_, *c.ret);
        }
        for (const Call& c : s_.calls)
            if (c.id == CallId::GenTextures)
                for (auto name : std::get<std::vector<std::int64_t>>(c.args[1])) texture_names_.insert(name);
        if (gl2_.count("glCompileShader")) gl2_.insert("glGetShaderiv"), gl2_.insert("glGetShaderInfoLog");
        if (gl2_.count("glLinkProgram")) gl2_.insert("glGetProgramiv"), gl2_.insert("glGetProgramInfoLog");
    }

    std::string write() {
        head();
        tables();
        frame();
        tail();
        return out_;
    }

  private:
    static std::string line_of(std::size_t index) { return std::to_string(index + 2); } // line 1 is the header

    void head() {
        const Header& h = s_.header;
        const std::string name = h.case_id.empty() ? std::string("a call stream") : "case " + h.case_id;
        out_ += "/* " + comment_text(name) + ": a reproducer exported by " +
                (h.tool_version.empty() ? std::string("ffconform") : comment_text(h.tool_version)) + ".\n";
        if (!h.scene.empty()) out_ += " * Scene file: " + comment_text(h.scene) + "\n";
        out_ += " *\n";
        out_ += " * It issues exactly the GL calls of the case's call stream (ffconform export --format calls; the format\n"
                " * is ffconform's docs/calls.md), in order, on an OSMesa context of " +
                std::to_string(h.width) + "x" + std::to_string(h.height) + " RGBA8 pixels with " +
                std::to_string(h.depth_bits) + " depth and " + std::to_string(h.stencil_bits) +
                " stencil bits,\n"
                " * and writes the frame as a binary PPM (P6, rows top-down) to argv[1], by default " +
                comment_text(ppm_) + ".\n";
        if (!gl2_.empty())
            out_ += " * The case renders through GLSL programs (as ffconform's reference does on Mesa); their GL 2.0 entry\n"
                    " * points come from OSMesaGetProcAddress.\n";
        out_ += " *\n"
                " * Build and run:   cc -o case case.c -lOSMesa && ./case out.ppm\n"
                " * Mesa's driver:   GALLIUM_DRIVER=llvmpipe (the default) or GALLIUM_DRIVER=softpipe\n"
                " * Another library: LD_LIBRARY_PATH=DIR ./case (any libOSMesa.so.8 with the OSMesa ABI)\n"
                " */\n"
                // Issue 17, blending: glBlendFuncSeparate and glBlendEquationSeparate are declared by glext.h only.
                "#define GL_GLEXT_PROTOTYPES\n"
                "#include <GL/osmesa.h>\n#include <GL/gl.h>\n#include <GL/glext.h>\n\n"
                "#include <math.h>\n#include <stddef.h>\n#include <stdio.h>\n#include <stdlib.h>\n\n";
        out_ += "#define WIDTH " + std::to_string(h.width) + "\n#define HEIGHT " + std::to_string(h.height) + "\n\n";
        if (!texture_names_.empty()) { // issue 19
            out_ += "/* The stream's texture names (its glGenTextures' answers) as this GL names them. */\n";
            for (auto name : texture_names_) out_ += "static GLuint texture_" + std::to_string(name) + ";\n";
            out_ += "\n";
        }
        if (!gl2_.empty()) {
            out_ += "/* GL 2.0 entry points, from OSMesaGetProcAddress. */\n";
            for (const auto& fn : gl2_) out_ += "static " + proc_type(fn) + " p_" + fn + ";\n";
            // Through void (*)(void), which GCC's -Wcast-function-type lets convert to any function type.
            out_ += "\nstatic int missing(const char *name) {\n"
                    "    fprintf(stderr, \"OSMesaGetProcAddress(\\\"%s\\\") found nothing; expected a GL 2.0 library\\n\", name);\n"
                    "    return 0;\n}\n\n"
                    "static int load_gl2(void) {\n";
            for (const auto& fn : gl2_)
                out_ += "    if (!(p_" + fn + " = (" + proc_type(fn) + ")(void (*)(void))OSMesaGetProcAddress(\"" + fn +
                        "\"))) return missing(\"" + fn + "\");\n";
            out_ += "    return 1;\n}\n\n";
            out_ += "/* The stream's shader and program names (its \"ret\" values) as this GL names them. */\n"
                    "static GLuint object[" + std::to_string(max_object_ + 1) + "];\n\n";
            if (gl2_.count("glGetShaderiv"))
                out_ += "/* Not calls of the stream: a shader that does not compile is reported, as ffconform does. */\n"
                        "static void check_shader(GLuint shader) {\n"
                        "    GLint ok = GL_FALSE;\n    p_glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);\n"
                        "    if (!ok) {\n        char log[2048] = {0};\n"
                        "        p_glGetShaderInfoLog(shader, sizeof log, NULL, log);\n"
                        "        fprintf(stderr, \"a shader did not compile: %s\\n\", log);\n    }\n}\n\n";
            if (gl2_.count("glGetProgramiv"))
                out_ += "static void check_program(GLuint program) {\n"
                        "    GLint ok = GL_FALSE;\n    p_glGetProgramiv(program, GL_LINK_STATUS, &ok);\n"
                        "    if (!ok) {\n        char log[2048] = {0};\n"
                        "        p_glGetProgramInfoLog(program, sizeof log, NULL, log);\n"
                        "        fprintf(stderr, \"a program did not link: %s\\n\", log);\n    }\n}\n\n";
        }
    }

    static std::string proc_type(std::string fn) {
        std::string upper;
        for (char c : fn) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return "PFN" + upper + "PROC";
    }

    // Runs of per-vertex calls long enough for a table: [begin, end) indices into the stream's calls.
    void find_runs() {
        for (std::size_t k = 0; k < s_.calls.size();) {
            if (!is_vertex_call(s_.calls[k].id)) {
                ++k;
                continue;
            }
            std::size_t e = k;
            while (e < s_.calls.size() && is_vertex_call(s_.calls[e].id)) ++e;
            if (e - k >= kTableRun)
                // At most kMaxRun calls a table: its letters are one string literal, and ISO C asks compilers for
                // 4095 characters (-pedantic warns beyond).
                for (std::size_t b = k; b < e; b += kMaxRun) runs_.push_back({b, std::min(e, b + kMaxRun)});
            k = e;
        }
    }

    void tables() {
        find_runs();
        if (runs_.empty()) return;
        // One letter per call and the calls' arguments in one array: as data, a mesh's thousands of calls compile
        // in a fraction of the time they take as statements.
        out_ += "/* Per-vertex calls as data: issue() makes one call per letter of `ops`, in order, taking its arguments\n"
                " * from `args`: c glColor4f (4), n glNormal3f (3), v glVertex3f (3), w glVertex4f (4), t glTexCoord2f (2). */\n"
                "static void issue(const char *ops, const GLfloat *v) {\n"
                "    for (; *ops; ++ops) {\n"
                "        switch (*ops) {\n"
                "        case 'c': glColor4f(v[0], v[1], v[2], v[3]); v += 4; break;\n"
                "        case 'n': glNormal3f(v[0], v[1], v[2]); v += 3; break;\n"
                "        case 'v': glVertex3f(v[0], v[1], v[2]); v += 3; break;\n"
                "        case 'w': glVertex4f(v[0], v[1], v[2], v[3]); v += 4; break;\n"
                "        case 't': glTexCoord2f(v[0], v[1]); v += 2; break;\n"
                "        }\n    }\n}\n\n";
        for (std::size_t r = 0; r < runs_.size(); ++r) {
            const std::string n = std::to_string(r + 1);
            out_ += "/* Stream lines " + line_of(runs_[r].first) + "-" + line_of(runs_[r].second - 1) + ". */\n";
            std::string ops, args;
            std::size_t on_line = 0;
            for (std::size_t k = runs_[r].first; k < runs_[r].second; ++k) {
                const Call& c = s_.calls[k];
                ops += c.id == CallId::Color4f    ? 'c'
                       : c.id == CallId::Normal3f ? 'n'
                       : c.id == CallId::Vertex3f ? 'v'
                       : c.id == CallId::Vertex4f ? 'w'
                                                  : 't';
                if ((k - runs_[r].first + 1) % 96 == 0 && k + 1 < runs_[r].second) ops += "\"\n    \"";
                for (const Arg& a : c.args) {
                    args += (on_line ? " " : "    ") + c_float(std::get<float>(a)) + ",";
                    if (++on_line == 12) args += "\n", on_line = 0;
                }
            }
            if (on_line) args += "\n";
            out_ += "static const char ops" + n + "[] =\n    \"" + ops + "\";\n";
            out_ += "static const GLfloat args" + n + "[] = {\n" + args + "};\n\n";
        }
    }

    std::string object(const Arg& a) const {
        const auto v = std::get<std::int64_t>(a);
        if (v == 0) return "0";
        // A name the stream created maps to this GL's; any other is passed as written (an illegal call's).
        for (const Call& c : s_.calls)
            if (c.ret && *c.ret == v) return "object[" + std::to_string(v) + "]";
        return std::to_string(v) + "u";
    }

    // Issue 19: a texture name as the executor takes it: the variable of a name the stream's glGenTextures gave
    // before this call, else the name as written.
    std::string texture(std::int64_t name) const {
        if (generated_.count(name)) return "texture_" + std::to_string(name);
        return std::to_string(name) + "u";
    }

    std::string argument(const Call& c, std::size_t k) const {
        const Param p = call_info(c.id).params[k];
        const Arg& a = c.args[k];
        switch (p) {
        case Param::Enum: return c_enum(c.id, std::get<std::int64_t>(a));
        case Param::Bitfield: return c_bitfield(std::get<std::int64_t>(a));
        case Param::Int: {
            const auto v = std::get<std::int64_t>(a);
            if (c.id == CallId::LightModeli && k == 1 && !enum_name(v).empty() && v > 1) return enum_name(v);
            // Issue 19: the texture calls' modes and internal formats by name.
            if (int_is_enum(c.id, k, c.args) && !enum_name(v).empty() && v > 1) return enum_name(v);
            // Issue 17: glFogi's mode and coordinate source by name.
            if (c.id == CallId::Fogi && k == 1 && !enum_name(v).empty() && v > 1 &&
                (std::get<std::int64_t>(c.args[0]) == GL_FOG_MODE || std::get<std::int64_t>(c.args[0]) == GL_FOG_COORD_SRC))
                return enum_name(v);
            return c_int(v);
        }
        case Param::UInt: return std::to_string(std::get<std::int64_t>(a)) + "u";
        case Param::Float: return c_float(std::get<float>(a));
        case Param::Double: return c_double(std::get<double>(a));
        case Param::Object: return object(a);
        case Param::Texture: return texture(std::get<std::int64_t>(a));
        case Param::Textures:
        case Param::Pixels:
        case Param::Floats:
        case Param::Strings:
        case Param::IntsOrNull:
        case Param::Bytes:
        case Param::Doubles: return "v"; // declared by statement()
        }
        return "0";
    }

    // Issue 19: texels as a C array padded with zeros as the executor pads them (call_executor.cpp, Texels): to
    // the most GL may read for the size at any alignment and the stream's row length and skips.
    std::string texels(const Call& c, std::size_t k) const {
        const auto& v = std::get<std::vector<std::uint8_t>>(c.args[k]);
        const bool sub = c.id == CallId::TexSubImage2D;
        const auto n = [&](std::size_t i) { return std::get<std::int64_t>(c.args[i]); };
        const std::int64_t width = n(sub ? 4 : 3), height = n(sub ? 5 : 4);
        std::size_t reach = 0;
        if (width > 0 && height > 0 && width <= (1 << 16) && height <= (1 << 16)) {
            const std::size_t pixel = n(7) == GL_UNSIGNED_BYTE ? 4 : 16;
            const std::size_t row = static_cast<std::size_t>(std::max<std::int64_t>(row_length_, width)) * pixel;
            const std::size_t stride = (row + 7) / 8 * 8;
            reach = (static_cast<std::size_t>(skip_rows_) + static_cast<std::size_t>(height) + 1) * stride +
                    static_cast<std::size_t>(skip_pixels_) * pixel;
        }
        std::string decl = "static const GLubyte p[" + std::to_string(std::max<std::size_t>({v.size(), reach, 1})) + "] = {";
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i % 24 == 0) decl += "\n        ";
            decl += std::to_string(v[i]) + (i + 1 < v.size() ? ", " : "");
        }
        if (v.empty()) decl += "0";
        return decl + "\n    };\n    ";
    }

    // One call as a C statement (a block when it needs an array).
    std::string statement(const Call& c) const {
        const CallInfo& info = call_info(c.id);
        const std::string fn = is_gl20_call(c.id) ? "p_" + std::string(info.name) : std::string(info.name);
        std::string decl;
        std::vector<std::string> args;
        for (std::size_t k = 0; k < c.args.size(); ++k) {
            const Param p = info.params[k];
            if (p == Param::Pixels) { // issue 19: texels, or null
                if (std::holds_alternative<std::monostate>(c.args[k])) {
                    args.push_back("NULL");
                } else {
                    decl += texels(c, k);
                    args.push_back("p");
                }
            } else if (p == Param::Textures) { // issue 19: glGenTextures' names (written back), glDeleteTextures'
                const auto& v = std::get<std::vector<std::int64_t>>(c.args[k]);
                if (c.id == CallId::GenTextures) {
                    decl += "GLuint t[" + std::to_string(std::max<std::size_t>(v.size(), 1)) + "]; ";
                } else {
                    decl += "const GLuint t[" + std::to_string(std::max<std::size_t>(v.size(), 1)) + "] = {";
                    for (std::size_t i = 0; i < v.size(); ++i) decl += (i ? ", " : "") + texture(v[i]);
                    decl += std::string(v.empty() ? "0" : "") + "}; ";
                }
                args.push_back("t");
            } else if (p == Param::Bytes) { // issue 17: glBitmap's rows; glPolygonStipple's pattern, always the 128 GL reads
                const auto& v = std::get<std::vector<std::int64_t>>(c.args[k]);
                const std::size_t n = std::max<std::size_t>(v.size(), c.id == CallId::PolygonStipple ? 128 : 1);
                decl += "static const GLubyte b[" + std::to_string(n) + "] = {";
                for (std::size_t i = 0; i < v.size(); ++i) decl += (i ? ", " : "") + std::to_string(v[i]);
                if (v.empty()) decl += "0";
                decl += "}; ";
                args.push_back("b");
            } else if (p == Param::Doubles) { // issue 17
                const auto& v = std::get<std::vector<double>>(c.args[k]);
                decl += "static const GLdouble v[4] = {";
                for (std::size_t i = 0; i < v.size(); ++i) decl += (i ? ", " : "") + c_double(v[i]);
                decl += "}; ";
                args.push_back("v");
            } else if (p == Param::Floats) {
                const auto& v = std::get<std::vector<float>>(c.args[k]);
                decl += "static const GLfloat v[" + std::to_string(std::max(v.size(), pointer_floats(c.id))) + "] = {";
                for (std::size_t i = 0; i < v.size(); ++i) decl += (i ? ", " : "") + c_float(v[i]);
                if (v.empty()) decl += "0";
                decl += "}; ";
                args.push_back("v");
            } else if (p == Param::Strings) {
                const auto& v = std::get<std::vector<std::string>>(c.args[k]);
                decl += "static const char *const s[] = {\n";
                for (const auto& text : v) decl += "        " + c_string(text, "        ") + ",\n";
                if (v.empty()) decl += "        NULL,\n";
                decl += "    };\n    ";
                args.push_back("s");
            } else if (p == Param::IntsOrNull) {
                if (const auto* v = std::get_if<std::vector<std::int64_t>>(&c.args[k]); v && !v->empty()) {
                    decl += "static const GLint n[] = {";
                    for (std::size_t i = 0; i < v->size(); ++i) decl += (i ? ", " : "") + c_int((*v)[i]);
                    decl += "}; ";
                    args.push_back("n");
                } else {
                    args.push_back("NULL");
                }
            } else {
                args.push_back(argument(c, k));
            }
        }
        std::string call = fn + "(";
        for (std::size_t k = 0; k < args.size(); ++k) call += (k ? ", " : "") + args[k];
        call += ")";
        if (c.ret) call = "object[" + std::to_string(*c.ret) + "] = " + call;
        call += ";";
        if (c.id == CallId::CompileShader) call += " check_shader(" + args[0] + ");";
        if (c.id == CallId::LinkProgram) call += " check_program(" + args[0] + ");";
        if (c.id == CallId::GenTextures) { // issue 19: the names this GL gave, in the stream's names' places
            const auto& v = std::get<std::vector<std::int64_t>>(c.args[1]);
            for (std::size_t i = 0; i < v.size(); ++i)
                call += " texture_" + std::to_string(v[i]) + " = t[" + std::to_string(i) + "];";
        }
        if (decl.empty()) return "    " + call + "\n";
        if (decl.find('\n') != std::string::npos) return "    {\n    " + decl + call + "\n    }\n";
        return "    { " + decl + call + " }\n";
    }

    void frame() {
        out_ += "/* The frame: every call of the stream, in order (stream line numbers in the comments). */\n"
                "static void frame(void) {\n";
        std::size_t run = 0;
        int depth = 0; // inside glBegin/glEnd
        for (std::size_t k = 0; k < s_.calls.size(); ++k) {
            if (run < runs_.size() && runs_[run].first == k) {
                const std::size_t count = runs_[run].second - runs_[run].first;
                out_ += std::string(depth ? "    " : "") + "    issue(ops" + std::to_string(run + 1) + ", args" +
                        std::to_string(run + 1) + "); /* stream lines " + line_of(k) + "-" +
                        line_of(runs_[run].second - 1) + ": " + std::to_string(count) + " calls */\n";
                k = runs_[run].second - 1;
                ++run;
                continue;
            }
            const Call& c = s_.calls[k];
            if (c.id == CallId::End && depth) --depth;
            std::string st = statement(c);
            track(c);
            if (depth) st = "    " + st;
            out_ += st;
            if (c.id == CallId::Begin) ++depth;
        }
        out_ += "}\n\n";
    }

    void tail() {
        out_ += "/* The frame as a binary PPM, rows top-down (OSMesa's buffer holds the bottom row first). */\n"
                "static int write_ppm(const char *path, const unsigned char *rgba) {\n"
                "    FILE *file = fopen(path, \"wb\");\n"
                "    if (!file) return 0;\n"
                "    fprintf(file, \"P6\\n%d %d\\n255\\n\", WIDTH, HEIGHT);\n"
                "    for (int y = HEIGHT - 1; y >= 0; --y)\n"
                "        for (int x = 0; x < WIDTH; ++x)\n"
                "            fwrite(rgba + 4 * ((size_t)y * WIDTH + x), 1, 3, file);\n"
                "    return fclose(file) == 0;\n"
                "}\n\n"
                "int main(int argc, char **argv) {\n"
                "    const char *path = argc > 1 ? argv[1] : " +
                c_string(ppm_, "") +
                ";\n"
                "    OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, " +
                std::to_string(s_.header.depth_bits) + ", " + std::to_string(s_.header.stencil_bits) +
                ", 0, NULL);\n"
                "    if (!context) {\n"
                "        fprintf(stderr, \"OSMesaCreateContextExt(OSMESA_RGBA, " +
                std::to_string(s_.header.depth_bits) + ", " + std::to_string(s_.header.stencil_bits) +
                ", 0, NULL) failed\\n\");\n"
                "        return 1;\n    }\n"
                "    unsigned char *buffer = calloc((size_t)WIDTH * HEIGHT, 4);\n"
                "    if (!buffer || !OSMesaMakeCurrent(context, buffer, GL_UNSIGNED_BYTE, WIDTH, HEIGHT)) {\n"
                "        fprintf(stderr, \"OSMesaMakeCurrent failed on a %dx%d RGBA8 buffer\\n\", WIDTH, HEIGHT);\n"
                "        return 1;\n    }\n";
        if (!gl2_.empty()) out_ += "    if (!load_gl2()) return 1;\n";
        out_ += "    frame(); /* ends with glFinish: the buffer holds the frame */\n"
                "    GLenum error = glGetError();\n"
                "    if (error != GL_NO_ERROR) fprintf(stderr, \"GL error 0x%04X after the frame\\n\", error);\n"
                "    if (!write_ppm(path, buffer)) {\n"
                "        fprintf(stderr, \"cannot write %s\\n\", path);\n"
                "        return 1;\n    }\n"
                "    OSMesaDestroyContext(context);\n"
                "    free(buffer);\n"
                "    return 0;\n}\n";
    }

    // Issue 19: what later statements depend on: the texture names generated so far, the pixel store set so far
    // (as the executor tracks them).
    void track(const Call& c) {
        if (c.id == CallId::GenTextures)
            for (auto name : std::get<std::vector<std::int64_t>>(c.args[1])) generated_.insert(name);
        if (c.id == CallId::PixelStorei) {
            const auto pname = std::get<std::int64_t>(c.args[0]), v = std::get<std::int64_t>(c.args[1]);
            if (v >= 0 && pname == GL_UNPACK_ROW_LENGTH) row_length_ = v;
            if (v >= 0 && pname == GL_UNPACK_SKIP_ROWS) skip_rows_ = v;
            if (v >= 0 && pname == GL_UNPACK_SKIP_PIXELS) skip_pixels_ = v;
        }
    }

    const Stream& s_;
    std::set<std::int64_t> texture_names_, generated_; // issue 19
    std::int64_t row_length_ = 0, skip_rows_ = 0, skip_pixels_ = 0;
    std::string ppm_;
    std::set<std::string> gl2_; // the GL 2.0 entry points the program loads
    std::uint64_t max_object_ = 0;
    std::vector<std::pair<std::size_t, std::size_t>> runs_;
    std::string out_;
};

} // namespace

std::string write_c_program(const Stream& stream, const std::string& default_ppm) {
    return CWriter(stream, default_ppm).write();
}

} // namespace ffc::calls
