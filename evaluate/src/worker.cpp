#include "ffconform/worker.h"

#include "ffconform/knife_edge.h"

#include <malloc.h>
#include <poll.h>
#include <sys/mman.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sched.h>

namespace ffc {

namespace {

constexpr int kRequestFd = 3;
constexpr int kResponseFd = 4;
constexpr std::uint32_t kMaxFrame = 1u << 30;

// --- framing: little helpers over a byte string -------------------------------------------------
void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }
void put_f64(std::string& out, double v) { out.append(reinterpret_cast<const char*>(&v), 8); }
void put_str(std::string& out, const std::string& s) {
    put_u32(out, static_cast<std::uint32_t>(s.size()));
    out += s;
}

struct Reader {
    const std::string& data;
    std::size_t at = 0;
    bool ok = true;
    std::uint32_t u32() {
        std::uint32_t v = 0;
        if (at + 4 > data.size()) return ok = false, 0;
        std::memcpy(&v, data.data() + at, 4);
        at += 4;
        return v;
    }
    double f64() {
        double v = 0;
        if (at + 8 > data.size()) return ok = false, 0.0;
        std::memcpy(&v, data.data() + at, 8);
        at += 8;
        return v;
    }
    std::string str() {
        std::uint32_t n = u32();
        if (!ok || at + n > data.size()) return ok = false, std::string();
        std::string s = data.substr(at, n);
        at += n;
        return s;
    }
    template <class T> void bytes(std::vector<T>& v, std::size_t count) {
        if (!ok || at + count * sizeof(T) > data.size()) return void(ok = false);
        v.resize(count);
        std::memcpy(v.data(), data.data() + at, count * sizeof(T));
        at += count * sizeof(T);
    }
};

bool write_all(int fd, const char* p, std::size_t n) {
    while (n > 0) {
        ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return false;
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

bool send_frame(int fd, const std::string& payload) {
    std::string frame;
    put_u32(frame, static_cast<std::uint32_t>(payload.size()));
    return write_all(fd, frame.data(), 4) && write_all(fd, payload.data(), payload.size());
}

enum class ReadStatus { ok, closed, timeout };

// Reads exactly n bytes, waiting at most until `deadline` (steady clock); deadline == max: no limit.
ReadStatus read_exact(int fd, char* p, std::size_t n, std::chrono::steady_clock::time_point deadline) {
    while (n > 0) {
        int wait_ms = -1;
        if (deadline != std::chrono::steady_clock::time_point::max()) {
            auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) return ReadStatus::timeout;
            wait_ms = static_cast<int>(std::min<long long>(left.count(), 1 << 30));
        }
        pollfd pfd{fd, POLLIN, 0};
        int r = ::poll(&pfd, 1, wait_ms);
        if (r < 0 && errno == EINTR) continue;
        if (r == 0) return ReadStatus::timeout;
        if (r < 0) return ReadStatus::closed;
        ssize_t got = ::read(fd, p, n);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) return ReadStatus::closed;
        p += got;
        n -= static_cast<std::size_t>(got);
    }
    return ReadStatus::ok;
}

ReadStatus read_frame(int fd, std::string& payload, std::chrono::steady_clock::time_point deadline) {
    std::uint32_t size = 0;
    if (auto s = read_exact(fd, reinterpret_cast<char*>(&size), 4, deadline); s != ReadStatus::ok) return s;
    if (size > kMaxFrame) return ReadStatus::closed;
    payload.resize(size);
    return read_exact(fd, payload.data(), size, deadline);
}

std::chrono::steady_clock::time_point deadline_after(double seconds) {
    if (seconds <= 0) return std::chrono::steady_clock::time_point::max();
    return std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

void encode_identity(std::string& out, const BackendIdentity& id) {
    put_str(out, id.name);
    put_str(out, id.library);
    put_str(out, id.renderer);
    put_str(out, id.version);
    put_str(out, id.driver);
    put_u32(out, static_cast<std::uint32_t>(id.cpu_caps.size()));
    for (const auto& cap : id.cpu_caps) put_str(out, cap);
}

BackendIdentity decode_identity(Reader& in) {
    BackendIdentity id;
    id.name = in.str();
    id.library = in.str();
    id.renderer = in.str();
    id.version = in.str();
    id.driver = in.str();
    std::uint32_t n = in.u32();
    for (std::uint32_t i = 0; in.ok && i < n && i < 64; ++i) id.cpu_caps.push_back(in.str());
    return id;
}

enum : std::uint32_t { kHelloOk = 0, kHelloBadInput = 1, kHelloFailed = 2, kRenderOk = 0, kRenderError = 1 };
enum : std::uint32_t { kHasFloat = 1, kHasCoverage = 2 };
// A request whose first word is this (no frame is that wide) is explain's points request (points_reply).
constexpr std::uint32_t kPointsRequest = 0xffffffffu;
// A request's first word is the case's width, or this for a call stream (no width comes near it): then the
// stream's text and a flags word (kStreamErrors) follow, and the reply to a frame adds the errors after each call.
constexpr std::uint32_t kCallStreamRequest = 0xCA11CA11u;
// Or this for a knife-edge mask: width, height, the canonical case and epsilon (f64) follow; the reply is render's.
constexpr std::uint32_t kKnifeEdgeMaskRequest = 0xED6E3A5Cu;
enum : std::uint32_t { kStreamErrors = 1 };

void put_image(std::string& reply, const Image& image) {
    put_u32(reply, static_cast<std::uint32_t>(image.width));
    put_u32(reply, static_cast<std::uint32_t>(image.height));
    put_u32(reply, (image.rgba_float.empty() ? 0u : kHasFloat) | (image.coverage.empty() ? 0u : kHasCoverage));
    reply.append(reinterpret_cast<const char*>(image.rgba8.data()), image.rgba8.size());
    reply.append(reinterpret_cast<const char*>(image.rgba_float.data()), image.rgba_float.size() * sizeof(float));
    reply.append(reinterpret_cast<const char*>(image.coverage.data()), image.coverage.size());
}

// A request's reply when it fails: kRenderError, the time spent and the message.
std::string error_reply(const std::string& message, double ms) {
    std::string reply;
    put_u32(reply, kRenderError);
    put_f64(reply, ms);
    put_str(reply, message);
    return reply;
}

// A request's reply with one frame: kRenderOk, one time and the image.
std::string frame_reply(const Image& image, double ms) {
    std::string reply;
    put_u32(reply, kRenderOk);
    put_u32(reply, 1);
    put_f64(reply, ms);
    put_image(reply, image);
    return reply;
}

bool read_image(Reader& in, Image& image) {
    image.width = static_cast<int>(in.u32());
    image.height = static_cast<int>(in.u32());
    const std::uint32_t flags = in.u32();
    if (!in.ok || image.width < 0 || image.height < 0 || image.width > 1 << 15 || image.height > 1 << 15) return false;
    const std::size_t pixels = image.pixel_count();
    in.bytes(image.rgba8, pixels * 4);
    if (flags & kHasFloat) in.bytes(image.rgba_float, pixels * 4);
    if (flags & kHasCoverage) in.bytes(image.coverage, pixels);
    return in.ok;
}

} // namespace

// --- the child -----------------------------------------------------------------------------------
namespace {

// A case's time must not depend on which cases ran before it in the same worker. glibc hands large
// blocks back to the kernel when they are freed and a first touch of new memory costs a page fault
// (about 10 us each on these VMs: a 256x256 case's buffers and geometry are several hundred pages),
// so the worker keeps what it frees and populates a first heap of kWarmHeap bytes now, in one call,
// before any case is timed. Every backend's worker does the same.
constexpr std::size_t kWarmHeap = 32u << 20;

void warm_heap() {
    ::mallopt(M_MMAP_THRESHOLD, 512 << 20); // large blocks from the heap, not from their own mappings
    ::mallopt(M_TRIM_THRESHOLD, 1 << 30);   // and freed memory kept
    void* block = std::malloc(kWarmHeap);
    if (!block) return;
    const std::uintptr_t page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
    const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(block) + page - 1) & ~(page - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(block) + kWarmHeap) & ~(page - 1);
#ifdef MADV_POPULATE_WRITE
    if (end <= begin || ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE) != 0)
#endif
        std::memset(block, 0, kWarmHeap); // kernels before 5.14: fault it in page by page
    std::free(block);
}

