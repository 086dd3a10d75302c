/* A program of tests/capture linked against no GL library: run with only the capture layer preloaded, every
   name the layer exports has no next definition. Calls some through dlsym and prints what they returned. */
#include <dlfcn.h>
#include <stdio.h>

typedef unsigned (*GetErrorFn)(void);
typedef void* (*CreateFn)(unsigned, int, int, int, void*);
typedef void* (*ProcFn)(const char*);
typedef void (*VoidFn)(void);
typedef void (*Vertex3fFn)(float, float, float);

int main(void) {
    GetErrorFn get_error = (GetErrorFn)dlsym(RTLD_DEFAULT, "glGetError");
    CreateFn create = (CreateFn)dlsym(RTLD_DEFAULT, "OSMesaCreateContextExt");
    ProcFn proc = (ProcFn)dlsym(RTLD_DEFAULT, "OSMesaGetProcAddress");
    VoidFn finish = (VoidFn)dlsym(RTLD_DEFAULT, "glFinish");
    Vertex3fFn vertex = (Vertex3fFn)dlsym(RTLD_DEFAULT, "glVertex3f");
    if (!get_error || !create || !proc || !finish || !vertex) {
        printf("the layer is not loaded\n");
        return 2;
    }
    vertex(1.0f, 2.0f, 3.0f);
    finish();
    printf("glGetError %u OSMesaCreateContextExt %s OSMesaGetProcAddress %s\n", get_error(),
           create(0x1908, 24, 8, 0, NULL) ? "non-null" : "null", proc("glClear") ? "non-null" : "null");
    return 0;
}
