/* The whole life of an FMU's binary as a plain C importer lives it, for running under valgrind:
 * dlopen, instantiate, initialize, step with inputs set and outputs read, get/set/serialize/
 * deserialize/free the FMU state, reset, free the instance (then, as a careless importer
 * would, step it and free it again, which must be refused), dlclose. Built with -DFMI3 it drives
 * the binary's FMI 3.0 functions, without it the FMI 2.0 ones: the life is the same.
 *
 * Usage: lifecycle BINARY.so TOKEN STEPS INPUTS OUTPUTS [RESOURCES]
 * INPUTS: the comma-separated value references of the Real inputs, set to a changing value before
 * each step; OUTPUTS: those of the Reals read after each step, each VR or, for an FMI 3.0 array,
 * VR*N with N its number of values (either list may be "-", none). TOKEN is the GUID (FMI 2.0)
 * or instantiationToken (FMI 3.0). Exits non-zero on any status other than OK or Warning (which a
 * step longer than the model's max_step returns once). RESOURCES is the resource location passed
 * at instantiation (FMI 2.0 a file: URI, FMI 3.0 a directory path), which a container reads its
 * system from; by default a location that does not exist. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef FMI3
#include "fmi3Functions.h"
#else
#include "fmi2Functions.h"
#endif

#define MAX_REFS 64
#define MAX_VALUES 4096

static const char *resources = "file:///nonexistent";

#define LOAD(prefix, name)                                                \
    F.name = (__typeof__(F.name))dlsym(lib, #prefix #name);               \
    if (!F.name) {                                                        \
        fprintf(stderr, "missing %s\n", #prefix #name);                   \
        return 0;                                                         \
    }

#define CHECK(call)                                                       \
    if (!ok(call)) {                                                      \
        fprintf(stderr, "%s failed at line %d\n", #call, __LINE__);       \
        return 3;                                                         \
    }

/* What the life needs of either standard, each call the standard's own. */
#ifdef FMI3
typedef fmi3Instance Instance;
typedef fmi3FMUState State;
typedef fmi3Status Status;
typedef fmi3Byte Byte;
static int ok(fmi3Status s) { return s == fmi3OK || s == fmi3Warning; }

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    if (status != fmi3OK) fprintf(stderr, "[%d %s] %s\n", status, category, message);
}

/* The functions, looked up in the binary. */
static struct {
    fmi3InstantiateCoSimulationTYPE *InstantiateCoSimulation;
    fmi3FreeInstanceTYPE *FreeInstance;
    fmi3EnterInitializationModeTYPE *EnterInitializationMode;
    fmi3ExitInitializationModeTYPE *ExitInitializationMode;
    fmi3TerminateTYPE *Terminate;
    fmi3ResetTYPE *Reset;
    fmi3GetFloat64TYPE *GetFloat64;
    fmi3SetFloat64TYPE *SetFloat64;
    fmi3DoStepTYPE *DoStep;
    fmi3GetFMUStateTYPE *GetFMUState;
    fmi3SetFMUStateTYPE *SetFMUState;
    fmi3FreeFMUStateTYPE *FreeFMUState;
    fmi3SerializedFMUStateSizeTYPE *SerializedFMUStateSize;
    fmi3SerializeFMUStateTYPE *SerializeFMUState;
    fmi3DeserializeFMUStateTYPE *DeserializeFMUState;
} F;

static int load(void *lib) {
    LOAD(fmi3, InstantiateCoSimulation)
    LOAD(fmi3, FreeInstance)
    LOAD(fmi3, EnterInitializationMode)
    LOAD(fmi3, ExitInitializationMode)
    LOAD(fmi3, Terminate)
    LOAD(fmi3, Reset)
    LOAD(fmi3, GetFloat64)
    LOAD(fmi3, SetFloat64)
    LOAD(fmi3, DoStep)
    LOAD(fmi3, GetFMUState)
    LOAD(fmi3, SetFMUState)
    LOAD(fmi3, FreeFMUState)
    LOAD(fmi3, SerializedFMUStateSize)
    LOAD(fmi3, SerializeFMUState)
    LOAD(fmi3, DeserializeFMUState)
    return 1;
}

