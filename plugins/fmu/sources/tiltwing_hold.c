/* Tilt-wing altitude and pitch-attitude hold around a feed-forward schedule (tandem tilt-wing:
 * a front "tandem" and a rear "main" tilting system, each a wing with its rotors), sampled at
 * the communication points with direct feedthrough: the outputs at t_k follow from the inputs at
 * t_k and the integrator states, which doStep advances (forward Euler, e h) over [t_k, t_k+1].
 *
 * Body axes x forward, z down; pitch-plane geometry of each system s (t tandem, m main): hinge
 * (x_s, z_s) about the CG [m], tilt tau_s (0 cruise, pi/2 hover: thrust up). A rotor's thrust
 * T (cos tau, 0, -sin tau) acts on the hinge line, so its pitch moment per newton is
 *   a_s = z_s cos tau_s + x_s sin tau_s           (a_t > 0 > a_m, D = a_t - a_m)
 * and it points gamma_s = tau_s + theta above the horizon.
 *
 * Loops (PID, errors e_up = z - z_sp [m] up, e_th = pitch_sp - pitch [rad]):
 *   F_up = mass (kp_z e_up + model_clamp(ki_z I_z, +-a_int_max) + kd_z vz)            [N]
 *   M_y  = Iyy (kp_pitch e_th + model_clamp(ki_pitch I_th, +-alpha_int_max)
 *               + kd_pitch (w_sp dpitch_sp/dt - q))                              [N m]
 * with dpitch_sp/dt the backward difference of the set point over the last step (0 at the
 * first) and w_sp = setpoint_rate_weight (1: a moving set point is followed without the lag
 * kd/kp of a damping on q alone; 0: damping on q only, for set points with steps).
 * Effectors, each split so that it does not act on the other axis:
 *   common thrust dT (tandem -a_m/D, main a_t/D of it: no moment), vertical per newton
 *     b_r = (-a_m sin gamma_t + a_t sin gamma_m) / D;
 *   common wing lift dL (tandem -x_m/(x_t - x_m), main x_t/(x_t - x_m) of it: no moment),
 *     through the tilts, dtau_s = dL_s / (qbar CLa_S_s), qbar = rho V^2 / 2;
 *   differential thrust d (tandem +d, main -d in total): moment D d;
 *   differential lift l (tandem +l, main -l): moment (x_t - x_m) l.
 * Allocation: least weighted norm, |dT / T_s|^2 + |dL / L_s|^2 with T_s = thrust_weight
 * T_ff (T_ff the feed-forward thrust of all rotors, kT_s rpm_ff_s^2 summed, at least 1 N: the
 * rotors' share shrinks with their thrust in cruise) and L_s = qbar (CLa_S_t + CLa_S_m)
 * tilt_scale (the same weights for d, l):
 *   dT = T_s^2 b_r F / (T_s^2 b_r^2 + L_s^2),  dL = L_s^2 F / (T_s^2 b_r^2 + L_s^2)
 *   d  = T_s^2 D M  / (T_s^2 D^2 + L_s^2 E^2), l  = L_s^2 E M / (T_s^2 D^2 + L_s^2 E^2),
 * E = x_t - x_m: in hover (qbar = 0) the rotors do everything, in cruise mostly the wings.
 * Rotor speeds: T_rotor,s = kT_s rpm_ff_s^2 + (dT_s +- d) / rotors_per_system with
 * kT_s = kT_cruise_s + (kT_hover_s - kT_cruise_s) sin(tau_ff_s) (clamped to [0, 1]);
 * rpm_s = sqrt(model_clamp(T_rotor,s / kT_s, rpm_min^2, rpm_max^2)).
 * Tilts: tilt_s = tilt_ff_s + dtau_s, |dtau_s| <= tilt_authority with the pitch part first:
 * the pitch corrections scaled down to the authority if alone beyond it, then the altitude
 * part scaled by the largest k in [0, 1] that keeps both tilts within it (each part keeps
 * its split, so the altitude part never pitches the vehicle).
 * Actuators: the corrections (rpm_s - rpm_ff_s and dtau_s) pass a first-order lag each,
 * time constants rpm_tau and tilt_tau [s], exact over the step with the correction held:
 * c(t + h) = c_cmd + (c(t) - c_cmd) exp(-h / tau), so the outputs are the feed-forward plus a
 * state (0: no lag, the correction at once). Without the tilt lag a wing that follows a
 * step-to-step correction pitches at rates whose lift (c tau' / 2V in angle of attack) closes
 * a loop through the dynamics with a gain above one per step.
 * Anti-windup: both integrators hold while a rotor speed is limited; the altitude integrator
 * also while the altitude part of the tilts is scaled down, the pitch integrator while the
 * pitch part is; each integral term is clamped (a_int_max, alpha_int_max).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

enum { TIME = 0, Z_SP = 1, Z = 2, VZ = 3, PITCH_SP = 4, PITCH = 5, Q = 6, AIRSPEED = 7,
       TILT_FF_MAIN = 8, TILT_FF_TANDEM = 9, RPM_FF_MAIN = 10, RPM_FF_TANDEM = 11, RHO = 12,
       RPM_MAIN = 13, RPM_TANDEM = 14, TILT_MAIN = 15, TILT_TANDEM = 16, FORCE_UP_CMD = 17,
       MOMENT_CMD = 18, MASS = 19, IYY = 20, G = 21, KP_Z = 22, KI_Z = 23, KD_Z = 24,
       KP_PITCH = 25, KI_PITCH = 26, KD_PITCH = 27, KT_HOVER_MAIN = 28, KT_CRUISE_MAIN = 29,
       KT_HOVER_TANDEM = 30, KT_CRUISE_TANDEM = 31, ROTORS_PER_SYSTEM = 32, X_MAIN = 33,
       Z_MAIN = 34, X_TANDEM = 35, Z_TANDEM = 36, CLA_S_MAIN = 37, CLA_S_TANDEM = 38,
       THRUST_WEIGHT = 39, TILT_SCALE = 40, TILT_AUTHORITY = 41, RPM_MIN = 42, RPM_MAX = 43,
       A_INT_MAX = 44, ALPHA_INT_MAX = 45, RPM_TAU = 46, TILT_TAU = 47,
       SETPOINT_RATE_WEIGHT = 48,
       /* internal states: integrators, lagged corrections, the raw corrections of the law,
        * the last set point and step */
       I_Z = 49, I_TH = 50, C_RPM_MAIN = 51, C_RPM_TANDEM = 52, C_TILT_MAIN = 53,
       C_TILT_TANDEM = 54, RAW_RPM_MAIN = 55, RAW_RPM_TANDEM = 56, RAW_TILT_MAIN = 57,
       RAW_TILT_TANDEM = 58, PITCH_SP_PREV = 59, H_PREV = 60 };
