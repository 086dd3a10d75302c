// bench.csv, pareto.svg and bench.html out of the bench's rows (ffconform/bench_report.h).
#include "ffconform/bench_report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <string_view>

namespace ffc {

namespace {

// printf into a std::string of any length: the SVG is text with many numbers in it.
__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
    va_list args, again;
    va_start(args, fmt);
    va_copy(again, args);
    const int n = std::vsnprintf(nullptr, 0, fmt, args);
    va_end(args);
    std::string s(static_cast<std::size_t>(std::max(n, 0)), '\0');
    std::vsnprintf(s.data(), s.size() + 1, fmt, again);
    va_end(again);
    return s;
}

// Text for XML and HTML, inside elements and quoted attributes.
std::string escape(std::string_view s) {
    std::string out;
    for (const char c : s) {
        if (c == '&')
            out += "&amp;";
        else if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '"')
            out += "&quot;";
        else
            out += c;
    }
    return out;
}

// The width a line of sans-serif text takes, estimated from its length: 0.6 of the font size per character is
// more than the average glyph of the common sans-serif faces (about 0.5 em), so the estimate errs wide.
double text_width(std::string_view s, double font_size) {
    return 0.6 * font_size * static_cast<double>(s.size());
}

// The distinct values of a field in the order the rows first name them.
template <class Field> std::vector<std::string> distinct(const std::vector<BenchRow>& rows, Field field) {
    std::vector<std::string> out;
    for (const BenchRow& r : rows)
        if (std::find(out.begin(), out.end(), r.*field) == out.end()) out.push_back(r.*field);
    return out;
}

// An axis box, in SVG user units.
struct Box {
    double x0, y0, x1, y1;
    bool overlaps(const Box& b) const { return x0 < b.x1 && b.x0 < x1 && y0 < b.y1 && b.y0 < y1; }
    bool inside(const Box& b) const { return x0 >= b.x0 && x1 <= b.x1 && y0 >= b.y0 && y1 <= b.y1; }
};

// A line of text and the box it takes: from 0.8 of the font size above the baseline to 0.25 below
// (descenders).
struct Label {
    double x, y, size;
    const char* anchor; // "start", "middle" or "end"
    std::string text;
    std::string attributes = {}; // more of the element's attributes, each after a space
    Box box() const {
        const double w = text_width(text, size);
        const double x0 = anchor[0] == 's' ? x : anchor[0] == 'm' ? x - w / 2 : x - w;
        return {x0, y - 0.8 * size, x0 + w, y + 0.25 * size};
    }
    std::string svg() const {
        return format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"%g\" text-anchor=\"%s\"%s>%s</text>\n", x, y,
                      size, anchor, attributes.c_str(), escape(text).c_str());
    }
};

// The scales every panel shares, relative to a panel's plot area: time across, log10 ms from t0 to t1 over
// `width`; error up, log10 LSB from e0 to e1 over `height`, and below that, past a gap, the band of RMSE 0 (a
// log axis has no 0; an exact match is the best a backend can do, so it must show).
struct Scales {
    double t0 = 0, t1 = 1, e0 = -1, e1 = 0;
    static constexpr double width = 300, height = 230, gap = 10, band = 18;
    static constexpr double full_height = height + gap + band; // the plot area with the 0 band
    static constexpr double min_ms = 1e-3;
    double x(double ms) const { return (std::log10(std::max(ms, min_ms)) - t0) / (t1 - t0) * width; }
    double y(double rmse) const {
        if (!(rmse > 0)) return height + gap + band / 2;
        const double e = std::clamp(std::log10(rmse), e0, e1);
        return height - (e - e0) / (e1 - e0) * height;
    }
};

