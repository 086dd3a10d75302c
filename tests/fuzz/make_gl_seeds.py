#!/usr/bin/env python3
"""Writes the hand-made seeds of fuzz_gl (corpus/gl/*.bin): call sequences in fuzz_gl.cpp's encoding.

Run from anywhere: python3 tests/fuzz/make_gl_seeds.py. The encoding is fuzz_gl.cpp's Session::step (one
byte per call, op % 96, then its arguments); the tables of enums, floats and ints are read from fuzz_gl.cpp,
so a change there changes the seeds with it (run this again and commit them)."""
import os
import re
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = open(os.path.join(HERE, "fuzz_gl.cpp")).read()


def table(name):
    body = re.search(r"const \w+ " + name + r"\[\] = \{(.*?)\};", SOURCE, re.S).group(1)
    return [t.strip() for t in body.replace("\n", " ").split(",") if t.strip()]


ENUMS = table("kEnums")
INTS = table("kInts")
FLOATS = table("kFloats")

OP = dict(enable=0, disable=1, is_enabled=2, shade_model=3, front_face=4, cull_face=5, depth_func=6, viewport=10,
          clear_color=11, clear=14, matrix_mode=19, load_identity=20, push_matrix=25, pop_matrix=27,
          translatef=29, rotatef=31, scalef=33, frustum=35, ortho=36, lightf=37, lightfv=38, light_modelf=43,
          light_modelfv=44, light_modeli=45, materialf=47, materialfv=48, color_material=53, begin=54, end=56,
          color3f=58, color4f=59, normal3f=63, vertex3f=66, vertex4f=69, client_state=72, pointer=73,
          array_element=74, draw_arrays=75, draw_elements=76, gen_lists=77, new_list=78, end_list=79,
          call_list=80, call_lists=81, delete_lists=83, push_attrib=85, pop_attrib=86, finish=87,
          pixel_storei=88, read_pixels=89, get_error=90, get_string=91, get=92, ext=93, other_context=94,
          no_context=95)


def e(name):
    return bytes([ENUMS.index(name)])


def f(value):
    """A float argument: the small-value encoding where it is exact, else raw bits."""
    if isinstance(value, str):
        return bytes([FLOATS.index(value)])
    b = value * 8 + 117
    if b == int(b) and 34 <= b < 200:
        return bytes([int(b)])
    return bytes([200]) + struct.pack(">f", value)


def d(value):
    return bytes([0]) + f(value)


def i(value):
    if isinstance(value, str):
        return bytes([INTS.index(value)])
    if 31 <= value + 128 < 224:
        return bytes([value + 128])
    return bytes([224]) + struct.pack(">i", value)


def op(name, *args):
    return bytes([OP[name]]) + b"".join(args)


def header(width=16, height=16, float_buffer=False, depth=2, stencil=True, profile=0):
    # make(0): depth bits index, stencil, profile; bind: width - 1, height - 1, buffer type.
    return bytes([depth, 1 if stencil else 0, profile, width - 1, height - 1, 1 if float_buffer else 0])


def ortho():
    return (op("matrix_mode", e("GL_PROJECTION")) + op("load_identity") +
            op("ortho", d(-1), d(1), d(-1), d(1), d(-1), d(1)) + op("matrix_mode", e("GL_MODELVIEW")))


def triangle(z=0.0):
    return (op("begin", e("GL_TRIANGLES")) + op("normal3f", f(0), f(0), f(1)) +
            op("vertex3f", f(-1), f(-1), f(z)) + op("vertex3f", f(1), f(-1), f(z)) + op("vertex3f", f(0), f(1), f(z)) +
            op("end"))


def quad():
    return (op("begin", e("GL_QUADS")) + op("normal3f", f(0), f(0), f(1)) + op("vertex3f", f(-1), f(-1), f(0)) +
            op("color3f", f(1), f(0), f(0)) + op("vertex3f", f(1), f(-1), f(0)) + op("normal3f", f(0.5), f(0), f(1)) +
            op("vertex3f", f(1), f(1), f(0)) + op("vertex3f", f(-1), f(1), f(0)) + op("end"))


