/* Failure injection and small helpers shared by the shipped models. */
#include <stdio.h>

#include "model.h"

/* Times within this margin [s] count as reached (communication points are sums of steps). */
#define TIME_EPS 1e-12

int model_check_fail(double fail_at, double t, double h, char *msg, size_t n) {
    if (fail_at >= 0.0 && t + h > fail_at + TIME_EPS) {
        snprintf(msg, n, "fail_at_time = %.9g s reached: failing on purpose in the step "
                 "from t = %.9g s", fail_at, t);
        return MODEL_ERROR;
    }
    return MODEL_OK;
}

int model_check_terminate(double terminate_at, double t_end, char *msg, size_t n) {
    if (terminate_at >= 0.0 && t_end >= terminate_at - TIME_EPS) {
        snprintf(msg, n, "terminate_at_time = %.9g s reached at t = %.9g s: "
                 "requesting the end of the simulation", terminate_at, t_end);
        return MODEL_TERMINATE;
    }
    return MODEL_OK;
}

double model_clamp(double u, double lo, double hi) { return u < lo ? lo : (u > hi ? hi : u); }

double model_integrate(double integral, double e, double h, double ki, double lim) {
    double next = integral + e * h;
    if (ki > 0.0) next = model_clamp(next, -lim / ki, lim / ki);
    return next;
}
