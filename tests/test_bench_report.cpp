// bench's figure and page (ffconform/bench_report.h): read back as a viewer would place them, from the SVG's
// attributes, with no knowledge of the code's layout.
#include "ffconform/bench_report.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

using ffc::BenchRow;

BenchRow row(const std::string& scene, const std::string& tess, const std::string& shade,
             const std::string& backend, double ms, double rmse) {
    BenchRow r;
    r.scene = scene, r.tessellation = tess, r.shade = shade, r.backend = backend;
    r.first_ms = 2 * ms, r.median_ms = ms, r.min_ms = ms;
    r.rmse = rmse, r.max_lsb = static_cast<int>(rmse * 3);
    return r;
}

// Rows shaped as a default bench's: two scenes, five tessellations, three shade models, seven lanes; time
// grows and error falls with the tessellation, phong is exact at the finest on the first lane.
std::vector<BenchRow> bench_like_rows() {
    const std::vector<std::string> lanes = {"mesa:llvmpipe", "mesa:softpipe", "shim:llvmpipe",
                                            "shim:softpipe", "shim:spec",     "shim:llvmpipe+generic",
                                            "shim:fast"};
    const std::map<std::string, std::vector<std::string>> tessellations = {
        {"sphere", {"6x3", "12x6", "24x12", "48x24", "96x48"}},
        {"plane_spot", {"2x2", "8x8", "24x24", "64x64", "128x128"}}};
    std::vector<BenchRow> rows;
    for (std::size_t l = 0; l < lanes.size(); ++l)
        for (const auto& [scene, tess] : tessellations)
            for (std::size_t t = 0; t < tess.size(); ++t)
                for (const char* shade : {"flat", "smooth", "phong"}) {
                    const double ms = 0.02 * (1 + l) * (1 << (2 * t)) * (shade[0] == 'p' ? 1.5 : 1);
                    double rmse = (shade[0] == 'f'   ? 40.0
                                   : shade[0] == 's' ? 10.0
                                                     : 2.0) /
                                  double(1 << (2 * t));
                    if (shade[0] == 'p' && t == 4) rmse = l == 4 ? 0 : 0.01 * double(l + 1);
                    rows.push_back(row(scene, tess[t], shade, lanes[l], ms, rmse));
                }
    return rows;
}

// An element's attributes: name="value" pairs (the figure quotes every value with ").
std::map<std::string, std::string> attributes(const std::string& tag) {
    std::map<std::string, std::string> out;
    for (std::size_t eq = tag.find("=\""); eq != std::string::npos; eq = tag.find("=\"", eq + 2)) {
        const std::size_t name = tag.rfind(' ', eq) + 1, end = tag.find('"', eq + 2);
        out[tag.substr(name, eq - name)] = tag.substr(eq + 2, end - eq - 2);
        eq = end;
    }
    return out;
}

// Each element `<name ...>` of the document: its attributes' text and what follows the opening tag, up to
// `until`.
struct Element {
    std::string tag, content;
};
std::vector<Element> elements(const std::string& doc, const std::string& name, const std::string& until) {
    std::vector<Element> out;
    for (std::size_t at = doc.find("<" + name + " "); at != std::string::npos;
         at = doc.find("<" + name + " ", at + 1)) {
        const std::size_t close = doc.find('>', at), end = doc.find(until, close);
        out.push_back({doc.substr(at + name.size() + 1, close - at - name.size() - 1),
                       doc.substr(close + 1, end - close - 1)});
    }
    return out;
}

// A <text> element: where it is anchored, its font size and its characters (an entity counts as one).
struct Text {
    double x, y, size;
    std::string anchor, text;
    std::map<std::string, std::string> attrs;
};

std::vector<Text> texts(const std::string& svg) {
    std::vector<Text> out;
    for (const Element& e : elements(svg, "text", "</text>")) {
        auto a = attributes(e.tag);
        std::string text;
        for (std::size_t i = 0; i < e.content.size(); ++i) {
            text += e.content[i];
            if (e.content[i] == '&') i = e.content.find(';', i);
        }
        out.push_back({std::stod(a.at("x")), std::stod(a.at("y")),
                       a.count("font-size") ? std::stod(a["font-size"]) : 12,
                       a.count("text-anchor") ? a["text-anchor"] : "start", text, a});
    }
    return out;
}

