/* The flapping actuator's hooks (native_model.h): the three modules of
 * components/plant/actuator.py, stepped as FlappingActuator steps them.
 *
 * Generated functions (functions.c):
 *   actuator_setup(q) -> (c, x0)              the constants (the crank-referred drives, the
 *                                             lift and vibration laws) and the crank speeds and
 *                                             angles at t0 from the FMU's Real parameters q
 *   actuator_initial_outputs(x, c) -> y       the outputs with the drives off (at t0)
 *   actuator_advance(x, u, h, c) -> (x, y)    the exact solution over h with the inputs held
 * The solution does not depend on the step, so a step of any length is one call.
 */
#include <string.h>

#include "native_model.h"

int actuator_setup(const double **arg, double **res, casadi_int *iw, double *w, int mem);
int actuator_initial_outputs(const double **arg, double **res, casadi_int *iw, double *w,
                             int mem);
int actuator_advance(const double **arg, double **res, casadi_int *iw, double *w, int mem);

int model_start(ModelData *data, ModelWork *work) {
    const double *arg[] = {data->real};
    double *res[] = {data->memory + MEMORY_constants, data->memory + MEMORY_state};
    return model_call(work, actuator_setup, 1, arg, 2, res);
}

int model_outputs(ModelData *data, ModelWork *work) {
    const double *arg[] = {data->memory + MEMORY_state, data->memory + MEMORY_constants};
    double *res[] = {data->real + OUTPUT_START};
    return model_call(work, actuator_initial_outputs, 2, arg, 1, res);
}

int model_step(ModelData *data, ModelWork *work, double h) {
    double next[MEMORY_state_SIZE];
    const double *arg[] = {data->memory + MEMORY_state, data->real + INPUT_START, &h,
                           data->memory + MEMORY_constants};
    double *res[] = {next, data->real + OUTPUT_START};
    if (model_call(work, actuator_advance, 4, arg, 2, res)) return 1;
    memcpy(data->memory + MEMORY_state, next, sizeof next);
    return 0;
}
