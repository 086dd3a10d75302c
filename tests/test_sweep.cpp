// Sweep expansion: case counts, ids, order, path creation and errors.
#include "ffconform/case.h"

#include "ffconform/json.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <vector>

namespace {

std::vector<std::string> ids_of(const std::string& text) {
    auto r = ffc::load_scene_text(text, "s.json");
    if (!r) FAIL(r.error().message);
    std::vector<std::string> ids;
    for (const auto& c : *r) ids.push_back(c.id);
    return ids;
}

std::string error_of(const std::string& text) {
    auto r = ffc::load_scene_text(text, "s.json");
    return r ? std::string("ok") : r.error().message;
}


} // namespace

TEST_CASE("A scene without a sweep is one case named after the scene", "[sweep]") {
    auto r = ffc::load_scene_text(R"({"name": "plain", "size": [32, 16], "tolerance": {"max_lsb": 1, "max_percent": 2.5},
                                      "description": "ignored", "lighting": true})", "s.json");
    REQUIRE(r.ok());
    REQUIRE(r->size() == 1);
    const auto& c = (*r)[0];
    CHECK(c.id == "plain");
    CHECK(c.source == "s.json");
    CHECK(c.width == 32);
    CHECK(c.height == 16);
    CHECK(c.tolerance.max_lsb == 1);
    CHECK(c.tolerance.max_percent == 2.5);
    // Only what the scene states, keys sorted, no description: defaults are not filled in.
    CHECK(c.canonical == R"({"lighting":true,"name":"plain","size":[32,16],"tolerance":{"max_lsb":1,"max_percent":2.5}})");
}

TEST_CASE("A grid sweep gives every combination, last axis fastest", "[sweep]") {
    const std::string text = R"({"name": "spot", "lights": [{"spot_cutoff": 10}], "sweep": {"axes": [
        {"path": "lights[0].spot_cutoff", "name": "cutoff", "values": [15, 30, 45]},
        {"path": "lights[0].spot_exponent", "values": [0, 0.5]}]}})";
    CHECK(ids_of(text) == std::vector<std::string>{
                              "spot/cutoff=15,spot_exponent=0", "spot/cutoff=15,spot_exponent=0.5",
                              "spot/cutoff=30,spot_exponent=0", "spot/cutoff=30,spot_exponent=0.5",
                              "spot/cutoff=45,spot_exponent=0", "spot/cutoff=45,spot_exponent=0.5"});
    auto r = ffc::load_scene_text(text, "s.json");
    REQUIRE(r.ok());
    CHECK((*r)[5].canonical == R"({"lights":[{"spot_cutoff":45,"spot_exponent":0.5}],"name":"spot"})");
}

TEST_CASE("A one_at_a_time sweep varies each axis alone, the others at the base scene's value", "[sweep]") {
    const std::string text = R"({"name": "oat", "lights": [{"spot_cutoff": 10}], "sweep": {"mode": "one_at_a_time", "axes": [
        {"path": "lights[0].spot_cutoff", "name": "cutoff", "values": [15, 30]},
        {"path": "light_model.local_viewer", "values": [true, false]},
        {"path": "clear_color", "values": [[0, 0, 1, 0], [1e-30, 0.5, 1, 1]]}]}})";
    CHECK(ids_of(text) == std::vector<std::string>{"oat/cutoff=15", "oat/cutoff=30", "oat/local_viewer=true",
                                                   "oat/local_viewer=false", "oat/clear_color=0:0:1:0",
                                                   "oat/clear_color=1e-30:0.5:1:1"});
    auto r = ffc::load_scene_text(text, "s.json");
    REQUIRE(r.ok());
    CHECK((*r)[2].canonical == R"({"light_model":{"local_viewer":true},"lights":[{"spot_cutoff":10}],"name":"oat"})");
    CHECK((*r)[4].canonical == R"({"clear_color":[0,0,1,0],"lights":[{"spot_cutoff":10}],"name":"oat"})");
}

