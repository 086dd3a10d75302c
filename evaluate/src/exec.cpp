// ffconform exec's machinery (exec.h): the environment a program runs with, running it under a timeout, and reading
// what the capture layer wrote (docs/capture.md).
#include "ffconform/exec.h"

#include "ffconform/install_layout.h"
#include "ffconform/json.h"
#include "ffconform/scene.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

extern char** environ;

namespace ffc {

namespace fs = std::filesystem;

std::string capture_library_path() {
    const std::string dir = private_lib_dir();
    return dir.empty() ? std::string() : (fs::path(dir) / "libffconform_capture.so").string();
}

std::string headless_glut_dir() {
    const std::string dir = private_lib_dir();
    if (dir.empty()) return {};
    const fs::path glut = fs::path(dir) / "glut";
    std::error_code ec;
    return fs::exists(glut / "libglut.so.3", ec) ? glut.string() : std::string();
}

std::vector<std::string> program_environment(const BackendSpec& backend, const std::string& library,
                                             const ExecOptions& options, const std::string& capture_dir) {
    std::map<std::string, std::string> env;
    for (char** e = environ; e && *e; ++e) {
        const char* eq = std::strchr(*e, '=');
        if (eq) env[std::string(*e, static_cast<std::size_t>(eq - *e))] = eq + 1;
    }
    // The capture layer first, so that its gl* and OSMesa* names win; the backend's library next, so that a program
    // linked to glvnd's libGL (GLUT programs) reaches OSMesa, and RTLD_NEXT from the layer finds it.
    std::string preload = options.capture_library + " " + library;
    if (auto it = env.find("LD_PRELOAD"); it != env.end() && !it->second.empty()) preload += " " + it->second;
    env["LD_PRELOAD"] = preload;
    std::string path = fs::path(library).parent_path().string();
    if (!options.glut_dir.empty()) path = options.glut_dir + (path.empty() ? "" : ":" + path);
    if (auto it = env.find("LD_LIBRARY_PATH"); it != env.end() && !it->second.empty()) path += ":" + it->second;
    env["LD_LIBRARY_PATH"] = path;
    env.erase("GALLIUM_DRIVER");
    env.erase("FFSHIM_PROFILE");
    if (backend.kind == BackendKind::mesa) env["GALLIUM_DRIVER"] = backend.driver;
    if (backend.kind == BackendKind::shim) env["FFSHIM_PROFILE"] = backend.driver;
    env["FFCONFORM_CAPTURE_DIR"] = capture_dir;
    env["FFCONFORM_CAPTURE_FRAMES"] = std::to_string(options.frames);
    env["FFCONFORM_GLUT_FRAMES"] = std::to_string(options.frames);
    env.erase("FFCONFORM_GLUT_EVENTS");
    if (!options.events_file.empty()) env["FFCONFORM_GLUT_EVENTS"] = options.events_file;
    // A sanitizer build's capture layer carries the ASan runtime into a program built without it: the runtime must
    // not insist on coming first, leaks in the program or its GL library are not ffconform's findings, and the
    // program's own crash must end it by its signal, as without the layer (not as ASan's report and exit 1).
    std::string asan = env.count("ASAN_OPTIONS") ? env["ASAN_OPTIONS"] : "";
    env["ASAN_OPTIONS"] = asan + (asan.empty() ? "" : ":") +
                          "verify_asan_link_order=0:detect_leaks=0:handle_segv=0:handle_sigbus=0:handle_sigfpe=0:"
                          "handle_sigill=0:handle_abort=0";
    // Mesa's shader cache would make a side's frames depend on earlier runs' files; llvmpipe compiles afresh.
    env["MESA_SHADER_CACHE_DISABLE"] = "true";
    std::vector<std::string> out;
    for (const auto& [k, v] : env) out.push_back(k + "=" + v);
    return out;
}

namespace {

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

} // namespace

std::string signal_name(int sig) {
    const char* name = sigabbrev_np(sig);
    return name ? std::string("SIG") + name : "signal " + std::to_string(sig);
}

std::vector<std::string> unimplemented_names(const std::string& output) {
    static const std::string prefix = "ffshim: ", suffix = " is not implemented";
    std::vector<std::string> names;
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind(prefix, 0) != 0) continue;
        const std::size_t end = line.find(suffix, prefix.size());
        if (end == std::string::npos) continue;
        std::string name = line.substr(prefix.size(), end - prefix.size());
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    return names;
}

