/* An FMI 2.0 Co-Simulation FMU as exporters with alias elimination write them: one value behind
 * several names of the same base type (aliases.xml gives every base type some), an empty
 * ModelStructure/InitialUnknowns and an Outputs list without the Boolean outputs, and names with
 * array brackets. The C side knows only value references, as an exporter's code does.
 *
 * Model: x' = k u (explicit Euler over each communication step, x(0) = x0); n counts the steps;
 * phase = 1 + n mod 3 (an Enumeration); on = x > 1; label = tag followed by n. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

enum { VR_U, VR_X, VR_K, VR_X0 };   /* Real */
enum { VR_N, VR_PHASE };            /* Integer and Enumeration */
enum { VR_ON };                     /* Boolean */
enum { VR_TAG, VR_LABEL };          /* String */

typedef struct {
    fmi2CallbackFunctions cb;
    double u, x, k, x0, time;
    int n;
    char tag[64], label[128];
} Model;

static void update(Model *m) { snprintf(m->label, sizeof m->label, "%s%d", m->tag, m->n); }

static void start(Model *m) {
    m->u = 0, m->k = 0.5, m->x0 = 0, m->x = 0, m->time = 0, m->n = 0;
    snprintf(m->tag, sizeof m->tag, "n=");
    update(m);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)name, (void)resources, (void)visible, (void)logging;
    if (!cb || type != fmi2CoSimulation || !guid || strcmp(guid, "{aliases-1}") != 0) return NULL;
    Model *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->cb = *cb;
    start(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd,
                               fmi2Real stop) {
    (void)td, (void)tol, (void)sd, (void)stop;
    ((Model *)c)->time = t0;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    m->x = m->x0;
    update(m);
    return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { start(c); return fmi2OK; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c, (void)on, (void)n, (void)cat;
    return fmi2OK;
}

static double *real(Model *m, fmi2ValueReference vr) {
    switch (vr) {
    case VR_U: return &m->u;
    case VR_X: return &m->x;
    case VR_K: return &m->k;
    case VR_X0: return &m->x0;
    default: return NULL;
    }
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    for (size_t i = 0; i < n; i++) {
        double *p = real(c, vr[i]);
        if (!p) return fmi2Error;
        v[i] = *p;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_X) return fmi2Error;
        double *p = real(c, vr[i]);
        if (!p) return fmi2Error;
        *p = v[i];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_N) v[i] = m->n;
        else if (vr[i] == VR_PHASE) v[i] = 1 + m->n % 3;
        else return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)c, (void)vr, (void)v;
    return n ? fmi2Error : fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_ON) return fmi2Error;
        v[i] = ((Model *)c)->x > 1;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c, (void)vr, (void)v;
    return n ? fmi2Error : fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_TAG) v[i] = m->tag;
        else if (vr[i] == VR_LABEL) v[i] = m->label;
        else return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_TAG || !v[i]) return fmi2Error;
        snprintf(m->tag, sizeof m->tag, "%s", v[i]);
    }
    update(m);
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)no_prior;
    Model *m = c;
    m->x += m->k * m->u * h;
    m->n += 1;
    m->time = t + h;
    update(m);
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { (void)c, (void)s, (void)v; return fmi2Discard; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) { (void)c, (void)s, (void)v; return fmi2Discard; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { (void)c, (void)s, (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { (void)c, (void)s, (void)v; return fmi2Discard; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { (void)c, (void)s, (void)v; return fmi2Discard; }

#include "refused.h"