TEST_CASE("Swept values print shortest round-trip numbers, strings as is, arrays joined by ':'", "[sweep]") {
    CHECK(ids_of(R"({"name": "v", "sweep": {"axes": [{"path": "shade_model", "values": ["flat", "smooth"]},
                     {"path": "size", "values": [[8, 4]]}, {"path": "tolerance.max_percent", "name": "p", "values": [0.1, 1e-5, 50]}]}})") ==
          std::vector<std::string>{"v/shade_model=flat,size=8:4,p=0.1", "v/shade_model=flat,size=8:4,p=1e-05",
                                   "v/shade_model=flat,size=8:4,p=50", "v/shade_model=smooth,size=8:4,p=0.1",
                                   "v/shade_model=smooth,size=8:4,p=1e-05", "v/shade_model=smooth,size=8:4,p=50"});
}

TEST_CASE("A sweep path creates missing object keys but not array elements", "[sweep]") {
    auto r = ffc::load_scene_text(R"({"name": "c", "sweep": {"axes": [{"path": "material.front.shininess", "values": [5]}]}})",
                                  "s.json");
    REQUIRE(r.ok());
    CHECK((*r)[0].id == "c/shininess=5");
    CHECK((*r)[0].canonical == R"({"material":{"front":{"shininess":5}},"name":"c"})");
    auto sized = ffc::load_scene_text(R"({"size": [8, 8], "sweep": {"axes": [{"path": "size[1]", "values": [7]}]}})", "s.json");
    REQUIRE(sized.ok());
    CHECK((*sized)[0].id == "s/size.1=7");
    CHECK((*sized)[0].height == 7);
}

TEST_CASE("Sweep errors are exact and point at the offending text", "[sweep]") {
    auto [text, expected] = GENERATE(table<std::string, std::string>({
        {R"({"sweep": {"axes": [{"path": "lights[0].spot_cutoff", "values": [10]}]}})",
         "s.json:1:30: error: sweep.axes[0].path: \"lights[0].spot_cutoff\": lights does not exist, so lights[0] cannot be "
         "reached (array elements are not created)"},
        {R"({"lights": [{}], "sweep": {"axes": [{"path": "lights[3].spot_cutoff", "values": [10]}]}})",
         "s.json:1:46: error: sweep.axes[0].path: \"lights[3].spot_cutoff\": lights[3] does not exist; lights has 1 element "
         "(array elements are not created)"},
        {R"({"size": [8, 8], "sweep": {"axes": [{"path": "size.x", "values": [10]}]}})",
         "s.json:1:46: error: sweep.axes[0].path: \"size.x\": size is an array, not an object"},
        {R"({"sweep": {"axes": [{"path": "lights[x]", "values": [10]}]}})",
         "s.json:1:30: error: sweep.axes[0].path: \"lights[x]\" is not a key path; expected names and [index] joined by '.', "
         "like \"lights[0].spot_cutoff\""},
        {R"({"sweep": {"axes": [{"path": "name", "values": ["a"]}]}})",
         "s.json:1:30: error: sweep.axes[0].path: \"name\" cannot be swept; expected a key of the scene"},
        // a bad swept value is reported at the value inside "values"
        {R"({"lights": [{}], "sweep": {"axes": [{"path": "lights[0].spot_cutoff", "values": [30,
                95]}]}})",
         "s.json:2:17: error: lights[0].spot_cutoff: 95 is out of range; expected 0..90 or 180"},
        {R"({"lights": [{}], "sweep": {"axes": [{"path": "lights[0].cutof", "values": [30]}]}})",
         "s.json:1:46: error: lights[0]: unknown key \"cutof\"; expected one of index, ambient, diffuse, specular, position, "
         "spot_direction, spot_exponent, spot_cutoff, constant_attenuation, linear_attenuation, quadratic_attenuation, space"},
        {R"({"sweep": {"axes": [{"path": "lighting", "values": [true, true]}]}})",
         "s.json:1:59: error: sweep.axes[0].values[1]: \"true\" is already values[0] of this axis; expected distinct values"},
        {R"({"sweep": {"axes": [{"path": "lighting", "values": [true]}, {"path": "light_model.lighting", "values": [false]}]}})",
         "s.json:1:70: error: sweep.axes[1]: axis name \"lighting\" is already used by sweep.axes[0]; expected distinct names (add \"name\")"},
        {R"({"sweep": {"axes": [{"path": "description", "values": ["a b"]}]}})",
         "s.json: error: case id \"s/description=a b\" holds ' '; expected only letters, digits and _ . : = , / + -"},
        {R"({"sweep": {"axes": [{"path": "lighting", "values": []}]}})",
         "s.json:1:52: error: sweep.axes[0].values: expected a non-empty array of values, got an empty array"},
        {R"({"sweep": {"axes": [{"path": "lighting", "values": [{}]}]}})",
         "s.json:1:53: error: sweep.axes[0].values[0]: expected a number, string, bool or array of them, got an object "
         "(give the axis \"labels\" to sweep objects)"},
        {R"({"sweep": {"axes": [{"path": "lighting", "values": [true, false], "labels": ["on"]}]}})",
         "s.json:1:77: error: sweep.axes[0].labels: expected an array of 2 strings, one per value"},
        {R"({"sweep": {"axes": [{"path": "lighting", "values": [true], "labels": ["o n"]}]}})",
         "s.json:1:71: error: sweep.axes[0].labels[0]: expected a label of letters, digits, '_', '.' and '-', got \"o n\""},
        {R"({"sweep": {"axes": [{"path": "lighting"}]}})",
         "s.json:1:21: error: sweep.axes[0]: missing key \"values\"; expected a non-empty array of values"},
        {R"({"sweep": {"mode": "random", "axes": []}})",
         "s.json:1:20: error: sweep.mode: unknown value \"random\"; expected one of grid, one_at_a_time, "
         "pairwise"},
        {R"({"sweep": {"mode": 2, "axes": []}})",
         "s.json:1:20: error: sweep.mode: expected a string (one of grid, one_at_a_time, pairwise), got a "
         "number"},
        {R"({"sweep": {"axes": []}})", "s.json:1:20: error: sweep.axes: expected a non-empty array of axes, got an empty array"},
        {R"({"sweep": {"axis": []}})", "s.json:1:12: error: sweep: unknown key \"axis\"; expected one of mode, axes"},
    }));
    CAPTURE(text);
    CHECK(error_of(text) == expected);
}