// The markers: per tooltip's first part ("backend, scene tessellation shade"), the marker's centre.
struct Marker {
    double x, y;
};
std::map<std::string, Marker> markers(const std::string& svg) {
    std::map<std::string, Marker> out;
    for (const char* shape : {"circle", "rect", "polygon"})
        for (const Element& e : elements(svg, shape, "</title>")) {
            if (e.content.rfind("<title>", 0) != 0) continue; // the legend's, with no tooltip
            auto a = attributes(e.tag);
            Marker m{};
            if (shape[0] == 'c')
                m = {std::stod(a["cx"]), std::stod(a["cy"])};
            else if (shape[0] == 'r')
                m = {std::stod(a["x"]) + std::stod(a["width"]) / 2,
                     std::stod(a["y"]) + std::stod(a["height"]) / 2};
            else { // the diamond's points: top, right, bottom, left
                double x1, y1, x2, y2;
                REQUIRE(std::sscanf(a["points"].c_str(), "%lf,%lf %lf,%lf", &x1, &y1, &x2, &y2) == 4);
                m = {x1, y2};
            }
            const std::size_t ms = e.content.find(" ms median");
            REQUIRE(ms != std::string::npos);
            out[e.content.substr(7, e.content.rfind(": ", ms) - 7)] = m;
        }
    return out;
}

std::vector<std::pair<double, double>> points_of(const std::string& points) {
    std::vector<std::pair<double, double>> out;
    double x, y;
    int n = 0;
    for (const char* p = points.c_str(); std::sscanf(p, " %lf,%lf%n", &x, &y, &n) == 2; p += n)
        out.emplace_back(x, y);
    return out;
}

std::size_t count(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1))
        ++n;
    return n;
}

} // namespace

TEST_CASE("the bench figure's error axis is logarithmic so 1e-6 and 1e-2 lie apart and in order",
          "[bench_report]") {
    const std::string svg =
        ffc::pareto_svg({row("s", "a", "smooth", "b", 1, 1e-6), row("s", "c", "smooth", "b", 2, 1e-2),
                         row("s", "d", "smooth", "b", 3, 1.0)});
    const auto m = markers(svg);
    REQUIRE(m.size() == 3);
    const double y6 = m.at("b, s a smooth").y, y2 = m.at("b, s c smooth").y, y0 = m.at("b, s d smooth").y;
    CAPTURE(y6, y2, y0);
    CHECK(y6 > y2 + 50); // lower on the page: less error
    CHECK(y2 > y0);
    // Four decades take twice the height of two (a linear axis would put 1e-6 and 1e-2 on the same pixel
    // row).
    CHECK_THAT((y6 - y2) / (y2 - y0), Catch::Matchers::WithinAbs(2.0, 0.02));
    // Time is on a log axis too: 1, 2 and 3 ms are spaced as their logarithms.
    const double x1 = m.at("b, s a smooth").x, x2 = m.at("b, s c smooth").x, x3 = m.at("b, s d smooth").x;
    CHECK_THAT((x3 - x2) / (x2 - x1), Catch::Matchers::WithinAbs(std::log(1.5) / std::log(2.0), 0.02));
}

TEST_CASE("an error of exactly 0 is drawn below every other error beside a 0 label", "[bench_report]") {
    const std::string svg =
        ffc::pareto_svg({row("s", "exact", "phong", "b", 1, 0), row("s", "close", "phong", "b", 2, 1e-4),
                         row("s", "far", "phong", "b", 0.5, 30)});
    const auto m = markers(svg);
    REQUIRE(m.size() == 3);
    const double y_zero = m.at("b, s exact phong").y;
    CHECK(y_zero > m.at("b, s close phong").y + 5);
    const auto t = texts(svg);
    const auto zero = std::find_if(t.begin(), t.end(), [&](const Text& x) { return x.text == "0"; });
    REQUIRE(zero != t.end());
    CHECK_THAT(zero->y - zero->size / 3, Catch::Matchers::WithinAbs(y_zero, 4.0));
    CHECK(zero->x < m.at("b, s exact phong").x);
}

