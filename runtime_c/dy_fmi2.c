/* dy_fmi2.c - the FMI 2.0 functions (Model Exchange and Co-Simulation) over
 * the generated dy_model, through an FMU instance (dy_fmu.h).
 *
 * Compiled with the standard's fmi2Functions.h, which the build takes from the
 * installed fmpy package (compiler/targets/fmu/build.py). Every variable is a
 * Real; input and output derivatives are not provided (the model description
 * says so).
 */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#include "dy_fmu.h"

typedef struct {
    dy_fmu *fmu;
    char *name;
    fmi2CallbackFunctions callbacks;
} instance;

static const fmi2Status STATUS[] = {fmi2OK, fmi2Warning, fmi2Discard, fmi2Error};
#define DY_FMI_STATUS fmi2Status /* for dy_fmu.h's DY_FMI_NOT_PROVIDED */
#define DY_FMI_REAL "Real"

static void log_message(void *env, int error, const char *message)
{
    instance *c = env;
    if (c->callbacks.logger)
        c->callbacks.logger(c->callbacks.componentEnvironment, c->name,
                            error ? fmi2Error : fmi2OK,
                            error ? "logStatusError" : "logAll", "%s", message);
}

static dy_fmu *fmu_of(fmi2Component c)
{
    return c != NULL ? ((instance *)c)->fmu : NULL;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    (void)loggingOn; (void)nCategories; (void)categories;
    return c == NULL ? fmi2Error : fmi2OK; /* errors are always logged, nothing else is */
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    instance *c;
    const char *name = instanceName ? instanceName : "";
    (void)fmuResourceLocation; (void)visible; (void)loggingOn;
    if (functions == NULL || fmuGUID == NULL || strcmp(fmuGUID, dy_fmu_guid) != 0) {
        if (functions && functions->logger)
            functions->logger(functions->componentEnvironment, name, fmi2Error,
                              "logStatusError", "the GUID %s is not this FMU's (%s)",
                              fmuGUID ? fmuGUID : "(null)", dy_fmu_guid);
        return NULL;
    }
    c = calloc(1, sizeof *c);
    if (c == NULL)
        return NULL;
    c->callbacks = *functions;
    c->name = malloc(strlen(name) + 1);
    c->fmu = dy_fmu_create(dy_main_model(), log_message, c);
    if (c->name == NULL || c->fmu == NULL) {
        dy_fmu_free(c->fmu);
        free(c->name);
        free(c);
        return NULL;
    }
    strcpy(c->name, name);
    c->fmu->co_simulation = fmuType == fmi2CoSimulation;
    return c;
}

void fmi2FreeInstance(fmi2Component component)
{
    instance *c = component;
    if (c == NULL)
        return;
    dy_fmu_free(c->fmu);
    free(c->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    dy_fmu *f = fmu_of(c);
    (void)stopTimeDefined; (void)stopTime;
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_INSTANTIATED), "fmi2SetupExperiment") != DY_FMU_OK)
        return fmi2Error;
    if (toleranceDefined && tolerance > 0.0)
        f->rtol = tolerance;
    dy_fmu_set_time(f, startTime);
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    dy_fmu *f = fmu_of(c);
    return STATUS[dy_fmu_enter_initialization(f, 0, 0.0, f ? f->t : 0.0)];
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    return STATUS[dy_fmu_exit_initialization(fmu_of(c))];
}

fmi2Status fmi2Terminate(fmi2Component c) { return STATUS[dy_fmu_terminate(fmu_of(c))]; }

fmi2Status fmi2Reset(fmi2Component c) { return STATUS[dy_fmu_restart(fmu_of(c))]; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    return STATUS[dy_fmu_get_values(fmu_of(c), vr, nvr, value)];
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    return STATUS[dy_fmu_set_values(fmu_of(c), vr, nvr, value)];
}

/* Every variable is a Real: the other types have no value references. */
DY_FMI_NO_VALUES(fmi2GetInteger, (fmi2Component i, const fmi2ValueReference vr[], size_t nvr,
                                  fmi2Integer value[]), (void)vr; (void)value)

DY_FMI_NO_VALUES(fmi2GetBoolean, (fmi2Component i, const fmi2ValueReference vr[], size_t nvr,
                                  fmi2Boolean value[]), (void)vr; (void)value)

DY_FMI_NO_VALUES(fmi2GetString, (fmi2Component i, const fmi2ValueReference vr[], size_t nvr,
                                 fmi2String value[]), (void)vr; (void)value)

DY_FMI_NO_VALUES(fmi2SetInteger, (fmi2Component i, const fmi2ValueReference vr[], size_t nvr,
                                  const fmi2Integer value[]), (void)vr; (void)value)

DY_FMI_NO_VALUES(fmi2SetBoolean, (fmi2Component i, const fmi2ValueReference vr[], size_t nvr,
                                  const fmi2Boolean value[]), (void)vr; (void)value)

