/* A toy FMI 3.0 co-simulation FMU for tests/test_fmi3_binding.py (not shipped).
 *
 * input  u[3]    (vr 1)  Float64 array
 * output y[3]    (vr 2)  Float64 array, y += gain[1] (mode + 1) u h at each step
 * output big     (vr 3)  Boolean, y[1] > 1
 * param  mode    (vr 4)  Int32
 * param  gain[2] (vr 5)  Float64 array
 * A step that takes y[1] above 5 logs an error and returns fmi3Error.
 * Every FMI 3.0 function the binding does not use is a stub returning fmi3Error (stubs.c, generated). */
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

typedef struct {
    double u[3], y[3], gain[2];
    fmi3Int32 mode;
    fmi3Boolean big;
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
} Toy;

static double *array(Toy *m, fmi3ValueReference vr, size_t *n, int writable) {
    *n = vr == 5 ? 2 : 3;
    if (vr == 1) return m->u;
    if (vr == 2 && !writable) return m->y;
    if (vr == 5) return m->gain;
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventMode, fmi3Boolean earlyReturn,
    const fmi3ValueReference required[], size_t nRequired, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback update) {
    if (strcmp(token, "{toy-1}") != 0) return NULL;
    Toy *m = calloc(1, sizeof(Toy));
    m->gain[0] = 1.0;
    m->gain[1] = 2.0;
    m->log = log;
    m->env = env;
    return m;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); }

fmi3Status fmi3SetDebugLogging(fmi3Instance i, fmi3Boolean on, size_t n, const fmi3String categories[]) {
    return fmi3OK;
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance i, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
    fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance i) { return fmi3OK; }

fmi3Status fmi3Terminate(fmi3Instance i) { return fmi3OK; }

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetPrior,
    fmi3Boolean *eventNeeded, fmi3Boolean *terminate, fmi3Boolean *earlyReturn, fmi3Float64 *lastTime) {
    Toy *m = instance;
    for (int k = 0; k < 3; k++) m->y[k] += m->gain[0] * (m->mode + 1) * m->u[k] * h;
    m->big = m->y[0] > 1.0;
    *eventNeeded = fmi3False;
    *terminate = fmi3False;
    *earlyReturn = fmi3False;
    *lastTime = t + h;
    if (m->y[0] > 5.0) {
        m->log(m->env, fmi3Error, "logStatusError", "y[1] above 5");
        return fmi3Error;
    }
    return fmi3OK;
}

static fmi3Status copy(Toy *m, const fmi3ValueReference vr[], size_t nvr, double *values, size_t nValues, int set) {
    size_t j = 0, n;
    for (size_t a = 0; a < nvr; a++) {
        double *data = array(m, vr[a], &n, set);
        if (data == NULL || j + n > nValues) return fmi3Error;
        for (size_t k = 0; k < n; k++, j++) {
            if (set) data[k] = values[j]; else values[j] = data[k];
        }
    }
    return j == nValues ? fmi3OK : fmi3Error;
}

fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[], size_t nv) {
    return copy(i, vr, nvr, v, nv, 0);
}

fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 v[], size_t nv) {
    return copy(i, vr, nvr, (double *)v, nv, 1);
}

fmi3Status fmi3GetBoolean(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, fmi3Boolean v[], size_t nv) {
    if (nvr != 1 || vr[0] != 3 || nv != 1) return fmi3Error;
    v[0] = ((Toy *)i)->big;
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 v[], size_t nv) {
    if (nvr != 1 || vr[0] != 4 || nv != 1) return fmi3Error;
    ((Toy *)i)->mode = v[0];
    return fmi3OK;
}