TEST_CASE("Labels name swept values in case ids, so whole objects can be swept", "[sweep]") {
    auto cases = ffc::load_scene_text(
        R"({"name": "k", "lights": [{}], "sweep": {"axes": [{"path": "lights[0]", "name": "light",
            "values": [{"position": [0, 0, 1, 1]}, {"constant_attenuation": 0}], "labels": ["point", "k0_zero"]}]}})",
        "s.json");
    REQUIRE(cases);
    REQUIRE(cases->size() == 2);
    CHECK((*cases)[0].id == "k/light=point");
    CHECK((*cases)[1].id == "k/light=k0_zero");
    CHECK((*cases)[1].canonical.find("\"constant_attenuation\":0") != std::string::npos);
}

TEST_CASE("A grid of more than 100000 cases is an error before anything is expanded", "[sweep]") {
    std::string values;
    for (int i = 0; i < 100; ++i) values += (i ? "," : "") + std::to_string(i);
    const std::string axis = R"({"path": "clear_color[0]", "name": "A", "values": [)" + values + "]}";
    auto named = [&](const char* n) {
        std::string a = axis;
        a.replace(a.find("\"A\""), 3, std::string("\"") + n + "\"");
        return a;
    };
    // Three axes within the limit expand (100 x 2 x 2 = 400 cases: expanding tens of thousands took 50 s under the
    // sanitizers; the exact limit is the [.slow] test below).
    const std::string text = R"({"clear_color": [0, 0, 0, 0], "sweep": {"axes": [)" + named("a") + "," +
                             R"({"path": "lighting", "values": [true, false]}, {"path": "clear_color[1]", "values": [0, 1]}]}})";
    CHECK(error_of(text) == "ok");
    std::string big = R"({"clear_color": [0, 0, 0, 0], "sweep": {"axes": [)" + named("a") + "," + named("b") + "," + named("c") + "]}}";
    CHECK(error_of(big) == "s.json:1:40: error: sweep: the grid has 1000000 cases (100 x 100 x 100), more than the limit of "
                           "100000; expected fewer axes or values");
}

