/* First-order lag on four rotor speeds, tau rpm' + rpm = rpm_cmd, exact over each step with the
 * command held (zero-order hold):
 *   rpm(t + h) = rpm_cmd + (rpm(t) - rpm_cmd) exp(-h / tau)
 * so a step of the command from rpm_start gives rpm(t) = rpm_cmd + (rpm_start - rpm_cmd)
 * exp(-t / tau) at every communication point, whatever h. The outputs are states (no direct
 * feedthrough); tau = 0 reaches the command in one step.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

enum { TIME = 0, RPM_CMD_1 = 1, RPM_1 = 5, TAU = 9, RPM_START = 10 };
enum { N_STEPS = 0 };

const int MODEL_NR = 11, MODEL_NI = 1, MODEL_NB = 0;

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    m->r[TAU] = 0.05;
}

void model_outputs(ModelData *m) { (void)m; }

static int check_tau(double tau, char *msg, size_t n) {
    if (!(tau >= 0.0)) {
        snprintf(msg, n, "tau must be >= 0 s (got %.9g)", tau);
        return MODEL_ERROR;
    }
    return MODEL_OK;
}

int model_exit_init(ModelData *m, char *msg, size_t n) {
    for (int i = 0; i < 4; i++) m->r[RPM_1 + i] = m->r[RPM_START];
    m->i[N_STEPS] = 0;
    return check_tau(m->r[TAU], msg, n);
}

int model_step(ModelData *m, double t, double h, char *msg, size_t n) {
    (void)t;
    double *r = m->r;
    int status = check_tau(r[TAU], msg, n);
    if (status != MODEL_OK) return status;
    double decay = r[TAU] > 0.0 ? exp(-h / r[TAU]) : 0.0;
    for (int i = 0; i < 4; i++) {
        double cmd = r[RPM_CMD_1 + i];
        r[RPM_1 + i] = cmd + (r[RPM_1 + i] - cmd) * decay;
    }
    m->i[N_STEPS] += 1;
    return MODEL_OK;
}