TEST_CASE("the bench figure has one panel per scene with the same axes", "[bench_report]") {
    std::vector<BenchRow> rows;
    for (const char* scene : {"sphere", "plane_spot", "torus", "cone"})
        for (const char* backend : {"shim:spec", "shim:fast"})
            rows.push_back(row(scene, "4x4", "smooth", backend, backend[5] == 's' ? 2.0 : 0.3, 1.5));
    const std::string svg = ffc::pareto_svg(rows);
    const auto t = texts(svg);
    std::map<std::string, int> headers; // bold panel titles
    std::map<std::string, int> tick_labels;
    for (const Text& x : t) {
        if (x.attrs.count("font-weight") && x.text != "backend" &&
            x.text.find("ffconform") == std::string::npos && x.text.find("shade model") == std::string::npos)
            ++headers[x.text];
        if (x.anchor == "middle" && (x.text == "0.1" || x.text == "1" || x.text == "10"))
            ++tick_labels[x.text];
    }
    CHECK(headers == std::map<std::string, int>{{"sphere", 1}, {"plane_spot", 1}, {"torus", 1}, {"cone", 1}});
    CHECK(count(svg, "time per frame, ms") == 4);
    // Shared axes: every panel's time axis has the same ticks (0.1 .. 10 ms), each shown once per panel, and
    // a marker of the same time and error sits at the same place within each panel.
    CHECK(tick_labels["0.1"] >= 4);
    CHECK(tick_labels["10"] == 4);
    const auto m = markers(svg);
    REQUIRE(m.size() == 8);
    CHECK(m.at("shim:fast, sphere 4x4 smooth").y == m.at("shim:fast, torus 4x4 smooth").y);
    CHECK(m.at("shim:fast, sphere 4x4 smooth").x - m.at("shim:spec, sphere 4x4 smooth").x ==
          Approx(m.at("shim:fast, cone 4x4 smooth").x - m.at("shim:spec, cone 4x4 smooth").x));
}

