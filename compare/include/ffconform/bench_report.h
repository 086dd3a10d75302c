// `ffconform bench`'s results as people and programs read them: bench.csv, pareto.svg (error against time,
// one panel per scene) and bench.html (the figure beside the table). Text out of plain rows, nothing written
// here: the bench (app/bench.cpp) measures and writes the files (docs/reference.md, "bench", says what each
// shows).
#pragma once

#include <string>
#include <vector>

namespace ffc {

// One configuration (scene x tessellation x shade model) on one backend.
struct BenchRow {
    std::string scene, tessellation, shade, backend; // shade: "flat", "smooth" or "phong"
    // min_ms: the fastest repeat (interference only adds time)
    double first_ms = 0, median_ms = 0, min_ms = 0;
    int max_lsb = 0;                     // against the truth, 8-bit RGB
    double rmse = 0, percent_over_1 = 0; // RMSE in LSB; % of covered pixels more than 1 LSB off
};

// bench.csv: a header line, then a line per row in the given order.
std::string bench_csv(const std::vector<BenchRow>& rows);

// Per row, whether it is on the Pareto front of its scene and shade model: among that scene's rows of that
// shade (every backend and tessellation), no row is faster (median_ms) with at most its error (rmse), and of
// rows with the same time and error only the first counts. Along a front, error falls strictly as time grows.
std::vector<bool> on_pareto_front(const std::vector<BenchRow>& rows);

// pareto.svg: a panel per scene (in the order the rows name them) with shared axes: median time per frame
// across (log), RMSE against the truth up (log, by decades; an RMSE of exactly 0 in a band of its own below
// the axis). A marker per row, its colour the backend, its shape the shade model, labelled with its
// tessellation where the label fits without covering another; a line per shade model joins its front. The
// legend is beside the panels; the document's size is computed from its content, so no text falls outside it.
std::string pareto_svg(const std::vector<BenchRow>& rows);

// What bench.html says about the run besides its rows.
struct BenchPage {
    int size = 0;      // image width and height, pixels
    int repeat = 0;    // timed frames per configuration
    std::string truth; // what the error is measured against
};

// bench.html: one self-contained page (inline CSS and SVG, no script, nothing fetched): the run's parameters,
// pareto_svg's figure, and a table of the rows with bench.csv's columns and whether the row is on its front.
std::string bench_html(const std::vector<BenchRow>& rows, const BenchPage& page);

} // namespace ffc
