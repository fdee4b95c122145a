/* Interface between a test model (pid.c, smd.c) and the FMI glue (fmi2_glue.c, fmi3_glue.c).
 *
 * A model keeps every number in one plain struct, so an FMU state is a byte copy of it.
 * Value references: reals 0..MODEL_MAX_REALS-1 (0 is time), integers 100+i, booleans 200+i.
 */
#ifndef VORTEXHUB_MODEL_H
#define VORTEXHUB_MODEL_H

#include <stddef.h>

#define MODEL_MAX_REALS 64
#define MODEL_MAX_INTS 8
#define MODEL_MAX_BOOLS 8
#define VR_INT0 100
#define VR_BOOL0 200

enum { MODEL_OK = 0, MODEL_WARNING = 1, MODEL_TERMINATE = 2, MODEL_ERROR = 3 };

typedef struct {
    double r[MODEL_MAX_REALS];  /* r[0] is the time [s] */
    int i[MODEL_MAX_INTS];
    int b[MODEL_MAX_BOOLS];
} ModelData;

/* Number of real, integer and boolean variables the model declares. */
extern const int MODEL_NR, MODEL_NI, MODEL_NB;

/* Start values of every variable. */
void model_defaults(ModelData *m);

/* Leave initialisation mode: derive the initial state from the parameters. */
int model_exit_init(ModelData *m, char *msg, size_t n);

/* Update the outputs that depend on the inputs at the same instant (direct feedthrough). */
void model_outputs(ModelData *m);

/* Advance from t to t + h with the inputs held; writes a message when not MODEL_OK. */
int model_step(ModelData *m, double t, double h, char *msg, size_t n);

/* Check the shared failure-injection parameters: fail_at_time and terminate_at_time [s]
 * (negative: never). Returns MODEL_ERROR before a step that would pass fail_at_time,
 * MODEL_TERMINATE after a step that reaches terminate_at_time, else MODEL_OK. */
int model_check_fail(double fail_at, double t, double h, char *msg, size_t n);
int model_check_terminate(double terminate_at, double t_end, char *msg, size_t n);

/* u limited to [lo, hi]. */
double model_clamp(double u, double lo, double hi);

/* One integrator step of a PID: I + e h, kept where |ki I| <= lim (any I when ki <= 0). */
double model_integrate(double integral, double e, double h, double ki, double lim);

#endif
