/* Quadrotor inner loop (attitude), sampled at the communication points with direct
 * feedthrough: the torques at t_k follow from the inputs at t_k and the integrator states,
 * which doStep advances (forward Euler, e_k h) over [t_k, t_k+1].
 *
 * Per axis (roll: Ixx, p; pitch: Iyy, q; yaw: Izz, r), on the 3-2-1 Euler angles:
 *   e     = angle_sp - angle                      (yaw: wrapped to [-pi, pi))
 *   tau   = model_clamp(I (kp e + model_clamp(ki E, +-int_max) - kd w), +-tau_max)
 *   E_k+1 = E_k + e_k h, held while tau is limited in the direction e pushes
 * The damping uses the body rate w (p, q, r), equal to the Euler rate near level attitude, so
 * the closed loop on I theta'' = tau is theta'' + kd theta' + kp theta = kp theta_sp
 * (omega_n = sqrt(kp), zeta = kd / (2 sqrt(kp))) while nothing saturates and ki = 0.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

enum { TIME = 0, ROLL_SP = 1, PITCH_SP = 2, YAW_SP = 3, ROLL = 4, PITCH = 5, YAW = 6, P = 7,
       Q = 8, R = 9, TAU_X = 10, TAU_Y = 11, TAU_Z = 12, IXX = 13, IYY = 14, IZZ = 15,
       KP_ROLL = 16, KI_ROLL = 17, KD_ROLL = 18, KP_PITCH = 19, KI_PITCH = 20, KD_PITCH = 21,
       KP_YAW = 22, KI_YAW = 23, KD_YAW = 24, TAU_MAX_X = 25, TAU_MAX_Y = 26, TAU_MAX_Z = 27,
       INT_MAX = 28,
       /* internal states: the integrals of the roll, pitch and yaw errors [rad s] */
       E_ROLL = 29, E_PITCH = 30, E_YAW = 31 };
enum { N_STEPS = 0 };

const int MODEL_NR = 32, MODEL_NI = 1, MODEL_NB = 0;

static const double PI = 3.14159265358979323846;

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    double *r = m->r;
    r[IXX] = 0.0114;
    r[IYY] = 0.0114;
    r[IZZ] = 0.0208;
    r[KP_ROLL] = r[KP_PITCH] = 100.0;
    r[KI_ROLL] = r[KI_PITCH] = 20.0;
    r[KD_ROLL] = r[KD_PITCH] = 14.0;
    r[KP_YAW] = 16.0;
    r[KI_YAW] = 2.0;
    r[KD_YAW] = 8.0;
    r[TAU_MAX_X] = r[TAU_MAX_Y] = 1.0;
    r[TAU_MAX_Z] = 0.1;
    r[INT_MAX] = 5.0;
}

/* An angle difference wrapped to [-pi, pi). */
static double wrap(double a) { return a - 2.0 * PI * floor((a + PI) / (2.0 * PI)); }

static int check_parameters(const double *r, char *msg, size_t n) {
    static const char *names[] = {"Ixx", "Iyy", "Izz"};
    for (int k = 0; k < 3; k++) {
        if (!(r[IXX + k] > 0.0)) {
            snprintf(msg, n, "%s must be > 0 kg.m2 (got %.9g)", names[k], r[IXX + k]);
            return MODEL_ERROR;
        }
        if (!(r[TAU_MAX_X + k] > 0.0)) {
            snprintf(msg, n, "tau_max_%c must be > 0 N.m (got %.9g)", "xyz"[k],
                     r[TAU_MAX_X + k]);
            return MODEL_ERROR;
        }
    }
    if (!(r[INT_MAX] >= 0.0)) {
        snprintf(msg, n, "int_max must be >= 0 rad/s2 (got %.9g)", r[INT_MAX]);
        return MODEL_ERROR;
    }
    return MODEL_OK;
}

/* One axis k (0 roll, 1 pitch, 2 yaw): sets the torque, returns whether to hold the integral. */
static int axis(ModelData *m, int k, double *e_out) {
    double *r = m->r;
    double e = r[ROLL_SP + k] - r[ROLL + k];
    if (k == 2) e = wrap(e);
    double kp = r[KP_ROLL + 3 * k], ki = r[KI_ROLL + 3 * k], kd = r[KD_ROLL + 3 * k];
    double lim = r[INT_MAX], tau_max = r[TAU_MAX_X + k];
    double alpha = kp * e + model_clamp(ki * r[E_ROLL + k], -lim, lim) - kd * r[P + k];
    double tau = r[IXX + k] * alpha;
    r[TAU_X + k] = model_clamp(tau, -tau_max, tau_max);
    *e_out = e;
    return (tau > tau_max && e > 0.0) || (tau < -tau_max && e < 0.0);
}

void model_outputs(ModelData *m) {
    double e;
    for (int k = 0; k < 3; k++) (void)axis(m, k, &e);
}

int model_exit_init(ModelData *m, char *msg, size_t n) {
    m->r[E_ROLL] = m->r[E_PITCH] = m->r[E_YAW] = 0.0;
    m->i[N_STEPS] = 0;
    int status = check_parameters(m->r, msg, n);
    if (status == MODEL_OK) model_outputs(m);
    return status;
}

int model_step(ModelData *m, double t, double h, char *msg, size_t n) {
    (void)t;
    double *r = m->r;
    int status = check_parameters(r, msg, n);
    if (status != MODEL_OK) return status;
    for (int k = 0; k < 3; k++) {
        double e;
        int held = axis(m, k, &e);
        double ki = r[KI_ROLL + 3 * k];
        if (held) continue;
        double next = r[E_ROLL + k] + e * h;
        if (ki > 0.0) next = model_clamp(next, -r[INT_MAX] / ki, r[INT_MAX] / ki);
        r[E_ROLL + k] = next;
    }
    m->i[N_STEPS] += 1;
    return MODEL_OK;
}
