// ffconform-worker: the child side of a worker process (worker.h), as its own small program. It links the
// backends and nothing that reads or writes image files, so a worker starts without loading OpenImageIO's
// libraries (about 260 of them: 0.3 s and 130 MiB per process), which only the parent needs.
#include "ffconform/worker.h"

#include <csignal>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
    std::signal(SIGPIPE, SIG_IGN); // a parent that is gone must not kill the worker mid-write
    if (argc == 3 && std::strcmp(argv[1], "__worker") == 0) return ffc::worker_main(argv[2]);
    std::fprintf(stderr, "ffconform-worker: started by ffconform only (usage: ffconform-worker __worker BACKEND)\n");
    return 2;
}
