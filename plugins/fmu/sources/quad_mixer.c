/* Quadrotor X mixer, algebraic (direct feedthrough, no state).
 *
 * Body frame FRD (x forward, y right, z down); every rotor thrusts along -z_B. Rotors (PX4
 * "quad X" numbering), at arm_length L from the centre and arm_angle a from the x axis:
 *   1 front-right (+L cos a, +L sin a)    2 rear-left  (-L cos a, -L sin a)
 *   3 front-left  (+L cos a, -L sin a)    4 rear-right (-L cos a, +L sin a)
 * dir_i = +1: CCW seen from above (angular velocity along -z_B); -1: CW. A rotor's reaction
 * torque on the body opposes its spin: Q_i = dir_i k_Q rpm_i^2 about +z_B (a CCW rotor yaws
 * the nose right). Defaults: 1, 2 CCW; 3, 4 CW (PX4).
 * Allocation, u = A T with T_i = k_T rpm_i^2 and rotor i at (x_i, y_i):
 *   thrust = sum T_i,  tau_x = -sum y_i T_i,  tau_y = sum x_i T_i,
 *   tau_z = sum dir_i (k_Q / k_T) T_i
 * Mixing: T = A^-1 u (Gauss-Jordan, partial pivoting), T_i clipped to >= 0, then
 * rpm_i = model_clamp(sqrt(T_i / k_T), rpm_min, rpm_max); thrust_i = k_T rpm_i^2 is what that command
 * gives, n_saturated counts the rotors clipped by either step.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

enum { TIME = 0, THRUST = 1, TAU_X = 2, TAU_Y = 3, TAU_Z = 4, RPM_1 = 5, THRUST_1 = 9,
       ARM_LENGTH = 13, ARM_ANGLE = 14, K_T = 15, K_Q = 16, RPM_MIN = 17, RPM_MAX = 18 };
enum { N_SATURATED = 0, DIR_1 = 1 };

const int MODEL_NR = 19, MODEL_NI = 5, MODEL_NB = 0;

/* signs of (x_i, y_i) for rotors 1..4 */
static const double SX[4] = {1.0, -1.0, 1.0, -1.0};
static const double SY[4] = {1.0, -1.0, -1.0, 1.0};

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    double *r = m->r;
    r[ARM_LENGTH] = 0.225;
    r[ARM_ANGLE] = 0.7853981633974483;
    r[K_T] = 8.13e-8;
    r[K_Q] = 1.1e-9;
    r[RPM_MIN] = 0.0;
    r[RPM_MAX] = 9000.0;
    m->i[DIR_1] = 1;
    m->i[DIR_1 + 1] = 1;
    m->i[DIR_1 + 2] = -1;
    m->i[DIR_1 + 3] = -1;
}

/* The inverse of the allocation matrix; returns 0 if it is singular. */
static int inverse(const ModelData *m, double inv[4][4]) {
    const double *r = m->r;
    double a[4][8];
    double lx = r[ARM_LENGTH] * cos(r[ARM_ANGLE]), ly = r[ARM_LENGTH] * sin(r[ARM_ANGLE]);
    for (int i = 0; i < 4; i++) {
        a[0][i] = 1.0;
        a[1][i] = -SY[i] * ly;
        a[2][i] = SX[i] * lx;
        a[3][i] = m->i[DIR_1 + i] * r[K_Q] / r[K_T];
        for (int j = 0; j < 4; j++) a[i][4 + j] = (i == j);
    }
    double scale = 0.0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) scale = fmax(scale, fabs(a[i][j]));
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int i = c + 1; i < 4; i++)
            if (fabs(a[i][c]) > fabs(a[piv][c])) piv = i;
        if (!(fabs(a[piv][c]) > 1e-12 * scale)) return 0;
        for (int j = 0; j < 8; j++) {
            double tmp = a[c][j];
            a[c][j] = a[piv][j];
            a[piv][j] = tmp;
        }
        double p = a[c][c];
        for (int j = 0; j < 8; j++) a[c][j] /= p;
        for (int i = 0; i < 4; i++) {
            if (i == c) continue;
            double f = a[i][c];
            for (int j = 0; j < 8; j++) a[i][j] -= f * a[c][j];
        }
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) inv[i][j] = a[i][4 + j];
    return 1;
}

static int check_parameters(const ModelData *m, char *msg, size_t n) {
    const double *r = m->r;
    if (!(r[ARM_LENGTH] > 0.0) || !(r[K_T] > 0.0) || !(r[K_Q] > 0.0)) {
        snprintf(msg, n, "arm_length, k_T and k_Q must be > 0 (got %.9g m, %.9g N/rpm2, "
                 "%.9g N.m/rpm2)", r[ARM_LENGTH], r[K_T], r[K_Q]);
        return MODEL_ERROR;
    }
    if (!(r[RPM_MIN] >= 0.0 && r[RPM_MAX] > r[RPM_MIN])) {
        snprintf(msg, n, "need 0 <= rpm_min < rpm_max (got %.9g, %.9g rpm)", r[RPM_MIN],
                 r[RPM_MAX]);
        return MODEL_ERROR;
    }
    for (int i = 0; i < 4; i++) {
        if (m->i[DIR_1 + i] != 1 && m->i[DIR_1 + i] != -1) {
            snprintf(msg, n, "dir_%d must be +1 (CCW seen from above) or -1 (CW) (got %d)",
                     i + 1, m->i[DIR_1 + i]);
            return MODEL_ERROR;
        }
    }
    double inv[4][4];
    if (!inverse(m, inv)) {
        snprintf(msg, n, "the allocation matrix is singular (arm_angle %.9g rad, dir %d %d %d "
                 "%d): yaw needs two rotors of each sense on a diagonal", r[ARM_ANGLE],
                 m->i[DIR_1], m->i[DIR_1 + 1], m->i[DIR_1 + 2], m->i[DIR_1 + 3]);
        return MODEL_ERROR;
    }
    return MODEL_OK;
}

void model_outputs(ModelData *m) {
    double *r = m->r;
    double inv[4][4];
    int saturated = 0;
    if (!inverse(m, inv) || !(r[K_T] > 0.0)) {
        for (int i = 0; i < 4; i++) {
            r[RPM_1 + i] = r[RPM_MIN];
            r[THRUST_1 + i] = 0.0;
        }
        m->i[N_SATURATED] = 4;
        return;
    }
    for (int i = 0; i < 4; i++) {
        double t = 0.0;
        for (int j = 0; j < 4; j++) t += inv[i][j] * r[THRUST + j];
        double rpm_raw = t > 0.0 ? sqrt(t / r[K_T]) : 0.0;
        double rpm = model_clamp(rpm_raw, r[RPM_MIN], r[RPM_MAX]);
        saturated += (t < 0.0 || rpm != rpm_raw);
        r[RPM_1 + i] = rpm;
        r[THRUST_1 + i] = r[K_T] * rpm * rpm;
    }
    m->i[N_SATURATED] = saturated;
}

int model_exit_init(ModelData *m, char *msg, size_t n) {
    int status = check_parameters(m, msg, n);
    if (status == MODEL_OK) model_outputs(m);
    return status;
}

int model_step(ModelData *m, double t, double h, char *msg, size_t n) {
    (void)t;
    (void)h;
    return check_parameters(m, msg, n);
}
