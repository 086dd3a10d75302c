#include "run.h"

#include "cache.h"
#include "worker.h"

#include "ffconform/image_io.h"
#include "ffconform/knife_edge.h"
#include "ffconform/report.h"

#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;

namespace ffc {

#ifndef FFCONFORM_VERSION
#define FFCONFORM_VERSION "0"
#endif

namespace {

constexpr const char* kManifestName = ".ffconform-out"; // lists every file ffconform wrote in a report folder

std::uint64_t fnv1a(const std::string& text) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    return h;
}

void print_error(const std::string& message) { std::fprintf(stderr, "ffconform: %s\n", message.c_str()); }

// Scene files of a folder, recursively, sorted by path so runs are reproducible.
std::vector<std::string> scene_files_in(const fs::path& folder) {
    std::vector<std::string> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
        if (it->is_regular_file() && it->path().extension() == ".json") files.push_back(it->path().string());
    std::sort(files.begin(), files.end());
    return files;
}

Result<std::vector<std::string>> resolve_input(const std::string& input) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
        auto files = scene_files_in(input);
        if (files.empty()) return Error{input + ": error: the folder holds no scene files (*.json)"};
        return files;
    }
    if (fs::exists(input, ec)) return std::vector<std::string>{input};
    // Not a path: a built-in suite?
    if (input.find('/') == std::string::npos) {
        fs::path suite_folder = fs::path(suites_dir()) / input;
        if (fs::is_directory(suite_folder, ec)) return scene_files_in(suite_folder);
        fs::path suite_file = fs::path(suites_dir()) / (input + ".json");
        if (fs::exists(suite_file, ec)) return std::vector<std::string>{suite_file.string()};
    }
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(suites_dir(), ec)) names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    std::string builtins;
    for (const auto& name : names) builtins += (builtins.empty() ? "" : ", ") + name;
    return Error{input + ": error: no such scene file, folder or built-in suite; built-in suites: " +
                 (builtins.empty() ? "(none found in " + suites_dir() + ")" : builtins)};
}

// The report folder: created if missing; refused if it holds files ffconform did not write.
struct OutputFolder {
    fs::path root;
    std::set<std::string> written; // relative paths, for the manifest

    Status open(const std::string& path) {
        root = path;
        std::error_code ec;
        if (fs::exists(root, ec) && !fs::is_directory(root, ec))
            return Error{"--out " + path + ": error: exists and is not a folder; expected a new or empty folder, "
                         "or one an earlier ffconform run wrote"};
        std::set<std::string> ours;
        if (std::ifstream manifest(root / kManifestName); manifest)
            for (std::string line; std::getline(manifest, line);)
                if (!line.empty()) ours.insert(line);
        if (fs::is_directory(root, ec)) {
            for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
                 it.increment(ec)) {
                if (it->is_directory()) continue;
                std::string rel = fs::relative(it->path(), root, ec).string();
                if (rel == kManifestName || ours.count(rel)) continue;
                return Error{"--out " + path + ": error: the folder holds \"" + rel +
                             "\", which ffconform did not write; choose a new or empty folder (nothing was changed)"};
            }
            // Everything there is ours from an earlier run: clear it, so no stale image outlives its case.
            for (const auto& rel : ours) fs::remove(root / rel, ec);
            remove_empty_folders(root / "images");
        }
        fs::create_directories(root, ec);
        if (ec) return Error{"--out " + path + ": error: cannot create the folder: " + ec.message()};
        return save_manifest();
    }
    static void remove_empty_folders(const fs::path& folder) {
        std::error_code ec;
        if (!fs::is_directory(folder, ec)) return;
        for (const auto& entry : fs::directory_iterator(folder, ec))
            if (entry.is_directory()) remove_empty_folders(entry.path());
        if (fs::is_empty(folder, ec)) fs::remove(folder, ec);
    }
    // Records a file before it is written, so a run cut short still leaves a truthful manifest.
    Status claim(const std::string& rel) {
        written.insert(rel);
        std::error_code ec;
        fs::create_directories((root / rel).parent_path(), ec);
        return save_manifest();
    }
    Status save_manifest() {
        std::string text;
        for (const auto& rel : written) text += rel + "\n";
        return write_file_atomically((root / kManifestName).string(), text);
    }
};

