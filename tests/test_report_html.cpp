// report.html (ffconform/report_html.h) without a browser: one file that names every case, reaches for nothing on
// the network, survives a run of no cases and an id that would end a <script> element; the pixels sidecar's bytes;
// --html-embed's data: URIs. tests/browser_report_test.py opens the page in chromium.
#include "ffconform/report_html.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace ffc;
namespace fs = std::filesystem;

namespace {

CaseResult a_case(const std::string& id, CaseStatus status, int max_lsb) {
    CaseResult c;
    c.id = id;
    c.source = "scenes/" + id + ".json";
    c.status = status;
    c.compared = true;
    c.metrics.width = c.metrics.height = 2;
    c.metrics.pixels = 4;
    c.metrics.max_abs_lsb = max_lsb;
    return c;
}

RunReport a_report() {
    RunReport r;
    r.tool_version = "0.2.0";
    r.ref.name = "mesa:llvmpipe";
    r.test.name = "osmesa:/lib/libOSMesa.so.8";
    r.timestamp = "2026-12-17T12:00:00Z";
    r.hostname = "host";
    r.wall_ms = 1234.0;
    r.cases.push_back(a_case("spot/cutoff=45", CaseStatus::fail, 9));
    r.cases.push_back(a_case("attenuation/constant=0.5", CaseStatus::pass, 0));
    r.cases.push_back(a_case("odd</script><!--id", CaseStatus::pass, 0));
    return r;
}

// The JSON document the page embeds (<script type="application/json" id="ffconform-report">).
nlohmann::json embedded_report(const std::string& html) {
    const std::string open = "<script type=\"application/json\" id=\"ffconform-report\">";
    auto at = html.find(open);
    REQUIRE(at != std::string::npos);
    at += open.size();
    auto end = html.find("</script>", at);
    REQUIRE(end != std::string::npos);
    return nlohmann::json::parse(html.substr(at, end - at));
}

std::vector<std::uint8_t> unbase64(const std::string& text) {
    std::vector<std::uint8_t> out;
    unsigned v = 0;
    int bits = 0;
    for (char ch : text) {
        const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char* p = ch ? std::strchr(digits, ch) : nullptr;
        if (!p) continue;
        v = v << 6 | unsigned(p - digits);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(std::uint8_t(v >> bits));
        }
    }
    return out;
}

} // namespace

TEST_CASE("report.html is one page that names every case and references nothing on the network", "[report][html]") {
    const RunReport report = a_report();
    auto html = report_html_text(report);
    REQUIRE(html);
    CHECK(html->rfind("<!DOCTYPE html>", 0) == 0);
    CHECK(html->find("http://") == std::string::npos);
    CHECK(html->find("https://") == std::string::npos);
    // Style and script inline: no element loads a file (the pixels sidecars are loaded by the script on demand).
    CHECK(html->find("<script src") == std::string::npos);
    CHECK(html->find("<link rel=\"stylesheet\"") == std::string::npos);
    // The id holding "</script>" does not end the data element: the document parses and names every case.
    const auto doc = embedded_report(*html);
    REQUIRE(doc["cases"].size() == report.cases.size());
    for (std::size_t i = 0; i < report.cases.size(); ++i) CHECK(doc["cases"][i]["id"] == report.cases[i].id);
    // The summary the page shows is report.json's.
    CHECK(doc == nlohmann::json::parse(report_json_text(report)));
    CHECK(doc["summary"]["failed"] == 1);
}

TEST_CASE("report.html of a run with no cases is still a page with its summary", "[report][html]") {
    RunReport report = a_report();
    report.cases.clear();
    auto html = report_html_text(report);
    REQUIRE(html);
    const auto doc = embedded_report(*html);
    CHECK(doc["cases"].empty());
    CHECK(doc["summary"]["cases"] == 0);
    CHECK(html->find("</html>") != std::string::npos);
}

