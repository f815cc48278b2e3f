/* FMI 2.0 co-simulation interface of a native model (native_model.h), with no dependency
 * beyond libc and libm.
 *
 * Real variables take the value references 0 .. REAL_COUNT - 1 (parameters, then inputs, then
 * outputs), Booleans the next BOOLEAN_COUNT; the model has no Integer or String variables.
 * Parameters are set before fmi2ExitInitializationMode (none is tunable), inputs at any time
 * before fmi2Terminate, outputs never. A parameter outside its declared range is refused; an
 * input is taken as it comes, as the Python component takes a connected one (its min and max
 * say what makes sense; the model clips what it must). A step whose outputs are not finite
 * fails the instance.
 * Memory comes from the importer's allocateMemory and freeMemory; errors are reported through
 * its logger under the category "logStatusError".
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "native_model.h"

typedef enum { INSTANTIATED, INITIALIZING, STEPPING, TERMINATED, FAILED } Phase;

typedef struct {
    ModelData data;
    ModelWork work;
    fmi2CallbackFunctions callbacks;
    char name[256];
} Instance;

static fmi2Status fail(Instance *instance, const char *format, ...) {
    char message[512];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    if (instance->callbacks.logger)
        instance->callbacks.logger(instance->callbacks.componentEnvironment, instance->name,
                                   fmi2Error, "logStatusError", "%s", message);
    return fmi2Error;
}

static void set_starts(ModelData *data) {
    memset(data, 0, sizeof *data);
    data->build = BUILD_KEY;
    memcpy(data->real, REAL_START, sizeof REAL_START);
    memcpy(data->boolean, BOOLEAN_START, sizeof BOOLEAN_START);
}

int model_call(ModelWork *work, CasadiFunction function, int n_arg, const double **arg,
               int n_res, double **res) {
    memcpy(work->arg, arg, n_arg * sizeof *arg);
    memcpy(work->res, res, n_res * sizeof *res);
    return function(work->arg, work->res, work->iw, work->w, 0);
}

/* ----- common functions ------------------------------------------------------------------ */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    (void)c, (void)loggingOn, (void)nCategories, (void)categories;
    return fmi2OK;  /* only errors are logged, always */
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    (void)fmuResourceLocation, (void)visible, (void)loggingOn;
    if (!functions || !functions->allocateMemory || !functions->freeMemory) return NULL;
    Instance *instance = functions->allocateMemory(1, sizeof(Instance));
    if (!instance) return NULL;
    instance->callbacks = *functions;
    snprintf(instance->name, sizeof instance->name, "%s", instanceName ? instanceName : "");
    if (fmuType != fmi2CoSimulation || !fmuGUID || strcmp(fmuGUID, MODEL_GUID) != 0) {
        fail(instance, "%s is a co-simulation FMU with the GUID %s", MODEL_IDENTIFIER,
             MODEL_GUID);
        functions->freeMemory(instance);
        return NULL;
    }
    set_starts(&instance->data);
    return instance;
}