def light(index, **params):
    out = op("enable", e(f"GL_LIGHT{index}"))
    for pname, value in params.items():
        if isinstance(value, tuple):
            out += op("lightfv", e(f"GL_LIGHT{index}"), e(pname), *[f(v) for v in value])
        else:
            out += op("lightf", e(f"GL_LIGHT{index}"), e(pname), f(value))
    return out


def readback():
    return op("finish", b"\0") + op("read_pixels", i(0), i(0), i(16), i(16), e("GL_RGBA"), e("GL_UNSIGNED_BYTE"))


SEEDS = {
    "lit-triangle": header() + ortho() + op("enable", e("GL_LIGHTING")) +
        light(0, GL_POSITION=(0, 0, 1, 0)) + triangle() + readback(),
    "spot-attenuated-local-viewer": header(profile=1) + ortho() + op("enable", e("GL_LIGHTING")) +
        light(1, GL_POSITION=(0, 0, 2, 1), GL_SPOT_DIRECTION=(0, 0, -1, 0), GL_SPOT_CUTOFF=30, GL_SPOT_EXPONENT=8,
              GL_LINEAR_ATTENUATION=0.5, GL_DIFFUSE=(1, 1, 1, 1), GL_SPECULAR=(1, 1, 1, 1)) +
        op("light_modeli", e("GL_LIGHT_MODEL_LOCAL_VIEWER"), i(1)) +
        op("light_modeli", e("GL_LIGHT_MODEL_TWO_SIDE"), i(1)) +
        op("materialfv", e("GL_FRONT_AND_BACK"), e("GL_SPECULAR"), f(1), f(1), f(1), f(1)) +
        op("materialf", e("GL_FRONT"), e("GL_SHININESS"), f(16)) + quad() + readback(),
    "flat-separate-specular": header(float_buffer=True, profile=2) + ortho() + op("shade_model", e("GL_FLAT")) +
        op("enable", e("GL_LIGHTING")) + light(0) +
        op("light_modeli", e("GL_LIGHT_MODEL_COLOR_CONTROL"), i(0x81FA)) + quad() + readback(),
    "phong-extension": header(profile=3) + ortho() + op("enable", e("GL_LIGHTING")) + light(0) +
        op("ext", b"\0", b"\1") + op("ext", b"\1", i(1)) + triangle() + op("ext", b"\0", b"\0") + triangle() +
        readback(),
    "matrix-stack-overflow-underflow": header() + op("push_matrix") * 40 + op("get_error") +
        op("pop_matrix") * 42 + op("get_error") + op("matrix_mode", e("GL_PROJECTION")) + op("push_matrix") * 3 +
        op("matrix_mode", e("GL_TEXTURE")) + op("push_matrix") * 12 + op("get_error") + triangle(),
    "begin-end-misuse": header() + op("end") + op("begin", e("GL_TRIANGLES")) + op("begin", e("GL_POINTS")) +
        op("enable", e("GL_LIGHTING")) + op("push_matrix") + op("get_error") + op("vertex3f", f(0), f(0), f(0)) +
        op("end") + op("end") + op("get_error") + op("begin", e("GL_POLYGON + 1")) + op("get_error") +
        op("begin", e("GL_LINE_LOOP")) + op("vertex3f", f(0), f(0), f(0)),
    "non-finite-and-huge": header() + ortho() + op("enable", e("GL_LIGHTING")) + light(0, GL_POSITION=(0, 0, 1, 1)) +
        op("begin", e("GL_TRIANGLES")) + op("normal3f", f("std::numeric_limits<float>::quiet_NaN()"), f(0), f(1)) +
        op("vertex3f", f("std::numeric_limits<float>::infinity()"), f(0), f(0)) +
        op("vertex3f", f("1e30f"), f("-1e30f"), f(0)) + op("vertex4f", f(0), f(1), f(0), f(0)) + op("end") +
        op("lightf", e("GL_LIGHT0"), e("GL_SPOT_EXPONENT"), f("128.0001f")) +
        op("lightf", e("GL_LIGHT0"), e("GL_SPOT_CUTOFF"), f("90.0001f")) +
        op("materialf", e("GL_FRONT"), e("GL_SHININESS"), f("std::numeric_limits<float>::quiet_NaN()")) +
        op("scalef", f("std::numeric_limits<float>::max()"), f(1), f(0)) + triangle() + op("get_error"),
    "eight-lights-and-one-more": header() + ortho() + op("enable", e("GL_LIGHTING")) +
        b"".join(light(n, GL_POSITION=(n / 8 - 0.5, 0.5, 1, 1), GL_DIFFUSE=(0.2, 0.1 * n, 0.5, 1)) for n in range(8)) +
        op("enable", e("GL_LIGHT0 + 8")) + op("lightf", e("GL_LIGHT0 + 8"), e("GL_SPOT_CUTOFF"), f(45)) +
        op("get_error") + quad() + readback(),
    "display-lists": header() + op("gen_lists", i(2)) + op("new_list", i(1), e("GL_COMPILE")) + ortho() + triangle() +
        op("new_list", i(2), e("GL_COMPILE")) + op("end_list") + op("call_list", i(1)) +
        op("new_list", i(2), e("GL_COMPILE_AND_EXECUTE")) + op("call_list", i(1)) + op("call_list", i(2)) +
        op("end_list") + op("call_list", i(2)) + op("call_lists", i(2), e("GL_UNSIGNED_BYTE"), b"\1\2\0\0\0\0\0\0\0") +
        op("delete_lists", i(1), i(2)) + op("call_list", i(1)) + readback(),
    "client-arrays": header() + ortho() + op("enable", e("GL_LIGHTING")) + light(0) +
        op("client_state", b"\0", b"\1", b"\1") + op("client_state", b"\1", b"\1", b"\1") +
        op("pointer", b"\0", i(3), e("GL_FLOAT"), i(0)) + op("pointer", b"\1", i(0), e("GL_FLOAT"), i(16)) +
        op("draw_arrays", e("GL_TRIANGLES"), i(0), i(12)) + op("draw_arrays", e("GL_TRIANGLE_STRIP"), i(-1), i(4)) +
        op("draw_elements", e("GL_TRIANGLE_FAN"), i(5), b"\1", b"\0\3\7\11\2") +
        op("pointer", b"\0", i(5), e("GL_DOUBLE"), i(-2)) + op("array_element", b"\4") + op("get_error"),
    "attribute-stack": header() + op("push_attrib", b"\12") * 20 + op("get_error") + op("enable", e("GL_LIGHTING")) +
        op("pop_attrib") * 22 + op("get_error") + op("push_attrib", b"\5") + op("shade_model", e("GL_FLAT")) +
        op("pop_attrib"),
    "two-contexts-and-none": header() + ortho() + triangle() + op("other_context", b"\1", b"\0", b"\2", b"\7", b"\7", b"\1") +
        triangle() + op("no_context", b"\1") + triangle() + op("enable", e("GL_LIGHTING")) + op("no_context", b"\0") +
        triangle() + readback(),
    "readback-formats": header(width=5, height=3) + op("clear_color", f(0.5), f(0.25), f(1), f(0)) +
        op("clear", b"\3") + op("pixel_storei", e("GL_PACK_ALIGNMENT"), i(8)) +
        op("read_pixels", i(-1), i(-1), i(7), i(5), e("GL_RGB"), e("GL_FLOAT")) +
        op("read_pixels", i(0), i(0), i(5), i(3), e("GL_DEPTH_COMPONENT"), e("GL_UNSIGNED_INT")) +
        op("read_pixels", i(0), i(0), i(5), i(3), e("GL_STENCIL_INDEX"), e("GL_UNSIGNED_BYTE")) +
        op("ext", b"\2", i(8)) + op("ext", b"\3", i(1)) + op("finish", b"\0") +
        op("get", e("GL_MODELVIEW_MATRIX"), b"\1") + op("get", e("GL_VIEWPORT"), b"\0") +
        op("get_string", e("GL_RENDERER")),
}

if __name__ == "__main__":
    out = os.path.join(HERE, "corpus", "gl")
    os.makedirs(out, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(out, name + ".bin"), "wb") as fh:
            fh.write(data)
    print(f"wrote {len(SEEDS)} seeds to {out}")
