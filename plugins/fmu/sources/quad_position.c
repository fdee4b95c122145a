/* Quadrotor outer loop (position and altitude), NED world frame, sampled at the communication
 * points with direct feedthrough: the outputs at t_k follow from the inputs at t_k and the
 * integrator states, which doStep advances (forward Euler, e_k h) over [t_k, t_k+1].
 *
 * Altitude (z down): e_z = z_sp - z
 *   a_z   = kp_z e_z + model_clamp(ki_z I_z, +-a_int_max) + kd_z (vz_ff - vz)  (down accel. [m/s2])
 *   d     = g - a_z                                                   (thrust / m, vertical part)
 * Horizontal cascade: v_sp = kp_xy (p_sp - p) + v_ff, |v_sp| <= v_xy_max
 *   a_h   = kp_vxy (v_sp - v) + model_clamp(ki_vxy I_v, +-a_int_max) - kd_vxy dv/dt + a_ff
 *   (dv/dt the backward difference of the measured velocity over the last step, 0 at first;
 *   a_ff = (ax_ff, ay_ff) the set point's own acceleration, so that a ramp in v_ff needs no
 *   velocity error to follow and the position does not fall behind)
 * Heading frame (rotated by yaw_sp): a_f = cos(psi) a_N + sin(psi) a_E,
 *                                    a_r = -sin(psi) a_N + cos(psi) a_E
 * Tilt limit: |a_h| <= d_c tan(tilt_max) with d_c = max(d, 0.1 g) (direction kept).
 * Attitude (3-2-1 Euler, thrust along -z_B): pitch = atan2(-a_f, d_c),
 *   roll = atan2(a_r cos(pitch), d_c): the thrust vector m (a_f, a_r, -d_c) in the heading frame.
 * Thrust: T = model_clamp(m d / (cos roll cos pitch), thrust_min, thrust_max).
 * Anti-windup: I_z integrates only while |e_z| <= z_int_zone and holds while T is limited in
 * the direction e_z pushes; I_v integrates only while |p_sp - p| <= xy_int_zone and holds while
 * the tilt is limited; every integral term is clamped to +-a_int_max.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

enum { TIME = 0, X_SP = 1, Y_SP = 2, Z_SP = 3, X = 4, Y = 5, Z = 6, VX = 7, VY = 8, VZ = 9,
       YAW_SP = 10, THRUST = 11, ROLL_CMD = 12, PITCH_CMD = 13, YAW_CMD = 14, VX_SP = 15,
       VY_SP = 16, MASS = 17, G = 18, KP_Z = 19, KI_Z = 20, KD_Z = 21, KP_XY = 22,
       V_XY_MAX = 23, KP_VXY = 24, KI_VXY = 25, KD_VXY = 26, TILT_MAX = 27, THRUST_MIN = 28,
       THRUST_MAX = 29, A_INT_MAX = 30, VX_FF = 31, VY_FF = 32, VZ_FF = 33, Z_INT_ZONE = 34,
       XY_INT_ZONE = 35,
       /* internal states */
       I_Z = 36, I_N = 37, I_E = 38, VX_PREV = 39, VY_PREV = 40, H_PREV = 41,
       /* inputs added after the internal states (value references kept stable) */
       AX_FF = 42, AY_FF = 43 };
enum { N_STEPS = 0, HAS_PREV = 1 };

const int MODEL_NR = 44, MODEL_NI = 2, MODEL_NB = 0;

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    double *r = m->r;
    r[MASS] = 1.2;
    r[G] = 9.80665;
    r[KP_Z] = 4.0;
    r[KI_Z] = 2.0;
    r[KD_Z] = 2.8;
    r[KP_XY] = 1.0;
    r[V_XY_MAX] = 3.0;
    r[KP_VXY] = 3.0;
    r[KI_VXY] = 0.0;
    r[KD_VXY] = 0.0;
    r[TILT_MAX] = 0.5235987755982988;
    r[THRUST_MIN] = 1.0;
    r[THRUST_MAX] = 25.0;
    r[A_INT_MAX] = 3.0;
    r[Z_INT_ZONE] = 0.3;
    r[XY_INT_ZONE] = 0.3;
}

static int check_parameters(const double *r, char *msg, size_t n) {
    if (!(r[MASS] > 0.0)) {
        snprintf(msg, n, "mass must be > 0 kg (got %.9g)", r[MASS]);
        return MODEL_ERROR;
    }
    if (!(r[G] > 0.0)) {
        snprintf(msg, n, "g must be > 0 m/s2 (got %.9g)", r[G]);
        return MODEL_ERROR;
    }
    if (!(r[TILT_MAX] > 0.0 && r[TILT_MAX] < 1.5707963267948966)) {
        snprintf(msg, n, "tilt_max must be in (0, pi/2) rad (got %.9g)", r[TILT_MAX]);
        return MODEL_ERROR;
    }
    if (!(r[THRUST_MIN] >= 0.0 && r[THRUST_MAX] > r[THRUST_MIN])) {
        snprintf(msg, n, "need 0 <= thrust_min < thrust_max (got %.9g, %.9g N)", r[THRUST_MIN],
                 r[THRUST_MAX]);
        return MODEL_ERROR;
    }
    if (!(r[V_XY_MAX] > 0.0) || !(r[A_INT_MAX] >= 0.0)) {
        snprintf(msg, n, "v_xy_max must be > 0 and a_int_max >= 0 (got %.9g, %.9g)",
                 r[V_XY_MAX], r[A_INT_MAX]);
        return MODEL_ERROR;
    }
    if (!(r[Z_INT_ZONE] >= 0.0) || !(r[XY_INT_ZONE] >= 0.0)) {
        snprintf(msg, n, "z_int_zone and xy_int_zone must be >= 0 m (got %.9g, %.9g)",
                 r[Z_INT_ZONE], r[XY_INT_ZONE]);
        return MODEL_ERROR;
    }
    return MODEL_OK;
}

