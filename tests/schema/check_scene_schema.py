#!/usr/bin/env python3
"""docs/scene.schema.json against the scenes and the C++ parser.

usage: check_scene_schema.py REPO FFCONFORM WORKDIR
1. every built-in scene (scenes/suites/**/*.json, tests/data/*.json) is valid (scripts/validate-json);
2. each invalid scene below is rejected by the schema, naming the bad key, and by the parser (ffconform list
   exits 2), so the schema catches what the parser refuses;
3. the keys the schema knows are the keys the parser accepts (its check_keys tables in core/src/scene.cpp and
   scenes/src/sweep.cpp, the matrix op names, the sweep's key comparisons), in both directions.
Exit 0 all hold, 1 one does not (each failure printed), 77 python3-jsonschema missing (CTest SKIP), 2 usage.
"""
import copy
import glob
import json
import os
import re
import subprocess
import sys

# Keys in the schema ahead of the parser, each with the change that adds it to the parser (none now). Entries that
# the parser has since gained are reported and harmless; a schema key in neither that the parser lacks fails.
PENDING = {}

BASE = {
    "name": "schema_probe", "size": [8, 8], "lighting": True,
    "lights": [{"position": [0, 0, 1, 0], "spot_cutoff": 45}],
    "material": {"front": {"shininess": 8}},
    "objects": [{"type": "sphere", "slices": 8}],
}


def edit(fn):
    scene = copy.deepcopy(BASE)
    fn(scene)
    return scene


# name: (scene, the key path the schema's message must name, why the parser rejects it too)
INVALID = {
    "typo-top-level": (edit(lambda s: s.update({"lightning": True})), "(top)", "unknown key lightning"),
    "typo-light": (edit(lambda s: s["lights"][0].update({"spot_cutof": 30})), "lights[0]", "unknown key"),
    "typo-object": (edit(lambda s: s["objects"][0].update({"slice": 8})), "objects[0]", "unknown key for a sphere"),
    "key-of-another-shape": (edit(lambda s: s["objects"][0].update({"rings": 8})), "objects[0]", "a torus key on a sphere"),
    "wrong-type-bool": (edit(lambda s: s.update({"lighting": "yes"})), "lighting", "a string for a bool"),
    "wrong-type-vec": (edit(lambda s: s["lights"][0].update({"position": [0, 0, 1]})), "lights[0].position", "3 numbers for 4"),
    "out-of-range-cutoff": (edit(lambda s: s["lights"][0].update({"spot_cutoff": 120})), "lights[0].spot_cutoff", "0..90 or 180"),
    "out-of-range-shininess": (edit(lambda s: s["material"]["front"].update({"shininess": 200})), "material.front.shininess", "0..128"),
    "out-of-range-size": (edit(lambda s: s.update({"size": [0, 8]})), "size[0]", "1..4096"),
    "out-of-range-slices": (edit(lambda s: s["objects"][0].update({"slices": 2})), "objects[0].slices", "3..1024"),
    "bad-enum": (edit(lambda s: s.update({"shade_model": "gouraud"})), "shade_model", "smooth flat phong"),
    "bad-op": (edit(lambda s: s.update({"projection": [{"perspectiv": [45, 1, 1, 10]}]})), "projection[0]", "unknown op"),
    "too-many-lights": (edit(lambda s: s.update({"lights": [{}] * 9})), "lights", "at most 8"),
    "empty-isolate": (edit(lambda s: s.update({"isolate": ""})), "isolate", "a non-empty reason"),
    "bad-expect": (edit(lambda s: s.update({"expect": {"broken": [{"backends": ["mesa"], "property": "steps"}]}})),
                   "expect.broken[0]", "why is required"),
}


