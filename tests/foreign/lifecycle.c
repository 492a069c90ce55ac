/* The whole life of an FMU's binary as a plain C importer lives it, for running under valgrind:
 * dlopen, instantiate, initialize, step with inputs set and outputs read, get/set/serialize/
 * deserialize/free the FMU state, reset, free the instance, dlclose.
 *
 * Usage: lifecycle BINARY.so GUID STEPS [INPUT_VR ...]
 * Every Real variable with value reference below 64 is read after each step; the Real inputs
 * given are set to a changing value before each step. Exits non-zero on any status other than
 * fmi2OK or fmi2Warning (which a step longer than the model's max_step returns once). */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void quiet(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                  fmi2String message, ...) {
    (void)env, (void)name, (void)status, (void)category, (void)message;
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    if (status != fmi2OK) {
        va_list args;
        va_start(args, message);
        fprintf(stderr, "[%s %d %s] ", name, status, category);
        vfprintf(stderr, message, args);
        fputc('\n', stderr);
        va_end(args);
    }
}

#define LOAD(type, name)                                                  \
    type name = (type)dlsym(lib, #name);                                  \
    if (!name) {                                                          \
        fprintf(stderr, "missing %s\n", #name);                           \
        return 2;                                                         \
    }

#define CHECK(call)                                                       \
    if (!ok(call)) {                                                      \
        fprintf(stderr, "%s failed at line %d\n", #call, __LINE__);       \
        return 3;                                                         \
    }

static int ok(fmi2Status s) { return s == fmi2OK || s == fmi2Warning; }

int main(int argc, char **argv) {
    if (argc < 4 || argc - 4 > 16) {
        fprintf(stderr, "usage: lifecycle BINARY.so GUID STEPS [INPUT_VR ...] (at most 16 inputs)\n");
        return 1;
    }
    int steps = atoi(argv[3]);
    size_t ninputs = (size_t)(argc - 4);
    fmi2ValueReference inputs[16];
    for (size_t i = 0; i < ninputs; i++) inputs[i] = (fmi2ValueReference)atoi(argv[4 + i]);
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    LOAD(fmi2InstantiateTYPE *, fmi2Instantiate)
    LOAD(fmi2FreeInstanceTYPE *, fmi2FreeInstance)
    LOAD(fmi2SetupExperimentTYPE *, fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationModeTYPE *, fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationModeTYPE *, fmi2ExitInitializationMode)
    LOAD(fmi2TerminateTYPE *, fmi2Terminate)
    LOAD(fmi2ResetTYPE *, fmi2Reset)
    LOAD(fmi2GetRealTYPE *, fmi2GetReal)
    LOAD(fmi2SetRealTYPE *, fmi2SetReal)
    LOAD(fmi2DoStepTYPE *, fmi2DoStep)
    LOAD(fmi2GetFMUstateTYPE *, fmi2GetFMUstate)
    LOAD(fmi2SetFMUstateTYPE *, fmi2SetFMUstate)
    LOAD(fmi2FreeFMUstateTYPE *, fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSizeTYPE *, fmi2SerializedFMUstateSize)
    LOAD(fmi2SerializeFMUstateTYPE *, fmi2SerializeFMUstate)
    LOAD(fmi2DeSerializeFMUstateTYPE *, fmi2DeSerializeFMUstate)

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2CallbackFunctions silent = {quiet, calloc, free, NULL, NULL};
    /* The Real variables: every reference below 64 that fmi2GetReal answers. */
    fmi2Real values[64];
    fmi2ValueReference all[64];
    size_t nreal = 0;
    for (fmi2ValueReference vr = 0; vr < 64; vr++) {
        fmi2Component probe = fmi2Instantiate("probe", fmi2CoSimulation, argv[2], "file:///nonexistent", &silent,
                                              fmi2False, fmi2False);
        if (!probe) {
            fprintf(stderr, "fmi2Instantiate returned NULL\n");
            return 3;
        }
        fmi2SetupExperiment(probe, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        fmi2EnterInitializationMode(probe);
        if (fmi2GetReal(probe, &vr, 1, values) == fmi2OK) all[nreal++] = vr;
        fmi2FreeInstance(probe);
    }
    for (int round = 0; round < 2; round++) {
        fmi2Component c = fmi2Instantiate("lifecycle", fmi2CoSimulation, argv[2], "file:///nonexistent", &cb,
                                          fmi2False, fmi2False);
        if (!c) {
            fprintf(stderr, "fmi2Instantiate returned NULL\n");
            return 3;
        }
        for (int run = 0; run < 2; run++) {
            CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0))
            CHECK(fmi2EnterInitializationMode(c))
            CHECK(fmi2ExitInitializationMode(c))
            fmi2FMUstate saved = NULL;
            double t = 0.0, h = 0.01;
            for (int k = 0; k < steps; k++) {
                if (k == steps / 2) CHECK(fmi2GetFMUstate(c, &saved))
                fmi2Real u[16];
                for (size_t i = 0; i < ninputs; i++) u[i] = 1e-6 * (double)((k * 7 + (int)i) % 11);
                CHECK(fmi2SetReal(c, inputs, ninputs, u))
                CHECK(fmi2DoStep(c, t, h, fmi2False))
                t += h;
                CHECK(fmi2GetReal(c, all, nreal, values))
            }
            size_t size = 0;
            CHECK(fmi2SerializedFMUstateSize(c, saved, &size))
            fmi2Byte *bytes = malloc(size);
            CHECK(fmi2SerializeFMUstate(c, saved, bytes, size))
            fmi2FMUstate restored = NULL;
            CHECK(fmi2DeSerializeFMUstate(c, bytes, size, &restored))
            free(bytes);
            CHECK(fmi2SetFMUstate(c, restored))
            CHECK(fmi2FreeFMUstate(c, &restored))
            /* `saved` is left for fmi2FreeInstance to release in the second round. */
            if (round == 0) CHECK(fmi2FreeFMUstate(c, &saved))
            CHECK(fmi2Terminate(c))
            CHECK(fmi2Reset(c))
        }
        fmi2FreeInstance(c);
    }
    if (dlclose(lib) != 0) {
        fprintf(stderr, "dlclose: %s\n", dlerror());
        return 2;
    }
    return 0;
}