// Both axes to whole decades around the rows' times and non-zero errors (at least one decade each; an error
// axis of at most 12 decades, which holds any RMSE of an 8-bit image that is not 0).
Scales scales_of(const std::vector<BenchRow>& rows) {
    double tmin = 1e300, tmax = 0, emin = 1e300, emax = 0;
    for (const BenchRow& r : rows) {
        tmin = std::min(tmin, std::max(r.median_ms, Scales::min_ms));
        tmax = std::max(tmax, std::max(r.median_ms, Scales::min_ms));
        if (r.rmse > 0) emin = std::min(emin, r.rmse), emax = std::max(emax, r.rmse);
    }
    Scales s;
    if (tmax > 0) {
        s.t0 = std::floor(std::log10(tmin));
        s.t1 = std::max(std::ceil(std::log10(tmax)), s.t0 + 1);
    }
    if (emax > 0) {
        s.e1 = std::ceil(std::log10(emax));
        s.e0 = std::clamp(std::floor(std::log10(emin)), s.e1 - 12, s.e1 - 1);
    }
    return s;
}

// A tick's label: 0.001 .. 1000 as decimals, other decades as 1e-5.
std::string tick_text(double value) {
    const double l = std::log10(value);
    return l >= -3.5 && l <= 3.5 ? format("%g", value) : format("1e%d", static_cast<int>(std::lround(l)));
}

// The marker of a shade model: square flat, circle smooth, diamond phong, triangle any other.
std::string marker(const std::string& shade, double x, double y, const std::string& fill) {
    if (shade == "flat")
        return format("<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"%s\"", x - 3.5, y - 3.5,
                      fill.c_str());
    if (shade == "smooth")
        return format("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"%s\"", x, y, fill.c_str());
    if (shade == "phong")
        return format("<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\"", x, y - 5,
                      x + 5, y, x, y + 5, x - 5, y, fill.c_str());
    return format("<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\"", x, y - 5, x + 5, y + 4,
                  x - 5, y + 4, fill.c_str());
}
constexpr double kMarkerRadius = 5;

// A front's line: dotted flat, dashed smooth, solid phong (and others), so the fronts differ without colour,
// which tells the backend.
const char* front_dash(const std::string& shade) {
    return shade == "flat" ? "1.5 3" : shade == "smooth" ? "6 3" : shade == "phong" ? "none" : "8 2 2 2";
}

const char* const kColours[] = {"#d62728", "#ff7f0e", "#1f77b4", "#2ca02c",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};
std::string colour(std::size_t k) {
    return kColours[k % (sizeof kColours / sizeof kColours[0])];
}

// The parts of the figure in document order, and the extent of everything in it.
struct Figure {
    std::string body;
    double right = 0, bottom = 0;
    void add(const Label& l) {
        body += l.svg();
        const Box b = l.box();
        right = std::max(right, b.x1), bottom = std::max(bottom, b.y1);
    }
};

constexpr double kMargin = 12, kTickSize = 11, kLabelSize = 9, kPanelGap = 44;

