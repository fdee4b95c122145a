/* FMI 3.0 co-simulation interface of a model.h model. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "model.h"

static char *copy_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *out = malloc(n);
    if (out) memcpy(out, s, n);
    return out;
}

typedef struct {
    ModelData m;
    int terminated;    /* the model asked to end the simulation */
} State;

typedef struct {
    State s;
    char *name;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback logger;
    fmi3Boolean logging_on;
} Instance;

#define INST ((Instance *)instance)

static void log_msg(Instance *inst, fmi3Status status, const char *category, const char *msg) {
    if (!inst || !inst->logger) return;
    if (status == fmi3OK && !inst->logging_on) return;
    inst->logger(inst->env, status, category, msg);
}

static fmi3Status from_model(Instance *inst, int status, const char *msg) {
    switch (status) {
        case MODEL_OK: return fmi3OK;
        case MODEL_WARNING: log_msg(inst, fmi3Warning, "logStatusWarning", msg); return fmi3Warning;
        case MODEL_TERMINATE: log_msg(inst, fmi3OK, "logEvents", msg); return fmi3OK;
        default: log_msg(inst, fmi3Error, "logStatusError", msg); return fmi3Error;
    }
}

static fmi3Status unsupported(fmi3Instance instance, const char *fn) {
    char msg[128];
    snprintf(msg, sizeof(msg), "%s is not supported by this co-simulation FMU", fn);
    log_msg(INST, fmi3Error, "logStatusError", msg);
    return fmi3Error;
}

static fmi3Status bad_vr(Instance *inst, const char *fn, fmi3ValueReference vr) {
    char msg[128];
    snprintf(msg, sizeof(msg), "%s: unknown value reference %u", fn, (unsigned)vr);
    log_msg(inst, fmi3Error, "logStatusError", msg);
    return fmi3Error;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean on, size_t n,
                               const fmi3String cat[]) {
    (void)n;
    (void)cat;
    INST->logging_on = on;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
    fmi3Boolean logging_on, fmi3Boolean event_mode_used, fmi3Boolean early_return_allowed,
    const fmi3ValueReference required[], size_t n_required, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback logger, fmi3IntermediateUpdateCallback intermediate) {
    (void)token; (void)resources; (void)visible; (void)early_return_allowed;
    (void)required; (void)n_required; (void)intermediate;
    if (event_mode_used) return NULL;
    Instance *inst = calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    inst->name = copy_string(name ? name : "");
    inst->env = env;
    inst->logger = logger;
    inst->logging_on = logging_on;
    model_defaults(&inst->s.m);
    log_msg(inst, fmi3OK, "logEvents", "instantiated");
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token,
                                          fmi3String resources, fmi3Boolean visible,
                                          fmi3Boolean logging_on, fmi3InstanceEnvironment env,
                                          fmi3LogMessageCallback logger) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging_on;
    (void)env; (void)logger;
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
    fmi3Boolean logging_on, fmi3InstanceEnvironment env, fmi3LogMessageCallback logger,
    fmi3ClockUpdateCallback clock_update, fmi3LockPreemptionCallback lock,
    fmi3UnlockPreemptionCallback unlock) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging_on; (void)env;
    (void)logger; (void)clock_update; (void)lock; (void)unlock;
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) {
    if (!instance) return;
    free(INST->name);
    free(instance);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean tol_defined,
                                       fmi3Float64 tol, fmi3Float64 t0,
                                       fmi3Boolean stop_defined, fmi3Float64 t_stop) {
    (void)tol_defined; (void)tol; (void)stop_defined; (void)t_stop;
    INST->s.m.r[0] = t0;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    char msg[256] = "";
    return from_model(INST, model_exit_init(&INST->s.m, msg, sizeof(msg)), msg);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterEventMode");
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    log_msg(INST, fmi3OK, "logEvents", "terminated");
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    model_defaults(&INST->s.m);
    INST->s.terminated = 0;
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          fmi3Float64 v[], size_t nv) {
    if (nv < n) return bad_vr(INST, "fmi3GetFloat64 (too few values)", 0);
    model_outputs(&INST->s.m);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= (fmi3ValueReference)MODEL_NR) return bad_vr(INST, "fmi3GetFloat64", vr[k]);
        v[k] = INST->s.m.r[vr[k]];
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          const fmi3Float64 v[], size_t nv) {
    if (nv < n) return bad_vr(INST, "fmi3SetFloat64 (too few values)", 0);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == 0 || vr[k] >= (fmi3ValueReference)MODEL_NR)
            return bad_vr(INST, "fmi3SetFloat64", vr[k]);
        INST->s.m.r[vr[k]] = v[k];
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                        fmi3Int32 v[], size_t nv) {
    if (nv < n) return bad_vr(INST, "fmi3GetInt32 (too few values)", 0);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_INT0 || vr[k] >= (fmi3ValueReference)(VR_INT0 + MODEL_NI))
            return bad_vr(INST, "fmi3GetInt32", vr[k]);
        v[k] = INST->s.m.i[vr[k] - VR_INT0];
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                        const fmi3Int32 v[], size_t nv) {
    if (nv < n) return bad_vr(INST, "fmi3SetInt32 (too few values)", 0);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_INT0 || vr[k] >= (fmi3ValueReference)(VR_INT0 + MODEL_NI))
            return bad_vr(INST, "fmi3SetInt32", vr[k]);
        INST->s.m.i[vr[k] - VR_INT0] = v[k];
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          fmi3Boolean v[], size_t nv) {
    if (nv < n) return bad_vr(INST, "fmi3GetBoolean (too few values)", 0);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_BOOL0 || vr[k] >= (fmi3ValueReference)(VR_BOOL0 + MODEL_NB))
            return bad_vr(INST, "fmi3GetBoolean", vr[k]);
        v[k] = INST->s.m.b[vr[k] - VR_BOOL0] != 0;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          const fmi3Boolean v[], size_t nv) {
    if (nv < n) return bad_vr(INST, "fmi3SetBoolean (too few values)", 0);
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < VR_BOOL0 || vr[k] >= (fmi3ValueReference)(VR_BOOL0 + MODEL_NB))
            return bad_vr(INST, "fmi3SetBoolean", vr[k]);
        INST->s.m.b[vr[k] - VR_BOOL0] = v[k] ? 1 : 0;
    }
    return fmi3OK;
}