struct Progress {
    bool tty = false;
    bool quiet = false;
    std::size_t total = 0, done = 0;
    std::mutex mutex;

    void report(const CaseReport& c) {
        std::lock_guard lock(mutex);
        ++done;
        std::string line = describe_case(c);
        if (tty) {
            // ninja-style: failures stay on screen, the status line is redrawn in place.
            if (c.status != CaseStatus::pass) std::fprintf(stdout, "\r\033[K%s\n", line.c_str());
            std::fprintf(stdout, "\r\033[K[%zu/%zu] %s", done, total, c.id.c_str());
            if (done == total) std::fprintf(stdout, "\r\033[K");
            std::fflush(stdout);
        } else if (!quiet || c.status != CaseStatus::pass) {
            std::fprintf(stdout, "[%zu/%zu] %s\n", done, total, line.c_str());
            std::fflush(stdout);
        }
    }
};

ReportBackend to_report(const BackendIdentity& id) {
    return {id.name, id.library, id.renderer, id.version, id.driver, id.cpu_caps};
}

// One side of the comparison: a backend, the cache in front of it and a worker per job.
struct Side {
    std::string label; // "ref" / "test"
    BackendSpec spec;
    BackendIdentity identity;
    std::vector<std::unique_ptr<Worker>> workers;
};

struct Frame {
    bool ok = false;
    bool cached = false;
    RenderOutcome outcome;
};

// Renders on the side's worker for this job (started if it is not running).
RenderOutcome render_uncached(Side& side, std::size_t job, const std::string& canonical, int width, int height,
                              const RunOptions& options) {
    Worker& worker = *side.workers[job];
    if (!worker.running()) {
        WorkerStart start = worker.start(options.executable, side.spec.name, options.timeout_s);
        if (!start.ok) {
            RenderOutcome failed;
            failed.kind = RenderOutcome::Kind::crash;
            failed.message = start.message;
            return failed;
        }
    }
    return worker.render(canonical, width, height, options.timeout_s);
}

Frame render_on(Side& side, std::size_t job, const Case& c, const RenderCache& cache, const RunOptions& options) {
    Frame frame;
    if (auto hit = cache.load(side.identity, c.canonical, c.width, c.height)) {
        frame.ok = frame.cached = true;
        frame.outcome.image = std::move(*hit);
        return frame;
    }
    frame.outcome = render_uncached(side, job, c.canonical, c.width, c.height, options);
    frame.ok = frame.outcome.kind == RenderOutcome::Kind::ok;
    if (frame.ok) cache.store(side.identity, c.canonical, c.width, c.height, frame.outcome.image);
    return frame;
}

// Knife edges: the mask's pixels (red > 0.5 where the mask case drew) counted, their differences
// counted, and the comparison repeated with them left out (made equal on both sides).
void measure_knife_edge(const Image& ref, const Image& test, const Image& mask, CaseReport& r) {
    if (mask.width != ref.width || mask.height != ref.height || ref.width != test.width || ref.height != test.height)
        return;
    Image outside = test; // the test frame with the mask's pixels set to the reference's
    const std::size_t n = ref.pixel_count();
    r.knife_edge_measured = true;
    for (std::size_t i = 0; i < n; ++i) {
        const bool on_mask = mask.rgba8[i * 4] > 127 && (mask.coverage.empty() || mask.coverage[i]);
        if (!on_mask) continue;
        ++r.knife_edge_pixels;
        bool differs = std::memcmp(&ref.rgba8[i * 4], &outside.rgba8[i * 4], 4) != 0;
        if (!ref.coverage.empty() && !outside.coverage.empty()) {
            differs = differs || ref.coverage[i] != outside.coverage[i];
            outside.coverage[i] = ref.coverage[i];
        }
        r.knife_edge_differing += differs;
        std::memcpy(&outside.rgba8[i * 4], &ref.rgba8[i * 4], 4);
        if (!ref.rgba_float.empty() && outside.rgba_float.size() == ref.rgba_float.size())
            std::memcpy(&outside.rgba_float[i * 4], &ref.rgba_float[i * 4], 4 * sizeof(float));
    }
    r.outside_knife_edge = compare_frames(ref, outside);
}