static Instance instantiate(const char *token) {
    return F.InstantiateCoSimulation("lifecycle", token, resources, fmi3False, fmi3False, fmi3False,
                                       fmi3False, NULL, 0, NULL, logger, NULL);
}
static Status initialize(Instance c) {
    Status s = F.EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0);
    return ok(s) ? F.ExitInitializationMode(c) : s;
}
static Status set_reals(Instance c, const unsigned *vr, size_t n, const double *v) {
    return F.SetFloat64(c, vr, n, v, n);
}
static Status get_reals(Instance c, const unsigned *vr, size_t n, double *v, size_t nvalues) {
    return F.GetFloat64(c, vr, n, v, nvalues);
}
static Status do_step(Instance c, double t, double h) {
    fmi3Boolean event, terminate, early;
    fmi3Float64 last;
    return F.DoStep(c, t, h, fmi3False, &event, &terminate, &early, &last);
}
#define GET_STATE F.GetFMUState
#define SET_STATE F.SetFMUState
#define FREE_STATE F.FreeFMUState
#define STATE_SIZE F.SerializedFMUStateSize
#define SERIALIZE F.SerializeFMUState
#define DESERIALIZE F.DeserializeFMUState
#define TERMINATE F.Terminate
#define RESET F.Reset
#define FREE_INSTANCE F.FreeInstance
#else
typedef fmi2Component Instance;
typedef fmi2FMUstate State;
typedef fmi2Status Status;
typedef fmi2Byte Byte;
static int ok(fmi2Status s) { return s == fmi2OK || s == fmi2Warning; }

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

/* The functions, looked up in the binary. */
static struct {
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2SetRealTYPE *SetReal;
    fmi2DoStepTYPE *DoStep;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
} F;

static int load(void *lib) {
    LOAD(fmi2, Instantiate)
    LOAD(fmi2, FreeInstance)
    LOAD(fmi2, SetupExperiment)
    LOAD(fmi2, EnterInitializationMode)
    LOAD(fmi2, ExitInitializationMode)
    LOAD(fmi2, Terminate)
    LOAD(fmi2, Reset)
    LOAD(fmi2, GetReal)
    LOAD(fmi2, SetReal)
    LOAD(fmi2, DoStep)
    LOAD(fmi2, GetFMUstate)
    LOAD(fmi2, SetFMUstate)
    LOAD(fmi2, FreeFMUstate)
    LOAD(fmi2, SerializedFMUstateSize)
    LOAD(fmi2, SerializeFMUstate)
    LOAD(fmi2, DeSerializeFMUstate)
    return 1;
}

static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static Instance instantiate(const char *token) {
    return F.Instantiate("lifecycle", fmi2CoSimulation, token, resources, &callbacks, fmi2False,
                           fmi2False);
}
static Status initialize(Instance c) {
    Status s = F.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    if (ok(s)) s = F.EnterInitializationMode(c);
    return ok(s) ? F.ExitInitializationMode(c) : s;
}
static Status set_reals(Instance c, const unsigned *vr, size_t n, const double *v) { return F.SetReal(c, vr, n, v); }
static Status get_reals(Instance c, const unsigned *vr, size_t n, double *v, size_t nvalues) {
    (void)nvalues; /* FMI 2.0 has no arrays: one value a reference */
    return F.GetReal(c, vr, n, v);
}
static Status do_step(Instance c, double t, double h) { return F.DoStep(c, t, h, fmi2False); }
#define GET_STATE F.GetFMUstate
#define SET_STATE F.SetFMUstate
#define FREE_STATE F.FreeFMUstate
#define STATE_SIZE F.SerializedFMUstateSize
#define SERIALIZE F.SerializeFMUstate
#define DESERIALIZE F.DeSerializeFMUstate
#define TERMINATE F.Terminate
#define RESET F.Reset
#define FREE_INSTANCE F.FreeInstance
#endif