TEST_CASE("A grid of exactly 100000 cases is expanded", "[sweep][.slow]") {
    std::string values;
    for (int i = 0; i < 1000; ++i) values += (i ? "," : "") + std::to_string(i);
    const std::string text = R"({"clear_color": [0, 0, 0, 0], "sweep": {"axes": [{"path": "clear_color[0]", "name": "r", "values": [)" +
                             values + R"(]}, {"path": "clear_color[1]", "name": "g", "values": [0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35,36,37,38,39,40,41,42,43,44,45,46,47,48,49,50,51,52,53,54,55,56,57,58,59,60,61,62,63,64,65,66,67,68,69,70,71,72,73,74,75,76,77,78,79,80,81,82,83,84,85,86,87,88,89,90,91,92,93,94,95,96,97,98,99]}]}})";
    auto r = ffc::load_scene_text(text, "s.json");
    REQUIRE(r.ok());
    CHECK(r->size() == 100000);
    CHECK(r->back().id == "s/r=999,g=99");
}

namespace {

const std::string kPairwise6 =
    R"({"name": "pw", "lights": [{}], "clear_color": [0, 0, 0, 1], "sweep": {"mode": "pairwise", "axes": [
        {"path": "lighting", "values": [true, false]},
        {"path": "lights[0].spot_cutoff", "name": "cutoff", "values": [15, 30, 45]},
        {"path": "lights[0].spot_exponent", "name": "exponent", "values": [0, 0.5, 2]},
        {"path": "clear_color[0]", "name": "red", "values": [0, 0.25, 0.5, 1]},
        {"path": "light_model.local_viewer", "values": [true, false]},
        {"path": "shade_model", "values": ["flat", "smooth", "phong"]}]}})";

} // namespace

TEST_CASE("A pairwise sweep covers every pair of values of every two axes in few cases", "[sweep]") {
    const std::vector<std::string> names = {"lighting", "cutoff",       "exponent",
                                            "red",      "local_viewer", "shade_model"};
    const std::vector<std::vector<std::string>> values = {{"true", "false"}, {"15", "30", "45"},
                                                          {"0", "0.5", "2"}, {"0", "0.25", "0.5", "1"},
                                                          {"true", "false"}, {"flat", "smooth", "phong"}};
    auto r = ffc::load_scene_text(kPairwise6, "s.json");
    REQUIRE(r.ok());
    // Each case's values, read from what is rendered (the typed scene), as value indices.
    auto typed_value = [](const ffc::scene::Scene& s, size_t axis) -> std::string {
        using ffc::json::number_text;
        switch (axis) {
        case 0: return s.lighting ? "true" : "false";
        case 1: return number_text(s.lights.at(0).spot_cutoff);
        case 2: return number_text(s.lights.at(0).spot_exponent);
        case 3: return number_text(s.clear_color[0]);
        case 4: return s.local_viewer ? "true" : "false";
        default: return std::array{"smooth", "flat", "phong"}[static_cast<size_t>(s.shade_model)];
        }
    };
    std::vector<std::vector<size_t>> rows;
    for (const auto& c : *r) {
        CAPTURE(c.id, c.canonical);
        std::vector<size_t> row;
        std::string id = "pw/";
        for (size_t a = 0; a < names.size(); ++a) {
            const std::string text = typed_value(*c.scene, a);
            auto it = std::find(values[a].begin(), values[a].end(), text);
            REQUIRE(it != values[a].end());
            row.push_back(static_cast<size_t>(it - values[a].begin()));
            id += (a ? "," : "") + names[a] + "=" + text;
        }
        CHECK(c.id == id); // every axis named, in the order of the axes
        rows.push_back(row);
    }
    size_t missing = 0;
    for (size_t a = 0; a < names.size(); ++a)
        for (size_t b = a + 1; b < names.size(); ++b)
            for (size_t va = 0; va < values[a].size(); ++va)
                for (size_t vb = 0; vb < values[b].size(); ++vb)
                    if (std::none_of(rows.begin(), rows.end(), [&](const std::vector<size_t>& row) {
                            return row[a] == va && row[b] == vb;
                        })) {
                        UNSCOPED_INFO("no case has " << names[a] << "=" << values[a][va] << " and "
                                                     << names[b] << "=" << values[b][vb]);
                        ++missing;
                    }
    CHECK(missing == 0);
    // At least 4 x 3 (the two largest axes), at most half as many again; the grid has 864.
    CHECK(r->size() >= 12);
    CHECK(r->size() <= 18);
    // The first case starts from the first pair (lighting=true, cutoff=15); on every other axis all values
    // cover equally many new pairs, so the lowest index wins.
    CHECK(r->front().id == "pw/lighting=true,cutoff=15,exponent=0,red=0,local_viewer=true,shade_model=flat");
}

