/* A minimal FMI 2.0 Co-Simulation FMU written directly against the standard headers, so the
 * lisa-acq importer is tested on a binary this project's export layer did not produce.
 * Model: x' = k u, output x; it integrates exactly for inputs held over each step. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

/* Leaves a mark when the library is loaded, if asked to: the importer tests check that a system
 * that is refused never loads (and so never runs) any FMU's code. */
__attribute__((constructor)) static void loaded(void) {
    const char *marker = getenv("LISA_ACQ_TEST_LOADED");
    if (marker) {
        FILE *f = fopen(marker, "a");
        if (f) {
            fputs("loaded\n", f);
            fclose(f);
        }
    }
}

enum { VR_K, VR_U, VR_X, VR_STEPS };

typedef struct {
    fmi2CallbackFunctions cb;
    char *name;
    double k, u, x, time;
    int steps;
    int initialized;
} Model;

static char *copy(const char *s) {
    char *c = malloc(strlen(s) + 1);
    strcpy(c, s);
    return c;
}

static void fail(Model *m, const char *what) {
    m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError", "%s", what);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)resources; (void)visible; (void)logging;
    if (!cb || !cb->logger || type != fmi2CoSimulation || strcmp(guid, "{8c4e810f-3df3-4a00-8276-176fa3c9f000}"))
        return NULL;
    Model *m = calloc(1, sizeof *m);
    m->cb = *cb;
    m->name = copy(name);
    m->k = 2.0;
    m->u = 1.0;
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Model *m = c;
    if (m) { free(m->name); free(m); }
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    ((Model *)c)->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { ((Model *)c)->initialized = 1; return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = c;
    m->k = 2.0; m->u = 1.0; m->x = 0.0; m->time = 0.0; m->steps = 0; m->initialized = 0;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_K: v[i] = m->k; break;
        case VR_U: v[i] = m->u; break;
        case VR_X: v[i] = m->x; break;
        default: fail(m, "fmi2GetReal: unknown value reference"); return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_K: m->k = v[i]; break;
        case VR_U: m->u = v[i]; break;
        default: fail(m, "fmi2SetReal: cannot set this value reference"); return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_STEPS) { fail(m, "fmi2GetInteger: unknown value reference"); return fmi2Error; }
        v[i] = m->steps;
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
    Model *m = c;
    (void)noPrior;
    if (!m->initialized) { fail(m, "fmi2DoStep before initialization"); return fmi2Error; }
    m->x += m->k * m->u * h;
    m->time = t + h;
    m->steps++;
#ifdef LOG_EVERY_STEP
    /* One OK message per step, with what a terminal acts on: the log book must stay bounded and
     * show it escaped. */
    m->cb.logger(m->cb.componentEnvironment, m->name, fmi2OK, "logAll", "step %d \x1b[31mdone\x1b[0m\r", m->steps);
#endif
#ifdef EXIT_AT_STEP
    /* A component that ends the host process inside a step. */
    if (m->steps == EXIT_AT_STEP) exit(EXIT_CODE);
#endif
    return fmi2OK;
}

/* Everything this small model does not support. */
#define UNSUPPORTED(c) do { fail((Model *)(c), "not supported"); return fmi2Error; } while (0)
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; UNSUPPORTED(c); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; UNSUPPORTED(c); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; UNSUPPORTED(c); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)s; (void)n; UNSUPPORTED(c); }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)s; (void)b; (void)n; UNSUPPORTED(c); }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)b; (void)n; (void)s; UNSUPPORTED(c); }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference k[], size_t nk, const fmi2Real dk[], fmi2Real du[]) { (void)u; (void)nu; (void)k; (void)nk; (void)dk; (void)du; UNSUPPORTED(c); }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { (void)vr; (void)n; (void)o; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { (void)vr; (void)n; (void)o; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2CancelStep(fmi2Component c) { UNSUPPORTED(c); }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) { (void)k; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) { (void)k; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) { (void)k; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) { (void)k; (void)v; UNSUPPORTED(c); }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) { (void)k; (void)v; UNSUPPORTED(c); }
