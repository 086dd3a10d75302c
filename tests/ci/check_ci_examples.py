#!/usr/bin/env python3
"""docs/ci/github-actions.yml and docs/ci/gitlab-ci.yml cannot rot unseen.

usage: check_ci_examples.py REPO FFCONFORM BINARY_DIR
Checks: both files are valid YAML; the documented structure is there (GitHub: a job with a shard matrix whose
steps install the Debian packages, build, run a shard and upload junit.xml and the report folder even on
failure; GitLab: a job with `parallel`, the shard taken from CI_NODE_INDEX/CI_NODE_TOTAL, JUnit in
artifacts:reports:junit and the report folder in artifacts:paths, kept on failure); the binary path they use is
where the build puts ffconform; and every `ffconform SUBCOMMAND --flag` they call is listed by
`ffconform SUBCOMMAND --help` of the built binary.
Exit 0 all hold, 1 one does not (each failure printed), 77 python3-yaml missing (CTest SKIP), 2 usage.
"""
import os
import re
import shlex
import subprocess
import sys

failures = []


def fail(text):
    failures.append(text)


def commands_of(lines):
    """The shell lines that call ffconform, as token lists ($FFCONFORM or a path ending in ffconform)."""
    calls = []
    for line in lines:
        for part in re.split(r"&&|;|\|\|", line):
            # GitHub expressions ${{ matrix.shard }} and shell expansions become one placeholder word.
            part = re.sub(r"\$\{\{[^}]*\}\}", "X", part)
            try:
                tokens = shlex.split(part)
            except ValueError as e:
                fail(f"cannot split the shell line {line!r}: {e}")
                continue
            if tokens and (tokens[0] in ("$FFCONFORM", "${FFCONFORM}", "ffconform") or tokens[0].endswith("/ffconform")):
                calls.append(tokens)
    return calls


def check_calls(where, calls, ffconform):
    if not calls:
        fail(f"{where}: no ffconform call found; expected `$FFCONFORM run default --shard I/N --out DIR`")
    helps = {}
    for tokens in calls:
        if len(tokens) < 2:
            fail(f"{where}: `{' '.join(tokens)}` names no subcommand")
            continue
        sub = tokens[1]
        if sub not in helps:
            r = subprocess.run([ffconform, sub, "--help"], capture_output=True, text=True)
            helps[sub] = r.stdout if r.returncode == 0 else None
            if r.returncode != 0:
                fail(f"{where}: `ffconform {sub}` is not a subcommand of the built binary "
                     f"(`ffconform {sub} --help` exit {r.returncode}: {r.stderr.strip()[:200]})")
        if helps[sub] is None:
            continue
        for tok in tokens[2:]:
            if tok.startswith("--"):
                flag = tok.split("=", 1)[0]
                if not re.search(r"(^|[\s,])" + re.escape(flag) + r"([\s=,]|$)", helps[sub], re.M):
                    fail(f"{where}: `ffconform {sub} {flag}`: the built binary's `ffconform {sub} --help` has no {flag}")


def check_binary_path(where, path, ffconform, binary_dir):
    # The examples build with the release preset (binaryDir build/); the path below it must be the target's.
    expected = "build/" + os.path.relpath(os.path.realpath(ffconform), os.path.realpath(binary_dir))
    if path != expected:
        fail(f"{where}: FFCONFORM is {path!r}, but the build puts ffconform at {expected!r}; update the example")


