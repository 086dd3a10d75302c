// The generic lighting path (one program for every light, flags tested per vertex) gives the same bits as
// the specialised one: specialising is a speed-up only, never a change of arithmetic. Every state is also run
// with the Phong reflection model (specular_model "phong").
#include "ffshim/vertex_stage.h"
#include "shim_light/random_state.h"

#include <catch2/catch.hpp>

#include <cstring>

TEST_CASE("the generic lighting path gives the same bits as the specialised one for every profile",
          "[shim][light]") {
    const auto [profile, fma] = GENERATE(table<ffshim::Profile, bool>(
        {{ffshim::Profile::llvmpipe, true}, {ffshim::Profile::llvmpipe, false}, {ffshim::Profile::softpipe, false}}));
    CAPTURE(int(profile), fma);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> signed_unit(-1.0f, 1.0f);
    std::size_t compared = 0, equal = 0;
    for (int state = 0; state < 200; ++state) {
        ffshim::VertexState vs = ffshim_test::random_state(rng);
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
