/* The airframe's hooks (native_model.h): the rigid body of components/models/rigid_body.py,
 * stepped as components/plant/airframe.py steps it.
 *
 * Generated functions (functions.c):
 *   airframe_setup(q, on_ground) -> (p, x0)  the model's parameters and the state at t0 from the
 *                                            FMU's Real parameters q and start_on_ground
 *   airframe_substep(x, u, p, dt) -> x       one RK4 substep, the quaternion renormalised
 *   airframe_outputs(x, u, p) -> y           the outputs at one state
 *   airframe_handover(u, p) -> (x, y)        the state a righting contact hands over (input
 *                                            handover 1) and the outputs there
 * A step of h takes max(1, round(h / internal_step)) substeps of equal length (round half to
 * even, as Python's round), then the outputs at the end state; a held body does not move, and
 * while handover is 1 the state is the one handed over.
 */
#include <math.h>
#include <string.h>

#include "native_model.h"

int airframe_setup(const double **arg, double **res, casadi_int *iw, double *w, int mem);
int airframe_substep(const double **arg, double **res, casadi_int *iw, double *w, int mem);
int airframe_outputs(const double **arg, double **res, casadi_int *iw, double *w, int mem);
int airframe_handover(const double **arg, double **res, casadi_int *iw, double *w, int mem);

int model_start(ModelData *data, ModelWork *work) {
    double on_ground = data->boolean[BOOLEAN_start_on_ground] ? 1.0 : 0.0;
    const double *arg[] = {data->real, &on_ground};
    double *res[] = {data->memory + MEMORY_p, data->memory + MEMORY_x};
    return model_call(work, airframe_setup, 2, arg, 2, res);
}

int model_outputs(ModelData *data, ModelWork *work) {
    const double *arg[] = {data->memory + MEMORY_x, data->real + INPUT_START,
                           data->memory + MEMORY_p};
    double *res[] = {data->real + OUTPUT_START};
    return model_call(work, airframe_outputs, 3, arg, 1, res);
}

int model_step(ModelData *data, ModelWork *work, double h) {
    if (data->boolean[BOOLEAN_held]) return 0;
    if (data->real[REAL_handover] >= 0.5) {
        const double *arg[] = {data->real + INPUT_START, data->memory + MEMORY_p};
        double *res[] = {data->memory + MEMORY_x, data->real + OUTPUT_START};
        return model_call(work, airframe_handover, 2, arg, 2, res);
    }
    double count = nearbyint(h / data->real[REAL_internal_step]);
    long substeps = count < 1.0 ? 1 : (long)count;
    double dt = h / (double)substeps, next[MEMORY_x_SIZE];
    const double *arg[] = {data->memory + MEMORY_x, data->real + INPUT_START,
                           data->memory + MEMORY_p, &dt};
    double *res[] = {next};
    for (long k = 0; k < substeps; k++) {
        if (model_call(work, airframe_substep, 4, arg, 1, res)) return 1;
        memcpy(data->memory + MEMORY_x, next, sizeof next);
    }
    return model_outputs(data, work);
}