enum { N_STEPS = 0, HAS_PREV = 1 };

const int MODEL_NR = 61, MODEL_NI = 2, MODEL_NB = 0;

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    double *r = m->r;
    r[RHO] = 1.225;
    r[MASS] = 130.0;
    r[IYY] = 290.0;
    r[G] = 9.80665;
    r[KP_Z] = 4.0;
    r[KI_Z] = 1.0;
    r[KD_Z] = 3.6;
    r[KP_PITCH] = 16.0;
    r[KI_PITCH] = 4.0;
    r[KD_PITCH] = 6.4;
    r[KT_HOVER_MAIN] = 4.0e-4;
    r[KT_CRUISE_MAIN] = 8.0e-5;
    r[KT_HOVER_TANDEM] = 4.0e-4;
    r[KT_CRUISE_TANDEM] = 5.0e-5;
    r[ROTORS_PER_SYSTEM] = 2.0;
    r[X_MAIN] = -1.629;
    r[Z_MAIN] = -0.79;
    r[X_TANDEM] = 2.897;
    r[Z_TANDEM] = 0.62;
    r[CLA_S_MAIN] = 22.7;
    r[CLA_S_TANDEM] = 18.8;
    r[THRUST_WEIGHT] = 1.0;
    r[TILT_SCALE] = 0.1;
    r[TILT_AUTHORITY] = 0.1745329251994330;
    r[RPM_MIN] = 100.0;
    r[RPM_MAX] = 1500.0;
    r[A_INT_MAX] = 3.0;
    r[ALPHA_INT_MAX] = 2.0;
    r[RPM_TAU] = 0.05;
    r[TILT_TAU] = 0.05;
    r[SETPOINT_RATE_WEIGHT] = 1.0;
}

