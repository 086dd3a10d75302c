// Delta debugging over the typed scene (ffconform/reduce.h): the passes and ddmin; the predicate is the caller's.
#include "ffconform/reduce.h"

#include "ffconform/as_triangles.h"
#include "ffconform/json.h"

#include "ddmin.h"

#include <algorithm>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace ffc {

namespace {

using scene::Object;
using scene::ObjectType;
using scene::Scene;

// A candidate of a pass: the scene and what it changed; nullopt where the edit makes no valid scene (a cone whose
// radius and top radius would both be 0), which is no candidate at all.
struct Candidate {
    Scene scene;
    std::string change;
};
// `removed`: the items (positions in the pass's base scene, ascending) the candidate goes without; `alive`: those
// the scene in force still has, whose positions in it (their places in `alive`) the step names.
using MakeCandidate = std::function<Result<std::optional<Candidate>>(const std::vector<std::size_t>& removed,
                                                                     const std::vector<std::size_t>& alive)>;

// Where the items of `removed` that are still alive sit in the scene in force.
std::vector<std::size_t> now_numbered(const std::vector<std::size_t>& removed, const std::vector<std::size_t>& alive) {
    std::vector<std::size_t> out;
    for (std::size_t r : removed)
        if (auto it = std::lower_bound(alive.begin(), alive.end(), r); it != alive.end() && *it == r)
            out.push_back(std::size_t(it - alive.begin()));
    return out;
}

// "3", "1,2", "0-3", "0-3,7": positions, ascending, in ranges.
std::string positions_text(const std::vector<std::size_t>& positions) {
    std::string out;
    for (std::size_t i = 0; i < positions.size();) {
        std::size_t j = i;
        while (j + 1 < positions.size() && positions[j + 1] == positions[j] + 1) ++j;
        if (!out.empty()) out += ",";
        out += std::to_string(positions[i]);
        if (j > i) out += (j == i + 1 ? "," : "-") + std::to_string(positions[j]);
        i = j + 1;
    }
    return out;
}

class Reducer {
  public:
    Reducer(const Scene& start, const StillFails& still_fails, const std::function<void(const ReduceStep&)>& on_step,
            const ReduceOptions& options)
        : still_fails_(still_fails), on_step_(on_step), options_(options) {
        result_.scene = start;
    }

    Result<ReduceResult> run() {
        for (;;) {
            const std::string round_start = scene::canonical_text(current());
            for (auto pass : {&Reducer::lights, &Reducer::objects, &Reducer::image, &Reducer::parameters,
                              &Reducer::tessellation, &Reducer::triangles}) {
                if (Status s = (this->*pass)(); !s) return s.error();
                if (bounded()) {
                    result_.fixed_point = false;
                    return result_;
                }
            }
            // A round that ends where it started (nothing kept, or a triangle list put back) is the fixed point.
            if (scene::canonical_text(current()) == round_start) return result_;
        }
    }

  private:
    const Scene& current() const { return result_.scene; }
    bool bounded() const { return result_.steps >= options_.max_steps; }

    // One candidate: tried unless it is the scene in force or was tried before; kept when it still fails.
    Result<bool> attempt(const Candidate& candidate) {
        const std::string text = scene::canonical_text(candidate.scene);
        if (text == scene::canonical_text(current()) || tried_.count(text) || bounded()) return false;
        ++result_.steps;
        auto fails = still_fails_(candidate.scene);
        if (!fails) return fails.error();
        on_step_(ReduceStep{candidate.change, *fails, ""});
        if (!*fails) {
            tried_.insert(text);
            return false;
        }
        ++result_.kept;
        result_.scene = candidate.scene;
        return true;
    }

    // ddmin (ddmin.h) over `count` items of the scene in force (the scene when it starts), `make` building the scene
    // without a set of them (positions at the start, ascending). At single items nothing more can go: the rounds of
    // the passes repeat until none keeps anything, so the result is 1-minimal.
    Status ddmin(std::size_t count, const MakeCandidate& make) {
        return ffc::ddmin(
            count,
            [&](const std::vector<std::size_t>& removed, const std::vector<std::size_t>& alive) {
                return try_removing(make, removed, alive);
            },
            [&] { return bounded(); });
    }

    Result<bool> try_removing(const MakeCandidate& make, const std::vector<std::size_t>& removed,
                              const std::vector<std::size_t>& alive) {
        auto candidate = make(removed, alive);
        if (!candidate) return candidate.error();
        if (!*candidate) return false;
        return attempt(**candidate);
    }