/* Variable types these models do not have. */
#define NO_GETSET(T, NAME)                                                                     \
    fmi3Status fmi3Get##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,   \
                             T v[], size_t nv) {                                                \
        (void)vr; (void)v; (void)nv;                                                           \
        return n ? unsupported(instance, "fmi3Get" #NAME) : fmi3OK;                            \
    }                                                                                          \
    fmi3Status fmi3Set##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,   \
                             const T v[], size_t nv) {                                          \
        (void)vr; (void)v; (void)nv;                                                           \
        return n ? unsupported(instance, "fmi3Set" #NAME) : fmi3OK;                            \
    }
NO_GETSET(fmi3Float32, Float32)
NO_GETSET(fmi3Int8, Int8)
NO_GETSET(fmi3UInt8, UInt8)
NO_GETSET(fmi3Int16, Int16)
NO_GETSET(fmi3UInt16, UInt16)
NO_GETSET(fmi3UInt32, UInt32)
NO_GETSET(fmi3Int64, Int64)
NO_GETSET(fmi3UInt64, UInt64)
NO_GETSET(fmi3String, String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                         size_t sizes[], fmi3Binary v[], size_t nv) {
    (void)vr; (void)n; (void)sizes; (void)v; (void)nv;
    return unsupported(instance, "fmi3GetBinary");
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                         const size_t sizes[], const fmi3Binary v[], size_t nv) {
    (void)vr; (void)n; (void)sizes; (void)v; (void)nv;
    return unsupported(instance, "fmi3SetBinary");
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                        fmi3Clock v[]) {
    (void)vr; (void)n; (void)v;
    return unsupported(instance, "fmi3GetClock");
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                        const fmi3Clock v[]) {
    (void)vr; (void)n; (void)v;
    return unsupported(instance, "fmi3SetClock");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference vr,
                                               size_t *n) {
    (void)vr; (void)n;
    return unsupported(instance, "fmi3GetNumberOfVariableDependencies");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elem_dep[], fmi3ValueReference independents[],
                                       size_t elem_ind[], fmi3DependencyKind kinds[], size_t n) {
    (void)dependent; (void)elem_dep; (void)independents; (void)elem_ind; (void)kinds; (void)n;
    return unsupported(instance, "fmi3GetVariableDependencies");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state) {
    if (!*state) *state = malloc(sizeof(State));
    if (!*state) return fmi3Error;
    memcpy(*state, &INST->s, sizeof(State));
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state) {
    if (!state) return fmi3Error;
    memcpy(&INST->s, state, sizeof(State));
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state) {
    (void)instance;
    free(*state);
    *state = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size) {
    (void)instance;
    (void)state;
    *size = sizeof(State);
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte out[],
                                 size_t size) {
    if (size < sizeof(State)) return from_model(INST, MODEL_ERROR, "serialize: buffer too small");
    memcpy(out, state, sizeof(State));
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte in[], size_t size,
                                   fmi3FMUState *state) {
    if (size != sizeof(State))
        return from_model(INST, MODEL_ERROR, "deserialize: wrong size of the serialized state");
    if (!*state) *state = malloc(sizeof(State));
    if (!*state) return fmi3Error;
    memcpy(*state, in, sizeof(State));
    return fmi3OK;
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference u[],
                                        size_t nu, const fmi3ValueReference k[], size_t nk,
                                        const fmi3Float64 seed[], size_t ns,
                                        fmi3Float64 sens[], size_t nsens) {
    (void)u; (void)nu; (void)k; (void)nk; (void)seed; (void)ns; (void)sens; (void)nsens;
    return unsupported(instance, "fmi3GetDirectionalDerivative");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference u[],
                                    size_t nu, const fmi3ValueReference k[], size_t nk,
                                    const fmi3Float64 seed[], size_t ns, fmi3Float64 sens[],
                                    size_t nsens) {
    (void)u; (void)nu; (void)k; (void)nk; (void)seed; (void)ns; (void)sens; (void)nsens;
    return unsupported(instance, "fmi3GetAdjointDerivative");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterConfigurationMode");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3ExitConfigurationMode");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                  size_t n, fmi3Float64 iv[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)n; (void)iv; (void)q;
    return unsupported(instance, "fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[],
                                   size_t n, fmi3UInt64 c[], fmi3UInt64 r[],
                                   fmi3IntervalQualifier q[]) {
    (void)vr; (void)n; (void)c; (void)r; (void)q;
    return unsupported(instance, "fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                               fmi3Float64 s[]) {
    (void)vr; (void)n; (void)s;
    return unsupported(instance, "fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                fmi3UInt64 c[], fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r;
    return unsupported(instance, "fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                  size_t n, const fmi3Float64 iv[]) {
    (void)vr; (void)n; (void)iv;
    return unsupported(instance, "fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[],
                                   size_t n, const fmi3UInt64 c[], const fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r;
    return unsupported(instance, "fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                               const fmi3Float64 s[]) {
    (void)vr; (void)n; (void)s;
    return unsupported(instance, "fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                const fmi3UInt64 c[], const fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r;
    return unsupported(instance, "fmi3SetShiftFraction");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    return unsupported(instance, "fmi3EvaluateDiscreteStates");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *need_update,
                                    fmi3Boolean *terminate, fmi3Boolean *nominals_changed,
                                    fmi3Boolean *values_changed, fmi3Boolean *next_defined,
                                    fmi3Float64 *next_time) {
    (void)need_update; (void)terminate; (void)nominals_changed; (void)values_changed;
    (void)next_defined; (void)next_time;
    return unsupported(instance, "fmi3UpdateDiscreteStates");
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterContinuousTimeMode");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean no_set_prior,
                                       fmi3Boolean *enter_event, fmi3Boolean *terminate) {
    (void)no_set_prior; (void)enter_event; (void)terminate;
    return unsupported(instance, "fmi3CompletedIntegratorStep");
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    return unsupported(instance, "fmi3SetTime");
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return unsupported(instance, "fmi3SetContinuousStates");
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t n) {
    (void)dx; (void)n;
    return unsupported(instance, "fmi3GetContinuousStateDerivatives");
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 z[], size_t n) {
    (void)z; (void)n;
    return unsupported(instance, "fmi3GetEventIndicators");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return unsupported(instance, "fmi3GetContinuousStates");
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return unsupported(instance, "fmi3GetNominalsOfContinuousStates");
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *n) {
    (void)instance;
    *n = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *n) {
    (void)instance;
    *n = 0;
    return fmi3OK;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance) { (void)instance; return fmi3OK; }

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t n, const fmi3Int32 order[], fmi3Float64 v[],
                                    size_t nv) {
    (void)vr; (void)n; (void)order; (void)v; (void)nv;
    return unsupported(instance, "fmi3GetOutputDerivatives");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h,
                      fmi3Boolean no_set_prior, fmi3Boolean *event_needed,
                      fmi3Boolean *terminate, fmi3Boolean *early_return,
                      fmi3Float64 *last_time) {
    (void)no_set_prior;
    char msg[256] = "";
    *event_needed = fmi3False;
    *early_return = fmi3False;
    *terminate = fmi3False;
    *last_time = t;
    if (INST->s.terminated)
        return from_model(INST, MODEL_ERROR, "fmi3DoStep called after the model terminated");
    int status = model_step(&INST->s.m, t, h, msg, sizeof(msg));
    if (status == MODEL_OK || status == MODEL_WARNING || status == MODEL_TERMINATE) {
        INST->s.m.r[0] = t + h;
        *last_time = t + h;
    }
    if (status == MODEL_TERMINATE) {
        INST->s.terminated = 1;
        *terminate = fmi3True;
    }
    return from_model(INST, status, msg);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clock,
                                      fmi3Float64 t) {
    (void)clock; (void)t;
    return unsupported(instance, "fmi3ActivateModelPartition");
}