/* What the control law needs beyond its outputs: the errors and the saturation flags. */
typedef struct {
    double e_z, e_vn, e_ve;   /* down position error [m], velocity errors [m/s] */
    double thrust_raw;
    int tilt_limited;
} Law;

static Law control(ModelData *m) {
    double *r = m->r;
    Law w;
    double lim = r[A_INT_MAX];
    /* altitude */
    w.e_z = r[Z_SP] - r[Z];
    double a_z = r[KP_Z] * w.e_z + model_clamp(r[KI_Z] * r[I_Z], -lim, lim)
                 + r[KD_Z] * (r[VZ_FF] - r[VZ]);
    double d = r[G] - a_z;
    /* horizontal position -> velocity set point */
    double vn_sp = r[KP_XY] * (r[X_SP] - r[X]) + r[VX_FF];
    double ve_sp = r[KP_XY] * (r[Y_SP] - r[Y]) + r[VY_FF];
    double v_sp = hypot(vn_sp, ve_sp);
    if (v_sp > r[V_XY_MAX]) {
        vn_sp *= r[V_XY_MAX] / v_sp;
        ve_sp *= r[V_XY_MAX] / v_sp;
    }
    r[VX_SP] = vn_sp;
    r[VY_SP] = ve_sp;
    /* velocity -> acceleration */
    w.e_vn = vn_sp - r[VX];
    w.e_ve = ve_sp - r[VY];
    double dvn = 0.0, dve = 0.0;
    if (m->i[HAS_PREV] && r[H_PREV] > 0.0) {
        dvn = (r[VX] - r[VX_PREV]) / r[H_PREV];
        dve = (r[VY] - r[VY_PREV]) / r[H_PREV];
    }
    double a_n = r[KP_VXY] * w.e_vn + model_clamp(r[KI_VXY] * r[I_N], -lim, lim) - r[KD_VXY] * dvn
                 + r[AX_FF];
    double a_e = r[KP_VXY] * w.e_ve + model_clamp(r[KI_VXY] * r[I_E], -lim, lim) - r[KD_VXY] * dve
                 + r[AY_FF];
    /* heading frame, tilt limit */
    double c = cos(r[YAW_SP]), s = sin(r[YAW_SP]);
    double a_f = c * a_n + s * a_e, a_r = -s * a_n + c * a_e;
    double d_c = fmax(d, 0.1 * r[G]);
    double a_h = hypot(a_f, a_r), a_h_max = d_c * tan(r[TILT_MAX]);
    w.tilt_limited = a_h > a_h_max;
    if (w.tilt_limited) {
        a_f *= a_h_max / a_h;
        a_r *= a_h_max / a_h;
    }
    double pitch = atan2(-a_f, d_c);
    double roll = atan2(a_r * cos(pitch), d_c);
    r[PITCH_CMD] = pitch;
    r[ROLL_CMD] = roll;
    r[YAW_CMD] = r[YAW_SP];
    w.thrust_raw = r[MASS] * d / (cos(roll) * cos(pitch));
    r[THRUST] = model_clamp(w.thrust_raw, r[THRUST_MIN], r[THRUST_MAX]);
    return w;
}

void model_outputs(ModelData *m) { (void)control(m); }

int model_exit_init(ModelData *m, char *msg, size_t n) {
    m->r[I_Z] = m->r[I_N] = m->r[I_E] = 0.0;
    m->i[N_STEPS] = 0;
    m->i[HAS_PREV] = 0;
    int status = check_parameters(m->r, msg, n);
    if (status == MODEL_OK) (void)control(m);
    return status;
}

int model_step(ModelData *m, double t, double h, char *msg, size_t n) {
    (void)t;
    double *r = m->r;
    int status = check_parameters(r, msg, n);
    if (status != MODEL_OK) return status;
    Law w = control(m);
    /* down error > 0 asks for less thrust: hold I_z while the thrust is limited that way */
    int z_held = (w.thrust_raw < r[THRUST_MIN] && w.e_z > 0.0) ||
                 (w.thrust_raw > r[THRUST_MAX] && w.e_z < 0.0);
    if (!z_held && fabs(w.e_z) <= r[Z_INT_ZONE])
        r[I_Z] = model_integrate(r[I_Z], w.e_z, h, r[KI_Z], r[A_INT_MAX]);
    if (!w.tilt_limited && hypot(r[X_SP] - r[X], r[Y_SP] - r[Y]) <= r[XY_INT_ZONE]) {
        r[I_N] = model_integrate(r[I_N], w.e_vn, h, r[KI_VXY], r[A_INT_MAX]);
        r[I_E] = model_integrate(r[I_E], w.e_ve, h, r[KI_VXY], r[A_INT_MAX]);
    }
    r[VX_PREV] = r[VX];
    r[VY_PREV] = r[VY];
    r[H_PREV] = h;
    m->i[HAS_PREV] = 1;
    m->i[N_STEPS] += 1;
    return MODEL_OK;
}
