// Running the shipped `ffconform` binary from tests, in a fresh temporary folder per test.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace ffc::test {

struct CommandResult {
    int exit_code = -1;
    std::string out; // standard output
    std::string err; // standard error
};

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// A temporary folder removed at the end of the test.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "ffconform-test-XXXXXX").string();
        char* made = ::mkdtemp(pattern.data());
        path = made ? made : pattern;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

inline std::string ffconform_binary() { return FFCONFORM_EXECUTABLE; }
inline std::string source_path(const std::string& rel) { return std::string(FFCONFORM_SOURCE_DIR) + "/" + rel; }
inline std::string fixture_library(const std::string& name) {
    return std::string(FFCONFORM_BINARY_DIR) + "/tests/lib" + name + ".so";
}

// Runs `env ffconform args` (env: "NAME=value ..." prefix, may be empty) with no standard input.
inline CommandResult run_ffconform(const std::string& args, const std::string& env = "") {
    TempDir scratch;
    const std::string out_file = scratch / "stdout", err_file = scratch / "stderr";
    const std::string command = (env.empty() ? "" : "env " + env + " ") + shell_quote(ffconform_binary()) + " " + args +
                                " </dev/null >" + shell_quote(out_file) + " 2>" + shell_quote(err_file);
    int status = std::system(command.c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(out_file);
    r.err = read_text(err_file);
    return r;
}

inline nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

// Runs a shell command with no standard input; its exit status and output.
inline CommandResult run_shell(const std::string& command) {
    TempDir scratch;
    const std::string out_file = scratch / "stdout", err_file = scratch / "stderr";
    int status = std::system((command + " </dev/null >" + shell_quote(out_file) + " 2>" + shell_quote(err_file)).c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(out_file);
    r.err = read_text(err_file);
    return r;
}

// The checks every report a test reads goes through: report.json against docs/report.schema.json
// (scripts/validate-report), junit.xml against tests/junit.xsd (xmllint). Exit status 0 when valid.
inline CommandResult validate_report_json(const std::string& path) {
    return run_shell(shell_quote(source_path("scripts/validate-report")) + " " + shell_quote(path));
}
inline CommandResult validate_junit_xml(const std::string& path) {
    return run_shell("xmllint --noout --schema " + shell_quote(source_path("tests/junit.xsd")) + " " + shell_quote(path));
}

} // namespace ffc::test