DY_FMI_NO_VALUES(fmi2SetString, (fmi2Component i, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2String value[]), (void)vr; (void)value)

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    return STATUS[dy_fmu_get_state(fmu_of(c), s)];
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s)
{
    return STATUS[dy_fmu_set_state(fmu_of(c), s)];
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    return STATUS[dy_fmu_free_state(fmu_of(c), s)];
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size)
{
    return STATUS[dy_fmu_state_size(fmu_of(c), s, size)];
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte bytes[],
                                 size_t size)
{
    return STATUS[dy_fmu_serialize_state(fmu_of(c), s, (unsigned char *)bytes, size)];
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *s)
{
    return STATUS[dy_fmu_deserialize_state(fmu_of(c), (const unsigned char *)bytes, size, s)];
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
                                        const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    return STATUS[dy_fmu_get_directional(fmu_of(c), vUnknown_ref, nUnknown, vKnown_ref,
                                         nKnown, dvKnown, dvUnknown)];
}

/* ---- Model Exchange ------------------------------------------------- */

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    return STATUS[dy_fmu_enter_event_mode(fmu_of(c))];
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    dy_fmu_events ev;
    if (dy_fmu_update(fmu_of(c), &ev) != DY_FMU_OK)
        return fmi2Error;
    info->newDiscreteStatesNeeded = ev.again ? fmi2True : fmi2False;
    info->terminateSimulation = ev.terminate ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = ev.states_changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = ev.has_next_time ? fmi2True : fmi2False;
    info->nextEventTime = ev.has_next_time ? ev.next_time : 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    return STATUS[dy_fmu_enter_continuous_mode(fmu_of(c))];
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation)
{
    int enter = 0;
    dy_fmu_status status = dy_fmu_completed_step(fmu_of(c), &enter);
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = enter ? fmi2True : fmi2False;
    *terminateSimulation = fmi2False;
    return STATUS[status];
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    return STATUS[dy_fmu_new_time(fmu_of(c), time)];
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    return STATUS[dy_fmu_put_states(fmu_of(c), x, nx)];
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    return STATUS[dy_fmu_get_derivatives(fmu_of(c), derivatives, nx)];
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    return STATUS[dy_fmu_get_indicators(fmu_of(c), eventIndicators, ni)];
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    return STATUS[dy_fmu_get_states(fmu_of(c), x, nx)];
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[],
                                             size_t nx)
{
    return STATUS[dy_fmu_get_nominals(fmu_of(c), x_nominal, nx)];
}

/* ---- Co-Simulation -------------------------------------------------- */

DY_FMI_NOT_PROVIDED(fmi2SetRealInputDerivatives, (fmi2Component i,
                                                  const fmi2ValueReference vr[], size_t nvr,
                                                  const fmi2Integer order[],
                                                  const fmi2Real value[]),
                    (void)vr; (void)nvr; (void)order; (void)value)

DY_FMI_NOT_PROVIDED(fmi2GetRealOutputDerivatives, (fmi2Component i,
                                                   const fmi2ValueReference vr[], size_t nvr,
                                                   const fmi2Integer order[],
                                                   fmi2Real value[]),
                    (void)vr; (void)nvr; (void)order; (void)value)

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    int terminated;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (dy_fmu_do_step(fmu_of(c), currentCommunicationPoint, communicationStepSize,
                       &terminated) != DY_FMU_OK)
        return fmi2Error;
    /* a stop event ended the step early, at fmi2LastSuccessfulTime (fmi2Terminated) */
    return terminated ? fmi2Discard : fmi2OK;
}

DY_FMI_NOT_PROVIDED(fmi2CancelStep, (fmi2Component i), (void)0)

DY_FMI_NOT_PROVIDED(fmi2GetStatus, (fmi2Component i, const fmi2StatusKind s,
                                    fmi2Status *value), (void)s; (void)value)

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (c != NULL && s == fmi2LastSuccessfulTime) {
        *value = fmu_of(c)->t;
        return fmi2OK;
    }
    return STATUS[dy_fmu_not_provided(fmu_of(c), "fmi2GetRealStatus")];
}

DY_FMI_NOT_PROVIDED(fmi2GetIntegerStatus, (fmi2Component i, const fmi2StatusKind s,
                                           fmi2Integer *value), (void)s; (void)value)

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                fmi2Boolean *value)
{
    if (c != NULL && s == fmi2Terminated) {
        *value = fmu_of(c)->terminated ? fmi2True : fmi2False;
        return fmi2OK;
    }
    return STATUS[dy_fmu_not_provided(fmu_of(c), "fmi2GetBooleanStatus")];
}

DY_FMI_NOT_PROVIDED(fmi2GetStringStatus, (fmi2Component i, const fmi2StatusKind s,
                                          fmi2String *value), (void)s; (void)value)
