# Metrics, coverage/shading split, diff images and heatmaps, image file I/O, idiff-style judging.
add_library(ffconform_compare
  src/compare.cpp
  src/diff_images.cpp
  src/image_io.cpp
  src/idiff.cpp
  src/report.cpp
  src/oiio_files.cpp
  src/json_writer.cpp
)
target_include_directories(ffconform_compare PUBLIC include PRIVATE src)
target_link_libraries(ffconform_compare PUBLIC ffconform_core nlohmann_json::nlohmann_json PRIVATE OpenImageIO::OpenImageIO)
