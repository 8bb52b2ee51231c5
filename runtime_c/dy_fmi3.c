/* dy_fmi3.c - the FMI 3.0 functions (Model Exchange and Co-Simulation) over
 * the generated dy_model, through an FMU instance (dy_fmu.h), as dy_fmi2.c
 * does for FMI 2.0.
 *
 * Compiled with the standard's fmi3Functions.h, taken from the installed fmpy
 * package (compiler/targets/fmu/build.py). Every variable is a Float64; value
 * reference 0 is time. FMI 3 lists event indicators as variables: they take
 * the references after the layout's last (first_indicator); samples are time
 * events. Clocks, adjoint
 * and output derivatives, intermediate updates and scheduled execution are
 * not provided (the model description says so).
 */
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"

#include "dy_fmu.h"

typedef struct {
    dy_fmu *fmu;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
    int early_return_allowed; /* co-simulation: fmi3DoStep may say it returned early */
} instance;

static const fmi3Status STATUS[] = {fmi3OK, fmi3Warning, fmi3Discard, fmi3Error};
#define DY_FMI_STATUS fmi3Status /* for dy_fmu.h's DY_FMI_NOT_PROVIDED */
#define DY_FMI_REAL "Float64"

static void log_message(void *env, int error, const char *message)
{
    instance *c = env;
    if (c->log)
        c->log(c->environment, error ? fmi3Error : fmi3OK,
               error ? "logStatusError" : "logAll", message);
}

static dy_fmu *fmu_of(fmi3Instance i)
{
    return i != NULL ? ((instance *)i)->fmu : NULL;
}

static instance *instantiate(fmi3String token, int co_simulation,
                             fmi3InstanceEnvironment environment, fmi3LogMessageCallback log)
{
    instance *c;
    if (token == NULL || strcmp(token, dy_fmu_guid) != 0) {
        if (log)
            log(environment, fmi3Error, "logStatusError",
                "the instantiation token is not this FMU's");
        return NULL;
    }
    c = calloc(1, sizeof *c);
    if (c == NULL)
        return NULL;
    c->environment = environment;
    c->log = log;
    c->fmu = dy_fmu_create(dy_main_model(), log_message, c);
    if (c->fmu == NULL) {
        free(c);
        return NULL;
    }
    c->fmu->co_simulation = co_simulation;
    return c;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance i, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    (void)loggingOn; (void)nCategories; (void)categories;
    return i == NULL ? fmi3Error : fmi3OK; /* errors are always logged, nothing else is */
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String token,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment environment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName; (void)resourcePath; (void)visible; (void)loggingOn;
    return instantiate(token, 0, environment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String token, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment environment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)instanceName; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)requiredIntermediateVariables; (void)nRequiredIntermediateVariables;
    instance *c;
    (void)intermediateUpdate;
    if (eventModeUsed) { /* canHandleEvents is false in the model description */
        if (logMessage)
            logMessage(environment, fmi3Error, "logStatusError",
                       "this FMU handles its events inside fmi3DoStep (no event mode)");
        return NULL;
    }
    c = instantiate(token, 1, environment, logMessage);
    if (c != NULL)
        c->early_return_allowed = earlyReturnAllowed;
    return c;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String token, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3InstanceEnvironment environment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)token; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage)
        logMessage(environment, fmi3Error, "logStatusError",
                   "scheduled execution is not provided by this FMU");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance i)
{
    instance *c = i;
    if (c == NULL)
        return;
    dy_fmu_free(c->fmu);
    free(c);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance i, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    (void)stopTimeDefined; (void)stopTime;
    return STATUS[dy_fmu_enter_initialization(fmu_of(i), toleranceDefined, tolerance,
                                              startTime)];
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance i)
{
    return STATUS[dy_fmu_exit_initialization(fmu_of(i))];
}

fmi3Status fmi3EnterEventMode(fmi3Instance i)
{
    return STATUS[dy_fmu_enter_event_mode(fmu_of(i))];
}

fmi3Status fmi3Terminate(fmi3Instance i) { return STATUS[dy_fmu_terminate(fmu_of(i))]; }

fmi3Status fmi3Reset(fmi3Instance i) { return STATUS[dy_fmu_restart(fmu_of(i))]; }

/* The event indicators' value references follow the layout's last
 * (compiler/targets/fmu/description.py). */