    // ---- the passes -------------------------------------------------------------------------------------------
    // Each list pass starts from the scene in force and builds every candidate from it (`base`), so positions
    // named in a ddmin stay those of the base; the step text renumbers them to the scene in force.
    Status lights() {
        const Scene base = current();
        return ddmin(base.lights.size(), [&](const std::vector<std::size_t>& removed,
                                             const std::vector<std::size_t>& alive) -> Result<std::optional<Candidate>> {
            Candidate c{base, ""};
            c.scene.lights.clear();
            std::string names;
            for (std::size_t i = 0; i < base.lights.size(); ++i) {
                if (!std::binary_search(removed.begin(), removed.end(), i)) c.scene.lights.push_back(base.lights[i]);
                else if (std::binary_search(alive.begin(), alive.end(), i))
                    names += std::string(names.empty() ? "" : ", ") + "GL_LIGHT" + std::to_string(base.lights[i].index);
            }
            c.change = "lights[" + positions_text(now_numbered(removed, alive)) + "] (" + names + ") removed";
            return std::optional<Candidate>(std::move(c));
        });
    }

    Status objects() {
        const Scene base = current();
        return ddmin(base.objects.size(), [&](const std::vector<std::size_t>& removed,
                                              const std::vector<std::size_t>& alive) -> Result<std::optional<Candidate>> {
            std::vector<Object> kept;
            for (std::size_t i = 0; i < base.objects.size(); ++i)
                if (!std::binary_search(removed.begin(), removed.end(), i)) kept.push_back(base.objects[i]);
            auto edited = scene::with_objects(base, std::move(kept));
            if (!edited) return edited.error();
            return std::optional<Candidate>(
                Candidate{std::move(*edited), "objects[" + positions_text(now_numbered(removed, alive)) + "] removed"});
        });
    }

    Status image() {
        for (;;) {
            const int w = current().width, h = current().height;
            bool kept = false;
            const std::pair<int, int> sizes[] = {{std::max(1, w / 2), std::max(1, h / 2)},
                                                 {std::max(1, w / 2), h},
                                                 {w, std::max(1, h / 2)}};
            for (auto [nw, nh] : sizes) {
                if (nw == w && nh == h) continue;
                Candidate c{current(), "size " + std::to_string(w) + "x" + std::to_string(h) + " -> " +
                                           std::to_string(nw) + "x" + std::to_string(nh)};
                c.scene.width = nw;
                c.scene.height = nh;
                auto tried = attempt(c);
                if (!tried) return tried.error();
                if ((kept = *tried)) break;
            }
            if (!kept) return Ok{};
        }
    }

    Status parameters() {
        const Scene base = current();
        std::vector<std::string> paths;
        stated_paths(scene::to_dom(base), "", paths);
        return ddmin(paths.size(), [&](const std::vector<std::size_t>& removed,
                                       const std::vector<std::size_t>& alive) -> Result<std::optional<Candidate>> {
            Scene s = base;
            std::string names;
            for (std::size_t i : removed) {
                auto edited = scene::with_default(s, paths[i]);
                if (!edited) return std::optional<Candidate>(); // no valid scene (the error says why; no candidate)
                s = std::move(*edited);
            }
            // Named by what the scene in force still states (earlier kept removals are already there).
            for (std::size_t i : removed)
                if (std::binary_search(alive.begin(), alive.end(), i)) names += (names.empty() ? "" : ", ") + paths[i];
            return std::optional<Candidate>(Candidate{std::move(s), names + " put back to GL's initial state"});
        });
    }

    // The key paths a scene DOM states that are parameters with an initial state, children before the object that
    // holds them ("color_material.face" before "color_material"), in the DOM's order.
    static void stated_paths(const json::Value& dom, const std::string& prefix, std::vector<std::string>& out) {
        static const std::set<std::string> kNotParameters = {
            "name", "size", "tolerance", "isolate", "index", "type", "slices", "stacks", "rings", "sides", "divisions"};
        static const std::set<std::string> kHolders = {"light_model", "material", "front_and_back", "front", "back"};
        for (std::size_t i = 0; i < dom.keys.size(); ++i) {
            const std::string& key = dom.keys[i];
            const json::Value& v = dom.items[i];
            // "size" and "divisions" are an object's tessellation or extent as well as the image's size; at the
            // top level "size" is the image (the image pass), in an object it is the extent, a parameter.
            const bool object_size = key == "size" && prefix.rfind("objects[", 0) == 0;
            if (kNotParameters.count(key) && !object_size) continue;
            const std::string path = prefix.empty() ? key : prefix + "." + key;
            if ((key == "lights" || key == "objects") && v.is(json::Type::Array)) {
                for (std::size_t k = 0; k < v.items.size(); ++k)
                    stated_paths(v.items[k], path + "[" + std::to_string(k) + "]", out);
                continue;
            }
            if (v.is(json::Type::Object)) {
                stated_paths(v, path, out);
                if (kHolders.count(key)) continue; // a holder's state is its members
            }
            out.push_back(path);
        }
    }

