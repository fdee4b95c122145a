/* FMI 2.0 co-simulation interface of a model.h model. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model.h"

static char *copy_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *out = malloc(n);
    if (out) memcpy(out, s, n);
    return out;
}

typedef struct {
    ModelData m;
    int terminated;      /* the model asked to end the simulation */
    double last_time;    /* last successful communication point [s] */
} State;

typedef struct {
    State s;
    char *name;
    fmi2CallbackFunctions cb;
    fmi2Boolean logging_on;
} Instance;

#define INST ((Instance *)c)

static void log_msg(Instance *inst, fmi2Status status, const char *category, const char *msg) {
    if (!inst || !inst->cb.logger) return;
    if (status == fmi2OK && !inst->logging_on) return;
    /* pass the text as an argument so that '%' in it is not interpreted */
    inst->cb.logger(inst->cb.componentEnvironment, inst->name, status, category, "%s", msg);
}

static fmi2Status from_model(Instance *inst, int status, const char *msg) {
    switch (status) {
        case MODEL_OK: return fmi2OK;
        case MODEL_WARNING: log_msg(inst, fmi2Warning, "logStatusWarning", msg); return fmi2Warning;
        case MODEL_TERMINATE: log_msg(inst, fmi2OK, "logEvents", msg); return fmi2Discard;
        default: log_msg(inst, fmi2Error, "logStatusError", msg); return fmi2Error;
    }
}

static fmi2Status bad_vr(Instance *inst, const char *fn, fmi2ValueReference vr) {
    char msg[128];
    snprintf(msg, sizeof(msg), "%s: unknown value reference %u", fn, (unsigned)vr);
    log_msg(inst, fmi2Error, "logStatusError", msg);
    return fmi2Error;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)n;
    (void)cat;
    INST->logging_on = on;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging_on) {
    (void)guid;
    (void)resources;
    (void)visible;
    if (type != fmi2CoSimulation || !cb) return NULL;
    Instance *inst = calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    inst->name = copy_string(name ? name : "");
    inst->cb = *cb;
    inst->logging_on = logging_on;
    model_defaults(&inst->s.m);
    log_msg(inst, fmi2OK, "logEvents", "instantiated");
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    if (!c) return;
    free(INST->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol,
                               fmi2Real t0, fmi2Boolean stop_defined, fmi2Real t_stop) {
    (void)tol_defined;
    (void)tol;
    (void)stop_defined;
    (void)t_stop;
    INST->s.m.r[0] = t0;
    INST->s.last_time = t0;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    char msg[256] = "";
    return from_model(INST, model_exit_init(&INST->s.m, msg, sizeof(msg)), msg);
}

fmi2Status fmi2Terminate(fmi2Component c) {
    log_msg(INST, fmi2OK, "logEvents", "terminated");
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    model_defaults(&INST->s.m);
    INST->s.terminated = 0;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    model_outputs(&INST->s.m);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= (fmi2ValueReference)MODEL_NR) return bad_vr(INST, "fmi2GetReal", vr[k]);
        v[k] = INST->s.m.r[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Integer v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_INT0 || vr[k] >= (fmi2ValueReference)(VR_INT0 + MODEL_NI))
            return bad_vr(INST, "fmi2GetInteger", vr[k]);
        v[k] = INST->s.m.i[vr[k] - VR_INT0];
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Boolean v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_BOOL0 || vr[k] >= (fmi2ValueReference)(VR_BOOL0 + MODEL_NB))
            return bad_vr(INST, "fmi2GetBoolean", vr[k]);
        v[k] = INST->s.m.b[vr[k] - VR_BOOL0];
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         fmi2String v[]) {
    (void)v;
    return n ? bad_vr(INST, "fmi2GetString", vr[0]) : fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == 0 || vr[k] >= (fmi2ValueReference)MODEL_NR)
            return bad_vr(INST, "fmi2SetReal", vr[k]);
        INST->s.m.r[vr[k]] = v[k];
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_INT0 || vr[k] >= (fmi2ValueReference)(VR_INT0 + MODEL_NI))
            return bad_vr(INST, "fmi2SetInteger", vr[k]);
        INST->s.m.i[vr[k] - VR_INT0] = v[k];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_BOOL0 || vr[k] >= (fmi2ValueReference)(VR_BOOL0 + MODEL_NB))
            return bad_vr(INST, "fmi2SetBoolean", vr[k]);
        INST->s.m.b[vr[k] - VR_BOOL0] = v[k] ? 1 : 0;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String v[]) {
    (void)v;
    return n ? bad_vr(INST, "fmi2SetString", vr[0]) : fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    if (!*state) *state = malloc(sizeof(State));
    if (!*state) return fmi2Error;
    memcpy(*state, &INST->s, sizeof(State));
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    if (!state) return fmi2Error;
    memcpy(&INST->s, state, sizeof(State));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    (void)c;
    free(*state);
    *state = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)c;
    (void)state;
    *size = sizeof(State);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte out[],
                                 size_t size) {
    if (size < sizeof(State)) return from_model(INST, MODEL_ERROR, "serialize: buffer too small");
    memcpy(out, state, sizeof(State));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte in[], size_t size,
                                   fmi2FMUstate *state) {
    if (size != sizeof(State))
        return from_model(INST, MODEL_ERROR, "deserialize: wrong size of the serialized state");
    if (!*state) *state = malloc(sizeof(State));
    if (!*state) return fmi2Error;
    memcpy(*state, in, sizeof(State));
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dz[], fmi2Real du[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dz; (void)du;
    return from_model(INST, MODEL_ERROR, "fmi2GetDirectionalDerivative is not supported");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return from_model(INST, MODEL_ERROR, "fmi2SetRealInputDerivatives is not supported");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t n, const fmi2Integer order[], fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return from_model(INST, MODEL_ERROR, "fmi2GetRealOutputDerivatives is not supported");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior) {
    (void)no_set_prior;
    char msg[256] = "";
    if (INST->s.terminated)
        return from_model(INST, MODEL_ERROR, "fmi2DoStep called after the model terminated");
    int status = model_step(&INST->s.m, t, h, msg, sizeof(msg));
    if (status == MODEL_OK || status == MODEL_WARNING || status == MODEL_TERMINATE) {
        INST->s.m.r[0] = t + h;
        INST->s.last_time = t + h;
    }
    if (status == MODEL_TERMINATE) INST->s.terminated = 1;
    return from_model(INST, status, msg);
}

fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)c; (void)s;
    *v = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = INST->s.last_time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    if (s != fmi2Terminated) return fmi2Discard;
    *v = INST->s.terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