CaseStatus status_of(RenderOutcome::Kind kind) {
    switch (kind) {
    case RenderOutcome::Kind::crash: return CaseStatus::crash;
    case RenderOutcome::Kind::timeout: return CaseStatus::timeout;
    default: return CaseStatus::error;
    }
}

std::string image_stem(const std::string& id) {
    std::string stem;
    for (char ch : id) stem += (ch == ':' ? '_' : ch); // ':' confuses some file browsers; '/' makes folders
    return "images/" + stem;
}

} // namespace

std::string suites_dir() {
    if (const char* dir = std::getenv("FFCONFORM_SUITES"); dir && *dir) return dir;
#ifdef FFCONFORM_SUITES_DIR
    return FFCONFORM_SUITES_DIR;
#else
    return "scenes/suites";
#endif
}

Result<Shard> parse_shard(const std::string& text, const std::string& what) {
    auto slash = text.find('/');
    auto bad = [&]() {
        return Error{what + ": \"" + text + "\" is not a shard; expected I/N with 0 <= I < N, e.g. 0/4"};
    };
    if (slash == std::string::npos) return bad();
    try {
        std::size_t used_i = 0, used_n = 0;
        std::string index_text = text.substr(0, slash), count_text = text.substr(slash + 1);
        if (index_text.empty() || count_text.empty() || index_text[0] == '-' || count_text[0] == '-') return bad();
        long index = std::stol(index_text, &used_i);
        long count = std::stol(count_text, &used_n);
        if (used_i != index_text.size() || used_n != count_text.size() || count < 1 || index < 0 || index >= count ||
            count > 1000000)
            return bad();
        return Shard{static_cast<int>(index), static_cast<int>(count)};
    } catch (const std::exception&) {
        return bad();
    }
}

Result<std::optional<Shard>> shard_from_environment() {
    for (auto [total_name, index_name] : {std::pair{"TEST_TOTAL_SHARDS", "TEST_SHARD_INDEX"},
                                          std::pair{"GTEST_TOTAL_SHARDS", "GTEST_SHARD_INDEX"}}) {
        const char* total = std::getenv(total_name);
        const char* index = std::getenv(index_name);
        if (!total || !*total) continue;
        auto shard = parse_shard(std::string(index ? index : "") + "/" + total,
                                 std::string(index_name) + "/" + total_name);
        if (!shard) return shard.error();
        return std::optional<Shard>(*shard);
    }
    return std::optional<Shard>();
}

bool in_shard(const std::string& case_id, const Shard& shard) {
    return shard.count <= 1 || fnv1a(case_id) % static_cast<std::uint64_t>(shard.count) == static_cast<std::uint64_t>(shard.index);
}

bool within_tolerance(const Comparison& m, const Tolerance& tolerance) {
    std::int64_t over = m.coverage_mismatch;
    for (int d = std::max(0, tolerance.max_lsb + 1); d < 256; ++d) over += m.lsb_histogram[static_cast<std::size_t>(d)];
    if (over == 0) return true;
    return m.pixels > 0 && 100.0 * double(over) / double(m.pixels) <= tolerance.max_percent;
}

namespace {

struct Family {
    const char* name;
    BackendKind kind;
};
constexpr Family kFamilies[] = {
    {"mesa", BackendKind::mesa}, {"osmesa", BackendKind::osmesa}, {"shim", BackendKind::shim}};

// A pattern's backend name as parse_backend_name normalises it ("shim" -> "shim:llvmpipe"); "" for a family.
std::string normalised_name(const std::string& text) {
    if (text.ends_with(":*")) return "";
    if (auto spec = parse_backend_name(text)) return spec->name;
    return text == "shim" ? "shim:llvmpipe" : text; // a shim name in a build without the shim library
}

std::string value_text(float v) { return std::isnan(v) ? "NaN" : v > 0 ? "+Inf" : "-Inf"; }

} // namespace