    Status tessellation() {
        for (std::size_t i = 0; i < current().objects.size(); ++i) {
            struct Knob {
                const char* key;
                int Object::*member;
                int minimum;
            };
            std::vector<Knob> knobs;
            switch (current().objects[i].type) {
            case ObjectType::Sphere: knobs = {{"slices", &Object::slices, 3}, {"stacks", &Object::stacks, 2}}; break;
            case ObjectType::Cylinder:
            case ObjectType::Cone: knobs = {{"slices", &Object::slices, 3}, {"stacks", &Object::stacks, 1}}; break;
            case ObjectType::Torus: knobs = {{"rings", &Object::rings, 3}, {"sides", &Object::sides, 3}}; break;
            case ObjectType::Cube: knobs = {{"divisions", &Object::cube_divisions, 1}}; break;
            case ObjectType::Plane: break;
            case ObjectType::Triangles: break;
            case ObjectType::BezierPatch: break; // evaluators: its nets and grid stay as they are
            }
            const std::string at = "objects[" + std::to_string(i) + "]";
            for (const Knob& k : knobs)
                for (;;) {
                    const int v = current().objects[i].*k.member;
                    if (v <= k.minimum) break;
                    const int lower = std::max(k.minimum, v / 2);
                    auto edited = scene::with_value(current(), at + "." + k.key, json::Value::make_number(lower));
                    if (!edited) return edited.error();
                    auto kept = attempt({std::move(*edited), at + "." + k.key + " " + std::to_string(v) + " -> " +
                                                                 std::to_string(lower)});
                    if (!kept) return kept.error();
                    if (!*kept) break;
                }
            if (current().objects[i].type == ObjectType::Plane)
                for (int axis = 0; axis < 2; ++axis)
                    for (;;) {
                        auto d = current().objects[i].plane_divisions;
                        if (d[axis] <= 1) break;
                        const int before = d[axis];
                        d[axis] = std::max(1, before / 2);
                        auto edited = scene::with_value(
                            current(), at + ".divisions",
                            json::Value::make_array({json::Value::make_number(d[0]), json::Value::make_number(d[1])}));
                        if (!edited) return edited.error();
                        auto kept = attempt({std::move(*edited), at + ".divisions[" + std::to_string(axis) + "] " +
                                                                     std::to_string(before) + " -> " +
                                                                     std::to_string(d[axis])});
                        if (!kept) return kept.error();
                        if (!*kept) break;
                    }
        }
        return Ok{};
    }

    Status triangles() {
        for (std::size_t i = 0; i < current().objects.size() && !bounded(); ++i) {
            const std::string at = "objects[" + std::to_string(i) + "]";
            const Scene before = current();
            const Object& o = before.objects[i];
            if (o.type == ObjectType::BezierPatch) continue; // evaluated by GL: no triangles of its own to cut
            const bool generated = o.type != ObjectType::Triangles;
            if (generated) {
                std::vector<Object> objects = before.objects;
                objects[i] = as_triangles(o);
                auto edited = scene::with_objects(before, std::move(objects));
                if (!edited) return edited.error();
                if (tried_.count(scene::canonical_text(*edited))) continue;
                if (options_.same_frame) {
                    auto same = options_.same_frame(before, *edited);
                    if (!same) return same.error();
                    if (!*same) {
                        tried_.insert(scene::canonical_text(*edited));
                        on_step_(ReduceStep{at + " as its " + std::to_string(edited->objects[i].positions.size() / 3) +
                                                " triangles: the frame differs, so the generator stays",
                                            false, ""});
                        continue;
                    }
                }
                auto kept = attempt({*edited, at + " (" + type_name(o.type) + ") as its " +
                                                  std::to_string(edited->objects[i].positions.size() / 3) + " triangles"});
                if (!kept) return kept.error();
                if (!*kept) continue;
            }
            const std::size_t triangles_before = current().objects[i].positions.size();
            if (Status s = cut_triangles(i); !s) return s;
            // No triangle cut: the generator says the same more plainly. The triangle list is not tried again
            // while the scene is otherwise the same.
            if (generated && current().objects[i].positions.size() == triangles_before) {
                tried_.insert(scene::canonical_text(current()));
                result_.scene = before;
                on_step_(ReduceStep{at + " back to its generator: no triangle could be cut", true, ""});
            }
        }
        return Ok{};
    }

