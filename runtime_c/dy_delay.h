/* dy_delay.h - a transport delay's history (features/delays): the samples (t, v)
   of its input after every step, oldest first in a ring of `capacity` entries,
   read at time - T by cubic interpolation through the four samples around that
   time (Lagrange on the steps as taken; fewer at the ends). Before the first
   sample the first value holds (the history before the start is the start
   value), after the last the last. The storage is the caller's: the embedded
   loop's state struct (fixed size, no heap), the simulation's buffers, which
   dy_delays.c grows. */
#ifndef DY_DELAY_H
#define DY_DELAY_H

typedef struct dy_delay {
    double *t, *v;   /* [capacity] */
    int capacity, first, count;
    double time;     /* T */
} dy_delay;

static inline int dy_delay_slot(const dy_delay *l, int i)
{
    return (l->first + i) % l->capacity;
}

/* Appends (t, v), dropping the oldest sample of a full ring; a sample at the
   time of the last replaces it (after an event: the value the run goes on from). */
static inline void dy_delay_push(dy_delay *l, double t, double v)
{
    int slot;
    if (l->count > 0 && t <= l->t[dy_delay_slot(l, l->count - 1)]) {
        l->v[dy_delay_slot(l, l->count - 1)] = v;
        return;
    }
    if (l->count == l->capacity) {
        l->first = (l->first + 1) % l->capacity;
        --l->count;
    }
    slot = dy_delay_slot(l, l->count++);
    l->t[slot] = t;
    l->v[slot] = v;
}

/* The input at time q. */
static inline double dy_delay_at(const dy_delay *l, double q)
{
    int low = 0, high = l->count - 1, first, n, i, j;
    double sum = 0.0;
    if (l->count == 0)
        return 0.0;
    if (q <= l->t[dy_delay_slot(l, 0)])
        return l->v[dy_delay_slot(l, 0)];
    if (q >= l->t[dy_delay_slot(l, high)])
        return l->v[dy_delay_slot(l, high)];
    while (high - low > 1) { /* t[low] <= q < t[high] */
        const int middle = (low + high) / 2;
        if (q >= l->t[dy_delay_slot(l, middle)]) low = middle; else high = middle;
    }
    n = l->count < 4 ? l->count : 4;
    first = low - 1;
    if (first > l->count - n) first = l->count - n;
    if (first < 0) first = 0;
    for (i = 0; i < n; ++i) {
        const int a = dy_delay_slot(l, first + i);
        double weight = l->v[a];
        for (j = 0; j < n; ++j) {
            const int b = dy_delay_slot(l, first + j);
            if (j != i)
                weight *= (q - l->t[b]) / (l->t[a] - l->t[b]);
        }
        sum += weight;
    }
    return sum;
}

/* The simulation's append (dy_delays.c), which grows the buffer while it holds
   less than T; 0 or -1 (out of memory). */
int dy_delay_append(dy_delay *l, double t, double v);

/* Line k of `lines` at time q (what the generated code calls). */
static inline double dy_delay_read(const dy_delay *lines, int k, double q)
{
    return dy_delay_at(&lines[k], q);
}

#endif