Status check_backend_pattern(const BackendPattern& pattern) {
    const std::string& text = pattern.text;
    if (text.find('*') != std::string::npos) {
        for (const Family& f : kFamilies)
            if (text == std::string(f.name) + ":*") return Ok{};
        return Error{pattern.where + ": \"" + text +
                     "\" is not a backend family; expected mesa:*, osmesa:* or shim:*, or one backend's name"};
    }
    auto spec = parse_backend_name(text);
    if (spec) return Ok{};
    // Without the shim library no run can use a shim backend; the pattern is taken as written.
    if ((text == "shim" || text.starts_with("shim:")) && shim_library_path().empty()) return Ok{};
    return Error{pattern.where + ": " + spec.error().message + " (or a family: mesa:*, osmesa:*, shim:*)"};
}

bool pattern_matches(const BackendPattern& pattern, const BackendSpec& backend) {
    for (const Family& f : kFamilies)
        if (pattern.text == std::string(f.name) + ":*") return backend.kind == f.kind;
    return normalised_name(pattern.text) == backend.name;
}

AppliedExpectation apply_expectation(const Expectation& expect, const BackendSpec& ref,
                                     const BackendSpec& test) {
    AppliedExpectation applied;
    for (const BackendPattern& p : expect.finite) {
        applied.finite_ref = applied.finite_ref || pattern_matches(p, ref);
        applied.finite_test = applied.finite_test || pattern_matches(p, test);
    }
    for (const KnownDeviation& d : expect.differ) {
        const bool straight = pattern_matches(d.between[0], ref) && pattern_matches(d.between[1], test);
        const bool swapped = pattern_matches(d.between[1], ref) && pattern_matches(d.between[0], test);
        if (straight || swapped) {
            applied.deviation = d;
            break;
        }
    }
    return applied;
}

CaseVerdict judge_case(bool within, const Image& ref, const Image& test, const AppliedExpectation& expect,
                       const std::string& ref_name, const std::string& test_name) {
    for (int s = 0; s < 2; ++s) {
        if (!(s == 0 ? expect.finite_ref : expect.finite_test)) continue;
        if (auto bad = find_nonfinite(s == 0 ? ref : test)) {
            char at[160];
            std::snprintf(at, sizeof at, " at pixel (%d,%d) channel %c (%lld non-finite samples in the frame)",
                          bad->x, bad->y, "RGBA"[bad->channel & 3], static_cast<long long>(bad->samples));
            return {CaseStatus::fail, "expect.finite: " + (s == 0 ? ref_name : test_name) + " wrote " +
                                          value_text(bad->value) + at +
                                          "; expected no NaN or Inf in its float buffer"};
        }
    }
    if (!expect.deviation) return {within ? CaseStatus::pass : CaseStatus::fail, ""};
    const KnownDeviation& d = *expect.deviation;
    const std::string pair = d.between[0].text + " vs " + d.between[1].text;
    if (!within) return {CaseStatus::xfail, "known deviation (" + d.key + ", " + pair + "): " + d.why};
    return {CaseStatus::xpass, "the known deviation is gone: within tolerance, where " + d.key + " (" + pair +
                                   ") expects a difference (\"" + d.why + "\"); update the scene's expect"};
}

