/* 1-DOF spring-mass-damper  m x'' + c x' + k x = F,  F held over each step (zero-order hold).
 *
 * The step is exact for the linear system: z = (x, v, 1) evolves as z' = M z with
 * M = [[0, 1, 0], [-k/m, -c/m, F/m], [0, 0, 0]], so z(t + h) = expm(M h) z(t); expm by scaling
 * and squaring with a 16-term Taylor series (error ~ 1e-16 relative).
 * The same source serves the translational (x [m], F [N]) and torsional (x [rad], F [N.m])
 * model descriptions.
 */
#include <math.h>
#include <string.h>

#include "model.h"

enum { TIME = 0, X = 1, V = 2, A = 3, F = 4, MASS = 5, DAMPING = 6, STIFFNESS = 7, X0 = 8,
       V0 = 9, FAIL_AT = 10, TERMINATE_AT = 11 };
enum { N_STEPS = 0 };

const int MODEL_NR = 12, MODEL_NI = 1, MODEL_NB = 0;

void model_defaults(ModelData *m) {
    memset(m, 0, sizeof(*m));
    m->r[MASS] = 1.0;
    m->r[DAMPING] = 0.4;
    m->r[STIFFNESS] = 4.0;
    m->r[FAIL_AT] = -1.0;
    m->r[TERMINATE_AT] = -1.0;
}

void model_outputs(ModelData *m) {
    double *r = m->r;
    r[A] = (r[F] - r[DAMPING] * r[V] - r[STIFFNESS] * r[X]) / r[MASS];
}

int model_exit_init(ModelData *m, char *msg, size_t n) {
    (void)msg;
    (void)n;
    m->r[X] = m->r[X0];
    m->r[V] = m->r[V0];
    m->i[N_STEPS] = 0;
    model_outputs(m);
    return MODEL_OK;
}

static void matmul3(const double a[3][3], const double b[3][3], double c[3][3]) {
    double t[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            t[i][j] = 0.0;
            for (int k = 0; k < 3; k++) t[i][j] += a[i][k] * b[k][j];
        }
    memcpy(c, t, sizeof(t));
}

static void expm3(const double a[3][3], double e[3][3]) {
    double norm = 0.0;
    for (int i = 0; i < 3; i++) {
        double row = 0.0;
        for (int j = 0; j < 3; j++) row += fabs(a[i][j]);
        if (row > norm) norm = row;
    }
    int s = 0;
    while (norm > 0.5 && s < 60) {
        norm *= 0.5;
        s++;
    }
    double scale = ldexp(1.0, -s), x[3][3], term[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            x[i][j] = a[i][j] * scale;
            e[i][j] = (i == j) ? 1.0 : 0.0;
            term[i][j] = e[i][j];
        }
    for (int k = 1; k <= 16; k++) {
        matmul3(term, x, term);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                term[i][j] /= k;
                e[i][j] += term[i][j];
            }
    }
    for (int q = 0; q < s; q++) matmul3(e, e, e);
}

int model_step(ModelData *m, double t, double h, char *msg, size_t n) {
    double *r = m->r;
    int status = model_check_fail(r[FAIL_AT], t, h, msg, n);
    if (status != MODEL_OK) return status;
    double mm[3][3] = {{0.0, h, 0.0},
                       {-r[STIFFNESS] / r[MASS] * h, -r[DAMPING] / r[MASS] * h, r[F] / r[MASS] * h},
                       {0.0, 0.0, 0.0}};
    double e[3][3];
    expm3(mm, e);
    double x = e[0][0] * r[X] + e[0][1] * r[V] + e[0][2];
    double v = e[1][0] * r[X] + e[1][1] * r[V] + e[1][2];
    r[X] = x;
    r[V] = v;
    m->i[N_STEPS] += 1;
    model_outputs(m);
    return model_check_terminate(r[TERMINATE_AT], t + h, msg, n);
}
