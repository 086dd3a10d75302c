// Sweep expansion and scene loading: load_scene_file / load_scene_text (case.h).
#include "ffconform/json.h"
#include "ffconform/scene.h"
#include "ffconform/calls.h"

#include "geometry.h"

#include "ffconform/case.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <unordered_set>
#include <utility>

namespace ffc {

namespace {

using json::Location;
using json::Type;
using json::Value;
using scene::error_text;

constexpr size_t kMaxCases = 100000;

using json::PathPart;

struct Axis {
    std::string path_text;
    std::string key;  // "sweep.axes[N].path", for errors
    std::vector<PathPart> path;
    Location path_loc;
    std::string name;
    std::vector<const Value*> values;
    std::vector<std::string> value_texts;  // as they appear in case ids
};

struct Failure {
    std::string message;
};

// Text of a swept value inside a case id; false for values that cannot name a case (objects, null).
bool id_text(const Value& v, std::string& out) {
    switch (v.type) {
    case Type::Number: out += json::number_text(v.number); return true;
    case Type::String: out += v.text; return true;
    case Type::Bool: out += v.boolean ? "true" : "false"; return true;
    case Type::Array:
        for (size_t i = 0; i < v.items.size(); ++i) {
            if (i) out += ':';
            if (!id_text(v.items[i], out)) return false;
        }
        return true;
    default: return false;
    }
}

std::string count_text(double n) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f", n);
    return buf;
}

bool valid_id(const std::string& id, char& bad) {
    for (char c : id) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_.:=,/+-", c))) {
            bad = c;
            return false;
        }
    }
    return true;
}

enum class Mode { Grid, OneAtATime, Pairwise };

