/* The contract between the FMI 2.0 co-simulation wrapper (fmi2_slave.c) and one model.
 *
 * The builder (runner/native_fmu.py) generates two files beside this one:
 *   variables.h  the model's variables: counts, start values, valid ranges, and an index per
 *                variable name (REAL_<name>, BOOLEAN_<name>, MEMORY_<name>), plus the sizes of
 *                the generated functions' work arrays;
 *   functions.c  the model's CasADi functions generated to C.
 * A model's own file (e.g. airframe.c) implements the three hooks below with those functions.
 *
 * Everything that changes during a run lives in one flat struct, ModelData, so an FMU state is
 * a copy of it (fmi2GetFMUstate) and its bytes are its serialisation.
 */
#ifndef NATIVE_MODEL_H
#define NATIVE_MODEL_H

#include "variables.h"

typedef long long int casadi_int;  /* as components/codegen.py generates the functions */
typedef int (*CasadiFunction)(const double **arg, double **res, casadi_int *iw, double *w,
                              int mem);

typedef struct {
    unsigned long long build;          /* BUILD_KEY of the FMU that wrote it */
    double real[REAL_COUNT];           /* Real variables by value reference: parameters, inputs,
                                          outputs */
    int boolean[BOOLEAN_COUNT + 1];    /* Boolean variables (value reference - REAL_COUNT) */
    double memory[MEMORY_COUNT + 1];   /* the model's own: constants derived from the parameters
                                          and the state */
    double time;
    int phase;                         /* a Phase of fmi2_slave.c */
} ModelData;

typedef struct {
    const double *arg[WORK_ARGUMENTS];
    double *res[WORK_RESULTS];
    casadi_int iw[WORK_INTEGERS];
    double w[WORK_REALS];
} ModelWork;

/* Evaluate a generated function on the given arguments and results; 0 on success. */
int model_call(ModelWork *work, CasadiFunction function, int n_arg, const double **arg,
               int n_res, double **res);

/* Derived constants and the state at t0 from the parameters; 0 on success. */
int model_start(ModelData *data, ModelWork *work);

/* The outputs from the state and the inputs (at t0); 0 on success. */
int model_outputs(ModelData *data, ModelWork *work);

/* Advance by h with the inputs held, the outputs describing the end; 0 on success. (The
 * wrapper fails the step when an output is not finite.) */
int model_step(ModelData *data, ModelWork *work, double h);

#endif