static unsigned int first_indicator(const dy_fmu *f)
{
    const dy_model *m = f->m;
    return m->n_variables > 0 ? m->variables[m->n_variables - 1].value_reference + 1 : 1;
}

static int is_indicator(const dy_fmu *f, fmi3ValueReference vr)
{
    return vr >= first_indicator(f) && vr - first_indicator(f) < (unsigned)f->m->n_events;
}

static double indicator(dy_fmu *f, fmi3ValueReference vr)
{
    double *g = f->g; /* the instance's indicator buffer, refilled here */
    dy_fmu_indicators(f, g);
    return g[vr - first_indicator(f)];
}

fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues)
{
    dy_fmu *f = fmu_of(i);
    size_t k;
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "fmi3GetFloat64") != DY_FMU_OK || nValues < nvr)
        return fmi3Error;
    for (k = 0; k < nvr; ++k) {
        if (vr[k] == 0) /* time */
            values[k] = f->t;
        else if (is_indicator(f, vr[k]))
            values[k] = indicator(f, vr[k]);
        else if (dy_fmu_get(f, vr[k], &values[k]) != DY_FMU_OK)
            return fmi3Error;
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    if (nValues < nvr)
        return fmi3Error;
    return STATUS[dy_fmu_set_values(fmu_of(i), vr, nvr, values)];
}

/* Every variable is a Float64: the other types have no value references. */
#define NO_VARIABLES_OF(type, get, set)                                                   \
    DY_FMI_NO_VALUES(get, (fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,     \
                           type values[], size_t nValues),                               \
                     (void)vr; (void)values; (void)nValues)                              \
    DY_FMI_NO_VALUES(set, (fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,     \
                           const type values[], size_t nValues),                         \
                     (void)vr; (void)values; (void)nValues)

NO_VARIABLES_OF(fmi3Float32, fmi3GetFloat32, fmi3SetFloat32)
NO_VARIABLES_OF(fmi3Int8, fmi3GetInt8, fmi3SetInt8)
NO_VARIABLES_OF(fmi3UInt8, fmi3GetUInt8, fmi3SetUInt8)
NO_VARIABLES_OF(fmi3Int16, fmi3GetInt16, fmi3SetInt16)
NO_VARIABLES_OF(fmi3UInt16, fmi3GetUInt16, fmi3SetUInt16)
NO_VARIABLES_OF(fmi3Int32, fmi3GetInt32, fmi3SetInt32)
NO_VARIABLES_OF(fmi3UInt32, fmi3GetUInt32, fmi3SetUInt32)
NO_VARIABLES_OF(fmi3Int64, fmi3GetInt64, fmi3SetInt64)
NO_VARIABLES_OF(fmi3UInt64, fmi3GetUInt64, fmi3SetUInt64)
NO_VARIABLES_OF(fmi3Boolean, fmi3GetBoolean, fmi3SetBoolean)
NO_VARIABLES_OF(fmi3String, fmi3GetString, fmi3SetString)

DY_FMI_NO_VALUES(fmi3GetBinary, (fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,
                                 size_t valueSizes[], fmi3Binary values[], size_t nValues),
                 (void)vr; (void)valueSizes; (void)values; (void)nValues)

DY_FMI_NO_VALUES(fmi3SetBinary, (fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,
                                 const size_t valueSizes[], const fmi3Binary values[],
                                 size_t nValues),
                 (void)vr; (void)valueSizes; (void)values; (void)nValues)

DY_FMI_NO_VALUES(fmi3GetClock, (fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,
                                fmi3Clock values[]), (void)vr; (void)values)

DY_FMI_NO_VALUES(fmi3SetClock, (fmi3Instance i, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3Clock values[]), (void)vr; (void)values)

DY_FMI_NOT_PROVIDED(fmi3GetNumberOfVariableDependencies, (fmi3Instance i,
                                                          fmi3ValueReference vr, size_t *n),
                    (void)vr; (void)n)

DY_FMI_NOT_PROVIDED(fmi3GetVariableDependencies, (fmi3Instance i,
                                                  fmi3ValueReference dependent,
                                                  size_t elementIndicesOfDependent[],
                                                  fmi3ValueReference independents[],
                                                  size_t elementIndicesOfIndependents[],
                                                  fmi3DependencyKind dependencyKinds[],
                                                  size_t nDependencies),
                    (void)dependent; (void)elementIndicesOfDependent; (void)independents;
                    (void)elementIndicesOfIndependents; (void)dependencyKinds;
                    (void)nDependencies)

