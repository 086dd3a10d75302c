// The generic lighting path (one program for every light, flags tested per vertex) gives the same bits as
// the specialised one: specialising is a speed-up only, never a change of arithmetic. Every state is also run
// with the Phong reflection model (specular_model "phong").
#include "ffshim/vertex_stage.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <random>

namespace {

ffshim::VertexState random_state(std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> coin(0, 1), count(1, 8);
    ffshim::VertexState vs;
    vs.modelview = glm::mat4(1.0f);
    vs.modelview[3] = glm::vec4(signed_unit(rng), signed_unit(rng), -3.0f, 1.0f);
    auto& l = vs.lighting;
    l.enabled = true;
    const int lights = count(rng);
    for (int i = 0; i < lights; ++i) {
        ffshim::Light& L = l.lights[std::size_t(i)];
        L.enabled = true;
        L.ambient = {unit(rng) * 0.2f, unit(rng) * 0.2f, unit(rng) * 0.2f, 1};
        L.diffuse = {unit(rng), unit(rng), unit(rng), 1};
        L.specular = {unit(rng), unit(rng), unit(rng), 1};
        L.position_eye = {signed_unit(rng) * 3, signed_unit(rng) * 3, signed_unit(rng) * 3, coin(rng) ? 1.0f : 0.0f};
        if (coin(rng)) {
            L.spot_cutoff = 10 + 80 * unit(rng);
            L.spot_exponent = 64 * unit(rng);
            L.spot_direction_eye = {signed_unit(rng), signed_unit(rng), -1};
        }
        if (coin(rng)) {
            L.linear_attenuation = unit(rng);
            L.quadratic_attenuation = unit(rng);
        }
    }
    l.front.specular = {unit(rng), unit(rng), unit(rng), 1};
    l.front.shininess = coin(rng) ? 0.0f : 128 * unit(rng);
    l.back = l.front;
    l.model.local_viewer = coin(rng);
    l.model.two_side = coin(rng);
    l.model.separate_specular = coin(rng);
    l.normalize = coin(rng);
    return vs;
}

} // namespace

TEST_CASE("the generic lighting path gives the same bits as the specialised one for every profile",
          "[shim][light]") {
    const auto [profile, fma] = GENERATE(table<ffshim::Profile, bool>(
        {{ffshim::Profile::llvmpipe, true}, {ffshim::Profile::llvmpipe, false}, {ffshim::Profile::softpipe, false}}));
    CAPTURE(int(profile), fma);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> signed_unit(-1.0f, 1.0f);
    std::size_t compared = 0, equal = 0;
    for (int state = 0; state < 200; ++state) {
        ffshim::VertexState vs = random_state(rng);
        std::vector<ffshim::VertexIn> in(32);
        for (auto& v : in) {
            v.position = {signed_unit(rng), signed_unit(rng), signed_unit(rng), 1};
            v.normal = {signed_unit(rng), signed_unit(rng), 1};
        }
        for (const auto model : {ffshim::SpecularModel::blinn, ffshim::SpecularModel::phong}) {
            vs.specular = model;
            ffshim::VertexStage specialised, generic;
            specialised.configure(vs, {profile, fma});
            generic.configure(vs, {profile, fma}, ffshim::Specialisation::generic);
            std::vector<ffshim::VertexOut> a(in.size()), b(in.size());
            specialised.run(in.data(), a.data(), in.size());
            generic.run(in.data(), b.data(), in.size());
            for (std::size_t i = 0; i < in.size(); ++i) {
                ++compared;
                equal += std::memcmp(&a[i].color, &b[i].color, sizeof a[i].color) == 0;
            }
        }
    }
    CHECK(equal == compared);
}