// One scene's panel with its plot area's top left at (left, top): the 0 band, grid, ticks, fronts, markers
// and their labels. `tick_labels_y`: the error ticks' labels (the first panel of each line of panels).
void draw_panel(Figure& fig, const std::vector<BenchRow>& rows, const std::vector<bool>& front,
                const std::string& scene, const Scales& s, const std::vector<std::string>& backends,
                const std::vector<std::string>& shades, double left, double top, bool tick_labels_y) {
    const Box area{left, top, left + Scales::width, top + Scales::full_height};
    // The scene's name centred above, or from the left edge where it is wider than the panel.
    const bool fits = text_width(scene, 13) <= Scales::width;
    fig.add({fits ? left + Scales::width / 2 : left, top - 8, 13, fits ? "middle" : "start", scene,
             " font-weight=\"bold\""});
    fig.body +=
        format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#999\"/>\n",
               left, top, Scales::width, Scales::height);
    fig.body +=
        format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%g\" height=\"%g\" fill=\"#f2f2f2\" stroke=\"#999\"/>\n",
               left, top + Scales::height + Scales::gap, Scales::width, Scales::band);
    // Error: a grid line and label per decade, and the 0 band's label.
    for (double e = s.e0; e <= s.e1 + 1e-9; ++e) {
        const double y = top + s.y(std::pow(10.0, e));
        fig.body += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#e0e0e0\"/>\n",
                           left, y, left + Scales::width, y);
        if (tick_labels_y) fig.add({left - 5, y + 4, kTickSize, "end", tick_text(std::pow(10.0, e))});
    }
    if (tick_labels_y) fig.add({left - 5, top + s.y(0) + 4, kTickSize, "end", "0"});
    // Time: a grid line per decade (labelled) and at 2 and 5 times it (labelled where the axis spans few
    // decades).
    const bool label_minor = s.t1 - s.t0 <= 2;
    for (double t = s.t0; t <= s.t1 + 1e-9; ++t)
        for (const double m : {1.0, 2.0, 5.0}) {
            const double ms = m * std::pow(10.0, t);
            if (std::log10(ms) > s.t1 + 1e-9) break;
            const double x = left + s.x(ms);
            fig.body += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n", x,
                               top, x, top + Scales::height, m == 1 ? "#e0e0e0" : "#f0f0f0");
            if (m == 1 || label_minor) fig.add({x, area.y1 + 15, kTickSize, "middle", tick_text(ms)});
        }
    fig.add({left + Scales::width / 2, area.y1 + 32, kTickSize, "middle",
             "time per frame, ms (median, log scale)"});

    // The fronts under the markers: per shade model, its front's rows from fast to slow.
    for (const std::string& shade : shades) {
        std::vector<const BenchRow*> points;
        for (std::size_t i = 0; i < rows.size(); ++i)
            if (front[i] && rows[i].scene == scene && rows[i].shade == shade) points.push_back(&rows[i]);
        std::sort(points.begin(), points.end(),
                  [](const BenchRow* a, const BenchRow* b) { return a->median_ms < b->median_ms; });
        std::string line;
        for (const BenchRow* r : points)
            line += format("%.1f,%.1f ", left + s.x(r->median_ms), top + s.y(r->rmse));
        if (!points.empty())
            fig.body +=
                format("<polyline class=\"front\" data-scene=\"%s\" data-shade=\"%s\" fill=\"none\" "
                       "stroke=\"#333\" stroke-width=\"1.3\" stroke-dasharray=\"%s\" points=\"%s\"/>\n",
                       escape(scene).c_str(), escape(shade).c_str(), front_dash(shade), line.c_str());
    }
    // The markers, each with its numbers as the tooltip.
    std::vector<std::size_t> mine;
    std::vector<Box> taken;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const BenchRow& r = rows[i];
        if (r.scene != scene) continue;
        mine.push_back(i);
        const double x = left + s.x(r.median_ms), y = top + s.y(r.rmse);
        const std::size_t k = std::find(backends.begin(), backends.end(), r.backend) - backends.begin();
        fig.body +=
            marker(r.shade, x, y, colour(k)) +
            format(" fill-opacity=\"0.85\"><title>%s, %s %s %s: %.3f ms median, RMSE %.3f LSB, max %d "
                   "LSB%s</title></%s>\n",
                   escape(r.backend).c_str(), escape(r.scene).c_str(), escape(r.tessellation).c_str(),
                   escape(r.shade).c_str(), r.median_ms, r.rmse, r.max_lsb, front[i] ? ", on the front" : "",
                   r.shade == "flat"     ? "rect"
                   : r.shade == "smooth" ? "circle"
                                         : "polygon");
        taken.push_back({x - kMarkerRadius, y - kMarkerRadius, x + kMarkerRadius, y + kMarkerRadius});
    }
    // The tessellation beside each marker where it fits inside the plot area and covers no marker or label:
    // the front's markers first, the others as room is left (every marker's tooltip names it).
    std::stable_sort(mine.begin(), mine.end(),
                     [&](std::size_t a, std::size_t b) { return front[a] > front[b]; });
    for (const std::size_t i : mine) {
        const double x = left + s.x(rows[i].median_ms), y = top + s.y(rows[i].rmse);
        const Label candidates[] = {
            {x + 7, y + 3, kLabelSize, "start", rows[i].tessellation, " fill=\"#444\""},
            {x - 7, y + 3, kLabelSize, "end", rows[i].tessellation, " fill=\"#444\""},
            {x, y - 7, kLabelSize, "middle", rows[i].tessellation, " fill=\"#444\""},
            {x, y + 13, kLabelSize, "middle", rows[i].tessellation, " fill=\"#444\""}};
        for (const Label& l : candidates) {
            const Box b = l.box();
            if (!b.inside(area) ||
                std::any_of(taken.begin(), taken.end(), [&](const Box& t) { return t.overlaps(b); }))
                continue;
            fig.add(l);
            taken.push_back(b);
            break;
        }
    }
}