Result<std::vector<CapturedFrame>> read_capture(const std::string& dir) {
    const fs::path index = fs::path(dir) / "frames.jsonl";
    std::vector<CapturedFrame> frames;
    std::ifstream in(index);
    if (!in) return frames; // no frame was saved
    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_number;
        if (line.empty()) continue;
        const std::string where = index.string() + ":" + std::to_string(line_number);
        nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.is_object())
            return Error{where + ": error: not a JSON object; expected one frame per line (docs/capture.md)"};
        try {
            CapturedFrame f;
            f.number = j.at("frame").get<int>();
            f.event = j.at("event").get<std::string>();
            f.context = j.at("context").get<int>();
            const int width = j.at("width").get<int>(), height = j.at("height").get<int>();
            if (width < 1 || height < 1 || width > 16384 || height > 16384)
                return Error{where + ": error: frame size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is out of range; expected 1 to 16384 each"};
            if (j.contains("untraced"))
                for (const auto& name : j.at("untraced")) f.untraced.push_back(name.get<std::string>());
            if (j.contains("calls") && j.at("calls").is_string())
                f.calls = read_file(fs::path(dir) / j.at("calls").get<std::string>());
            const fs::path file = fs::path(dir) / j.at("file").get<std::string>();
            std::string bytes = read_file(file);
            const std::size_t expected = std::size_t(width) * std::size_t(height) * 4;
            if (bytes.size() != expected)
                return Error{file.string() + ": error: holds " + std::to_string(bytes.size()) + " bytes; expected " +
                             std::to_string(expected) + " (" + std::to_string(width) + "x" + std::to_string(height) +
                             " RGBA8)"};
            f.image.width = width;
            f.image.height = height;
            f.image.rgba8.assign(bytes.begin(), bytes.end());
            frames.push_back(std::move(f));
        } catch (const nlohmann::json::exception& e) {
            return Error{where + ": error: " + e.what() + "; expected the keys of docs/capture.md"};
        }
    }
    return frames;
}