static int check_parameters(const double *r, char *msg, size_t n) {
    if (!(r[MASS] > 0.0) || !(r[IYY] > 0.0) || !(r[G] > 0.0)) {
        snprintf(msg, n, "mass, Iyy and g must be > 0 (got %.9g kg, %.9g kg m2, %.9g m/s2)",
                 r[MASS], r[IYY], r[G]);
        return MODEL_ERROR;
    }
    if (!(r[KT_HOVER_MAIN] > 0.0) || !(r[KT_CRUISE_MAIN] > 0.0) || !(r[KT_HOVER_TANDEM] > 0.0)
        || !(r[KT_CRUISE_TANDEM] > 0.0)) {
        snprintf(msg, n, "the thrust factors kT_* must be > 0 N/rpm2 (got %.9g, %.9g, %.9g, "
                 "%.9g)", r[KT_HOVER_MAIN], r[KT_CRUISE_MAIN], r[KT_HOVER_TANDEM],
                 r[KT_CRUISE_TANDEM]);
        return MODEL_ERROR;
    }
    if (!(r[ROTORS_PER_SYSTEM] >= 1.0)) {
        snprintf(msg, n, "rotors_per_system must be >= 1 (got %.9g)", r[ROTORS_PER_SYSTEM]);
        return MODEL_ERROR;
    }
    if (!(r[X_TANDEM] > r[X_MAIN])) {
        snprintf(msg, n, "the tandem hinge must be ahead of the main hinge: x_tandem > x_main "
                 "(got %.9g, %.9g m)", r[X_TANDEM], r[X_MAIN]);
        return MODEL_ERROR;
    }
    if (!(r[CLA_S_MAIN] >= 0.0) || !(r[CLA_S_TANDEM] >= 0.0) || !(r[THRUST_WEIGHT] > 0.0)
        || !(r[TILT_SCALE] >= 0.0) || !(r[TILT_AUTHORITY] >= 0.0)) {
        snprintf(msg, n, "need CLa_S_* >= 0, thrust_weight > 0, tilt_scale >= 0 and "
                 "tilt_authority >= 0");
        return MODEL_ERROR;
    }
    if (!(r[RPM_MIN] >= 0.0 && r[RPM_MAX] > r[RPM_MIN])) {
        snprintf(msg, n, "need 0 <= rpm_min < rpm_max (got %.9g, %.9g rpm)", r[RPM_MIN],
                 r[RPM_MAX]);
        return MODEL_ERROR;
    }
    if (!(r[RPM_TAU] >= 0.0) || !(r[TILT_TAU] >= 0.0)) {
        snprintf(msg, n, "rpm_tau and tilt_tau must be >= 0 s (got %.9g, %.9g)", r[RPM_TAU],
                 r[TILT_TAU]);
        return MODEL_ERROR;
    }
    if (!(r[A_INT_MAX] >= 0.0) || !(r[ALPHA_INT_MAX] >= 0.0)) {
        snprintf(msg, n, "a_int_max and alpha_int_max must be >= 0 (got %.9g, %.9g)",
                 r[A_INT_MAX], r[ALPHA_INT_MAX]);
        return MODEL_ERROR;
    }
    return MODEL_OK;
}

/* kT of one system at its feed-forward tilt [N/rpm2]. */
static double thrust_factor(double hover, double cruise, double tilt) {
    double s = model_clamp(sin(tilt), 0.0, 1.0);
    return cruise + (hover - cruise) * s;
}

/* One system's rotor speed for a rotor thrust [N]; *limited set when clamped. */
static double rotor_speed(const double *r, double thrust, double k_t, int *limited) {
    double lo = r[RPM_MIN] * r[RPM_MIN], hi = r[RPM_MAX] * r[RPM_MAX];
    double w2 = thrust / k_t;
    if (w2 < lo || w2 > hi) *limited = 1;
    return sqrt(model_clamp(w2, lo, hi));
}

