# ffconform in GitHub Actions: the default suite against Mesa, sharded over 4 jobs, with each shard's JUnit
# file and report folder kept as artifacts. Copy to .github/workflows/ffconform.yml. Checked by CTest
# ci/examples (tests/ci/check_ci_examples.py): valid YAML, this structure, and every ffconform flag it uses.
name: ffconform

on:
  push:
  pull_request:

jobs:
  conform:
    name: default suite, shard ${{ matrix.shard }} of 4
    runs-on: ubuntu-latest
    # Debian bookworm: the Mesa (22.3) and OpenImageIO that ffconform is built and checked against.
    container: debian:bookworm
    strategy:
      fail-fast: false
      matrix:
        shard: [0, 1, 2, 3]
    env:
      SHARDS: 4
      # Where the release preset puts the binary.
      FFCONFORM: build/bin/ffconform
      OUT: ffconform-out/shard-${{ matrix.shard }}
    steps:
      - name: Install git, for the checkout
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - name: Install the Debian packages
        run: scripts/install-deps
      - name: Build
        run: cmake --preset release && cmake --build --preset release
      - name: Keep Mesa's reference frames between runs
        uses: actions/cache@v4
        with:
          path: .ffconform-cache
          key: ffconform-ref-${{ matrix.shard }}-${{ hashFiles('scenes/**') }}
          restore-keys: ffconform-ref-${{ matrix.shard }}-
      - name: Run the shard
        # Shards are 0-based (I/N); exit 1 when a case is out of tolerance fails the job.
        run: $FFCONFORM run default --shard ${{ matrix.shard }}/$SHARDS --out $OUT --cache-dir .ffconform-cache --quiet
      - name: Publish the JUnit file
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: junit-shard-${{ matrix.shard }}
          path: ffconform-out/shard-${{ matrix.shard }}/junit.xml
      - name: Publish the report folder (report.json, junit.xml, images of failing cases)
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: report-shard-${{ matrix.shard }}
          path: ffconform-out/shard-${{ matrix.shard }}
