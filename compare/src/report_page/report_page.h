// report.html's style and script (page.css, page.js), compiled in (report_page.cpp.in).
#pragma once

namespace ffc::report_page {
extern const char* const kStyle;
extern const char* const kScript;
} // namespace ffc::report_page