/* The largest k in [0, 1] with |base + k add| <= lim (|base| <= lim). */
static double authority_left(double base, double add, double lim) {
    if (add == 0.0) return 1.0;
    double k = add > 0.0 ? (lim - base) / add : (-lim - base) / add;
    return model_clamp(k, 0.0, 1.0);
}

enum { HOLD_Z = 1, HOLD_PITCH = 2 };

/* The control law; returns the integrators to hold (HOLD_Z | HOLD_PITCH) for the limits met. */
static int control(ModelData *m) {
    double *r = m->r;
    double e_up = r[Z] - r[Z_SP], e_th = r[PITCH_SP] - r[PITCH];
    double f_up = r[MASS] * (r[KP_Z] * e_up + model_clamp(r[KI_Z] * r[I_Z], -r[A_INT_MAX], r[A_INT_MAX])
                             + r[KD_Z] * r[VZ]);
    double sp_rate = m->i[HAS_PREV] && r[H_PREV] > 0.0
                     ? (r[PITCH_SP] - r[PITCH_SP_PREV]) / r[H_PREV] : 0.0;
    double m_y = r[IYY] * (r[KP_PITCH] * e_th
                           + model_clamp(r[KI_PITCH] * r[I_TH], -r[ALPHA_INT_MAX], r[ALPHA_INT_MAX])
                           + r[KD_PITCH] * (r[SETPOINT_RATE_WEIGHT] * sp_rate - r[Q]));
    r[FORCE_UP_CMD] = f_up;
    r[MOMENT_CMD] = m_y;
    double tau_t = r[TILT_FF_TANDEM], tau_m = r[TILT_FF_MAIN];
    double a_t = r[Z_TANDEM] * cos(tau_t) + r[X_TANDEM] * sin(tau_t);
    double a_m = r[Z_MAIN] * cos(tau_m) + r[X_MAIN] * sin(tau_m);
    double D = fmax(a_t - a_m, 0.1), E = r[X_TANDEM] - r[X_MAIN];
    double b_r = (-a_m * sin(tau_t + r[PITCH]) + a_t * sin(tau_m + r[PITCH])) / D;
    double qbar = 0.5 * fmax(r[RHO], 0.0) * r[AIRSPEED] * r[AIRSPEED];
    double n = r[ROTORS_PER_SYSTEM];
    double kt_t = thrust_factor(r[KT_HOVER_TANDEM], r[KT_CRUISE_TANDEM], tau_t);
    double kt_m = thrust_factor(r[KT_HOVER_MAIN], r[KT_CRUISE_MAIN], tau_m);
    double ff_t = kt_t * r[RPM_FF_TANDEM] * r[RPM_FF_TANDEM];
    double ff_m = kt_m * r[RPM_FF_MAIN] * r[RPM_FF_MAIN];
    double t_s = r[THRUST_WEIGHT] * fmax(n * (ff_t + ff_m), 1.0), ts2 = t_s * t_s;
    double ls = qbar * (r[CLA_S_MAIN] + r[CLA_S_TANDEM]) * r[TILT_SCALE], ls2 = ls * ls;
    double den_v = ts2 * b_r * b_r + ls2, den_p = ts2 * D * D + ls2 * E * E;
    double d_t = den_v > 0.0 ? ts2 * b_r * f_up / den_v : 0.0;
    double d_l = den_v > 0.0 ? ls2 * f_up / den_v : 0.0;
    double dd = ts2 * D * m_y / den_p, dl = ls2 * E * m_y / den_p;
    /* thrust per rotor and rotor speeds */
    double th_t = ff_t + (d_t * (-a_m / D) + dd) / n;
    double th_m = ff_m + (d_t * (a_t / D) - dd) / n;
    int limited = 0;
    r[RAW_RPM_TANDEM] = rotor_speed(r, th_t, kt_t, &limited) - r[RPM_FF_TANDEM];
    r[RAW_RPM_MAIN] = rotor_speed(r, th_m, kt_m, &limited) - r[RPM_FF_MAIN];
    /* wing lift through the tilts: the pitch part first, then as much of the altitude part
     * as the authority leaves (both scaled, never clipped apart: each stays moment-free) */
    double w_t = qbar * r[CLA_S_TANDEM], w_m = qbar * r[CLA_S_MAIN];
    double pt = w_t > 0.0 ? dl / w_t : 0.0, pm = w_m > 0.0 ? -dl / w_m : 0.0;
    double at = w_t > 0.0 ? d_l * (-r[X_MAIN] / E) / w_t : 0.0;
    double am = w_m > 0.0 ? d_l * (r[X_TANDEM] / E) / w_m : 0.0;
    double lim = r[TILT_AUTHORITY];
    double k_p = fmin(1.0, lim / fmax(fmax(fabs(pt), fabs(pm)), 1e-300));
    pt *= k_p;
    pm *= k_p;
    double k_a = fmin(authority_left(pt, at, lim), authority_left(pm, am, lim));
    int hold = limited ? HOLD_Z | HOLD_PITCH : 0;
    if (k_a < 1.0) hold |= HOLD_Z;
    if (k_p < 1.0) hold |= HOLD_PITCH;
    r[RAW_TILT_TANDEM] = model_clamp(pt + k_a * at, -lim, lim);
    r[RAW_TILT_MAIN] = model_clamp(pm + k_a * am, -lim, lim);
    /* actuators: the lagged corrections (the raw ones at once without a lag) */
    double c_rpm_t = r[RPM_TAU] > 0.0 ? r[C_RPM_TANDEM] : r[RAW_RPM_TANDEM];
    double c_rpm_m = r[RPM_TAU] > 0.0 ? r[C_RPM_MAIN] : r[RAW_RPM_MAIN];
    double c_tilt_t = r[TILT_TAU] > 0.0 ? r[C_TILT_TANDEM] : r[RAW_TILT_TANDEM];
    double c_tilt_m = r[TILT_TAU] > 0.0 ? r[C_TILT_MAIN] : r[RAW_TILT_MAIN];
    r[RPM_TANDEM] = model_clamp(r[RPM_FF_TANDEM] + c_rpm_t, r[RPM_MIN], r[RPM_MAX]);
    r[RPM_MAIN] = model_clamp(r[RPM_FF_MAIN] + c_rpm_m, r[RPM_MIN], r[RPM_MAX]);
    r[TILT_TANDEM] = tau_t + c_tilt_t;
    r[TILT_MAIN] = tau_m + c_tilt_m;
    return hold;
}

