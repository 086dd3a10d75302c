// The report writers on a run that holds every case status: junit.xml valid against tests/junit.xsd (the Jenkins
// xUnit plugin's JUnit rules), report.json valid against docs/report.schema.json, and the details a CI server
// shows: timestamp, hostname, classnames, attachments, the timeout's limit, the unstable case.
#include "ffconform/report.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs a shell command; its exit status, and its output (stdout and stderr) in `output`.
int shell(const std::string& command, std::string& output, const fs::path& scratch) {
    const fs::path log = scratch / "shell.log";
    int status = std::system((command + " >" + quote(log.string()) + " 2>&1").c_str());
    output = slurp(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kXsd = std::string(FFCONFORM_SOURCE_DIR) + "/tests/junit.xsd";
const std::string kValidator = std::string(FFCONFORM_SOURCE_DIR) + "/scripts/validate-report";

struct Scratch {
    fs::path path;
    Scratch() {
        std::string pattern = (fs::temp_directory_path() / "ffconform-report-XXXXXX").string();
        path = ::mkdtemp(pattern.data()) ? fs::path(pattern) : fs::temp_directory_path();
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

ffc::CaseResult compared_case(const std::string& id, ffc::CaseStatus status, int max_lsb) {
    ffc::CaseResult c;
    c.id = id;
    c.source = "/scenes/a.b.json"; // a dot in the stem: must not split the JUnit classname
    c.status = status;
    c.compared = true;
    c.metrics.width = c.metrics.height = 4;
    c.metrics.pixels = 16;
    c.metrics.pixels_both_covered = 16;
    c.metrics.max_abs_lsb = max_lsb;
    if (max_lsb > 0) {
        c.metrics.pixels_differing = 2;
        c.metrics.max_at = {1, 2, 0, {10, 0, 0, 255}, {10 + max_lsb, 0, 0, 255}};
        c.metrics.lsb[0].max_abs = max_lsb;
        c.metrics.lsb[0].max_x = 1;
        c.metrics.lsb[0].max_y = 2;
        c.metrics.lsb[0].differing = 2;
        c.metrics.lsb[0].psnr = 40.0;
    } else {
        for (auto& ch : c.metrics.lsb) ch.psnr = std::numeric_limits<double>::infinity();
    }
    c.ref_ms = 1.5;
    c.test_ms = 2.0;
    return c;
}

ffc::CaseResult broken_case(const std::string& id, ffc::CaseStatus status, const std::string& message) {
    ffc::CaseResult c;
    c.id = id;
    c.source = "/scenes/misbehaving.json";
    c.status = status;
    c.failed_side = "test";
    c.message = message;
    return c;
}

// A run holding every status, with the fields other flags fill (determinism, baseline, Mesa version) set on
// some cases and left unset on others.
ffc::RunReport every_status() {
    ffc::RunReport r;
    r.tool_version = "test";
    r.ref = {"mesa:llvmpipe", "/usr/lib/libOSMesa.so.8", "llvmpipe", "4.5 Mesa 22.3.6", "llvmpipe", {"avx2", "fma"}};
    r.test = {"shim", "/build/libOSMesa.so.8", "ffshim", "2.1 ffshim", "llvmpipe", {}};
    r.shard = "1/3";
    r.wall_ms = 1234.5;
    r.timestamp = "2026-12-17T12:40:00Z";
    r.hostname = "ci-runner-7";
    r.out_dir = "/reports/out";
    r.timeout_s = 0.5;
    r.mesa_version = ffc::MesaVersionCheck{"22.3.6", "22.3.6", true};
    r.baseline = ffc::BaselineSummary{"known-failures.txt", 1, 1, 1, 0, 0};

    auto pass = compared_case("quad/pass", ffc::CaseStatus::pass, 0);
    pass.determinism = ffc::DeterminismCheck{true, 0, 0};
    pass.baseline = ffc::BaselineMatch{"pass", "", "", ""};
    r.cases.push_back(pass);

    auto fail = compared_case("quad/fail", ffc::CaseStatus::fail, 7);
    fail.images = {{"ref", "images/quad/fail.ref.png"},   {"test", "images/quad/fail.test.png"},
                   {"diff", "images/quad/fail.diff.png"}, {"heatmap", "images/quad/fail.heatmap.png"}};
    fail.knife_edge_measured = true;
    fail.knife_edge_pixels = 3;
    fail.knife_edge_differing = 1;
    fail.baseline = ffc::BaselineMatch{"new", "", "", ""};
    r.cases.push_back(fail);

    auto xfail = compared_case("quad/xfail", ffc::CaseStatus::xfail, 3);
    xfail.message = "known deviation (expect.differ[0], mesa:llvmpipe vs shim:*): it differs";
    xfail.expect_applies = true;
    xfail.finite_checked = {"shim:llvmpipe"};
    xfail.deviation = ffc::KnownDeviation{{ffc::BackendPattern{"mesa:llvmpipe", ""}, ffc::BackendPattern{"shim:*", ""}},
                                          "it differs", "expect.differ[0]"};
    xfail.baseline = ffc::BaselineMatch{"known", "xfail", "tracked upstream", "quad/*"};
    r.cases.push_back(xfail);

    auto xpass = compared_case("quad/xpass", ffc::CaseStatus::xpass, 0);
    xpass.message = "the known deviation is gone; update the scene's expect";
    r.cases.push_back(xpass);

    auto unstable = compared_case("quad/unstable", ffc::CaseStatus::unstable, 0);
    unstable.determinism = ffc::DeterminismCheck{false, 5, 2};
    r.cases.push_back(unstable);

    r.cases.push_back(broken_case("misbehaving/timeout", ffc::CaseStatus::timeout, "no frame within 0.5 s (--timeout); worker killed"));
    r.cases.push_back(broken_case("misbehaving/crash", ffc::CaseStatus::crash, "worker killed by signal 6 (SIGABRT)"));
    r.cases.push_back(broken_case("misbehaving/error", ffc::CaseStatus::error, "shim: GL error 0x0500 \"<&>\""));
    return r;
}

} // namespace

TEST_CASE("junit.xml of a run holding every status is valid JUnit, and shows what a CI server displays",
          "[report][junit]") {
    Scratch dir;
    const ffc::RunReport report = every_status();
    const fs::path file = dir.path / "junit.xml";
    REQUIRE(ffc::write_junit_xml(report, file.string()));
    std::string log;
    CHECK(shell("xmllint --noout --schema " + quote(kXsd) + " " + quote(file.string()), log, dir.path) == 0);
    INFO(log);
    const std::string x = slurp(file);
    INFO(x);
    CHECK(x.find("<testsuite name=\"ffconform\" tests=\"8\" failures=\"3\" errors=\"3\" skipped=\"1\" time=\"1.234\" "
                 "timestamp=\"2026-12-17T12:40:00Z\" hostname=\"ci-runner-7\">") != std::string::npos);
    // The scene a.b.json is one class, ffconform.a_b; not package "a", class "b".
    CHECK(x.find("<testcase classname=\"ffconform.a_b\" name=\"quad/fail\" time=\"0.004\">") != std::string::npos);
    CHECK(x.find("classname=\"ffconform.a.b\"") == std::string::npos);
    CHECK(x.find("<failure type=\"tolerance\" message=\"max 7 LSB at (1,2) channel R") != std::string::npos);
    CHECK(x.find("<failure type=\"xpass\" message=\"the known deviation is gone") != std::string::npos);
    CHECK(x.find("<skipped type=\"xfail\" message=\"known deviation (expect.differ[0]") != std::string::npos);
    CHECK(x.find("<failure type=\"unstable\" message=\"the reference frame came out different when rendered twice "
                 "(5 px, max 2 LSB)\">") != std::string::npos);
    // The limit is the run's --timeout, as it was given (0.5, not a rounded 0).
    CHECK(x.find("<error type=\"timeout\" message=\"test: no frame within the --timeout of 0.5 s; worker "
                 "killed\">") != std::string::npos);
    CHECK(x.find("<error type=\"crash\" message=\"test: worker killed by signal 6 (SIGABRT)\">") != std::string::npos);
    CHECK(x.find("<error type=\"error\" message=\"test: shim: GL error 0x0500 &quot;&lt;&amp;&gt;&quot;\">") !=
          std::string::npos);
    // Images as attachments, with absolute paths, one line each, in the case's output.
    for (const char* kind : {"ref", "test", "diff", "heatmap"})
        CHECK(x.find(std::string("\n[[ATTACHMENT|/reports/out/images/quad/fail.") + kind + ".png]]") !=
              std::string::npos);
    CHECK(x.find("<property name=\"timeout_s\" value=\"0.5\"/>") != std::string::npos);
    CHECK(x.find("<property name=\"shard\" value=\"1/3\"/>") != std::string::npos);
    // <properties> only on the suite: once.
    std::size_t count = 0;
    for (auto at = x.find("<properties>"); at != std::string::npos; at = x.find("<properties>", at + 1)) ++count;
    CHECK(count == 1);
}

TEST_CASE("the JUnit schema rejects what CI servers reject: properties in a testcase, a testcase without a name",
          "[report][junit]") {
    Scratch dir;
    struct Bad {
        const char* what;
        const char* xml;
    };
    for (const Bad& bad :
         {Bad{"properties in a testcase",
              "<testsuites><testsuite name=\"s\" tests=\"1\" failures=\"0\" errors=\"0\"><testcase name=\"c\">"
              "<properties><property name=\"a\" value=\"b\"/></properties></testcase></testsuite></testsuites>"},
          Bad{"a testcase without a name",
              "<testsuite name=\"s\" tests=\"1\" failures=\"0\" errors=\"0\"><testcase/></testsuite>"},
          Bad{"a testsuite without its counts", "<testsuite name=\"s\"><testcase name=\"c\"/></testsuite>"},
          Bad{"skipped on testsuites", "<testsuites skipped=\"1\"/>"},
          Bad{"a time with a unit", "<testsuite name=\"s\" tests=\"0\" failures=\"0\" errors=\"0\" time=\"1s\"/>"}}) {
        CAPTURE(bad.what);
        const fs::path file = dir.path / "bad.xml";
        std::ofstream(file) << bad.xml;
        std::string log;
        CHECK(shell("xmllint --noout --schema " + quote(kXsd) + " " + quote(file.string()), log, dir.path) != 0);
        CHECK(log.find("fails to validate") != std::string::npos);
    }
    // And it accepts the smallest report a CI server takes.
    const fs::path good = dir.path / "good.xml";
    std::ofstream(good) << "<testsuites><testsuite name=\"s\" tests=\"1\" failures=\"0\" errors=\"0\" time=\"1,234.5\">"
                           "<properties/><testcase name=\"c\"><system-out>x</system-out></testcase></testsuite>"
                           "</testsuites>";
    std::string log;
    CHECK(shell("xmllint --noout --schema " + quote(kXsd) + " " + quote(good.string()), log, dir.path) == 0);
}

TEST_CASE("report.json of a run holding every status is valid against docs/report.schema.json, with one key set "
          "per case and null where a value does not apply",
          "[report][json]") {
    Scratch dir;
    const ffc::RunReport report = every_status();
    const fs::path file = dir.path / "report.json";
    REQUIRE(ffc::write_report_json(report, file.string()));
    std::string log;
    CHECK(shell(quote(kValidator) + " " + quote(file.string()), log, dir.path) == 0);
    INFO(log);
    const auto doc = nlohmann::json::parse(slurp(file));
    CHECK(doc["schema"] == "ffconform-report/2");
    CHECK(doc["timestamp"] == "2026-12-17T12:40:00Z");
    CHECK(doc["shard"] == "1/3");
    CHECK(doc["timeout_s"] == 0.5);
    CHECK(doc["mesa_version"] == nlohmann::json{{"modelled", "22.3.6"}, {"loaded", "22.3.6"}, {"matches", true}});
    CHECK(doc["baseline"]["file"] == "known-failures.txt");
    const auto& s = doc["summary"];
    CHECK(s["crashed"] == 1); // timeouts apart
    CHECK(s["timeouts"] == 1);
    CHECK(s["unstable"] == 1);
    CHECK(s["errors"] == 1);
    CHECK(s["failed"] == 1);
    std::set<std::string> first_keys;
    for (const auto& c : doc["cases"]) {
        CAPTURE(c["id"].get<std::string>());
        std::set<std::string> keys;
        for (const auto& item : c.items()) keys.insert(item.key());
        if (first_keys.empty()) first_keys = keys;
        CHECK(keys == first_keys);
    }
    const auto& fail = doc["cases"][1];
    CHECK(fail["max_at"] == nlohmann::json{{"x", 1}, {"y", 2}});
    CHECK(fail["max_channel"] == "R");
    CHECK(fail["ref_at_max"] == nlohmann::json::array({10, 0, 0, 255}));
    CHECK(fail["channels"]["R"]["max_at"] == nlohmann::json{{"x", 1}, {"y", 2}});
    CHECK(fail["channels"]["G"]["max_at"].is_null()); // no difference: no position, not [-1, -1]
    CHECK(fail["knife_edge"]["pixels_differing"] == 1);
    CHECK(fail["images"]["heatmap"] == "images/quad/fail.heatmap.png");
    CHECK(fail["determinism"].is_null());
    const auto& pass = doc["cases"][0];
    CHECK(pass["max_at"].is_null());
    CHECK(pass["message"].is_null());
    CHECK(pass["images"].is_null());
    CHECK(pass["channels"]["R"]["psnr"].is_null()); // +inf: JSON has none
    CHECK(doc["cases"][2]["baseline"] == nlohmann::json{{"outcome", "known"}, {"expected", "xfail"},
                                                        {"reason", "tracked upstream"}, {"pattern", "quad/*"}});
    CHECK(doc["cases"][4]["determinism"] == nlohmann::json{{"stable", false}, {"pixels_differing", 5}, {"max_abs_lsb", 2}});
    const auto& timeout = doc["cases"][5];
    CHECK(timeout["status"] == "timeout");
    CHECK(timeout["pixels"].is_null()); // not compared: no metrics
    CHECK(timeout["max_abs_lsb"].is_null());
    CHECK(timeout["failed_side"] == "test");
}

TEST_CASE("a run with nothing optional set writes null for shard, baseline, Mesa version, and is valid",
          "[report][json]") {
    Scratch dir;
    ffc::RunReport report;
    report.ref.name = "mesa:llvmpipe";
    report.test.name = "shim";
    report.timeout_s = 120;
    report.cases.push_back(compared_case("only", ffc::CaseStatus::pass, 0));
    const fs::path file = dir.path / "report.json";
    REQUIRE(ffc::write_report_json(report, file.string()));
    std::string log;
    CHECK(shell(quote(kValidator) + " " + quote(file.string()), log, dir.path) == 0);
    INFO(log);
    const auto doc = nlohmann::json::parse(slurp(file));
    CHECK(doc["shard"].is_null());
    CHECK(doc["baseline"].is_null());
    CHECK(doc["mesa_version"].is_null());
    CHECK_FALSE(doc["hostname"].get<std::string>().empty());
    CHECK(doc["timestamp"].get<std::string>().size() == 20);
    REQUIRE(ffc::write_junit_xml(report, (dir.path / "junit.xml").string()));
    CHECK(shell("xmllint --noout --schema " + quote(kXsd) + " " + quote((dir.path / "junit.xml").string()), log,
                dir.path) == 0);
}

TEST_CASE("validate-report fails on a report that breaks the schema, naming where", "[report][json]") {
    Scratch dir;
    const fs::path file = dir.path / "report.json";
    REQUIRE(ffc::write_report_json(every_status(), file.string()));
    const auto good = nlohmann::json::parse(slurp(file));
    struct Doctor {
        const char* what;
        std::string where; // what the validator names
        void (*apply)(nlohmann::json&);
    };
    const Doctor doctors[] = {
        {"a key left out of a case", "cases/0: 'message' is a required property",
         [](nlohmann::json& d) { d["cases"][0].erase("message"); }},
        {"a key it does not know", "cases/1: Additional properties are not allowed",
         [](nlohmann::json& d) { d["cases"][1]["differing"] = 3; }},
        {"a position as a pair", "cases/1/max_at: ", [](nlohmann::json& d) { d["cases"][1]["max_at"] = {1, 2}; }},
        {"the old schema", "schema: ", [](nlohmann::json& d) { d["schema"] = "ffconform-report/1"; }},
        {"an unknown status", "cases/2/status: ", [](nlohmann::json& d) { d["cases"][2]["status"] = "flaky"; }},
        {"a summary without timeouts", "summary: 'timeouts' is a required property",
         [](nlohmann::json& d) { d["summary"].erase("timeouts"); }},
    };
    for (const Doctor& doctor : doctors) {
        CAPTURE(doctor.what);
        nlohmann::json bad = good;
        doctor.apply(bad);
        std::ofstream(dir.path / "bad.json") << bad.dump(2);
        std::string log;
        CHECK(shell(quote(kValidator) + " " + quote((dir.path / "bad.json").string()), log, dir.path) == 1);
        CHECK(log.find("bad.json: " + doctor.where) != std::string::npos);
        CHECK(log.find("1 reports, 1 invalid") != std::string::npos);
    }
    std::string log;
    CHECK(shell(quote(kValidator) + " --require 2 " + quote(dir.path.string()), log, dir.path) == 1);
    CHECK(log.find("expected at least 2 reports") != std::string::npos);
}
