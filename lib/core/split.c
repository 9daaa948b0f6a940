#include "core/split.h"

#include <stdlib.h>

#define SECS(s, t) adem_tslot(&(s)->secs, t)

adem_status adem_split_reset(adem_split *s, int nt)
{
    if (nt < 1) nt = 1;
    if (s->nt != nt) {
        /* the cuts on lines of their own: every thread reads them at every step, and the
         * updating thread writes speed and last at every step */
        size_t bytes = ((size_t)(nt + 1) * sizeof(double) + 63) / 64 * 64;
        double *c = aligned_alloc(64, bytes);
        if (c) free(s->cut), s->cut = c;
        double *v = realloc(s->speed, (size_t)nt * sizeof *v);
        if (v) s->speed = v;
        double *l = realloc(s->last, (size_t)nt * sizeof *l);
        if (l) s->last = l;
        int t = adem_tslots_reserve(&s->secs, nt);
        if (!c || !v || !l || t) {
            s->nt = 0;
            return ADEM_ERR_NOMEM;
        }
        for (int k = 0; k < nt; ++k) s->speed[k] = 0.0, s->last[k] = *SECS(s, k) = 0.0;
        s->nt = nt;
    }
    for (int k = 0; k <= nt; ++k) s->cut[k] = (double)k / nt;
    s->work = 0;
    return ADEM_OK;
}

void adem_split_free(adem_split *s)
{
    free(s->cut), free(s->speed), free(s->last);
    adem_tslots_free(&s->secs);
    s->cut = s->speed = s->last = NULL;
    s->nt = 0;
}

/* Sets cut[t] to c unless the first index of thread t's range stays the same. */
static void set_cut(adem_split *s, int t, double c)
{
    double n = (double)s->work;
    if ((size_t)(c * n) != (size_t)(s->cut[t] * n)) s->cut[t] = c;
}

/* Thread t's busy time since the last update (the slots are never reset: only their own
 * thread writes them). */
static double busy_of(const adem_split *s, int t) { return *SECS(s, t) - s->last[t]; }

/* The busy times are used once. */
static void consume(adem_split *s)
{
    for (int t = 0; t < s->nt; ++t) s->last[t] = *SECS(s, t);
}

void adem_split_update(adem_split *s)
{
    int nt = s->nt;
    if (nt < 1) return;
    double sum = 0.0, mx = 0.0;
    for (int t = 0; t < nt; ++t) {
        double b = busy_of(s, t);
        sum += b, mx = b > mx ? b : mx;
    }
    s->busy += sum / nt, s->busy_max += mx; /* the balance seen, for adem_world_timings */
    /* frozen (tests), or too little work to time (clock resolution, the cost of waking a
     * thread) */
    if (s->frozen || nt < 2 || s->work < 256 * (size_t)nt) {
        consume(s);
        return;
    }
    /* a share is kept from shrinking below a quarter of an equal one: a thread that was
     * interrupted once must not be starved (and its speed must stay measurable) */
    const double smooth = 0.05, floor_share = 0.25 / nt;
    /* every thread must have timed its share this step */
    for (int t = 0; t < nt; ++t)
        if (!(busy_of(s, t) > 0.0 && (s->cut[t + 1] - s->cut[t]) * (double)s->work >= 1.0)) {
            consume(s);
            return;
        }
    double vsum = 0.0;
    for (int t = 0; t < nt; ++t) {
        double v = (s->cut[t + 1] - s->cut[t]) * (double)s->work / busy_of(s, t);
        s->speed[t] = s->speed[t] > 0.0 ? (1.0 - smooth) * s->speed[t] + smooth * v : v;
        vsum += s->speed[t];
    }
    consume(s);
    /* shares below the floor are raised to it, the others scaled to fill the rest */
    double low = 0.0, rest = 0.0;
    for (int t = 0; t < nt; ++t) {
        double sh = s->speed[t] / vsum;
        if (sh < floor_share) low += floor_share;
        else rest += sh;
    }
    double scale = rest > 0.0 ? (1.0 - low) / rest : 0.0;
    double c = 0.0;
    for (int t = 0; t + 1 < nt; ++t) {
        double sh = s->speed[t] / vsum;
        c += sh < floor_share ? floor_share : sh * scale;
        set_cut(s, t + 1, c);
    }
}