def parser_keys(repo):
    keys = set()
    for rel in ("core/src/scene.cpp", "scenes/src/sweep.cpp"):
        text = open(os.path.join(repo, rel), encoding="utf-8").read()
        # check_keys(v, path, {"a", "b", ...}[, context]): the allowed keys of one object.
        for m in re.finditer(r"check_keys\([^{;]*\{([^}]*)\}", text):
            keys |= set(re.findall(r'"([A-Za-z_0-9]+)"', m.group(1)))
        # The sweep checks its keys one by one: keys[i] != "mode".
        keys |= set(re.findall(r'keys\[\w+\] != "([A-Za-z_0-9]+)"', text))
        # The matrix ops' names: the table with "frustum".
        for m in re.finditer(r"\{\s*\"frustum\"[^}]*\}", text):
            keys |= set(re.findall(r'"([A-Za-z_0-9]+)"', m.group(0)))
    return keys


def schema_keys(node, out):
    if isinstance(node, dict):
        for k, v in node.get("properties", {}).items():
            out.add(k)
        for v in node.values():
            schema_keys(v, out)
    elif isinstance(node, list):
        for v in node:
            schema_keys(v, out)
    return out


def main(argv):
    if len(argv) != 4:
        print("usage: check_scene_schema.py REPO FFCONFORM WORKDIR", file=sys.stderr)
        return 2
    repo, ffconform, work = argv[1:]
    try:
        import jsonschema  # noqa: F401
    except ImportError:
        print("SKIPPED: python3-jsonschema is not installed (scripts/install-deps installs it)")
        return 77
    validate = [sys.executable, os.path.join(repo, "scripts/validate-json"), os.path.join(repo, "docs/scene.schema.json")]
    failures = []

    scenes = sorted(glob.glob(os.path.join(repo, "scenes/suites/**/*.json"), recursive=True) +
                    glob.glob(os.path.join(repo, "tests/data/*.json")))
    if len(scenes) < 10:
        failures.append(f"found only {len(scenes)} built-in scenes under {repo}; expected the suites")
    r = subprocess.run(validate + scenes, capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"the schema rejects built-in scenes (exit {r.returncode}):\n{r.stdout}{r.stderr}")

    os.makedirs(work, exist_ok=True)
    base_path = os.path.join(work, "base.json")
    json.dump(BASE, open(base_path, "w"))
    r = subprocess.run(validate + [base_path], capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"the probes' base scene is invalid, so the probes prove nothing:\n{r.stdout}")
    for name, (scene, where, why) in INVALID.items():
        path = os.path.join(work, name + ".json")
        json.dump(scene, open(path, "w"))
        r = subprocess.run(validate + [path], capture_output=True, text=True)
        if r.returncode != 1 or f"{path}: {where}: " not in r.stdout:
            failures.append(f"{name} ({why}): expected the schema to reject it at {where} (exit 1), "
                            f"got exit {r.returncode}: {r.stdout.strip() or r.stderr.strip()}")
        p = subprocess.run([ffconform, "list", path], capture_output=True, text=True)
        if p.returncode != 2:
            failures.append(f"{name} ({why}): the parser accepts it (ffconform list exit {p.returncode}); "
                            "the probe is not a scene the parser rejects")

    known_schema = schema_keys(json.load(open(os.path.join(repo, "docs/scene.schema.json"))), set())
    known_parser = parser_keys(repo)
    if len(known_parser) < 50:
        failures.append(f"read only {len(known_parser)} keys from the parser's tables; the patterns in "
                        "check_scene_schema.py no longer match core/src/scene.cpp or scenes/src/sweep.cpp")
    for key in sorted(known_parser - known_schema):
        failures.append(f"the parser accepts \"{key}\" but docs/scene.schema.json does not know it; add it to the schema")
    for key in sorted(known_schema - known_parser):
        if key not in PENDING:
            failures.append(f"docs/scene.schema.json knows \"{key}\" but the parser does not accept it; "
                            "remove it from the schema (or add it to PENDING with the change that adds it)")
    for key in sorted(set(PENDING) & known_parser):
        print(f"note: \"{key}\" is in the parser now; its PENDING entry in check_scene_schema.py can go")

    for f in failures:
        print("FAILED: " + f)
    if failures:
        return 1
    print(f"check_scene_schema.py: {len(scenes)} scenes valid, {len(INVALID)} invalid scenes rejected by schema and "
          f"parser, {len(known_parser)} parser keys = schema keys" + (f" (pending: {', '.join(sorted(PENDING))})" if PENDING else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
