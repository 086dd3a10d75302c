# Image files and `ffconform diff` (image_io.h, idiff.h) on their own, for what needs no report: the fuzz target
# fuzz_image builds only these three files of the folder.
add_library(ffconform_image_files STATIC src/image_io.cpp src/idiff.cpp src/image_files.cpp)
target_include_directories(ffconform_image_files PUBLIC include PRIVATE src)
target_link_libraries(ffconform_image_files PUBLIC ffconform_core PRIVATE ${CMAKE_DL_LIBS})

# Metrics, coverage/shading split, diff images and heatmaps, the reports (JSON, JUnit, Markdown, HTML), bench's.
add_library(ffconform_compare
  src/compare.cpp
  src/diff_images.cpp
  src/report.cpp
  src/report_markdown.cpp
  src/json_writer.cpp
  src/report_html.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_page.cpp
)
# ffconform bench's CSV, figure and page (ffconform/bench_report.h).
target_sources(ffconform_compare PRIVATE src/bench_report.cpp)
target_include_directories(ffconform_compare PUBLIC include PRIVATE src src/report_page)
# report.html's style and script (src/report_page/page.css, page.js) become string constants of the library; an
# edit of either re-runs the configure step.
set(report_page_dir ${CMAKE_CURRENT_SOURCE_DIR}/src/report_page)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${report_page_dir}/page.css ${report_page_dir}/page.js)
file(READ ${report_page_dir}/page.css FFC_PAGE_CSS)
file(READ ${report_page_dir}/page.js FFC_PAGE_JS)
configure_file(${report_page_dir}/report_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/report_page.cpp @ONLY)
target_link_libraries(ffconform_compare PUBLIC ffconform_core ffconform_image_files nlohmann_json::nlohmann_json)

# The image codec (src/image_codec.h): every OpenImageIO call, in a module the library opens on the first file
# it reads or writes, so that a process that touches no image file never loads OpenImageIO's 260 libraries.
add_library(ffconform_images MODULE src/oiio_codec.cpp)
target_link_libraries(ffconform_images PRIVATE OpenImageIO::OpenImageIO)
target_compile_features(ffconform_images PRIVATE cxx_std_20)
set_target_properties(ffconform_images PROPERTIES
  PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}")
# Built before anything that links the library, so that every program of the build tree finds it.
add_dependencies(ffconform_image_files ffconform_images)
# The same codec compiled into a program (the fuzz targets: OpenImageIO in process, our code around it
# instrumented); linking it makes the library use it instead of the module.
add_library(ffconform_images_builtin OBJECT src/oiio_codec.cpp)
target_compile_definitions(ffconform_images_builtin PRIVATE FFCONFORM_IMAGE_CODEC_BUILTIN)
target_link_libraries(ffconform_images_builtin PUBLIC OpenImageIO::OpenImageIO)
target_compile_features(ffconform_images_builtin PRIVATE cxx_std_20)
