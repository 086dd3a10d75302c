// Issue 19: softpipe's texture sampling and texture environment (ffshim/texture.h). Interim: shim:spec's sampler with
// the quad's differences as derivatives, and shim:spec's environment, in float; replaced by softpipe's own arithmetic.
#include "ffshim/texture.h"

namespace ffshim {

void sample_quad_softpipe(const TextureObject& tex, const TextureEnv& env, const float s[4], const float t[4],
                    float rgba[4][4]) {
    const double dsdx = double(s[1]) - s[0], dtdx = double(t[1]) - t[0];
    const double dsdy = double(s[2]) - s[0], dtdy = double(t[2]) - t[0];
    for (int k = 0; k < 4; ++k) {
        double texel[4];
        sample_spec(tex, env, s[k], t[k], dsdx, dtdx, dsdy, dtdy, texel);
        for (int c = 0; c < 4; ++c) rgba[k][c] = static_cast<float>(texel[c]);
    }
}

void tex_env_softpipe(const TextureEnv& env, GLenum base_format, const float color[4], const float texel[4], float out[4]) {
    double c[4], t[4], o[4];
    for (int k = 0; k < 4; ++k) c[k] = color[k], t[k] = texel[k];
    tex_env_spec(env, base_format, c, t, o);
    for (int k = 0; k < 4; ++k) out[k] = static_cast<float>(o[k]);
}

} // namespace ffshim