Result<CaseSelection> select_cases(const std::vector<std::string>& inputs, const std::vector<std::string>& filters,
                                   const std::optional<Shard>& shard) {
    CaseSelection selection;
    std::set<std::string> checked; // pattern texts already checked (each case of a file repeats them)
    auto check = [&](const BackendPattern& p) -> Status {
        if (checked.count(p.text)) return Ok{};
        if (auto status = check_backend_pattern(p); !status) return status;
        checked.insert(p.text);
        return Ok{};
    };
    std::map<std::string, std::string> seen; // id -> source
    std::vector<std::string> names = inputs.empty() ? std::vector<std::string>{"default"} : inputs;
    for (const auto& input : names) {
        auto files = resolve_input(input);
        if (!files) return files.error();
        for (const auto& file : *files) {
            auto cases = load_scene_file(file);
            if (!cases) return cases.error();
            for (auto& c : *cases) {
                auto [it, fresh] = seen.emplace(c.id, c.source);
                if (!fresh)
                    return Error{c.source + ": error: case id \"" + c.id + "\" is also a case of " + it->second +
                                 "; give one of the scenes another \"name\""};
                for (const BackendPattern& p : c.expect.finite)
                    if (auto status = check(p); !status) return status.error();
                for (const KnownDeviation& d : c.expect.differ)
                    for (const BackendPattern& p : d.between)
                        if (auto status = check(p); !status) return status.error();
                ++selection.before_filter;
                bool wanted = filters.empty();
                for (const auto& glob : filters) wanted = wanted || fnmatch(glob.c_str(), c.id.c_str(), 0) == 0;
                if (wanted && (!shard || in_shard(c.id, *shard))) selection.cases.push_back(std::move(c));
            }
        }
    }
    return selection;
}