// The legend at (x, y), its first baseline: backends by colour, shade models by marker and front line, and
// what the labels are.
void draw_legend(Figure& fig, double x, double y, const std::vector<std::string>& backends,
                 const std::vector<std::string>& shades) {
    constexpr double kLine = 18;
    fig.add({x, y, 12, "start", "backend", " font-weight=\"bold\""});
    for (std::size_t k = 0; k < backends.size(); ++k) {
        y += kLine;
        fig.body += format("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/>\n", x + 6, y - 4,
                           colour(k).c_str());
        fig.add({x + 18, y, 12, "start", backends[k]});
    }
    y += kLine * 1.6;
    fig.add({x, y, 12, "start", "shade model: marker, front", " font-weight=\"bold\""});
    for (const std::string& shade : shades) {
        y += kLine;
        fig.body += marker(shade, x + 6, y - 4, "#666") + "/>\n";
        fig.body += format(
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\" stroke-width=\"1.3\" "
            "stroke-dasharray=\"%s\"/>\n",
            x + 16, y - 4, x + 44, y - 4, front_dash(shade));
        fig.add({x + 50, y, 12, "start", shade});
    }
    y += kLine * 1.6;
    for (const char* note : {"labels: tessellation", "front: per scene and shade,",
                             "no point of that shade is", "both faster and more accurate"}) {
        fig.add({x, y, 11, "start", note, " fill=\"#444\""});
        y += kLine * 0.85;
    }
}

// The figure; `standalone`: an SVG file of its own (with its namespace), else for inline use in HTML, where
// the parser gives <svg> its namespace.
std::string svg_document(const std::vector<BenchRow>& rows, bool standalone) {
    const std::vector<std::string> scenes = distinct(rows, &BenchRow::scene);
    const std::vector<std::string> backends = distinct(rows, &BenchRow::backend);
    const std::vector<std::string> shades = distinct(rows, &BenchRow::shade);
    const std::vector<bool> front = on_pareto_front(rows);
    const Scales s = scales_of(rows);

    Figure fig;
    fig.add({kMargin, kMargin + 14, 15, "start", "ffconform bench: error against the truth vs time per frame",
             " font-weight=\"bold\""});
    fig.add(
        {kMargin, kMargin + 32, 11, "start",
         "error: RMSE in LSB, log scale (decades); an RMSE of exactly 0 in the grey band below each panel"});
    // The error ticks' labels set the panels' left edge.
    double tick_width = text_width("0", kTickSize);
    for (double e = s.e0; e <= s.e1 + 1e-9; ++e)
        tick_width = std::max(tick_width, text_width(tick_text(std::pow(10.0, e)), kTickSize));
    const double left0 = kMargin + tick_width + 8, top0 = kMargin + 32 + 36;
    const std::size_t columns = std::min<std::size_t>(std::max<std::size_t>(scenes.size(), 1), 3);
    const double column_step = Scales::width + kPanelGap, row_step = Scales::full_height + 90;
    for (std::size_t p = 0; p < scenes.size(); ++p)
        draw_panel(fig, rows, front, scenes[p], s, backends, shades, left0 + column_step * (p % columns),
                   top0 + row_step * (p / columns), p % columns == 0);
    draw_legend(fig, left0 + column_step * columns - kPanelGap + 24, top0, backends, shades);

    const double w = std::ceil(fig.right + kMargin), h = std::ceil(fig.bottom + kMargin);
    return format("<svg%s width=\"%g\" height=\"%g\" viewBox=\"0 0 %g %g\" font-family=\"sans-serif\" "
                  "font-size=\"12\">\n<rect width=\"%g\" height=\"%g\" fill=\"white\"/>\n",
                  standalone ? " xmlns=\"http://www.w3.org/2000/svg\"" : " id=\"pareto\"", w, h, w, h, w, h) +
           fig.body + "</svg>\n";
}

} // namespace