def check_github(doc, ffconform, binary_dir):
    where = "docs/ci/github-actions.yml"
    triggers = doc.get("on", doc.get(True))  # YAML 1.1 reads the key `on` as true
    if not triggers:
        fail(f"{where}: no `on:` triggers")
    jobs = doc.get("jobs") or {}
    if not isinstance(jobs, dict) or not jobs:
        fail(f"{where}: no jobs")
        return
    sharded = [(n, j) for n, j in jobs.items() if isinstance(j, dict) and (j.get("strategy") or {}).get("matrix")]
    if not sharded:
        fail(f"{where}: no job with strategy.matrix; expected the suite sharded over a matrix")
        return
    name, job = sharded[0]
    matrix = job["strategy"]["matrix"]
    shards = matrix.get("shard")
    env = job.get("env") or {}
    if not isinstance(shards, list) or len(shards) < 2 or shards != list(range(len(shards))):
        fail(f"{where}: jobs.{name}.strategy.matrix.shard is {shards!r}; expected 0, 1, ..., N-1 (0-based shards)")
    elif env.get("SHARDS") != len(shards):
        fail(f"{where}: env SHARDS is {env.get('SHARDS')!r} but the matrix has {len(shards)} shards")
    check_binary_path(where, env.get("FFCONFORM"), ffconform, binary_dir)
    steps = job.get("steps") or []
    runs = [s["run"] for s in steps if isinstance(s, dict) and "run" in s]
    text = "\n".join(runs)
    for needle, what in (("scripts/install-deps", "installs the Debian packages"), ("cmake --build", "builds"),
                         ("--shard ${{ matrix.shard }}/$SHARDS", "runs the matrix's shard"), ("--out $OUT", "writes the report folder")):
        if needle not in text:
            fail(f"{where}: no step that {what} (`{needle}`)")
    uploads = [s for s in steps if isinstance(s, dict) and str(s.get("uses", "")).startswith("actions/upload-artifact")]
    paths = [str((s.get("with") or {}).get("path", "")) for s in uploads]
    out = str(env.get("OUT", "")).replace("${{ matrix.shard }}", "{shard}")
    if not any(p.endswith("/junit.xml") and p.replace("${{ matrix.shard }}", "{shard}") == out + "/junit.xml" for p in paths):
        fail(f"{where}: no upload-artifact step with path $OUT/junit.xml (paths: {paths}, OUT: {env.get('OUT')!r})")
    if not any(p.replace("${{ matrix.shard }}", "{shard}") == out for p in paths):
        fail(f"{where}: no upload-artifact step with the report folder $OUT (paths: {paths})")
    if any(s.get("if") != "always()" for s in uploads):
        fail(f"{where}: an upload-artifact step without `if: always()`: a failing shard would publish nothing")
    check_calls(where, commands_of(runs), ffconform)


def check_gitlab(doc, ffconform, binary_dir):
    where = "docs/ci/gitlab-ci.yml"
    jobs = {n: j for n, j in doc.items() if isinstance(j, dict) and "script" in j}
    if not jobs:
        fail(f"{where}: no job (a key with `script:`)")
        return
    name, job = next(iter(jobs.items()))
    parallel = job.get("parallel")
    if not isinstance(parallel, int) or parallel < 2:
        fail(f"{where}: {name}.parallel is {parallel!r}; expected a number of shards >= 2")
    check_binary_path(where, (job.get("variables") or {}).get("FFCONFORM"), ffconform, binary_dir)
    script = [str(s) for s in job.get("script") or []]
    text = "\n".join(script)
    for needle, what in (("scripts/install-deps", "installs the Debian packages"), ("cmake --build", "builds"),
                         ("CI_NODE_INDEX - 1))/$CI_NODE_TOTAL", "takes the shard from CI_NODE_INDEX/CI_NODE_TOTAL"),
                         ("--shard \"$SHARD\"", "runs that shard"),
                         ("--out \"ffconform-out/shard-$CI_NODE_INDEX\"", "writes the report folder")):
        if needle not in text:
            fail(f"{where}: no script line that {what} (`{needle}`)")
    artifacts = job.get("artifacts") or {}
    if artifacts.get("when") != "always":
        fail(f"{where}: {name}.artifacts.when is {artifacts.get('when')!r}; expected always (a failing shard's report is the one wanted)")
    junit = (artifacts.get("reports") or {}).get("junit")
    if junit != "ffconform-out/shard-*/junit.xml":
        fail(f"{where}: {name}.artifacts.reports.junit is {junit!r}; expected ffconform-out/shard-*/junit.xml")
    if "ffconform-out/" not in (artifacts.get("paths") or []):
        fail(f"{where}: {name}.artifacts.paths lacks the report folder ffconform-out/")
    check_calls(where, commands_of(script), ffconform)


def main(argv):
    if len(argv) != 4:
        print("usage: check_ci_examples.py REPO FFCONFORM BINARY_DIR", file=sys.stderr)
        return 2
    repo, ffconform, binary_dir = argv[1:]
    try:
        import yaml
    except ImportError:
        print("SKIPPED: python3-yaml is not installed (scripts/install-deps installs it)")
        return 77
    for rel, check in (("docs/ci/github-actions.yml", check_github), ("docs/ci/gitlab-ci.yml", check_gitlab)):
        try:
            doc = yaml.safe_load(open(os.path.join(repo, rel), encoding="utf-8"))
        except (OSError, yaml.YAMLError) as e:
            fail(f"{rel}: not valid YAML: {e}")
            continue
        if not isinstance(doc, dict):
            fail(f"{rel}: expected a mapping at the top, got {type(doc).__name__}")
            continue
        check(doc, ffconform, binary_dir)
    for f in failures:
        print("FAILED: " + f)
    if failures:
        return 1
    print("check_ci_examples.py: both CI examples are valid YAML, structured as documented, and call only flags the built ffconform has")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