TEST_CASE("no text of the bench figure reaches outside its viewBox whatever the names", "[bench_report]") {
    std::vector<BenchRow> rows = bench_like_rows();
    SECTION("a default bench's rows") {}
    SECTION("long backend and scene names and huge and tiny values") {
        rows.push_back(row("a_scene_with_a_name_far_longer_than_any_panel_of_the_figure_is_wide", "1000x1000",
                           "smooth", "shim:llvmpipe+generic+another+long+suffix", 12345.0, 1e-9));
        rows.push_back(row("z", "1x1", "gouraud", "mesa:llvmpipe", 1e-5, 9999.0));
    }
    const std::string svg = ffc::pareto_svg(rows);
    REQUIRE(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
    double w = 0, h = 0, x0 = -1, y0 = -1;
    REQUIRE(std::sscanf(attributes(svg.substr(0, svg.find('>')))["viewBox"].c_str(), "%lf %lf %lf %lf", &x0,
                        &y0, &w, &h) == 4);
    CHECK(x0 == 0);
    CHECK(y0 == 0);
    const auto t = texts(svg);
    REQUIRE(t.size() > 20);
    for (const Text& x : t) {
        // The estimate: 0.6 of the font size per character (wider than the average sans-serif glyph), ascent
        // 0.8 of the font size above the baseline, descent 0.25 below.
        const double width = 0.6 * x.size * double(x.text.size());
        const double left = x.anchor == "start" ? x.x : x.anchor == "middle" ? x.x - width / 2 : x.x - width;
        CAPTURE(x.text, x.x, x.y, x.anchor, w, h);
        CHECK(left >= 0);
        CHECK(left + width <= w);
        CHECK(x.y - 0.8 * x.size >= 0);
        CHECK(x.y + 0.25 * x.size <= h);
    }
    // Every backend is in the legend.
    for (const BenchRow& r : rows)
        CHECK(std::any_of(t.begin(), t.end(), [&](const Text& x) { return x.text == r.backend; }));
}

TEST_CASE("each shade model's Pareto front runs from fast and inaccurate to slow and accurate",
          "[bench_report]") {
    const std::vector<BenchRow> rows = bench_like_rows();
    const std::string svg = ffc::pareto_svg(rows);
    std::set<std::pair<std::string, std::string>> fronts;
    for (const Element& e : elements(svg, "polyline", ">")) {
        auto a = attributes(e.tag);
        REQUIRE(a["class"] == "front");
        CAPTURE(a["data-scene"], a["data-shade"], a["points"]);
        CHECK(fronts.insert({a["data-scene"], a["data-shade"]}).second);
        const auto p = points_of(a["points"]);
        REQUIRE(p.size() >= 2);
        for (std::size_t i = 1; i < p.size(); ++i) {
            CHECK(p[i].first > p[i - 1].first);   // slower
            CHECK(p[i].second > p[i - 1].second); // lower: less error
        }
    }
    CHECK(fronts.size() == 6); // 2 scenes x 3 shade models
}

TEST_CASE("a row is on its front exactly when no row of its scene and shade dominates it", "[bench_report]") {
    std::vector<BenchRow> rows;
    // A deterministic scatter with ties in time and in error, over two scenes and two shade models.
    unsigned seed = 12345;
    auto next = [&] { return seed = seed * 1103515245u + 12345u, (seed >> 16) % 20; };
    for (int i = 0; i < 200; ++i)
        rows.push_back(row(i % 2 ? "a" : "b", std::to_string(i), i % 3 ? "flat" : "phong", "x",
                           0.1 * (1 + next()), 0.5 * next()));
    const std::vector<bool> front = ffc::on_pareto_front(rows);
    REQUIRE(front.size() == rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        bool dominated = false;
        for (std::size_t j = 0; j < rows.size(); ++j) {
            if (j == i || rows[j].scene != rows[i].scene || rows[j].shade != rows[i].shade) continue;
            const bool no_worse = rows[j].median_ms <= rows[i].median_ms && rows[j].rmse <= rows[i].rmse;
            const bool better = rows[j].median_ms < rows[i].median_ms || rows[j].rmse < rows[i].rmse;
            // an identical row counts once: the first of them
            dominated |= no_worse && (better || j < i);
        }
        CAPTURE(i, rows[i].median_ms, rows[i].rmse);
        CHECK(front[i] == !dominated);
    }
}

TEST_CASE("bench.html is one self-contained page with the figure and a table row per bench row",
          "[bench_report]") {
    const std::vector<BenchRow> rows = bench_like_rows();
    const std::string html = ffc::bench_html(rows, {24, 3, "shim:spec, phong"});
    CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
    // Nothing is fetched: no address, no script, stylesheet or image file.
    CHECK(html.find("http://") == std::string::npos);
    CHECK(html.find("https://") == std::string::npos);
    CHECK(html.find("<script") == std::string::npos);
    CHECK(html.find("<link") == std::string::npos);
    CHECK(html.find("src=") == std::string::npos);
    CHECK(html.find("url(") == std::string::npos);
    CHECK(count(html, "<svg") == 1);
    CHECK(count(html, "</svg>") == 1);
    CHECK(html.find("<svg id=\"pareto\"") != std::string::npos);
    const auto tbody = html.substr(html.find("<tbody>"), html.find("</tbody>") - html.find("<tbody>"));
    CHECK(count(tbody, "<tr") == rows.size());
    // The rows in order, each with its configuration and numbers as bench.csv writes them.
    const std::size_t first = tbody.find("<tr"), second = tbody.find("<tr", first + 1);
    const std::string line = tbody.substr(first, second - first);
    CHECK(line.find("<td>mesa:llvmpipe</td>") != std::string::npos);
    CHECK(line.find("<td>plane_spot</td><td>2x2</td><td>flat</td>") != std::string::npos);
    CHECK(line.find(">0.0200<") != std::string::npos);
    CHECK(line.find(">40.0000<") != std::string::npos);
    CHECK(html.find("24&times;24 pixels, 3 timed frames") != std::string::npos);
    // As many header cells as bench.csv has columns, plus whether the row is on its front.
    const std::string csv = ffc::bench_csv(rows);
    const std::string header = csv.substr(0, csv.find('\n'));
    const auto thead = html.substr(html.find("<thead>"), html.find("</thead>") - html.find("<thead>"));
    CHECK(count(thead, "<th>") == std::size_t(std::count(header.begin(), header.end(), ',')) + 2);
    CHECK(std::size_t(std::count(csv.begin(), csv.end(), '\n')) == rows.size() + 1);
}

TEST_CASE("names with markup characters are escaped in the figure and the page", "[bench_report]") {
    const std::vector<BenchRow> rows = {row("a<b>&c", "1x1", "flat", "x\"y", 1, 1)};
    const std::string svg = ffc::pareto_svg(rows), html = ffc::bench_html(rows, {8, 1, "t"});
    CHECK(svg.find("a<b>") == std::string::npos);
    CHECK(svg.find("a&lt;b&gt;&amp;c") != std::string::npos);
    CHECK(html.find("<td>a&lt;b&gt;&amp;c</td>") != std::string::npos);
    CHECK(html.find("<td>x&quot;y</td>") != std::string::npos);
}