    Status cut_triangles(std::size_t i) {
        const Scene base = current();
        const Object& o = base.objects[i];
        const std::size_t count = o.positions.size() / 3;
        const std::string at = "objects[" + std::to_string(i) + "]";
        return ddmin(count, [&](const std::vector<std::size_t>& removed,
                                const std::vector<std::size_t>& alive) -> Result<std::optional<Candidate>> {
            if (removed.size() == count) return std::optional<Candidate>(); // an object keeps a triangle
            Object cut = o;
            cut.positions.clear();
            cut.given_normals.clear();
            cut.colors.clear();
            for (std::size_t t = 0; t < count; ++t) {
                if (std::binary_search(removed.begin(), removed.end(), t)) continue;
                for (std::size_t v = 3 * t; v < 3 * t + 3; ++v) {
                    cut.positions.push_back(o.positions[v]);
                    if (!o.given_normals.empty()) cut.given_normals.push_back(o.given_normals[v]);
                    if (!o.colors.empty()) cut.colors.push_back(o.colors[v]);
                }
            }
            std::vector<Object> objects = base.objects;
            objects[i] = std::move(cut);
            auto edited = scene::with_objects(base, std::move(objects));
            if (!edited) return edited.error();
            return std::optional<Candidate>(Candidate{
                std::move(*edited), at + " triangles " + positions_text(now_numbered(removed, alive)) + " cut (" +
                                        std::to_string(alive.size()) + " -> " + std::to_string(count - removed.size()) +
                                        " triangles)"});
        });
    }

    static std::string type_name(ObjectType t) {
        static const char* const kTypes[] = {"plane", "sphere", "cylinder", "cone", "torus", "cube", "triangles"};
        return kTypes[static_cast<int>(t)];
    }

    const StillFails& still_fails_;
    const std::function<void(const ReduceStep&)>& on_step_;
    ReduceOptions options_;
    ReduceResult result_;
    std::set<std::string> tried_; // canonical texts of candidates tried and dropped
};

} // namespace

Result<ReduceResult> reduce_scene_steps(const Scene& start, const StillFails& still_fails,
                                        const std::function<void(const ReduceStep&)>& on_step,
                                        const ReduceOptions& options) {
    return Reducer(start, still_fails, on_step, options).run();
}

Result<Scene> reduce_scene(const Scene& start, const StillFails& still_fails,
                           const std::function<void(const ReduceStep&)>& on_step) {
    auto reduced = reduce_scene_steps(start, still_fails, on_step);
    if (!reduced) return reduced.error();
    return reduced->scene;
}

} // namespace ffc

namespace ffc {

namespace {

// Compact JSON of a DOM value, members in their order (scene::to_dom's, the scene format's own).
void compact(const json::Value& v, std::string& out) {
    switch (v.type) {
    case json::Type::Null: out += "null"; break;
    case json::Type::Bool: out += v.boolean ? "true" : "false"; break;
    case json::Type::Number: out += json::number_text(v.number); break;
    case json::Type::String: out += json::canonical(v); break;
    case json::Type::Array:
        out += '[';
        for (std::size_t i = 0; i < v.items.size(); ++i) {
            if (i) out += ", ";
            compact(v.items[i], out);
        }
        out += ']';
        break;
    case json::Type::Object:
        out += '{';
        for (std::size_t i = 0; i < v.items.size(); ++i) {
            if (i) out += ", ";
            out += json::canonical(json::Value::make_string(v.keys[i])) + ": ";
            compact(v.items[i], out);
        }
        out += '}';
        break;
    }
}

} // namespace

std::string scene_file_text(const scene::Scene& scene, const std::string& description) {
    json::Value dom = scene::to_dom(scene);
    std::string out = "{\n";
    for (std::size_t i = 0; i < dom.keys.size(); ++i) {
        const std::string& key = dom.keys[i];
        const json::Value& v = dom.items[i];
        out += "  " + json::canonical(json::Value::make_string(key)) + ": ";
        if ((key == "lights" || key == "objects") && v.is(json::Type::Array) && !v.items.empty()) {
            out += "[\n";
            for (std::size_t k = 0; k < v.items.size(); ++k) {
                out += "    ";
                compact(v.items[k], out);
                out += k + 1 < v.items.size() ? ",\n" : "\n";
            }
            out += "  ]";
        } else {
            compact(v, out);
        }
        if (key == "name" && !description.empty())
            out += ",\n  \"description\": " + json::canonical(json::Value::make_string(description));
        out += i + 1 < dom.keys.size() ? ",\n" : "\n";
    }
    return out + "}\n";
}

} // namespace ffc