/* Parses a comma-separated list of VR or VR*N into refs; returns how many, adds the values to
 * *nvalues, or -1 for a list too long or malformed. */
static int refs_of(const char *list, unsigned *refs, size_t *nvalues) {
    int n = 0;
    if (strcmp(list, "-") == 0) return 0;
    for (const char *p = list; *p;) {
        char *end;
        unsigned long vr = strtoul(p, &end, 10), count = 1;
        if (end == p || n == MAX_REFS) return -1;
        if (*end == '*') {
            p = end + 1;
            count = strtoul(p, &end, 10);
            if (end == p || count == 0) return -1;
        }
        refs[n++] = (unsigned)vr;
        *nvalues += count;
        if (*nvalues > MAX_VALUES) return -1;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return n;
}

int main(int argc, char **argv) {
    if (argc != 6 && argc != 7) {
        fprintf(stderr, "usage: lifecycle BINARY.so TOKEN STEPS INPUTS OUTPUTS [RESOURCES]\n");
        return 1;
    }
    if (argc == 7) resources = argv[6];
    int steps = atoi(argv[3]);
    unsigned inputs[MAX_REFS], all[MAX_REFS];
    size_t ninput_values = 0, nvalues = 0;
    int ninputs = refs_of(argv[4], inputs, &ninput_values), nreal = refs_of(argv[5], all, &nvalues);
    if (ninputs < 0 || nreal < 0 || ninput_values != (size_t)ninputs) {
        fprintf(stderr, "INPUTS and OUTPUTS: at most %d scalar inputs and %d values read\n", MAX_REFS, MAX_VALUES);
        return 1;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    if (!load(lib)) return 2;
    static double values[MAX_VALUES];
    for (int round = 0; round < 2; round++) {
        Instance c = instantiate(argv[2]);
        if (!c) {
            fprintf(stderr, "instantiation returned NULL\n");
            return 3;
        }
        for (int run = 0; run < 2; run++) {
            CHECK(initialize(c))
            State saved = NULL;
            double t = 0.0, h = 0.01;
            for (int k = 0; k < steps; k++) {
                if (k == steps / 2) CHECK(GET_STATE(c, &saved))
                double u[MAX_REFS];
                for (int i = 0; i < ninputs; i++) u[i] = 1e-6 * (double)((k * 7 + i) % 11);
                CHECK(set_reals(c, inputs, (size_t)ninputs, u))
                CHECK(do_step(c, t, h))
                t += h;
                CHECK(get_reals(c, all, (size_t)nreal, values, nvalues))
            }
            size_t size = 0;
            CHECK(STATE_SIZE(c, saved, &size))
            Byte *bytes = malloc(size);
            CHECK(SERIALIZE(c, saved, bytes, size))
            State restored = NULL;
            CHECK(DESERIALIZE(c, bytes, size, &restored))
            free(bytes);
            CHECK(SET_STATE(c, restored))
            CHECK(FREE_STATE(c, &restored))
            /* `saved` is left for the instance's freeing to release in the second round. */
            if (round == 0) CHECK(FREE_STATE(c, &saved))
            CHECK(TERMINATE(c))
            CHECK(RESET(c))
        }
        FREE_INSTANCE(c);
        /* An importer that breaks the rules: the freed instance used again and freed again. The
         * layer must refuse it without reading freed memory (valgrind says whether it did). */
        if (ok(do_step(c, 0.0, 0.01))) {
            fprintf(stderr, "a step on a freed instance was accepted\n");
            return 5;
        }
        FREE_INSTANCE(c);
    }
    if (dlclose(lib) != 0) {
        fprintf(stderr, "dlclose: %s\n", dlerror());
        return 2;
    }
    return 0;
}
