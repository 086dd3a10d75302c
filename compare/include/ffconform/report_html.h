// report.html (docs/report.md, "report.html"): one self-contained page over a run's report — the summary, a table
// of cases to sort and filter, and per case the four images side by side with synchronised zoom and pan, a
// ref/test flicker, the knife-edge overlay, a pixel inspector and the blame chart. Plain HTML, CSS and JavaScript
// in one file; no network. The page embeds report.json's document (report_json_document), so both show the same
// figures; the images stay beside it in images/ (referenced relatively) unless embedded (run --html-embed).
#pragma once

#include "ffconform/error.h"
#include "ffconform/image.h"
#include "ffconform/report.h"

#include <string>

namespace ffc {

struct HtmlOptions {
    // Every image and pixels sidecar the report names is read from the report folder (RunReport::out_dir) and
    // embedded (PNGs as data: URIs), so that the page is the one file to copy.
    bool embed = false;
};

// The page's text. With options.embed, an image file that cannot be read is an error naming it.
Result<std::string> report_html_text(const RunReport& report, const HtmlOptions& options = {});
// report_html_text written to `path` through a temporary file and a rename.
Status write_report_html(const RunReport& report, const std::string& path, const HtmlOptions& options = {});

// The pixels sidecar of a case, images/<id>.pixels.js (docs/report.md, "The pixels sidecar"): one JavaScript call,
// ffconformPixels({...}), whose "data" is base64 of little-endian sections listed by name with [offset, bytes]:
// "ref.rgba8" and "test.rgba8" (width*height*4 bytes), "ref.float" and "test.float" (float32 RGBA, where the frame
// has float readback), "ref.coverage" and "test.coverage" (1 byte a pixel, where the frame has coverage) and
// "knife" (1 byte a pixel: 1 on a knife edge, where `mask` is given and of the frame's size). Pixels in GL order:
// row 0 is the bottom row, pixel (x, y) at index y * width + x. A script rather than a binary file because a page
// opened from the file system may load a script beside it but not read a file's bytes (fetch and canvas reads are
// refused for file: URLs).
std::string pixels_sidecar_text(const std::string& case_id, const Image& ref, const Image& test, const Image* mask);

// The knife-edge mask as images/<id>.knife.png shows it: opaque yellow (255, 221, 0) on the mask's pixels
// (red > 0.5 where the mask case drew), transparent elsewhere.
Image knife_mask_image(const Image& mask);

// RFC 4648 base64, with padding.
std::string base64(const std::uint8_t* bytes, std::size_t size);

} // namespace ffc