/* One lag over h with the command held: exact first-order response (tau 0: the command). */
static double lag(double state, double command, double h, double tau) {
    return tau > 0.0 ? command + (state - command) * exp(-h / tau) : command;
}

void model_outputs(ModelData *m) { (void)control(m); }

int model_exit_init(ModelData *m, char *msg, size_t n) {
    m->r[I_Z] = m->r[I_TH] = 0.0;
    m->r[C_RPM_MAIN] = m->r[C_RPM_TANDEM] = m->r[C_TILT_MAIN] = m->r[C_TILT_TANDEM] = 0.0;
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
    int hold = control(m);
    if (!(hold & HOLD_Z)) r[I_Z] = model_integrate(r[I_Z], r[Z] - r[Z_SP], h, r[KI_Z], r[A_INT_MAX]);
    if (!(hold & HOLD_PITCH))
        r[I_TH] = model_integrate(r[I_TH], r[PITCH_SP] - r[PITCH], h, r[KI_PITCH], r[ALPHA_INT_MAX]);
    r[C_RPM_MAIN] = lag(r[C_RPM_MAIN], r[RAW_RPM_MAIN], h, r[RPM_TAU]);
    r[C_RPM_TANDEM] = lag(r[C_RPM_TANDEM], r[RAW_RPM_TANDEM], h, r[RPM_TAU]);
    r[C_TILT_MAIN] = lag(r[C_TILT_MAIN], r[RAW_TILT_MAIN], h, r[TILT_TAU]);
    r[C_TILT_TANDEM] = lag(r[C_TILT_TANDEM], r[RAW_TILT_TANDEM], h, r[TILT_TAU]);
    r[PITCH_SP_PREV] = r[PITCH_SP];
    r[H_PREV] = h;
    m->i[HAS_PREV] = 1;
    m->i[N_STEPS] += 1;
    return MODEL_OK;
}
