# A project that tests with an installed ffconform and nothing else: `cmake -DCMAKE_PREFIX_PATH=<prefix>`.
# tests/install_test.sh copies it out of this tree, configures, builds and runs it. Also the example that
# docs/install.md walks through.
cmake_minimum_required(VERSION 3.25)
project(ffconform_external_example LANGUAGES NONE)
enable_testing()

find_package(ffconform 0.2 CONFIG REQUIRED)

# Every scene below scenes/, named by its path there: exact/directional/sphere and exact/point/sphere.
# The shim reproduces llvmpipe exactly (the default tolerance: every pixel, every coverage bit).
ffconform_add_suite(NAME exact SCENES scenes ARGS --ref mesa:llvmpipe --test shim LABELS external)

# Mesa's two drivers on the point-light sphere, whose attenuation (0, 0, 0) makes the lit terms inf: llvmpipe's
# colour clamp gives white, softpipe's black (255 LSB on 39% of the pixels), so the run exits 1 and CTest counts
# that as the expected outcome.
ffconform_add_suite(NAME drivers SCENES scenes/point/sphere.json
  ARGS --ref mesa:llvmpipe --test mesa:softpipe LABELS external PROPERTIES WILL_FAIL TRUE)