TEST_CASE("the pixels sidecar holds both frames' bytes and little-endian floats and the knife-edge mask in GL order",
          "[report][html]") {
    Image ref, test, mask;
    for (Image* i : {&ref, &test, &mask}) {
        i->width = 2;
        i->height = 1;
        i->rgba8 = {10, 20, 30, 255, 40, 50, 60, 255};
        i->rgba_float = {0.1f, 0.2f, 0.3f, 1.0f, -0.5f, 2.0f, 0.25f, 1.0f};
        i->coverage = {1, 0};
    }
    test.rgba8[1] = 21;
    test.rgba_float[5] = 3.5f;
    mask.rgba8 = {0, 0, 0, 255, 255, 0, 0, 255};
    mask.coverage = {1, 1};
    const std::string text = pixels_sidecar_text("a/b", ref, test, &mask);
    REQUIRE(text.rfind("ffconformPixels(", 0) == 0);
    const auto doc = nlohmann::json::parse(text.substr(16, text.rfind(')') - 16));
    CHECK(doc["id"] == "a/b");
    CHECK(doc["width"] == 2);
    CHECK(doc["height"] == 1);
    const auto bytes = unbase64(doc["data"]);
    auto section = [&](const char* name) {
        REQUIRE(doc["sections"].contains(name));
        const std::size_t at = doc["sections"][name][0], size = doc["sections"][name][1];
        REQUIRE(at + size <= bytes.size());
        return std::vector<std::uint8_t>(bytes.begin() + long(at), bytes.begin() + long(at + size));
    };
    CHECK(section("ref.rgba8") == ref.rgba8);
    CHECK(section("test.rgba8") == test.rgba8);
    const auto f = section("test.float");
    REQUIRE(f.size() == 32);
    const std::uint32_t bits = std::uint32_t(f[20]) | std::uint32_t(f[21]) << 8 | std::uint32_t(f[22]) << 16 |
                               std::uint32_t(f[23]) << 24; // pixel 1, green
    float green;
    std::memcpy(&green, &bits, 4);
    CHECK(green == 3.5f);
    CHECK(section("ref.coverage") == std::vector<std::uint8_t>{1, 0});
    CHECK(section("knife") == std::vector<std::uint8_t>{0, 1});
    // The knife-edge PNG's image: opaque on the mask, transparent elsewhere.
    const Image shown = knife_mask_image(mask);
    CHECK(shown.rgba8[3] == 0);
    CHECK(shown.rgba8[7] == 255);
}

TEST_CASE("base64 is RFC 4648's", "[report][html]") {
    auto b = [](const char* s) { return base64(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)); };
    CHECK(b("") == "");
    CHECK(b("f") == "Zg==");
    CHECK(b("fo") == "Zm8=");
    CHECK(b("foo") == "Zm9v");
    CHECK(b("foobar") == "Zm9vYmFy");
}

TEST_CASE("with embed the page carries its images as data URIs and its sidecars inline", "[report][html]") {
    const fs::path dir = fs::temp_directory_path() / ("ffconform-html-" + std::to_string(::getpid()));
    fs::create_directories(dir / "images");
    std::ofstream(dir / "images/x.ref.png", std::ios::binary) << "PNGBYTES";
    std::ofstream(dir / "images/x.pixels.js", std::ios::binary) << "ffconformPixels({\"id\":\"x\"});\n";
    RunReport report = a_report();
    report.out_dir = dir.string();
    report.cases[0].images = {{"ref", "images/x.ref.png"}, {"pixels", "images/x.pixels.js"}};
    auto html = report_html_text(report, HtmlOptions{true});
    REQUIRE(html);
    CHECK(html->find("\"images/x.ref.png\":\"data:image/png;base64," + base64(reinterpret_cast<const std::uint8_t*>("PNGBYTES"), 8) + "\"") !=
          std::string::npos);
    CHECK(html->find("<script>ffconformPixels({\"id\":\"x\"});") != std::string::npos);
    // A file the report names that is gone is an error naming it, not a page with a hole.
    fs::remove(dir / "images/x.ref.png");
    auto missing = report_html_text(report, HtmlOptions{true});
    REQUIRE_FALSE(missing);
    CHECK(missing.error().message.find("x.ref.png") != std::string::npos);
    fs::remove_all(dir);
}
