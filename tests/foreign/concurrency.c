/* Two threads on one FMU instance, calling every pair of FMI 2.0 entry points at the same time,
 * many thousand times: the standard allows one call at a time per instance, and a conformant FMU
 * may answer a second thread with fmi2Error, but must never corrupt itself or the heap. Run by
 * tests/test_concurrency.py on each of our FMUs.
 *
 * Usage: concurrency LIBRARY GUID CALLS. Prints "CONCURRENCY pairs=P calls=C refused=R" and exits
 * 0 when every pair ran and the instance still simulates afterwards. */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2FunctionTypes.h"

#define LOAD(name) name = (name##TYPE *)dlsym(lib, #name); if (!name) { printf("no %s\n", #name); return 1; }

static fmi2InstantiateTYPE *fmi2Instantiate;
static fmi2FreeInstanceTYPE *fmi2FreeInstance;
static fmi2SetupExperimentTYPE *fmi2SetupExperiment;
static fmi2EnterInitializationModeTYPE *fmi2EnterInitializationMode;
static fmi2ExitInitializationModeTYPE *fmi2ExitInitializationMode;
static fmi2TerminateTYPE *fmi2Terminate;
static fmi2ResetTYPE *fmi2Reset;
static fmi2SetDebugLoggingTYPE *fmi2SetDebugLogging;
static fmi2GetRealTYPE *fmi2GetReal;
static fmi2SetRealTYPE *fmi2SetReal;
static fmi2GetIntegerTYPE *fmi2GetInteger;
static fmi2SetIntegerTYPE *fmi2SetInteger;
static fmi2GetBooleanTYPE *fmi2GetBoolean;
static fmi2GetStringTYPE *fmi2GetString;
static fmi2DoStepTYPE *fmi2DoStep;
static fmi2CancelStepTYPE *fmi2CancelStep;
static fmi2GetStatusTYPE *fmi2GetStatus;
static fmi2GetRealStatusTYPE *fmi2GetRealStatus;
static fmi2GetBooleanStatusTYPE *fmi2GetBooleanStatus;
static fmi2GetFMUstateTYPE *fmi2GetFMUstate;
static fmi2SetFMUstateTYPE *fmi2SetFMUstate;
static fmi2FreeFMUstateTYPE *fmi2FreeFMUstate;
static fmi2SerializedFMUstateSizeTYPE *fmi2SerializedFMUstateSize;
static fmi2SerializeFMUstateTYPE *fmi2SerializeFMUstate;
static fmi2DeSerializeFMUstateTYPE *fmi2DeSerializeFMUstate;
static fmi2GetRealOutputDerivativesTYPE *fmi2GetRealOutputDerivatives;
static fmi2SetRealInputDerivativesTYPE *fmi2SetRealInputDerivatives;
static fmi2GetDirectionalDerivativeTYPE *fmi2GetDirectionalDerivative;

static fmi2Component comp;

/* Frees a state, retrying while the other thread holds the instance; a state that cannot be
 * freed after that many tries was lost, which ends the run. */
static void release(fmi2FMUstate *x) {
    for (long tries = 0; tries < 100000000; tries++)
        if (fmi2FreeFMUstate(comp, x) == fmi2OK) return;
    puts("a state could not be freed");
    exit(1);
}
static double now[2]; /* each thread's own idea of the time, for its steps */

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
    (void)e, (void)n, (void)s, (void)c, (void)m;
}

/* A state each thread owns for the whole run (taken before the threads race). */
static fmi2FMUstate own[2];

/* One call of entry point `which` by thread `t`; returns its status. */
static fmi2Status call(int which, int t) {
    fmi2ValueReference vr[2] = {0, 1};
    fmi2Real r[2] = {0, 0};
    fmi2Integer i[2] = {0, 0}, order[2] = {1, 1};
    fmi2Boolean b[2] = {0, 0};
    fmi2String s[2] = {NULL, NULL};
    fmi2Status st;
    switch (which) {
    case 0: return fmi2GetReal(comp, vr, 2, r);
    case 1: return fmi2SetReal(comp, vr, 1, r);
    case 2: return fmi2GetInteger(comp, vr, 1, i);
    case 3: return fmi2SetInteger(comp, vr, 1, i);
    case 4: return fmi2GetBoolean(comp, vr, 1, b);
    case 5: return fmi2GetString(comp, vr, 1, s);
    case 6: {
        fmi2Status x = fmi2DoStep(comp, now[t], 1e-3, fmi2True);
        if (x == fmi2OK) now[t] += 1e-3;
        return x;
    }
    case 7: return fmi2CancelStep(comp);
    case 8: return fmi2GetStatus(comp, fmi2DoStepStatus, &st);
    case 9: return fmi2GetRealStatus(comp, fmi2LastSuccessfulTime, r);
    case 10: return fmi2GetBooleanStatus(comp, fmi2Terminated, b);
    case 11: { /* a state taken and given back */
        fmi2FMUstate x = NULL;
        fmi2Status got = fmi2GetFMUstate(comp, &x);
        if (got != fmi2OK) return got;
        release(&x);
        return fmi2OK;
    }
    case 12: return fmi2SetFMUstate(comp, own[t]);
    case 13: return fmi2GetFMUstate(comp, &own[t]); /* into the thread's own state */
    case 14: {
        size_t n = 0;
        fmi2Status x = fmi2SerializedFMUstateSize(comp, own[t], &n);
        if (x != fmi2OK || n == 0 || n > (64u << 20)) return x;
        fmi2Byte *buf = malloc(n);
        if (!buf) return fmi2Error;
        x = fmi2SerializeFMUstate(comp, own[t], buf, n);
        if (x == fmi2OK) {
            fmi2FMUstate back = NULL;
            x = fmi2DeSerializeFMUstate(comp, buf, n, &back);
            if (x == fmi2OK) release(&back);
        }
        free(buf);
        return x;
    }
    case 15: return fmi2SetDebugLogging(comp, fmi2False, 0, NULL);
    case 16: return fmi2GetRealOutputDerivatives(comp, vr, 1, order, r);
    case 17: return fmi2SetRealInputDerivatives(comp, vr, 1, order, r);
    case 18: return fmi2GetDirectionalDerivative(comp, vr, 1, vr, 1, r, r);
    case 19: { /* back to the start and through initialization again */
        fmi2Status x = fmi2Reset(comp);
        if (x != fmi2OK) return x;
        now[t] = 0;
        if ((x = fmi2SetupExperiment(comp, fmi2False, 0, 0, fmi2False, 0)) != fmi2OK) return x;
        if ((x = fmi2EnterInitializationMode(comp)) != fmi2OK) return x;
        return fmi2ExitInitializationMode(comp);
    }
    case 20: return fmi2Terminate(comp);
    }
    return fmi2Fatal;
}
#define ENTRIES 21
/* Entries that rebuild the model: fewer calls, so the run stays short. */
static int heavy(int which) { return which == 19; }