// explain's points request: kPointsRequest, width, height, the canonical case, a count and that many (object, vertex,
// negate_normal) words. The reply is render's: kRenderOk, one time, the size, the flags, RGBA8 (zero), float and
// coverage; or kRenderError, a time and the message.
std::string points_reply(Backend& backend, Reader& in) {
    in.u32();
    const int width = static_cast<int>(in.u32());
    const int height = static_cast<int>(in.u32());
    const std::string canonical = in.str();
    const std::uint32_t count = in.u32();
    std::vector<LitPoint> points;
    for (std::uint32_t i = 0; in.ok && i < count && i < (1u << 20); ++i) {
        LitPoint p;
        p.object = in.u32();
        p.vertex = in.u32();
        p.negate_normal = in.u32() != 0;
        points.push_back(p);
    }
    auto scene = scene::parse_canonical(canonical);
    Status status = !in.ok ? Status(Error{"the points request was malformed"})
                   : scene ? Status(Ok{})
                           : Status(scene.error());
    Image image = blank_image(width, height);
    const auto t0 = std::chrono::steady_clock::now();
    if (status) status = backend.render_points_into(*scene, points, image);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!status) return error_reply(status.error().message, ms);
    return frame_reply(image, ms); // blank_image's float and coverage planes, which the points fill
}