std::string bench_csv(const std::vector<BenchRow>& rows) {
    std::string csv =
        "scene,tessellation,shade,backend,first_ms,median_ms,min_ms,max_lsb,rmse_lsb,percent_over_1_lsb\n";
    for (const BenchRow& r : rows)
        csv += format("%s,%s,%s,%s,%.4f,%.4f,%.4f,%d,%.4f,%.4f\n", r.scene.c_str(), r.tessellation.c_str(),
                      r.shade.c_str(), r.backend.c_str(), r.first_ms, r.median_ms, r.min_ms, r.max_lsb,
                      r.rmse, r.percent_over_1);
    return csv;
}

std::vector<bool> on_pareto_front(const std::vector<BenchRow>& rows) {
    std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> groups; // by scene and shade
    for (std::size_t i = 0; i < rows.size(); ++i)
        groups[{rows[i].scene, rows[i].shade}].push_back(i);
    std::vector<bool> front(rows.size(), false);
    for (auto& [key, members] : groups) {
        // Fast to slow, and of equal times the more accurate first: each row that beats the best error so far
        // is not dominated.
        std::stable_sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
            return rows[a].median_ms != rows[b].median_ms ? rows[a].median_ms < rows[b].median_ms
                                                          : rows[a].rmse < rows[b].rmse;
        });
        double best = HUGE_VAL;
        for (const std::size_t i : members)
            if (rows[i].rmse < best) best = rows[i].rmse, front[i] = true;
    }
    return front;
}

std::string pareto_svg(const std::vector<BenchRow>& rows) {
    return svg_document(rows, true);
}

std::string bench_html(const std::vector<BenchRow>& rows, const BenchPage& page) {
    const std::vector<bool> front = on_pareto_front(rows);
    std::string h = R"(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>ffconform bench</title>
<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; }
figure { margin: 1em 0; overflow-x: auto; }
figure svg { max-width: 100%; height: auto; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { padding: 0.15em 0.6em; border-bottom: 1px solid #ddd; }
th { text-align: left; background: #f2f2f2; position: sticky; top: 0; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
tr.front td { font-weight: bold; }
</style>
</head>
<body>
<h1>ffconform bench</h1>
)";
    h += format("<p>Time per frame and error against the truth (%s) per scene, tessellation, shade model and "
                "backend: %zu rows; images %d&times;%d pixels, %d timed frame%s per configuration. The same "
                "rows are in bench.csv and bench.json; the figure is pareto.svg. Bold rows are on the Pareto "
                "front of their scene and shade model.</p>\n",
                escape(page.truth).c_str(), rows.size(), page.size, page.size, page.repeat,
                page.repeat == 1 ? "" : "s");
    h += "<figure>\n" + svg_document(rows, false) + "</figure>\n";
    h += "<table id=\"rows\">\n<thead><tr><th>scene</th><th>tessellation</th><th>shade</th><th>backend</th>"
         "<th>first ms</th><th>median ms</th><th>min ms</th><th>max LSB</th><th>RMSE LSB</th>"
         "<th>% &gt;1 LSB</th><th>front</th></tr></thead>\n<tbody>\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const BenchRow& r = rows[i];
        h += format(
            "<tr%s><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td class=\"n\">%.4f</td><td class=\"n\">%.4f"
            "</td><td class=\"n\">%.4f</td><td class=\"n\">%d</td><td class=\"n\">%.4f</td><td "
            "class=\"n\">%.4f"
            "</td><td>%s</td></tr>\n",
            front[i] ? " class=\"front\"" : "", escape(r.scene).c_str(), escape(r.tessellation).c_str(),
            escape(r.shade).c_str(), escape(r.backend).c_str(), r.first_ms, r.median_ms, r.min_ms, r.max_lsb,
            r.rmse, r.percent_over_1, front[i] ? "yes" : "");
    }
    return h + "</tbody>\n</table>\n</body>\n</html>\n";
}

} // namespace ffc