int run_command(const RunOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();

    // --- inputs -----------------------------------------------------------------------------
    std::optional<Shard> shard = options.shard;
    if (!shard) {
        auto from_environment = shard_from_environment();
        if (!from_environment) return print_error(from_environment.error().message), kExitBadInput;
        shard = *from_environment;
    }
    if (const char* status_file = std::getenv("TEST_SHARD_STATUS_FILE"); status_file && *status_file)
        std::ofstream(status_file, std::ios::app); // tells Bazel this test honours sharding

    auto selection = select_cases(options.inputs, options.filters, shard);
    if (!selection) return print_error(selection.error().message), kExitBadInput;
    if (!options.filters.empty() && selection->cases.empty() && !shard) {
        std::string globs;
        for (const auto& g : options.filters) globs += (globs.empty() ? "\"" : ", \"") + g + "\"";
        print_error("--filter " + globs + ": no case id matches (of " + std::to_string(selection->before_filter) +
                    " cases); `ffconform list` prints the ids");
        return kExitBadInput;
    }
    std::vector<Case>& cases = selection->cases;
    for (auto& c : cases) {
        if (options.max_lsb) c.tolerance.max_lsb = *options.max_lsb;
        if (options.max_percent) c.tolerance.max_percent = *options.max_percent;
    }

    std::string out_path = options.out ? *options.out : "";
    if (out_path.empty()) {
        const char* bazel_out = std::getenv("TEST_UNDECLARED_OUTPUTS_DIR");
        out_path = bazel_out && *bazel_out ? bazel_out : "ffconform-out";
    }
    OutputFolder out;
    if (auto status = out.open(out_path); !status) return print_error(status.error().message), kExitBadInput;

    // --- backends ---------------------------------------------------------------------------
    RenderCache cache(options.cache_dir, !options.no_cache);
    const std::size_t jobs = std::max<std::size_t>(
        1, std::min<std::size_t>(options.jobs > 0 ? std::size_t(options.jobs) : std::max(1u, std::thread::hardware_concurrency()),
                                 std::max<std::size_t>(cases.size(), 1)));
    Side sides[2];
    const std::string* names[2] = {&options.ref, &options.test};
    for (int s = 0; s < 2; ++s) {
        Side& side = sides[s];
        side.label = s == 0 ? "ref" : "test";
        auto spec = parse_backend_name(*names[s]);
        if (!spec) return print_error("--" + side.label + ": " + spec.error().message), kExitBadInput;
        side.spec = *spec;
        for (std::size_t j = 0; j < jobs; ++j) side.workers.push_back(std::make_unique<Worker>());
        if (auto known = cache.load_identity(side.spec)) {
            side.identity = *known;
            continue;
        }
        WorkerStart start = side.workers[0]->start(options.executable, side.spec.name, options.timeout_s);
        if (!start.ok) {
            print_error("--" + side.label + ": " + start.message);
            return start.bad_input ? kExitBadInput : kExitBackend;
        }
        side.identity = start.identity;
        cache.store_identity(side.spec, side.identity);
    }

    // --- the cases --------------------------------------------------------------------------
    RunReport report;
    report.tool_version = FFCONFORM_VERSION;
    report.ref = to_report(sides[0].identity);
    report.test = to_report(sides[1].identity);
    if (shard && shard->count > 1) report.shard = std::to_string(shard->index) + "/" + std::to_string(shard->count);
    report.cases.resize(cases.size());

    Progress progress;
    progress.tty = ::isatty(STDOUT_FILENO) && !std::getenv("NO_COLOR") && std::getenv("TERM") &&
                   std::string(std::getenv("TERM")) != "dumb";
    progress.quiet = options.quiet;
    progress.total = cases.size();
    std::mutex out_mutex;
    std::atomic<std::size_t> next{0};
    std::atomic<bool> image_error{false};

    auto work = [&](std::size_t job) {
        for (std::size_t i; (i = next.fetch_add(1)) < cases.size();) {
            const Case& c = cases[i];
            CaseReport& r = report.cases[i];
            r.id = c.id;
            r.source = c.source;
            r.tolerance = c.tolerance;
            Frame frames[2];
            for (int s = 0; s < 2; ++s) {
                frames[s] = render_on(sides[s], job, c, cache, options);
                (s == 0 ? r.ref_ms : r.test_ms) = frames[s].cached ? 0.0 : frames[s].outcome.ms;
                (s == 0 ? r.ref_cached : r.test_cached) = frames[s].cached;
                if (!frames[s].ok) {
                    r.status = status_of(frames[s].outcome.kind);
                    r.failed_side = sides[s].label;
                    r.message = frames[s].outcome.message;
                    break;
                }
            }
            if (frames[0].ok && frames[1].ok) {
                const Image& ref = frames[0].outcome.image;
                const Image& test = frames[1].outcome.image;
                r.metrics = compare_frames(ref, test);
                r.compared = true;
                bool mask_failed = false;
                if (options.knife_edge) {
                    // The mask frame is cached under the case itself (deriving the mask case costs more
                    // than reading its frame back).
                    char epsilon[40];
                    std::snprintf(epsilon, sizeof epsilon, "%.17g", options.knife_edge_epsilon);
                    const std::string mask_key = std::string("knife-edge mask, epsilon ") + epsilon + ", of " + c.canonical;
                    if (auto hit = cache.load(sides[0].identity, mask_key, c.width, c.height)) {
                        measure_knife_edge(ref, test, *hit, r);
                    } else if (auto mask_case = knife_edge_case(*c.scene, options.knife_edge_epsilon); !mask_case) {
                        mask_failed = true;
                        r.message = "knife-edge mask: " + mask_case.error().message;
                    } else if (*mask_case) {
                        RenderOutcome mask = render_uncached(sides[0], job, scene::canonical_text(**mask_case), c.width,
                                                             c.height, options);
                        if (mask.kind != RenderOutcome::Kind::ok) {
                            mask_failed = true;
                            r.failed_side = sides[0].label;
                            r.message = "knife-edge mask: " + mask.message;
                        } else {
                            cache.store(sides[0].identity, mask_key, c.width, c.height, mask.image);
                            measure_knife_edge(ref, test, mask.image, r);
                        }
                    }
                }
                const Comparison& judged =
                    options.ignore_knife_edge && r.knife_edge_measured ? r.outside_knife_edge : r.metrics;
                const AppliedExpectation expect = apply_expectation(c.expect, sides[0].spec, sides[1].spec);
                r.expect_applies = expect.applies();
                if (expect.finite_ref) r.finite_checked.push_back(sides[0].spec.name);
                if (expect.finite_test) r.finite_checked.push_back(sides[1].spec.name);
                r.deviation = expect.deviation;
                if (mask_failed) {
                    r.status = CaseStatus::error;
                } else {
                    CaseVerdict verdict = judge_case(within_tolerance(judged, c.tolerance), ref, test, expect,
                                                     sides[0].spec.name, sides[1].spec.name);
                    r.status = verdict.status;
                    r.message = verdict.message;
                }
                if (r.status == CaseStatus::fail || r.status == CaseStatus::xfail || options.keep_images) {
                    const std::string stem = image_stem(c.id);
                    std::lock_guard lock(out_mutex);
                    for (const char* kind : {"ref", "test", "diff", "heatmap"}) {
                        std::string rel = stem + "." + kind + ".png";
                        if (!out.claim(rel)) image_error = true;
                        std::string path = (out.root / rel).string();
                        Status written = std::string(kind) == "ref"    ? write_image(ref, path)
                                         : std::string(kind) == "test" ? write_image(test, path)
                                         : std::string(kind) == "diff" ? write_signed_diff_png(ref, test, path)
                                                                       : write_heatmap_png(ref, test, path);
                        if (!written) {
                            print_error(written.error().message);
                            image_error = true;
                        } else {
                            r.images[kind] = rel;
                        }
                    }
                }
            }
            progress.report(r);
        }
    };
    std::vector<std::thread> threads;
    for (std::size_t j = 1; j < jobs; ++j) threads.emplace_back(work, j);
    work(0);
    for (auto& t : threads) t.join();
    for (auto& side : sides)
        for (auto& w : side.workers) w->stop();

    // --- reports ----------------------------------------------------------------------------
    report.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const RunSummary s = summarize(report);
    for (const char* file : {"report.json", "junit.xml"}) {
        if (!out.claim(file)) image_error = true;
        Status status = std::string(file) == "report.json" ? write_report_json(report, (out.root / file).string())
                                                           : write_junit_xml(report, (out.root / file).string());
        if (!status) return print_error(status.error().message), kExitBackend;
    }
    if (const char* xml = std::getenv("XML_OUTPUT_FILE"); xml && *xml)
        if (auto status = write_junit_xml(report, xml); !status) print_error(status.error().message);

    char line[512];
    const double percent = s.pixels ? 100.0 * double(s.pixels_differing) / double(s.pixels) : 0.0;
    std::snprintf(line, sizeof line,
                  "%lld cases: %lld passed, %lld failed, %lld xfail, %lld xpass, %lld crashed, %lld errors; %lld of "
                  "%lld pixels differ (%.4f%%), %lld coverage mismatches, max %d LSB",
                  (long long)s.cases, (long long)s.passed, (long long)s.failed, (long long)s.xfailed,
                  (long long)s.xpassed, (long long)s.crashed, (long long)s.errors, (long long)s.pixels_differing,
                  (long long)s.pixels, percent, (long long)s.coverage_mismatch, s.max_abs_lsb);
    std::printf("ffconform: %s vs %s: %s\n", report.ref.name.c_str(), report.test.name.c_str(), line);
    if (s.knife_edge_differing > 0)
        std::printf("ffconform: %lld of the differing pixels are at knife edges (a lighting decision on its threshold: "
                    "spot cone edge, n.L or n.H = 0)%s\n",
                    (long long)s.knife_edge_differing, options.ignore_knife_edge ? "; not judged (--ignore-knife-edge)" : "");
    std::printf("ffconform: report: %s (%.1f s)\n", (out.root / "report.json").string().c_str(), report.wall_ms / 1000.0);
    if (s.xfailed > 0)
        std::printf("ffconform: %lld cases differ as their scenes expect (xfail: known deviations, not failures)\n",
                    (long long)s.xfailed);
    if (s.xpassed > 0)
        std::printf("ffconform: %lld known deviations are gone (xpass): update the \"expect\" of their scenes\n",
                    (long long)s.xpassed);
    const char* verdict = s.crashed + s.errors ? "ERROR" : s.failed + s.xpassed ? "FAILURE" : "PASS";
    std::printf("%s\n", verdict);
    if (s.crashed + s.errors) return kExitBackend;
    if (s.failed + s.xpassed) return kExitFail;
    return image_error ? kExitBackend : kExitPass;
}

} // namespace ffc
