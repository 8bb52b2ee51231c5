/* dy_fmu_state.c - an FMU instance's state saved, restored and serialised
 * (dy_fmu.h; FMI's FMUstate of both versions).
 *
 * A snapshot is one byte block, its serialised form as it is: a header (the
 * FMU's guid and the blocks' lengths, checked when it is read back), the
 * instance's scalars, then its blocks of doubles, flags and the torn loops'
 * convergence flags (dy_fmu.c's allocate). Co-simulation's CVODE history is not
 * in it: saving and restoring both restart CVODE at the snapshot's t and x,
 * so that every continuation from a snapshot takes the same steps.
 */
#include <stdlib.h>
#include <string.h>

#include "dy_fmu.h"

#define GUID_LENGTH 64 /* dynco's guids have 38 characters */

typedef struct {
    char guid[GUID_LENGTH];
    size_t n_reals, n_flags, n_loops;
} header;

typedef struct {
    double t, rtol;
    long tick;
    int round, inputs_changed, terminated;
    dy_fmu_phase phase;
} scalars;

static size_t snapshot_size(const dy_fmu *f)
{
    return sizeof(header) + sizeof(scalars) + f->n_reals * sizeof(double) + f->n_flags +
           (size_t)f->m->n_loops * sizeof(int);
}

static header header_of(const dy_fmu *f)
{
    header h;
    memset(&h, 0, sizeof h);
    strncpy(h.guid, dy_fmu_guid, GUID_LENGTH - 1);
    h.n_reals = f->n_reals;
    h.n_flags = f->n_flags;
    h.n_loops = (size_t)f->m->n_loops;
    return h;
}

static void write_snapshot(const dy_fmu *f, unsigned char *at)
{
    header h = header_of(f);
    scalars s;
    memset(&s, 0, sizeof s);
    s.t = f->t;
    s.rtol = f->rtol;
    s.tick = f->tick;
    s.round = f->round;
    s.inputs_changed = f->inputs_changed;
    s.terminated = f->terminated;
    s.phase = f->phase;
    memcpy(at, &h, sizeof h);
    at += sizeof h;
    memcpy(at, &s, sizeof s);
    at += sizeof s;
    memcpy(at, f->x, f->n_reals * sizeof(double));
    at += f->n_reals * sizeof(double);
    memcpy(at, f->holds, f->n_flags);
    at += f->n_flags;
    memcpy(at, f->solved, (size_t)f->m->n_loops * sizeof(int));
}

/* An error unless bytes are a snapshot of this FMU with f's lengths. */
static dy_fmu_status check_snapshot(const dy_fmu *f, const unsigned char *bytes, size_t size)
{
    header expected = header_of(f), found;
    if (size != snapshot_size(f))
        return dy_fmu_error(f, "%s: a serialised FMU state of %lu bytes is not one of this "
                            "FMU's (%lu bytes)", f->m->name, (unsigned long)size,
                            (unsigned long)snapshot_size(f));
    memcpy(&found, bytes, sizeof found);
    if (memcmp(&found, &expected, sizeof found) != 0)
        return dy_fmu_error(f, "%s: the FMU state was saved by another FMU (its guid or "
                            "sizes differ from %s)", f->m->name, dy_fmu_guid);
    return DY_FMU_OK;
}

static void read_snapshot(dy_fmu *f, const unsigned char *at)
{
    scalars s;
    at += sizeof(header);
    memcpy(&s, at, sizeof s);
    at += sizeof s;
    f->t = s.t;
    f->rtol = s.rtol;
    f->tick = s.tick;
    f->round = s.round;
    f->terminated = s.terminated;
    f->phase = s.phase;
    memcpy(f->x, at, f->n_reals * sizeof(double));
    at += f->n_reals * sizeof(double);
    memcpy(f->holds, at, f->n_flags);
    at += f->n_flags;
    memcpy(f->solved, at, (size_t)f->m->n_loops * sizeof(int));
    f->xdot_valid = 0;
    f->y_valid = 0;
    f->inputs_changed = 1; /* CVODE restarts from the restored t and x */
}

static dy_fmu_status allocated(dy_fmu *f, void **state)
{
    if (*state == NULL)
        *state = malloc(snapshot_size(f));
    return *state != NULL ? DY_FMU_OK : dy_fmu_error(f, "%s: out of memory", f->m->name);
}

dy_fmu_status dy_fmu_get_state(dy_fmu *f, void **state)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "get the FMU state") != DY_FMU_OK ||
        allocated(f, state) != DY_FMU_OK)
        return DY_FMU_ERROR;
    f->inputs_changed = 1; /* the run continues as a restored one would */
    write_snapshot(f, *state);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_set_state(dy_fmu *f, const void *state)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "set the FMU state") != DY_FMU_OK)
        return DY_FMU_ERROR;
    if (state == NULL)
        return dy_fmu_error(f, "%s: no FMU state to set", f->m->name);
    read_snapshot(f, state);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_free_state(dy_fmu *f, void **state)
{
    if (f == NULL)
        return DY_FMU_ERROR;
    if (state != NULL) {
        free(*state);
        *state = NULL;
    }
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_state_size(dy_fmu *f, const void *state, size_t *size)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "the serialised FMU state's size") != DY_FMU_OK)
        return DY_FMU_ERROR;
    (void)state; /* every snapshot of an instance has its size */
    *size = snapshot_size(f);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_serialize_state(dy_fmu *f, const void *state, unsigned char *bytes,
                                     size_t size)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "serialise the FMU state") != DY_FMU_OK ||
        check_snapshot(f, state, size) != DY_FMU_OK)
        return DY_FMU_ERROR;
    memcpy(bytes, state, size);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_deserialize_state(dy_fmu *f, const unsigned char *bytes, size_t size,
                                       void **state)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "de-serialise the FMU state") != DY_FMU_OK ||
        check_snapshot(f, bytes, size) != DY_FMU_OK || allocated(f, state) != DY_FMU_OK)
        return DY_FMU_ERROR;
    memcpy(*state, bytes, size);
    return DY_FMU_OK;
}
