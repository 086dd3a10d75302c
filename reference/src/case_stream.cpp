// record_case_stream (case_stream.h).
#include "ffconform/case_stream.h"

#include "ffconform/glsl_lighting.h"
#include "ffconform/replay.h"

namespace ffc {

Result<calls::Stream> record_case_stream(const scene::Scene& scene, calls::Header header) {
    header.width = scene.width;
    header.height = scene.height;
    calls::Recorder recorder(std::move(header));
    calls::Recorder::Current current(recorder);
    // The reference's own GlslLighting, resolving its GL 2.0 entry points from the recorder exactly as the
    // OSMesa backend resolves them from Mesa: the programs in the stream are the ones Mesa renders with.
    auto glsl = GlslLighting::open([](const char* name) { return calls::Recorder::lookup(name); }, recorder.gl(),
                                   "export");
    if (!glsl) return Error{"the call recorder lacks a GL 2.0 entry point the phong programs need"};
    const GlExtensions extensions = glsl->extensions();
    if (auto status = replay_case(scene, recorder.gl(), &extensions); !status) return status.error();
    return recorder.take();
}

} // namespace ffc
