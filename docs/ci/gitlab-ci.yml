# ffconform in GitLab CI: the default suite against Mesa, sharded over 4 parallel jobs, JUnit shown in the
# merge request, the report folders kept as artifacts. Copy into .gitlab-ci.yml. Checked by CTest
# ci/examples (tests/ci/check_ci_examples.py): valid YAML, this structure, and every ffconform flag it uses.
stages:
  - test

ffconform:
  stage: test
  # Debian bookworm: the Mesa (22.3) and OpenImageIO that ffconform is built and checked against.
  image: debian:bookworm
  parallel: 4
  variables:
    # Where the release preset puts the binary.
    FFCONFORM: build/bin/ffconform
  cache:
    key: ffconform-ref-$CI_NODE_INDEX
    paths:
      - .ffconform-cache
  script:
    - scripts/install-deps
    - cmake --preset release && cmake --build --preset release
    # CI_NODE_INDEX counts from 1, ffconform's shards from 0.
    - SHARD="$((CI_NODE_INDEX - 1))/$CI_NODE_TOTAL"
    - $FFCONFORM run default --shard "$SHARD" --out "ffconform-out/shard-$CI_NODE_INDEX" --cache-dir .ffconform-cache --quiet
  artifacts:
    when: always
    expire_in: 2 weeks
    paths:
      - ffconform-out/
    reports:
      junit: ffconform-out/shard-*/junit.xml
