/* Discrete PID controller sampled at the communication points.
 *
 * In the step from t_k to t_k+1 it reads the error e_k = r_k - y_k and sets the output held over
 * the next step (one sample of computation delay, so u has no direct feedthrough):
 *   I_k+1 = I_k + e_k h                           (not integrated while saturating further)
 *   D_k   = -(y_k - y_k-1) / h                    (derivative on the measurement; 0 at k = 0)
 *   u_k+1 = model_clamp(kp e_k + ki I_k+1 + kd D_k, u_min, u_max)
 * With enable = false the output is u_start and the integrator holds.
 */
#include <string.h>

#include "model.h"

enum { TIME = 0, SETPOINT = 1, MEASUREMENT = 2, U = 3, KP = 4, KI = 5, KD = 6, U_MIN = 7,
       U_MAX = 8, U_START = 9, FAIL_AT = 10, TERMINATE_AT = 11, INTEGRAL = 12, Y_PREV = 13 };
enum { N_STEPS = 0, HAS_PREV = 1 };
enum { ENABLE = 0 };

const int MODEL_NR = 14, MODEL_NI = 2, MODEL_NB = 1;

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    m->r[KP] = 1.0;
    m->r[U_MIN] = -1e30;
    m->r[U_MAX] = 1e30;
    m->r[FAIL_AT] = -1.0;
    m->r[TERMINATE_AT] = -1.0;
    m->b[ENABLE] = 1;
}

void model_outputs(ModelData *m) { (void)m; }

int model_exit_init(ModelData *m, char *msg, size_t n) {
    (void)msg;
    (void)n;
    m->r[U] = m->r[U_START];
    m->r[INTEGRAL] = 0.0;
    m->i[N_STEPS] = 0;
    m->i[HAS_PREV] = 0;
    return MODEL_OK;
}

int model_step(ModelData *m, double t, double h, char *msg, size_t n) {
    double *r = m->r;
    int status = model_check_fail(r[FAIL_AT], t, h, msg, n);
    if (status != MODEL_OK) return status;
    double y = r[MEASUREMENT], e = r[SETPOINT] - y;
    if (m->b[ENABLE]) {
        double d = m->i[HAS_PREV] ? -(y - r[Y_PREV]) / h : 0.0;
        double integral = r[INTEGRAL] + e * h;
        double u = r[KP] * e + r[KI] * integral + r[KD] * d;
        if ((u > r[U_MAX] && e * r[KI] > 0.0) || (u < r[U_MIN] && e * r[KI] < 0.0)) {
            integral = r[INTEGRAL];
            u = r[KP] * e + r[KI] * integral + r[KD] * d;
        }
        r[INTEGRAL] = integral;
        r[U] = model_clamp(u, r[U_MIN], r[U_MAX]);
    } else {
        r[U] = r[U_START];
    }
    r[Y_PREV] = y;
    m->i[HAS_PREV] = 1;
    m->i[N_STEPS] += 1;
    return model_check_terminate(r[TERMINATE_AT], t + h, msg, n);
}