fmi3Status fmi3GetFMUState(fmi3Instance i, fmi3FMUState *s)
{
    return STATUS[dy_fmu_get_state(fmu_of(i), s)];
}

fmi3Status fmi3SetFMUState(fmi3Instance i, fmi3FMUState s)
{
    return STATUS[dy_fmu_set_state(fmu_of(i), s)];
}

fmi3Status fmi3FreeFMUState(fmi3Instance i, fmi3FMUState *s)
{
    return STATUS[dy_fmu_free_state(fmu_of(i), s)];
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance i, fmi3FMUState s, size_t *size)
{
    return STATUS[dy_fmu_state_size(fmu_of(i), s, size)];
}

fmi3Status fmi3SerializeFMUState(fmi3Instance i, fmi3FMUState s, fmi3Byte bytes[],
                                 size_t size)
{
    return STATUS[dy_fmu_serialize_state(fmu_of(i), s, bytes, size)];
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance i, const fmi3Byte bytes[], size_t size,
                                   fmi3FMUState *s)
{
    return STATUS[dy_fmu_deserialize_state(fmu_of(i), bytes, size, s)];
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance i, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[],
                                        size_t nSensitivity)
{
    if (nSeed != nKnowns || nSensitivity != nUnknowns)
        return fmi3Error; /* a scalar per value reference: every variable is one */
    return STATUS[dy_fmu_get_directional(fmu_of(i), unknowns, nUnknowns, knowns, nKnowns,
                                         seed, sensitivity)];
}

DY_FMI_NOT_PROVIDED(fmi3GetAdjointDerivative, (fmi3Instance i,
                                               const fmi3ValueReference unknowns[],
                                               size_t nUnknowns,
                                               const fmi3ValueReference knowns[],
                                               size_t nKnowns, const fmi3Float64 seed[],
                                               size_t nSeed, fmi3Float64 sensitivity[],
                                               size_t nSensitivity),
                    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed;
                    (void)nSeed; (void)sensitivity; (void)nSensitivity)

DY_FMI_NOT_PROVIDED(fmi3EnterConfigurationMode, (fmi3Instance i), (void)0)

DY_FMI_NOT_PROVIDED(fmi3ExitConfigurationMode, (fmi3Instance i), (void)0)

/* The clock functions: the model description declares no clocks. */
DY_FMI_NO_VALUES(fmi3GetIntervalDecimal, (fmi3Instance i, const fmi3ValueReference vr[],
                                          size_t nvr, fmi3Float64 intervals[],
                                          fmi3IntervalQualifier qualifiers[]),
                 (void)vr; (void)intervals; (void)qualifiers)

DY_FMI_NO_VALUES(fmi3GetIntervalFraction, (fmi3Instance i, const fmi3ValueReference vr[],
                                           size_t nvr, fmi3UInt64 counters[],
                                           fmi3UInt64 resolutions[],
                                           fmi3IntervalQualifier qualifiers[]),
                 (void)vr; (void)counters; (void)resolutions; (void)qualifiers)

DY_FMI_NO_VALUES(fmi3GetShiftDecimal, (fmi3Instance i, const fmi3ValueReference vr[],
                                       size_t nvr, fmi3Float64 shifts[]),
                 (void)vr; (void)shifts)

DY_FMI_NO_VALUES(fmi3GetShiftFraction, (fmi3Instance i, const fmi3ValueReference vr[],
                                        size_t nvr, fmi3UInt64 counters[],
                                        fmi3UInt64 resolutions[]),
                 (void)vr; (void)counters; (void)resolutions)

DY_FMI_NO_VALUES(fmi3SetIntervalDecimal, (fmi3Instance i, const fmi3ValueReference vr[],
                                          size_t nvr, const fmi3Float64 intervals[]),
                 (void)vr; (void)intervals)

DY_FMI_NO_VALUES(fmi3SetIntervalFraction, (fmi3Instance i, const fmi3ValueReference vr[],
                                           size_t nvr, const fmi3UInt64 counters[],
                                           const fmi3UInt64 resolutions[]),
                 (void)vr; (void)counters; (void)resolutions)

DY_FMI_NO_VALUES(fmi3SetShiftDecimal, (fmi3Instance i, const fmi3ValueReference vr[],
                                       size_t nvr, const fmi3Float64 shifts[]),
                 (void)vr; (void)shifts)