ProgramRun run_program(const std::vector<std::string>& argv, const std::vector<std::string>& environment,
                       const ExecOptions& options, const std::string& capture_dir) {
    ProgramRun run;
    if (argv.empty()) {
        run.problem = "no program given";
        return run;
    }
    const fs::path log = fs::path(capture_dir) / "program.log";
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out < 0) {
        run.problem = "cannot create " + log.string() + ": " + std::strerror(errno);
        return run;
    }
    // A pipe that the child closes on a successful exec: what comes through it is the errno of a failed one.
    int report[2];
    if (::pipe2(report, O_CLOEXEC) != 0) {
        ::close(out);
        run.problem = std::string("pipe: ") + std::strerror(errno);
        return run;
    }
    std::vector<char*> args, env;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const auto& e : environment) env.push_back(const_cast<char*>(e.c_str()));
    env.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::setpgid(0, 0);
        ::dup2(out, STDOUT_FILENO);
        ::dup2(out, STDERR_FILENO);
        const int null = ::open("/dev/null", O_RDONLY);
        if (null >= 0) ::dup2(null, STDIN_FILENO);
        ::execvpe(args[0], args.data(), env.data());
        const int err = errno;
        (void)!::write(report[1], &err, sizeof err);
        ::_exit(127);
    }
    ::close(out);
    ::close(report[1]);
    if (pid < 0) {
        ::close(report[0]);
        run.problem = std::string("fork: ") + std::strerror(errno);
        return run;
    }
    ::setpgid(pid, pid);
    int exec_errno = 0;
    const bool exec_failed = ::read(report[0], &exec_errno, sizeof exec_errno) == sizeof exec_errno;
    ::close(report[0]);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.timeout_s);
    for (;;) {
        const pid_t done = ::waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (done < 0 && errno != EINTR) break;
        if (std::chrono::steady_clock::now() >= deadline) {
            ::kill(-pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            run.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(-pid, SIGKILL); // anything the program left running in its group
    run.output = read_file(log);
    if (exec_failed) {
        run.problem = "cannot run \"" + argv[0] + "\": " + std::strerror(exec_errno) +
                      "; expected a program on PATH or a path to an executable";
        return run;
    }
    run.started = true;
    if (run.timed_out) {
        char text[64];
        std::snprintf(text, sizeof text, "%g", options.timeout_s);
        run.problem = std::string("timed out after ") + text + " s (--timeout) and was killed";
    } else if (WIFSIGNALED(status)) {
        run.signal = WTERMSIG(status);
        run.problem = "crashed: " + signal_name(run.signal);
    } else if (WIFEXITED(status)) {
        run.exit_status = WEXITSTATUS(status);
    }
    run.unimplemented = unimplemented_names(run.output);
    auto frames = read_capture(capture_dir);
    if (!frames) {
        if (run.problem.empty()) run.problem = frames.error().message;
    } else {
        run.frames = std::move(*frames);
    }
    run.frames_seen = -1;
    const nlohmann::json summary = nlohmann::json::parse(read_file(fs::path(capture_dir) / "summary.json"), nullptr, false);
    if (summary.is_object() && summary.contains("frames_seen") && summary["frames_seen"].is_number_integer())
        run.frames_seen = summary["frames_seen"].get<int>();
    return run;
}


namespace {

// "frame=N", N written in decimal without a leading zero, 1 <= N <= limit.
bool is_frame_label(const json::Value& v, int limit) {
    const std::string prefix = "frame=";
    if (!v.is(json::Type::String) || v.text.compare(0, prefix.size(), prefix) != 0) return false;
    const std::string digits = v.text.substr(prefix.size());
    if (digits.empty() || digits.size() > 6 || digits[0] == '0' ||
        digits.find_first_not_of("0123456789") != std::string::npos)
        return false;
    return std::stoi(digits) <= limit;
}

} // namespace

Result<std::vector<ProgramDeviation>> parse_program_expectations(std::string_view text, const std::string& origin,
                                                                 int frames_limit) {
    using json::Type;
    using json::Value;
    auto root = json::parse(text, origin);
    if (!root) return root.error();
    auto error = [&](const Value& v, const std::string& key, const std::string& what) {
        return Error{scene::error_text(origin, v.loc, key, what)};
    };
    auto got = [](const Value& v) { return std::string("got ") + json::describe(v.type); };
    auto unknown_key = [&](const Value& object, const std::string& key,
                           std::initializer_list<std::string_view> allowed) -> std::optional<Error> {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        if (!object.is(Type::Object)) return error(object, key, "expected an object with keys " + list + ", " + got(object));
        for (std::size_t i = 0; i < object.keys.size(); ++i)
            if (std::find(allowed.begin(), allowed.end(), object.keys[i]) == allowed.end())
                return Error{scene::error_text(origin, object.key_locs[i], key,
                                        "unknown key \"" + object.keys[i] + "\"; expected one of " + list)};
        return std::nullopt;
    };
    if (auto bad = unknown_key(*root, "", {"differ"})) return *bad;
    std::vector<ProgramDeviation> entries;
    const Value* differ = root->find("differ");
    if (!differ) return error(*root, "", "missing key \"differ\"; expected {\"differ\": [{\"between\", \"cases\", \"why\"}, ...]}");
    if (!differ->is(Type::Array))
        return error(*differ, "differ", "expected an array of {\"between\", \"cases\", \"why\"} objects, " + got(*differ));
    for (std::size_t j = 0; j < differ->items.size(); ++j) {
        const Value& entry = differ->items[j];
        const std::string key = "differ[" + std::to_string(j) + "]";
        if (auto bad = unknown_key(entry, key, {"between", "cases", "why"})) return *bad;
        ProgramDeviation d;
        d.deviation.key = key;
        const Value* between = entry.find("between");
        if (!between || !between->is(Type::Array) || between->items.size() != 2)
            return error(between ? *between : entry, key + ".between",
                         "expected an array of the 2 backends that differ, e.g. [\"mesa:llvmpipe\", \"shim:llvmpipe\"], " +
                             (!between ? std::string("got none")
                              : between->is(Type::Array) ? "got " + std::to_string(between->items.size()) + " elements"
                                                         : got(*between)));
        for (std::size_t k = 0; k < 2; ++k) {
            const Value& p = between->items[k];
            const std::string pkey = key + ".between[" + std::to_string(k) + "]";
            if (!p.is(Type::String) || p.text.empty())
                return error(p, pkey, "expected a backend name or family (\"mesa:llvmpipe\", \"shim:*\"), " +
                                          (p.is(Type::String) ? std::string("got an empty string") : got(p)));
            d.deviation.between[k] = {p.text, scene::error_text(origin, p.loc, "", "") + pkey};
        }
        if (d.deviation.between[0].text == d.deviation.between[1].text)
            return error(between->items[1], key + ".between[1]",
                         "\"" + d.deviation.between[1].text + "\" is also between[0]; expected two different backends");
        const Value* why = entry.find("why");
        if (!why || !why->is(Type::String) || why->text.empty())
            return error(why ? *why : entry, key + ".why",
                         "expected a sentence saying why these backends differ, " +
                             (!why ? std::string("got none") : why->is(Type::String) ? "got an empty string" : got(*why)));
        d.deviation.why = why->text;
        if (const Value* cases = entry.find("cases")) {
            if (!cases->is(Type::Array) || cases->items.empty())
                return error(*cases, key + ".cases",
                             "expected a non-empty array of labels (\"frame=1\", \"exit\"), " +
                                 (cases->is(Type::Array) ? std::string("got an empty array") : got(*cases)));
            for (std::size_t k = 0; k < cases->items.size(); ++k) {
                const Value& v = cases->items[k];
                const std::string lkey = key + ".cases[" + std::to_string(k) + "]";
                if (!(is_frame_label(v, frames_limit) || (v.is(Type::String) && v.text == "exit")))
                    return error(v, lkey,
                                 (v.is(Type::String) ? "\"" + v.text + "\"" : got(v)) +
                                     " is not a case label of the program; expected \"frame=N\" with N from 1 to " +
                                     std::to_string(frames_limit) + " (--frames), or \"exit\"");
                if (std::find(d.labels.begin(), d.labels.end(), v.text) != d.labels.end())
                    return error(v, lkey, "\"" + v.text + "\" is listed twice; expected each case once");
                d.labels.push_back(v.text);
            }
        }
        entries.push_back(std::move(d));
    }
    return entries;
}

AppliedExpectation program_expectation(const std::vector<ProgramDeviation>& entries, const std::string& label,
                                       const BackendSpec& ref, const BackendSpec& test) {
    for (const ProgramDeviation& d : entries) {
        if (!d.labels.empty() && std::find(d.labels.begin(), d.labels.end(), label) == d.labels.end()) continue;
        Expectation one;
        one.differ.push_back(d.deviation);
        AppliedExpectation applied = apply_expectation(one, ref, test);
        if (applied.deviation) return applied;
    }
    return {};
}

} // namespace ffc
