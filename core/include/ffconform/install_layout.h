// Where ffconform's own files are, found relative to the running executable, so an installed tree can be
// moved anywhere and the build tree (which mirrors the layout) works the same way. Under the prefix:
//   bin/ffconform                    the CLI (build/bin/; test programs sit at the same depth, build/tests/)
//   lib/ffconform/                   the private folder: the drop-in shim libOSMesa.so.8 (never on the
//                                    loader's path, so it cannot shadow Mesa's), ffconform-worker and the
//                                    image codec libffconform_images.so (OpenImageIO, opened when needed)
//   share/ffconform/suites/          the built-in suites (a symlink to scenes/suites in the build tree)
// The prefix is the executable's folder less lib/ffconform for a program in the private folder, else its
// folder's parent (bin/ up). The folder names come from GNUInstallDirs at configure time; no absolute build
// or source path is compiled in.
#pragma once

#include <string>

namespace ffc {

// The folder of the running executable (/proc/self/exe, symlinks resolved); "" when it cannot be read.
std::string executable_dir();

// The prefix the executable is installed under (the build folder in the build tree); "" when unknown.
std::string prefix_dir();

// <prefix>/lib/ffconform: the shim library and the worker executable live here.
std::string private_lib_dir();

// The built-in suites: $FFCONFORM_SUITES when set, else <prefix>/share/ffconform/suites (symlinks resolved).
std::string suites_dir();

// The shim's drop-in library: $FFCONFORM_SHIM_LIBRARY when set, else <private_lib_dir>/libOSMesa.so.8 when
// that file exists; "" when neither.
std::string shim_library_path();

// The image codec module: $FFCONFORM_IMAGE_CODEC when set, else <private_lib_dir>/libffconform_images.so
// (whether or not it exists, so that an error can say where it looked); "" when the private folder is unknown.
std::string image_codec_path();

} // namespace ffc
