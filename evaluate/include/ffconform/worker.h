// Worker processes: each backend renders in a process of its own (Mesa fixes its gallium driver once
// per process, and a hostile case may crash or hang a driver). The parent streams cases to a worker
// over a pipe and gets frames back; a crash or hang becomes a result, and the run goes on.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/error.h"
#include "ffconform/image.h"

#include <cstdint>
#include <string>
#include <vector>
#include <sys/types.h>

namespace ffc {

struct RenderOutcome {
    enum class Kind { ok, error, crash, timeout } kind = Kind::ok;
    Image image;
    double ms = 0.0;     // time the worker spent rendering (both readbacks); of the last frame, when several
    std::vector<double> frame_ms; // every frame's time, in order (render's `frames`)
    std::string message; // error text, or the signal / exit status of a crashed worker
};

// A call stream's frame on a worker (Worker::render_call_stream).
struct CallStreamOutcome {
    RenderOutcome frame;               // kind, image (RGBA8, float, coverage), ms, message, as for a case
    std::vector<std::uint32_t> errors; // with errors: glGetError after each call of the RGBA8 pass, in order
                                       // (calls::kErrorNotChecked between glBegin and glEnd)
};

struct WorkerStart {
    bool ok = false;
    bool bad_input = false; // the backend named something that cannot work (exit 2), else exit 3
    std::string message;
    BackendIdentity identity;
};

class Worker {
  public:
    Worker() = default;
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;
    ~Worker();

    // Starts `executable __worker BACKEND` and waits (at most max(timeout_s, kMinStartSeconds)) for it to
    // report its identity. cpu >= 0: the worker runs on that CPU alone (sched_setaffinity before exec).
    static constexpr double kMinStartSeconds = 30.0;
    WorkerStart start(const std::string& executable, const std::string& backend_name, double timeout_s, int cpu = -1);
    bool running() const { return pid_ > 0; }
    // Renders one case, `frames` times back to back into the same buffers (each frame timed, the image of the last
    // one sent back; timeout_s per frame). After a crash or timeout the worker is gone; start() a new one.
    RenderOutcome render(const std::string& canonical, int width, int height, double timeout_s, int frames = 1);
    // ffconform explain: the case's vertices `points` drawn lit as points (Backend::render_points_into); the
    // outcome's image holds the float buffer and coverage (its RGBA8 buffer zero). Crash and timeout as render().
    RenderOutcome render_points(const std::string& canonical, int width, int height, const std::vector<LitPoint>& points,
                                double timeout_s);
    // The knife-edge mask of a case (knife_edge_case of the canonical case with `epsilon`, made and rendered in the
    // worker: the mask's triangles are many, its text several times the case's). A case without knife edges
    // (has_knife_edges false) is an error outcome. Crash and timeout as render().
    RenderOutcome render_knife_edge_mask(const std::string& canonical, int width, int height, double epsilon,
                                         double timeout_s);
    // Executes a call stream's text (docs/calls.md; parsed in the worker, its errors an `error` outcome) from GL's
    // initial state, within timeout_s, with glGetError after each call when `errors`; a crash or timeout as for
    // render().
    CallStreamOutcome render_call_stream(const std::string& stream, double timeout_s, bool errors);
    void stop();

  private:
    // Sends a request, waits at most timeout_s * frames for the reply and decodes it (render's reply format).
    RenderOutcome exchange(const std::string& request, int width, int height, double timeout_s, int frames);
    // Sends a request and waits at most timeout_s * frames for the reply: false when none came, `outcome` then a
    // timeout (the worker killed) or a crash (how it ended).
    bool send_and_wait(const std::string& request, std::string& reply, double timeout_s, int frames,
                       RenderOutcome& outcome);
    std::string collect_death(); // reaps the child, describes how it ended
    pid_t pid_ = -1;
    int to_worker_ = -1;
    int from_worker_ = -1;
};

// The CPUs this process may run on, ascending (sched_getaffinity); empty if it cannot say.
std::vector<int> allowed_cpus();

// The child's side: `ffconform __worker BACKEND` (fds 3 = requests in, 4 = responses out).
int worker_main(const std::string& backend_name);

} // namespace ffc
