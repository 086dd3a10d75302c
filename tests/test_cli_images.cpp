// The images of a run's cases: every case that keeps its images gets a file of each kind, whatever the length
// of its id.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <set>

using namespace ffc::test;
namespace fs = std::filesystem;

TEST_CASE("run --keep-images writes the four images and the pixels sidecar of every case, also of ids longer than a file name may be",
          "[cli][images]") {
    // A pairwise sweep of many material keys: its case ids run to nearly 400 bytes.
    const std::string scene = source_path("scenes/suites/default/model-materials.json");
    TempDir dir;
    auto r = run_ffconform("run " + shell_quote(scene) + " --keep-images --out " + shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("cannot") == std::string::npos);
    auto report = read_json(dir / "out/report.json");
    std::set<std::string> files;
    std::size_t longest_id = 0, knife_masks = 0;
    for (const auto& c : report["cases"]) {
        longest_id = std::max(longest_id, c["id"].get<std::string>().size());
        REQUIRE(c["images"].size() == 6);
        for (const char* kind : {"ref", "test", "diff", "heatmap", "pixels"}) CHECK(c["images"][kind].is_string());
        knife_masks += c["images"]["knife"].is_string(); // where the case has a knife-edge mask
        for (const auto& [kind, file] : c["images"].items()) {
            if (file.is_null()) continue;
            CAPTURE(c["id"], kind, file);
            CHECK(fs::is_regular_file(dir.path / "out" / file.get<std::string>()));
            CHECK(files.insert(file.get<std::string>()).second); // no two cases share a file
        }
    }
    CHECK(longest_id > 255);
    CHECK(files.size() == 5 * report["cases"].size() + knife_masks);
}