void fmi2FreeInstance(fmi2Component c) {
    if (c) ((Instance *)c)->callbacks.freeMemory(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    Instance *instance = c;
    if (instance->data.phase != INSTANTIATED)
        return fail(instance, "fmi2SetupExperiment is called once, after fmi2Instantiate");
    instance->data.time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *instance = c;
    if (instance->data.phase != INSTANTIATED)
        return fail(instance, "fmi2EnterInitializationMode follows fmi2SetupExperiment");
    instance->data.phase = INITIALIZING;
    return fmi2OK;
}

static fmi2Status start(Instance *instance) {
    if (model_start(&instance->data, &instance->work) ||
        model_outputs(&instance->data, &instance->work))
        return fail(instance, "the state at the start could not be computed");
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *instance = c;
    if (instance->data.phase != INITIALIZING)
        return fail(instance, "fmi2ExitInitializationMode follows fmi2EnterInitializationMode");
    if (start(instance) != fmi2OK) return fmi2Error;
    instance->data.phase = STEPPING;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ((Instance *)c)->data.phase = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    set_starts(&((Instance *)c)->data);
    return fmi2OK;
}

/* ----- getting and setting values ------------------------------------------------------- */
static int in_range(int index, double value) {
    double low = REAL_LOW[index], high = REAL_HIGH[index];
    return (REAL_LOW_STRICT[index] ? value > low : value >= low) &&
           (REAL_HIGH_STRICT[index] ? value < high : value <= high);
}

static fmi2Status check_settable(Instance *instance, fmi2ValueReference vr, const char *kind) {
    int phase = instance->data.phase;
    if (vr < PARAMETER_REAL_COUNT || (vr >= REAL_COUNT && vr < REAL_COUNT + BOOLEAN_COUNT)) {
        if (phase != INSTANTIATED && phase != INITIALIZING)
            return fail(instance, "%s %u is a parameter: it is set before initialisation ends",
                        kind, vr);
    } else if (vr >= INPUT_START + INPUT_COUNT || phase >= TERMINATED) {
        return fail(instance, "%s %u cannot be set now", kind, vr);
    }
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    Instance *instance = c;
    if (nvr && instance->data.phase == INITIALIZING && start(instance) != fmi2OK)
        return fmi2Error;  /* outputs during initialisation: from the values set so far */
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= REAL_COUNT) return fail(instance, "no Real variable %u", vr[i]);
        value[i] = instance->data.real[vr[i]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    Instance *instance = c;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= REAL_COUNT) return fail(instance, "no Real variable %u", vr[i]);
        if (check_settable(instance, vr[i], "Real variable") != fmi2OK) return fmi2Error;
        if (vr[i] < PARAMETER_REAL_COUNT && !in_range(vr[i], value[i]))
            return fail(instance, "%s = %g is outside its range", REAL_NAMES[vr[i]], value[i]);
        instance->data.real[vr[i]] = value[i];
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    Instance *instance = c;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] < REAL_COUNT || vr[i] >= REAL_COUNT + BOOLEAN_COUNT)
            return fail(instance, "no Boolean variable %u", vr[i]);
        value[i] = instance->data.boolean[vr[i] - REAL_COUNT];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    Instance *instance = c;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] < REAL_COUNT || vr[i] >= REAL_COUNT + BOOLEAN_COUNT)
            return fail(instance, "no Boolean variable %u", vr[i]);
        if (check_settable(instance, vr[i], "Boolean variable") != fmi2OK) return fmi2Error;
        instance->data.boolean[vr[i] - REAL_COUNT] = value[i] != fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    (void)vr, (void)value;
    return nvr ? fail(c, "%s has no Integer variables", MODEL_IDENTIFIER) : fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    (void)vr, (void)value;
    return nvr ? fail(c, "%s has no Integer variables", MODEL_IDENTIFIER) : fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    (void)vr, (void)value;
    return nvr ? fail(c, "%s has no String variables", MODEL_IDENTIFIER) : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    (void)vr, (void)value;
    return nvr ? fail(c, "%s has no String variables", MODEL_IDENTIFIER) : fmi2OK;
}

/* ----- FMU state -------------------------------------------------------------------------- */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Instance *instance = c;
    if (!*state) *state = instance->callbacks.allocateMemory(1, sizeof(ModelData));
    if (!*state) return fail(instance, "no memory for an FMU state");
    memcpy(*state, &instance->data, sizeof(ModelData));
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    Instance *instance = c;
    if (!state || ((ModelData *)state)->build != BUILD_KEY)
        return fail(instance, "not an FMU state of %s", MODEL_IDENTIFIER);
    memcpy(&instance->data, state, sizeof(ModelData));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    if (state && *state) ((Instance *)c)->callbacks.freeMemory(*state);
    if (state) *state = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)c, (void)state;
    *size = sizeof(ModelData);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size) {
    if (size != sizeof(ModelData)) return fail(c, "a serialised state takes %zu bytes",
                                               sizeof(ModelData));
    memcpy(bytes, state, size);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *state) {
    Instance *instance = c;
    if (size != sizeof(ModelData) || ((const ModelData *)bytes)->build != BUILD_KEY)
        return fail(instance, "not a serialised FMU state of %s", MODEL_IDENTIFIER);
    if (!*state) *state = instance->callbacks.allocateMemory(1, sizeof(ModelData));
    if (!*state) return fail(instance, "no memory for an FMU state");
    memcpy(*state, bytes, size);
    return fmi2OK;
}

/* ----- stepping --------------------------------------------------------------------------- */
static int all_finite(const double *values, int count) {
    for (int i = 0; i < count; i++)
        if (!isfinite(values[i])) return 0;
    return 1;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *instance = c;
    if (instance->data.phase != STEPPING)
        return fail(instance, "fmi2DoStep follows fmi2ExitInitializationMode");
    if (!(communicationStepSize > 0.0))
        return fail(instance, "the communication step must be positive");
    if (model_step(&instance->data, &instance->work, communicationStepSize) ||
        !all_finite(instance->data.real + OUTPUT_START, OUTPUT_COUNT)) {
        instance->data.phase = FAILED;
        return fail(instance, "the outputs are not finite after the step at t = %g",
                    currentCommunicationPoint);
    }
    instance->data.time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

/* ----- not supported: the capability flags of modelDescription.xml say so ----------------- */
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    (void)vUnknown, (void)nUnknown, (void)vKnown, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return fail(c, "directional derivatives are not provided");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    return fail(c, "inputs are held over a step; their derivatives are not used");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    return fail(c, "output derivatives are not provided");
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return fail(c, "steps run synchronously; there is none to cancel");
}

static fmi2Status no_status(fmi2Component c) {
    return fail(c, "steps run synchronously; there is no asynchronous status");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s, (void)value;
    return no_status(c);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    (void)s, (void)value;
    return no_status(c);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s, (void)value;
    return no_status(c);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)s, (void)value;
    return no_status(c);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s, (void)value;
    return no_status(c);
}