// The knife-edge mask request (kKnifeEdgeMaskRequest, after its code): the case's mask scene made here and rendered.
std::string knife_edge_mask_reply(Backend& backend, Reader& in) {
    const int width = static_cast<int>(in.u32());
    const int height = static_cast<int>(in.u32());
    const std::string canonical = in.str();
    const double epsilon = in.f64();
    if (!in.ok) return error_reply("the worker got a malformed knife-edge mask request", 0.0);
    auto scene = scene::parse_canonical(canonical);
    if (!scene) return error_reply(scene.error().message, 0.0);
    const auto mask = knife_edge_case(*scene, epsilon);
    if (!mask) return error_reply("the case has no knife edges (lighting off or no light): there is no mask to render", 0.0);
    Image image = blank_image(width, height);
    const auto t0 = std::chrono::steady_clock::now();
    const Status status = backend.render_into(*mask, image);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!status) return error_reply(status.error().message, ms);
    return frame_reply(image, ms);
}

} // namespace

namespace {

// A call stream request (kCallStreamRequest): parsed and executed here, the reply a frame and its errors.
std::string serve_call_stream(Backend& backend, Reader& in) {
    const std::string text = in.str();
    const std::uint32_t flags = in.u32();
    if (!in.ok) return error_reply("the worker got a malformed call stream request", 0.0);
    auto stream = calls::parse_stream(text, "call stream");
    if (!stream) return error_reply(stream.error().message, 0.0);
    Image image = blank_image(stream->header.width, stream->header.height);
    std::vector<GLenum> errors;
    const auto t0 = std::chrono::steady_clock::now();
    Status status = backend.execute_into(*stream, flags & kStreamErrors, image, errors);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!status) return error_reply(status.error().message, ms);
    std::string reply = frame_reply(image, ms);
    put_u32(reply, static_cast<std::uint32_t>(errors.size()));
    for (GLenum e : errors) put_u32(reply, e);
    return reply;
}

} // namespace