// A covering array of strength 2 over axes of `sizes` values: rows of value indices in which every value of
// every axis meets every value of every other axis at least once. Greedy and deterministic: each row starts
// from the first uncovered pair (axes i < j, then values a, b), then fills the other axes in order, each with
// the value that covers the most still-uncovered pairs with the values already in the row (ties: the lowest
// index). Gives up after `limit` + 1 rows.
std::vector<std::vector<int>> pairwise_rows(const std::vector<size_t>& sizes, size_t limit) {
    const size_t n = sizes.size();
    // One flag per pair of values a, b of axes i < j, at start + a * sizes[j] + b of table (i, j); the
    // tables lie in the order (i, j), so the flags lie in the order of the pairs.
    struct Table {
        size_t i, j, start, end;
    };
    std::vector<Table> tables;
    std::vector<size_t> start(n * n, 0);
    size_t flags = 0;
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) {
            start[i * n + j] = flags;
            tables.push_back({i, j, flags, flags + sizes[i] * sizes[j]});
            flags += sizes[i] * sizes[j];
        }
    std::vector<char> covered(flags, 0);
    auto flag = [&](size_t i, size_t a, size_t j, size_t b) -> char& {
        if (i > j) {
            std::swap(i, j);
            std::swap(a, b);
        }
        return covered[start[i * n + j] + a * sizes[j] + b];
    };
    std::vector<std::vector<int>> rows;
    size_t uncovered = flags;
    size_t next = 0;  // every flag before this one is set
    size_t t = 0;     // the table that holds `next`
    while (uncovered > 0 && rows.size() <= limit) {
        while (covered[next]) ++next;
        while (next >= tables[t].end) ++t;
        const Table& first = tables[t];
        std::vector<int> row(n, -1);
        row[first.i] = static_cast<int>((next - first.start) / sizes[first.j]);
        row[first.j] = static_cast<int>((next - first.start) % sizes[first.j]);
        for (size_t k = 0; k < n; ++k) {
            if (row[k] >= 0) continue;
            size_t best = 0, best_gain = 0;
            for (size_t v = 0; v < sizes[k]; ++v) {
                size_t gain = 0;
                for (size_t m = 0; m < n; ++m)
                    if (row[m] >= 0 && !flag(k, v, m, static_cast<size_t>(row[m]))) ++gain;
                if (gain > best_gain) {
                    best = v;
                    best_gain = gain;
                }
            }
            row[k] = static_cast<int>(best);
        }
        for (const Table& p : tables) {
            char& f = flag(p.i, static_cast<size_t>(row[p.i]), p.j, static_cast<size_t>(row[p.j]));
            if (!f) --uncovered;
            f = 1;
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

class Expander {
  public:
    explicit Expander(const std::string& origin) : origin_(origin) {}

    [[noreturn]] void fail(Location loc, const std::string& path, const std::string& what) const {
        throw Failure{error_text(origin_, loc, path, what)};
    }

    // Puts `value` at `axis.path` in `root`, creating missing object keys on the way.
    void substitute(Value& root, const Axis& axis, const Value& value) const {
        const std::string why = json::put_at_path(root, axis.path, value, axis.path_loc);
        if (!why.empty()) fail(axis.path_loc, axis.key, "\"" + axis.path_text + "\": " + why);
    }

    std::vector<Case> run(const Value& root, const std::string& default_name) {
        std::vector<Case> cases = expand(root, default_name);
        if (const Value* expect = root.find("expect")) attach_expect(cases, *expect);
        return cases;
    }

  private:
    const std::string& origin_;

    std::vector<Case> expand(const Value& root, const std::string& default_name) {
        if (!root.is(Type::Object)) {
            // Let the scene parser word the error.
            auto r = scene::parse_scene(root, origin_, default_name);
            throw Failure{r ? std::string("unreachable") : r.error().message};
        }
        Value base = root;
        base.erase("sweep");
        base.erase("description");  // free text: not part of what is rendered or cached
        base.erase("expect");       // a judgement of the frame, not part of it (attach_expect reads it)
        std::string name = default_name;
        if (const Value* n = base.find("name"); n && n->is(Type::String)) name = n->text;
        else if (!n && !scene::valid_name(default_name))
            fail({}, "", "the file name \"" + default_name +
                             "\" is not a valid case name; add a \"name\" key of letters, digits, '_', '.' and '-'");

        const Value* sweep = root.find("sweep");
        if (!sweep) return {make_case(base, name, name)};

        Mode mode = Mode::Grid;
        std::vector<Axis> axes = read_sweep(*sweep, mode);
        if (mode == Mode::Pairwise && axes.size() < 2) mode = Mode::Grid;  // no pairs: every value once

        std::vector<Case> cases;
        std::unordered_set<std::string> ids;
        auto add = [&](const std::vector<int>& pick) {
            Value v = base;
            std::string id = name + "/";
            bool first = true;
            for (size_t a = 0; a < axes.size(); ++a) {
                if (pick[a] < 0) continue;
                substitute(v, axes[a], *axes[a].values[static_cast<size_t>(pick[a])]);
                id += (first ? "" : ",") + axes[a].name + "=" + axes[a].value_texts[static_cast<size_t>(pick[a])];
                first = false;
            }
            if (!ids.insert(id).second) fail(sweep->loc, "sweep", "case id \"" + id + "\" appears twice; expected unique ids");
            cases.push_back(make_case(v, name, id));
        };

        if (mode == Mode::Grid) {
            double total = 1;
            std::string product;
            for (const Axis& a : axes) {
                total *= static_cast<double>(a.values.size());
                product += (product.empty() ? "" : " x ") + std::to_string(a.values.size());
            }
            if (total > kMaxCases)
                fail(sweep->loc, "sweep",
                     "the grid has " + count_text(total) + " cases (" + product + "), more than the limit of " +
                         std::to_string(kMaxCases) + "; expected fewer axes or values");
            std::vector<int> pick(axes.size(), 0);
            while (true) {
                add(pick);
                // Odometer: the last axis varies fastest.
                size_t a = axes.size();
                while (a > 0) {
                    --a;
                    if (++pick[a] < static_cast<int>(axes[a].values.size())) break;
                    pick[a] = 0;
                    if (a == 0) return cases;
                }
            }
        }
        if (mode == Mode::Pairwise) {
            // Every value pair of the two largest axes needs a case of its own.
            std::vector<size_t> sizes;
            for (const Axis& a : axes) sizes.push_back(a.values.size());
            std::vector<size_t> sorted = sizes;
            std::sort(sorted.begin(), sorted.end(), std::greater<>());
            if (static_cast<double>(sorted[0]) * static_cast<double>(sorted[1]) > kMaxCases)
                fail(sweep->loc, "sweep",
                     "pairwise needs at least " + count_text(static_cast<double>(sorted[0]) * sorted[1]) +
                         " cases (" + std::to_string(sorted[0]) + " x " + std::to_string(sorted[1]) +
                         ", the two largest axes), more than the limit of " + std::to_string(kMaxCases) +
                         "; expected fewer values");
            std::vector<std::vector<int>> rows = pairwise_rows(sizes, kMaxCases);
            if (rows.size() > kMaxCases)
                fail(sweep->loc, "sweep",
                     "pairwise gives more cases than the limit of " + std::to_string(kMaxCases) +
                         "; expected fewer axes or values");
            for (const std::vector<int>& row : rows) add(row);
            return cases;
        }
        size_t total = 0;
        for (const Axis& a : axes) total += a.values.size();
        if (total > kMaxCases)
            fail(sweep->loc, "sweep",
                 "one_at_a_time gives " + std::to_string(total) + " cases, more than the limit of " +
                     std::to_string(kMaxCases) + "; expected fewer values");
        for (size_t a = 0; a < axes.size(); ++a)
            for (size_t k = 0; k < axes[a].values.size(); ++k) {
                std::vector<int> pick(axes.size(), -1);
                pick[a] = static_cast<int>(k);
                add(pick);
            }
        return cases;
    }

    // The start of an error message about the value at `loc`, key path `key`: "ORIGIN:L:C: error: KEY".
    std::string where(Location loc, const std::string& key) const {
        return error_text(origin_, loc, "", "") + key;
    }

    static std::string got_type(const Value& v) { return std::string("got ") + json::describe(v.type); }

    // A backend pattern: any string here; the CLI checks it against the backend names it knows.
    BackendPattern pattern(const Value& v, const std::string& key) const {
        if (!v.is(Type::String) || v.text.empty())
            fail(v.loc, key,
                 "expected a backend name or family (\"mesa:llvmpipe\", \"shim:*\"), " +
                     (v.is(Type::String) ? std::string("got an empty string") : got_type(v)));
        return {v.text, where(v.loc, key)};
    }

    void check_keys(const Value& v, const std::string& key,
                    std::initializer_list<std::string_view> allowed) const {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        if (!v.is(Type::Object)) fail(v.loc, key, "expected an object with keys " + list + ", " + got_type(v));
        for (size_t i = 0; i < v.keys.size(); ++i) {
            if (std::find(allowed.begin(), allowed.end(), v.keys[i]) != allowed.end()) continue;
            std::string hint;
            for (auto a : allowed)
                if (scene::edit_distance(v.keys[i], a) < 3) hint = "; did you mean \"" + std::string(a) + "\"?";
            fail(v.key_locs[i], key, "unknown key \"" + v.keys[i] + "\"; expected one of " + list + hint);
        }
    }

    // Scene key "expect" (case.h, Expectation), read after the sweep is expanded: "cases" selects cases
    // by their label, the text of the case id after "<name>/" ("at=0:0:0:1", "n=tiny,normalize=true"),
    // compared whole.
    void attach_expect(std::vector<Case>& cases, const Value& expect) const {
        check_keys(expect, "expect", {"finite", "differ", "broken"});
        // A scene without a sweep has one case, whose id is the name: it has no label.
        auto label_of = [](const Case& c) {
            size_t slash = c.id.find('/');
            return slash == std::string::npos ? std::string() : c.id.substr(slash + 1);
        };
        const bool swept = !cases.empty() && !label_of(cases[0]).empty();
        Expectation common;
        if (const Value* finite = expect.find("finite")) {
            if (!finite->is(Type::Array))
                fail(finite->loc, "expect.finite",
                     "expected an array of backend names or families, " + got_type(*finite));
            for (size_t i = 0; i < finite->items.size(); ++i) {
                const std::string key = "expect.finite[" + std::to_string(i) + "]";
                BackendPattern p = pattern(finite->items[i], key);
                for (size_t k = 0; k < common.finite.size(); ++k)
                    if (common.finite[k].text == p.text)
                        fail(finite->items[i].loc, key,
                             "\"" + p.text + "\" is already expect.finite[" + std::to_string(k) +
                                 "]; expected each backend once");
                common.finite.push_back(std::move(p));
            }
        }
        for (Case& c : cases) c.expect.finite = common.finite;
        attach_broken(cases, expect);
        const Value* differ = expect.find("differ");
        if (!differ) return;
        if (!differ->is(Type::Array))
            fail(differ->loc, "expect.differ",
                 "expected an array of {\"between\", \"cases\", \"why\"} objects, " + got_type(*differ));
        for (size_t j = 0; j < differ->items.size(); ++j) {
            const Value& entry = differ->items[j];
            const std::string key = "expect.differ[" + std::to_string(j) + "]";
            check_keys(entry, key, {"between", "cases", "why"});
            KnownDeviation d;
            d.key = key;
            const Value* between = entry.find("between");
            if (!between)
                fail(entry.loc, key, "missing key \"between\"; expected the two backends that differ, e.g. "
                                     "[\"mesa:llvmpipe\", \"shim:spec\"]");
            if (!between->is(Type::Array) || between->items.size() != 2)
                fail(between->loc, key + ".between",
                     "expected an array of 2 backend names or families, " +
                         (between->is(Type::Array) ? "got " + std::to_string(between->items.size()) +
                                                         (between->items.size() == 1 ? " element" : " elements")
                                                   : got_type(*between)));
            for (size_t k = 0; k < 2; ++k)
                d.between[k] = pattern(between->items[k], key + ".between[" + std::to_string(k) + "]");
            if (d.between[0].text == d.between[1].text)
                fail(between->items[1].loc, key + ".between[1]",
                     "\"" + d.between[1].text + "\" is also between[0]; expected two different backends");
            const Value* why = entry.find("why");
            if (!why)
                fail(entry.loc, key,
                     "missing key \"why\"; expected a sentence saying why these backends differ");
            if (!why->is(Type::String) || why->text.empty())
                fail(why->loc, key + ".why",
                     "expected a sentence saying why these backends differ, " +
                         (why->is(Type::String) ? std::string("got an empty string") : got_type(*why)));
            d.why = why->text;
            std::vector<bool> selected(cases.size(), true);
            if (const Value* which = entry.find("cases")) {
                const std::string ckey = key + ".cases";
                if (!swept)
                    fail(which->loc, ckey,
                         "the scene has no sweep, so its one case \"" +
                             (cases.empty() ? std::string() : cases[0].id) +
                             "\" has no label to select; expected no \"cases\" (the entry then applies to "
                             "that case)");
                if (!which->is(Type::Array) || which->items.empty())
                    fail(which->loc, ckey,
                         "expected a non-empty array of case labels (the text of a case id after \"" +
                             scene_name(cases[0]) + "/\"), " +
                             (which->is(Type::Array) ? std::string("got an empty array") : got_type(*which)));
                selected.assign(cases.size(), false);
                for (size_t k = 0; k < which->items.size(); ++k) {
                    const Value& v = which->items[k];
                    const std::string vkey = ckey + "[" + std::to_string(k) + "]";
                    if (!v.is(Type::String))
                        fail(v.loc, vkey,
                             "expected a case label like \"" + label_of(cases[0]) + "\", " + got_type(v));
                    for (size_t q = 0; q < k; ++q)
                        if (which->items[q].is(Type::String) && which->items[q].text == v.text)
                            fail(v.loc, vkey, "\"" + v.text + "\" is already cases[" + std::to_string(q) +
                                                  "]; expected each case once");
                    bool found = false;
                    for (size_t i = 0; i < cases.size(); ++i)
                        if (label_of(cases[i]) == v.text) selected[i] = found = true;
                    if (!found) {
                        std::string labels;
                        const size_t shown = std::min<size_t>(cases.size(), 12);
                        for (size_t i = 0; i < shown; ++i) labels += (i ? ", " : "") + label_of(cases[i]);
                        if (shown < cases.size())
                            labels += " and " + std::to_string(cases.size() - shown) +
                                      " more (`ffconform list` prints the ids)";
                        fail(v.loc, vkey,
                             "\"" + v.text + "\" is no case of this scene; expected the text after \"" +
                                 scene_name(cases[0]) + "/\" of one of its case ids: " + labels);
                    }
                }
            }
            for (size_t i = 0; i < cases.size(); ++i)
                if (selected[i]) cases[i].expect.differ.push_back(d);
        }
    }

    // Scene key "expect.broken" (case.h, KnownBreak): curve properties these backends break, for every case.
    void attach_broken(std::vector<Case>& cases, const Value& expect) const {
        const Value* broken = expect.find("broken");
        if (!broken) return;
        if (!broken->is(Type::Array))
            fail(broken->loc, "expect.broken",
                 "expected an array of {\"backends\", \"property\", \"why\"} objects, " + got_type(*broken));
        for (size_t j = 0; j < broken->items.size(); ++j) {
            const Value& entry = broken->items[j];
            const std::string key = "expect.broken[" + std::to_string(j) + "]";
            check_keys(entry, key, {"backends", "property", "why"});
            KnownBreak b;
            b.key = key;
            const Value* backends = entry.find("backends");
            if (!backends)
                fail(entry.loc, key, "missing key \"backends\"; expected the backends that break the property, "
                                     "e.g. [\"mesa:*\"]");
            if (!backends->is(Type::Array) || backends->items.empty())
                fail(backends->loc, key + ".backends",
                     "expected a non-empty array of backend names or families, " +
                         (backends->is(Type::Array) ? std::string("got an empty array") : got_type(*backends)));
            for (size_t k = 0; k < backends->items.size(); ++k) {
                const std::string bkey = key + ".backends[" + std::to_string(k) + "]";
                BackendPattern p = pattern(backends->items[k], bkey);
                for (size_t q = 0; q < b.backends.size(); ++q)
                    if (b.backends[q].text == p.text)
                        fail(backends->items[k].loc, bkey,
                             "\"" + p.text + "\" is already backends[" + std::to_string(q) +
                                 "]; expected each backend once");
                b.backends.push_back(std::move(p));
            }
            const Value* property = entry.find("property");
            if (!property)
                fail(entry.loc, key, "missing key \"property\"; expected the curve property that breaks, "
                                     "e.g. \"steps\"");
            if (!property->is(Type::String) || property->text.empty())
                fail(property->loc, key + ".property",
                     "expected the name of a curve property (monotonic, steps, steps8, clamp, cutoff), " +
                         (property->is(Type::String) ? std::string("got an empty string") : got_type(*property)));
            b.property = property->text;
            b.property_where = where(property->loc, key + ".property");
            const Value* why = entry.find("why");
            if (!why)
                fail(entry.loc, key, "missing key \"why\"; expected a sentence saying why the property breaks");
            if (!why->is(Type::String) || why->text.empty())
                fail(why->loc, key + ".why",
                     "expected a sentence saying why the property breaks, " +
                         (why->is(Type::String) ? std::string("got an empty string") : got_type(*why)));
            b.why = why->text;
            for (Case& c : cases) c.expect.broken.push_back(b);
        }
    }

    static std::string scene_name(const Case& c) { return c.id.substr(0, c.id.find('/')); }

    Case make_case(const Value& v, const std::string& name, const std::string& id) const {
        auto s = scene::parse_scene(v, origin_, name);
        if (!s) throw Failure{s.error().message};
        // call-order probes: the stated calls as the call stream checks them, vertex indices against the geometry.
        if (!s->calls.empty()) {
            std::vector<std::size_t> vertices(s->objects.size(), 0);
            for (const auto& c : s->calls)
                if (c.vertex >= 0 && vertices[static_cast<std::size_t>(c.object)] == 0)
                    vertices[static_cast<std::size_t>(c.object)] =
                        geometry::generate(s->objects[static_cast<std::size_t>(c.object)]).positions.size();
            if (auto placed = calls::scene_calls(*s, origin_, vertices); !placed) throw Failure{placed.error().message};
        }
        char bad = 0;
        if (!valid_id(id, bad))
            fail({}, "", "case id \"" + id + "\" holds '" + std::string(1, bad) +
                             "'; expected only letters, digits and _ . : = , / + -");
        return ffc::make_case(std::make_shared<const Scene>(std::move(*s)), id, origin_);
    }

    std::vector<Axis> read_sweep(const Value& sweep, Mode& mode) {
        if (!sweep.is(Type::Object)) fail(sweep.loc, "sweep", "expected an object with \"axes\" and \"mode\", got " + std::string(json::describe(sweep.type)));
        for (size_t i = 0; i < sweep.keys.size(); ++i)
            if (sweep.keys[i] != "mode" && sweep.keys[i] != "axes")
                fail(sweep.key_locs[i], "sweep", "unknown key \"" + sweep.keys[i] + "\"; expected one of mode, axes");
        if (const Value* m = sweep.find("mode")) {
            if (m->is(Type::String) && m->text == "grid") mode = Mode::Grid;
            else if (m->is(Type::String) && m->text == "one_at_a_time") mode = Mode::OneAtATime;
            else if (m->is(Type::String) && m->text == "pairwise") mode = Mode::Pairwise;
            else if (m->is(Type::String))
                fail(m->loc, "sweep.mode",
                     "unknown value \"" + m->text + "\"; expected one of grid, one_at_a_time, pairwise");
            else
                fail(m->loc, "sweep.mode",
                     "expected a string (one of grid, one_at_a_time, pairwise), got " +
                         std::string(json::describe(m->type)));
        }
        const Value* axes_v = sweep.find("axes");
        if (!axes_v) fail(sweep.loc, "sweep", "missing key \"axes\"; expected an array of {\"path\", \"values\"} objects");
        if (!axes_v->is(Type::Array) || axes_v->items.empty())
            fail(axes_v->loc, "sweep.axes",
                 "expected a non-empty array of axes, got " +
                     (axes_v->is(Type::Array) ? std::string("an empty array") : std::string(json::describe(axes_v->type))));
        std::vector<Axis> axes;
        for (size_t i = 0; i < axes_v->items.size(); ++i) {
            const Value& a = axes_v->items[i];
            std::string p = "sweep.axes[" + std::to_string(i) + "]";
            if (!a.is(Type::Object)) fail(a.loc, p, "expected an object with \"path\" and \"values\", got " + std::string(json::describe(a.type)));
            for (size_t k = 0; k < a.keys.size(); ++k)
                if (a.keys[k] != "path" && a.keys[k] != "name" && a.keys[k] != "values" && a.keys[k] != "labels")
                    fail(a.key_locs[k], p, "unknown key \"" + a.keys[k] + "\"; expected one of path, name, values, labels");
            Axis axis;
            const Value* path = a.find("path");
            if (!path) fail(a.loc, p, "missing key \"path\"; expected a key path like \"lights[0].spot_cutoff\"");
            if (!path->is(Type::String)) fail(path->loc, p + ".path", "expected a string, got " + std::string(json::describe(path->type)));
            axis.path_text = path->text;
            axis.path_loc = path->loc;
            axis.key = p + ".path";
            if (!json::parse_key_path(path->text, axis.path))
                fail(path->loc, p + ".path",
                     "\"" + path->text + "\" is not a key path; expected names and [index] joined by '.', like \"lights[0].spot_cutoff\"");
            if (axis.path[0].key == "sweep" || axis.path[0].key == "name" || axis.path[0].key == "expect")
                fail(path->loc, p + ".path", "\"" + axis.path[0].key + "\" cannot be swept; expected a key of the scene");
            // Default name: the last key, with any trailing indices as ".N" ("clear_color[0]" -> "clear_color.0").
            size_t last = axis.path.size();
            while (last > 0 && axis.path[last - 1].key.empty()) --last;
            axis.name = axis.path[last - 1].key;
            for (size_t k = last; k < axis.path.size(); ++k) axis.name += "." + std::to_string(axis.path[k].index);
            if (const Value* n = a.find("name")) {
                if (!n->is(Type::String)) fail(n->loc, p + ".name", "expected a string, got " + std::string(json::describe(n->type)));
                if (!scene::valid_name(n->text))
                    fail(n->loc, p + ".name", "\"" + n->text + "\" is not a valid axis name; expected letters, digits, '_', '.' and '-' only");
                axis.name = n->text;
            }
            for (size_t k = 0; k < axes.size(); ++k)
                if (axes[k].name == axis.name)
                    fail(a.find("name") ? a.find("name")->loc : path->loc, p,
                         "axis name \"" + axis.name + "\" is already used by sweep.axes[" + std::to_string(k) +
                             "]; expected distinct names (add \"name\")");
            const Value* values = a.find("values");
            if (!values) fail(a.loc, p, "missing key \"values\"; expected a non-empty array of values");
            if (!values->is(Type::Array) || values->items.empty())
                fail(values->loc, p + ".values",
                     "expected a non-empty array of values, got " +
                         (values->is(Type::Array) ? std::string("an empty array") : std::string(json::describe(values->type))));
            // "labels": the values' names in case ids, one per value; then a value may be anything,
            // objects included (a whole light, a whole object).
            const Value* labels = a.find("labels");
            if (labels && (!labels->is(Type::Array) || labels->items.size() != values->items.size()))
                fail(labels->loc, p + ".labels",
                     "expected an array of " + std::to_string(values->items.size()) + " strings, one per value");
            for (size_t k = 0; k < values->items.size(); ++k) {
                const Value& v = values->items[k];
                std::string vp = p + ".values[" + std::to_string(k) + "]";
                std::string text;
                if (labels) {
                    const Value& label = labels->items[k];
                    std::string lp = p + ".labels[" + std::to_string(k) + "]";
                    if (!label.is(Type::String) || !scene::valid_name(label.text))
                        fail(label.loc, lp, "expected a label of letters, digits, '_', '.' and '-', got " +
                                                (label.is(Type::String) ? "\"" + label.text + "\"" : std::string(json::describe(label.type))));
                    text = label.text;
                } else if (!id_text(v, text))
                    fail(v.loc, vp, "expected a number, string, bool or array of them, got " + std::string(json::describe(v.type)) +
                                        " (give the axis \"labels\" to sweep objects)");
                for (size_t q = 0; q < axis.value_texts.size(); ++q)
                    if (axis.value_texts[q] == text)
                        fail(v.loc, vp, "\"" + text + "\" is already values[" + std::to_string(q) +
                                            "] of this axis; expected distinct values");
                axis.values.push_back(&v);
                axis.value_texts.push_back(text);
            }
            axes.push_back(std::move(axis));
        }
        return axes;
    }
};

} // namespace

Result<std::vector<Case>> load_scene_text(std::string_view text, const std::string& origin) {
    auto root = json::parse(text, origin);
    if (!root) return root.error();
    try {
        std::string stem = std::filesystem::path(origin).stem().string();
        return Expander(origin).run(*root, stem);
    } catch (const Failure& f) {
        return Error{f.message};
    }
}

Result<std::string> read_input_file(const std::string& path, const std::string& kind) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        return Error{path + ": error: cannot open " + kind + ": " + std::strerror(EISDIR)};
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path + ": error: cannot open " + kind + ": " + std::strerror(errno)};
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return Error{path + ": error: cannot read " + kind + ": " + std::strerror(errno)};
    return text.str();
}

Result<std::vector<Case>> load_scene_file(const std::string& path) {
    auto text = read_input_file(path, "scene file");
    if (!text) return text.error();
    return load_scene_text(*text, path);
}

} // namespace ffc