TEST_CASE("A pairwise sweep gives the same cases in the same order every time", "[sweep]") {
    const std::vector<std::string> first = ids_of(kPairwise6);
    CHECK(first.size() >= 12);
    CHECK(ids_of(kPairwise6) == first);
    auto a = ffc::load_scene_text(kPairwise6, "s.json");
    auto b = ffc::load_scene_text(kPairwise6, "s.json");
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(a->size() == b->size());
    for (size_t i = 0; i < a->size(); ++i)
        CHECK((*a)[i].canonical == (*b)[i].canonical);
}

TEST_CASE("A pairwise sweep of one axis, or of two, is the grid", "[sweep]") {
    auto with_mode = [](const std::string& axes, const std::string& mode) {
        return R"({"name": "g", "lights": [{}], "sweep": {)" + mode + R"("axes": [)" + axes + "]}}";
    };
    const std::string one = R"({"path": "lights[0].spot_cutoff", "name": "cutoff", "values": [15, 30, 45]})";
    const std::string two = one + R"(, {"path": "lights[0]", "name": "light", "labels": ["point", "k0_zero"],
        "values": [{"position": [0, 0, 1, 1]}, {"constant_attenuation": 0}]})";
    for (const std::string& axes : {one, two}) {
        CAPTURE(axes);
        auto grid = ffc::load_scene_text(with_mode(axes, ""), "s.json");
        auto pairwise = ffc::load_scene_text(with_mode(axes, R"("mode": "pairwise", )"), "s.json");
        REQUIRE(grid.ok());
        REQUIRE(pairwise.ok());
        REQUIRE(pairwise->size() == grid->size());
        for (size_t i = 0; i < grid->size(); ++i) {
            CHECK((*pairwise)[i].id == (*grid)[i].id);
            CHECK((*pairwise)[i].canonical == (*grid)[i].canonical);
        }
    }
    CHECK(ids_of(with_mode(two, R"("mode": "pairwise", )")) ==
          std::vector<std::string>{"g/cutoff=15,light=point", "g/cutoff=15,light=k0_zero",
                                   "g/cutoff=30,light=point", "g/cutoff=30,light=k0_zero",
                                   "g/cutoff=45,light=point", "g/cutoff=45,light=k0_zero"});
}

TEST_CASE("A pairwise sweep whose two largest axes exceed 100000 pairs is an error before expansion",
          "[sweep]") {
    auto axis = [](const char* name, int n) {
        std::string values;
        for (int i = 0; i < n; ++i)
            values += (i ? "," : "") + std::to_string(i);
        return R"({"path": "clear_color[)" + std::string(name) + R"(]", "name": "c)" + name +
               R"(", "values": [)" + values + "]}";
    };
    const std::string text = R"({"clear_color": [0, 0, 0, 0], "sweep": {"mode": "pairwise", "axes": [)" +
                             axis("0", 2) + "," + axis("1", 400) + "," + axis("2", 300) + "]}}";
    CHECK(error_of(text) ==
          "s.json:1:40: error: sweep: pairwise needs at least 120000 cases (400 x 300, the two "
          "largest axes), more than the limit of 100000; expected fewer values");
}