int worker_main(const std::string& backend_name) {
    // Anything Mesa prints to stdout must not mix with the parent's output: send it to stderr.
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    warm_heap();
    std::string hello;
    auto spec = parse_backend_name(backend_name);
    if (!spec) {
        put_u32(hello, kHelloBadInput);
        put_str(hello, spec.error().message);
        send_frame(kResponseFd, hello);
        return 2;
    }
    OpenError error;
    auto backend = open_osmesa_backend(*spec, error);
    if (!backend) {
        put_u32(hello, error.bad_input ? kHelloBadInput : kHelloFailed);
        put_str(hello, error.message);
        send_frame(kResponseFd, hello);
        return error.bad_input ? 2 : 3;
    }
    put_u32(hello, kHelloOk);
    encode_identity(hello, backend->identity());
    if (!send_frame(kResponseFd, hello)) return 3;

    std::string request;
    while (read_frame(kRequestFd, request, std::chrono::steady_clock::time_point::max()) == ReadStatus::ok) {
        Reader in{request};
        if (request.size() >= 4 && std::memcmp(request.data(), &kPointsRequest, 4) == 0) {
            if (!send_frame(kResponseFd, points_reply(*backend, in))) return 3;
            continue;
        }
        if (request.size() >= 4 && std::memcmp(request.data(), &kKnifeEdgeMaskRequest, 4) == 0) {
            in.u32();
            if (!send_frame(kResponseFd, knife_edge_mask_reply(*backend, in))) return 3;
            continue;
        }
        if (request.size() >= 4 && std::memcmp(request.data(), &kCallStreamRequest, 4) == 0) {
            in.u32();
            if (!send_frame(kResponseFd, serve_call_stream(*backend, in))) return 3;
            continue;
        }
        int width = static_cast<int>(in.u32());
        int height = static_cast<int>(in.u32());
        std::string canonical = in.str();
        const std::uint32_t frames = in.u32();
        std::string reply;
        if (!in.ok || frames == 0) return 3;
        // Each frame is timed, not the making of the buffers it renders into (alike for every backend).
        Image image = blank_image(width, height);
        std::vector<double> times;
        // The case crosses the process boundary as its canonical text: the one place it is parsed back.
        auto scene = scene::parse_canonical(canonical);
        Status frame = scene ? Status(Ok{}) : Status(scene.error());
        if (!scene) times.push_back(0.0);
        for (std::uint32_t f = 0; f < frames && frame; ++f) {
            auto t0 = std::chrono::steady_clock::now();
            frame = backend->render_into(*scene, image);
            times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        if (!frame) {
            reply = error_reply(frame.error().message, times.back());
        } else {
            put_u32(reply, kRenderOk);
            put_u32(reply, static_cast<std::uint32_t>(times.size()));
            for (double ms : times) put_f64(reply, ms);
            put_image(reply, image);
        }
        if (!send_frame(kResponseFd, reply)) return 3;
    }
    return 0;
}

// --- the parent ----------------------------------------------------------------------------------
Worker::~Worker() { stop(); }

std::vector<int> allowed_cpus() {
    std::vector<int> cpus;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
        if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
    return cpus;
}

WorkerStart Worker::start(const std::string& executable, const std::string& backend_name, double timeout_s, int cpu) {
    stop();
    WorkerStart result;
    int requests[2], responses[2];
    if (::pipe2(requests, O_CLOEXEC) != 0 || ::pipe2(responses, O_CLOEXEC) != 0) {
        result.message = std::string("cannot create a pipe for the worker: ") + std::strerror(errno);
        return result;
    }
    pid_t pid = ::fork();
    if (pid < 0) {
        result.message = std::string("cannot start a worker process: ") + std::strerror(errno);
        return result;
    }
    if (pid == 0) {
        // Child: requests on fd 3, responses on fd 4. The pipe ends may already sit on 3 or 4, so they
        // are first moved above 10; dup2 onto 3 and 4 then always makes fresh fds without close-on-exec.
        int request_end = ::fcntl(requests[0], F_DUPFD_CLOEXEC, 10);
        int response_end = ::fcntl(responses[1], F_DUPFD_CLOEXEC, 10);
        if (request_end < 0 || response_end < 0) ::_exit(127);
        ::dup2(request_end, kRequestFd);
        ::dup2(response_end, kResponseFd);
        int devnull = ::open("/dev/null", O_RDONLY);
        if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
        if (cpu >= 0) {
            cpu_set_t set;
            CPU_ZERO(&set);
            CPU_SET(cpu, &set);
            if (::sched_setaffinity(0, sizeof set, &set) != 0) ::_exit(127);
        }
        ::execl(executable.c_str(), executable.c_str(), "__worker", backend_name.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    ::close(requests[0]);
    ::close(responses[1]);
    pid_ = pid;
    to_worker_ = requests[1];
    from_worker_ = responses[0];

    // Starting loads a driver and creates a context (softpipe ~0.5 s, several seconds under sanitizers or a
    // loaded machine): a per-frame timeout as short as 1 s must not fail the start.
    const double start_s = timeout_s > 0 ? std::max(timeout_s, kMinStartSeconds) : timeout_s;
    std::string hello;
    auto status = read_frame(from_worker_, hello, deadline_after(start_s));
    if (status != ReadStatus::ok) {
        if (status == ReadStatus::timeout) ::kill(pid_, SIGKILL);
        std::string death = collect_death();
        result.message = backend_name + ": the worker " +
                         (status == ReadStatus::timeout ? "did not start within " + std::to_string(int(start_s)) + " s"
                                                        : "died while starting (" + death + ")");
        return result;
    }
    Reader in{hello};
    std::uint32_t kind = in.u32();
    if (kind != kHelloOk) {
        result.bad_input = kind == kHelloBadInput;
        result.message = in.str();
        stop();
        return result;
    }
    result.identity = decode_identity(in);
    result.ok = in.ok;
    if (!result.ok) result.message = backend_name + ": the worker sent a malformed greeting";
    return result;
}

RenderOutcome Worker::render(const std::string& canonical, int width, int height, double timeout_s, int frames) {
    std::string request;
    frames = std::max(frames, 1);
    put_u32(request, static_cast<std::uint32_t>(width));
    put_u32(request, static_cast<std::uint32_t>(height));
    put_str(request, canonical);
    put_u32(request, static_cast<std::uint32_t>(frames));
    return exchange(request, width, height, timeout_s, frames);
}

bool Worker::send_and_wait(const std::string& request, std::string& reply, double timeout_s, int frames,
                           RenderOutcome& outcome) {
    // A worker that died between cases shows up here as a failed write (SIGPIPE is ignored by main).
    ReadStatus status = ReadStatus::closed;
    if (send_frame(to_worker_, request)) status = read_frame(from_worker_, reply, deadline_after(timeout_s * frames));
    if (status == ReadStatus::ok) return true;
    if (status == ReadStatus::timeout) {
        ::kill(pid_, SIGKILL);
        collect_death();
        outcome.kind = RenderOutcome::Kind::timeout;
        // The real limit (std::to_string(int) made --timeout 0.5 read "0 s").
        char limit[64];
        if (frames > 1)
            std::snprintf(limit, sizeof limit, "%g s (--timeout %g s x %d frames)", timeout_s * frames, timeout_s,
                          frames);
        else
            std::snprintf(limit, sizeof limit, "%g s (--timeout)", timeout_s);
        outcome.message = std::string("no frame within ") + limit + "; worker killed";
        outcome.ms = timeout_s * 1000.0;
    } else {
        outcome.kind = RenderOutcome::Kind::crash;
        outcome.message = collect_death();
    }
    return false;
}

RenderOutcome Worker::exchange(const std::string& request, int width, int height, double timeout_s, int frames) {
    RenderOutcome outcome;
    std::string reply;
    if (!send_and_wait(request, reply, timeout_s, frames, outcome)) return outcome;
    Reader in{reply};
    std::uint32_t kind = in.u32();
    if (kind == kRenderError) {
        outcome.ms = in.f64();
        outcome.kind = RenderOutcome::Kind::error;
        outcome.message = in.str();
        return outcome;
    }
    const std::uint32_t count = in.u32();
    for (std::uint32_t f = 0; f < count && in.ok; ++f) outcome.frame_ms.push_back(in.f64());
    if (!outcome.frame_ms.empty()) outcome.ms = outcome.frame_ms.back();
    Image& image = outcome.image;
    if (!read_image(in, image) || image.width != width || image.height != height || count != static_cast<std::uint32_t>(frames)) {
        outcome.kind = RenderOutcome::Kind::error;
        outcome.message = "the worker sent a malformed frame";
    }
    return outcome;
}

RenderOutcome Worker::render_points(const std::string& canonical, int width, int height,
                                    const std::vector<LitPoint>& points, double timeout_s) {
    std::string request;
    put_u32(request, kPointsRequest);
    put_u32(request, static_cast<std::uint32_t>(width));
    put_u32(request, static_cast<std::uint32_t>(height));
    put_str(request, canonical);
    put_u32(request, static_cast<std::uint32_t>(points.size()));
    for (const LitPoint& p : points) {
        put_u32(request, p.object);
        put_u32(request, p.vertex);
        put_u32(request, p.negate_normal ? 1u : 0u);
    }
    return exchange(request, width, height, timeout_s, 1);
}

RenderOutcome Worker::render_knife_edge_mask(const std::string& canonical, int width, int height, double epsilon,
                                             double timeout_s) {
    std::string request;
    put_u32(request, kKnifeEdgeMaskRequest);
    put_u32(request, static_cast<std::uint32_t>(width));
    put_u32(request, static_cast<std::uint32_t>(height));
    put_str(request, canonical);
    put_f64(request, epsilon);
    return exchange(request, width, height, timeout_s, 1);
}

CallStreamOutcome Worker::render_call_stream(const std::string& stream, double timeout_s, bool errors) {
    CallStreamOutcome result;
    RenderOutcome& outcome = result.frame;
    std::string request;
    put_u32(request, kCallStreamRequest);
    put_str(request, stream);
    put_u32(request, errors ? kStreamErrors : 0u);
    std::string reply;
    if (!send_and_wait(request, reply, timeout_s, 1, outcome)) return result;
    Reader in{reply};
    if (in.u32() == kRenderError) {
        outcome.ms = in.f64();
        outcome.kind = RenderOutcome::Kind::error;
        outcome.message = in.str();
        return result;
    }
    const std::uint32_t count = in.u32();
    for (std::uint32_t f = 0; f < count && f < 1 && in.ok; ++f) outcome.frame_ms.push_back(in.f64());
    if (!outcome.frame_ms.empty()) outcome.ms = outcome.frame_ms.back();
    const bool image_ok = count == 1 && read_image(in, outcome.image);
    const std::uint32_t n = in.u32();
    for (std::uint32_t k = 0; k < n && in.ok && k < (1u << 24); ++k) result.errors.push_back(in.u32());
    if (!image_ok || !in.ok) {
        outcome.kind = RenderOutcome::Kind::error;
        outcome.message = "the worker sent a malformed frame";
    }
    return result;
}

std::string Worker::collect_death() {
    if (to_worker_ >= 0) ::close(to_worker_);
    if (from_worker_ >= 0) ::close(from_worker_);
    to_worker_ = from_worker_ = -1;
    if (pid_ <= 0) return "no worker";
    int wstatus = 0;
    pid_t r;
    do r = ::waitpid(pid_, &wstatus, 0);
    while (r < 0 && errno == EINTR);
    pid_ = -1;
    if (r < 0) return "worker lost";
    if (WIFSIGNALED(wstatus)) {
        int sig = WTERMSIG(wstatus);
        const char* abbrev = sigabbrev_np(sig);
        return "worker killed by signal " + std::to_string(sig) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
    }
    if (WIFEXITED(wstatus)) return "worker exited with status " + std::to_string(WEXITSTATUS(wstatus));
    return "worker ended";
}

void Worker::stop() {
    if (pid_ <= 0) return;
    ::close(to_worker_); // EOF: the worker's loop ends and it exits
    to_worker_ = -1;
    // Give it a moment to exit cleanly; then make sure.
    for (int i = 0; i < 200; ++i) {
        int wstatus;
        if (::waitpid(pid_, &wstatus, WNOHANG) == pid_) {
            pid_ = -1;
            break;
        }
        ::usleep(5000);
    }
    if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }
    if (from_worker_ >= 0) ::close(from_worker_);
    from_worker_ = -1;
}

} // namespace ffc