static long calls, refused;
static pthread_mutex_t count_lock = PTHREAD_MUTEX_INITIALIZER;

typedef struct { int which, t; long n; } Job;

static void *run(void *arg) {
    Job *j = arg;
    long mine = 0, no = 0;
    for (long k = 0; k < j->n; k++, mine++)
        if (call(j->which, j->t) != fmi2OK) no++;
    pthread_mutex_lock(&count_lock);
    calls += mine, refused += no;
    pthread_mutex_unlock(&count_lock);
    return NULL;
}

int main(int argc, char **argv) {
    if (argc != 4) { puts("usage: concurrency LIBRARY GUID CALLS"); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) { printf("%s\n", dlerror()); return 1; }
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2Terminate) LOAD(fmi2Reset) LOAD(fmi2SetDebugLogging)
    LOAD(fmi2GetReal) LOAD(fmi2SetReal) LOAD(fmi2GetInteger) LOAD(fmi2SetInteger) LOAD(fmi2GetBoolean)
    LOAD(fmi2GetString) LOAD(fmi2DoStep) LOAD(fmi2CancelStep) LOAD(fmi2GetStatus) LOAD(fmi2GetRealStatus)
    LOAD(fmi2GetBooleanStatus) LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate) LOAD(fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate) LOAD(fmi2DeSerializeFMUstate)
    LOAD(fmi2GetRealOutputDerivatives) LOAD(fmi2SetRealInputDerivatives) LOAD(fmi2GetDirectionalDerivative)
    long n = atol(argv[3]);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    comp = fmi2Instantiate("racer", fmi2CoSimulation, argv[2], "file:///nonexistent", &cb, fmi2False, fmi2False);
    if (!comp) { puts("fmi2Instantiate failed"); return 1; }
    if (fmi2SetupExperiment(comp, fmi2False, 0, 0, fmi2False, 0) != fmi2OK || fmi2EnterInitializationMode(comp) != fmi2OK
        || fmi2ExitInitializationMode(comp) != fmi2OK) { puts("initialization failed"); return 1; }
    for (int t = 0; t < 2; t++)
        if (fmi2GetFMUstate(comp, &own[t]) != fmi2OK) { puts("fmi2GetFMUstate failed"); return 1; }
    int pairs = 0;
    for (int a = 0; a < ENTRIES; a++) {
        for (int b = a; b < ENTRIES; b++) {
            /* Each pair starts from an initialized instance, not from where the last one left it. */
            now[0] = now[1] = 0;
            if (call(19, 0) != fmi2OK) { printf("re-initialization before pair %d failed\n", pairs); return 1; }
            Job ja = {a, 0, heavy(a) ? n / 100 + 1 : n}, jb = {b, 1, heavy(b) ? n / 100 + 1 : n};
            pthread_t x, y;
            pthread_create(&x, NULL, run, &ja);
            pthread_create(&y, NULL, run, &jb);
            pthread_join(x, NULL);
            pthread_join(y, NULL);
            pairs++;
        }
    }
    /* Still a working instance: its own states restore, and it steps from a fresh start. */
    if (fmi2Reset(comp) != fmi2OK) { puts("fmi2Reset failed"); return 1; }
    for (int t = 0; t < 2; t++)
        if (fmi2SetFMUstate(comp, own[t]) != fmi2OK || fmi2FreeFMUstate(comp, &own[t]) != fmi2OK || own[t]) {
            puts("an own state was lost");
            return 1;
        }
    if (fmi2Reset(comp) != fmi2OK || fmi2SetupExperiment(comp, fmi2False, 0, 0, fmi2False, 0) != fmi2OK
        || fmi2EnterInitializationMode(comp) != fmi2OK || fmi2ExitInitializationMode(comp) != fmi2OK
        || fmi2DoStep(comp, 0, 1e-3, fmi2True) != fmi2OK) {
        puts("the instance no longer simulates");
        return 1;
    }
    fmi2FreeInstance(comp);
    printf("CONCURRENCY pairs=%d calls=%ld refused=%ld\n", pairs, calls, refused);
    return 0;
}