DY_FMI_NO_VALUES(fmi3SetShiftFraction, (fmi3Instance i, const fmi3ValueReference vr[],
                                        size_t nvr, const fmi3UInt64 counters[],
                                        const fmi3UInt64 resolutions[]),
                 (void)vr; (void)counters; (void)resolutions)

DY_FMI_NOT_PROVIDED(fmi3EvaluateDiscreteStates, (fmi3Instance i), (void)0)

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance i, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    dy_fmu_events ev;
    if (dy_fmu_update(fmu_of(i), &ev) != DY_FMU_OK)
        return fmi3Error;
    *discreteStatesNeedUpdate = ev.again ? fmi3True : fmi3False;
    *terminateSimulation = ev.terminate ? fmi3True : fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = ev.states_changed ? fmi3True : fmi3False;
    *nextEventTimeDefined = ev.has_next_time ? fmi3True : fmi3False;
    *nextEventTime = ev.has_next_time ? ev.next_time : 0.0;
    return fmi3OK;
}

/* ---- Model Exchange ------------------------------------------------- */

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance i)
{
    return STATUS[dy_fmu_enter_continuous_mode(fmu_of(i))];
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance i,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation)
{
    int enter = 0;
    dy_fmu_status status = dy_fmu_completed_step(fmu_of(i), &enter);
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = enter ? fmi3True : fmi3False;
    *terminateSimulation = fmi3False;
    return STATUS[status];
}

fmi3Status fmi3SetTime(fmi3Instance i, fmi3Float64 time)
{
    return STATUS[dy_fmu_new_time(fmu_of(i), time)];
}

fmi3Status fmi3SetContinuousStates(fmi3Instance i, const fmi3Float64 x[], size_t nx)
{
    return STATUS[dy_fmu_put_states(fmu_of(i), x, nx)];
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance i, fmi3Float64 derivatives[],
                                             size_t nx)
{
    return STATUS[dy_fmu_get_derivatives(fmu_of(i), derivatives, nx)];
}

fmi3Status fmi3GetEventIndicators(fmi3Instance i, fmi3Float64 eventIndicators[], size_t ni)
{
    return STATUS[dy_fmu_get_indicators(fmu_of(i), eventIndicators, ni)];
}

fmi3Status fmi3GetContinuousStates(fmi3Instance i, fmi3Float64 x[], size_t nx)
{
    return STATUS[dy_fmu_get_states(fmu_of(i), x, nx)];
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance i, fmi3Float64 nominals[],
                                             size_t nx)
{
    return STATUS[dy_fmu_get_nominals(fmu_of(i), nominals, nx)];
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance i, size_t *n)
{
    if (i == NULL)
        return fmi3Error;
    *n = (size_t)fmu_of(i)->m->n_events;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance i, size_t *n)
{
    if (i == NULL)
        return fmi3Error;
    *n = (size_t)fmu_of(i)->m->n_states;
    return fmi3OK;
}

/* ---- Co-Simulation -------------------------------------------------- */

/* no event mode: always in step mode */
DY_FMI_NOT_PROVIDED(fmi3EnterStepMode, (fmi3Instance i), (void)0)

DY_FMI_NOT_PROVIDED(fmi3GetOutputDerivatives, (fmi3Instance i, const fmi3ValueReference vr[],
                                               size_t nvr, const fmi3Int32 orders[],
                                               fmi3Float64 values[], size_t nValues),
                    (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues)

fmi3Status fmi3DoStep(fmi3Instance i, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    int terminated;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (dy_fmu_do_step(fmu_of(i), currentCommunicationPoint, communicationStepSize,
                       &terminated) != DY_FMU_OK)
        return fmi3Error;
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = terminated ? fmi3True : fmi3False;
    /* ended early, at the stop event (else terminateSimulation alone says so) */
    *earlyReturn = terminated && ((instance *)i)->early_return_allowed ? fmi3True : fmi3False;
    *lastSuccessfulTime = fmu_of(i)->t;
    return fmi3OK;
}

DY_FMI_NOT_PROVIDED(fmi3ActivateModelPartition, (fmi3Instance i,
                                                 fmi3ValueReference clockReference,
                                                 fmi3Float64 activationTime),
                    (void)clockReference; (void)activationTime)
