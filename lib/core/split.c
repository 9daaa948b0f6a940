#include "core/split.h"

#include <stdlib.h>

#define SECS(s, t) adem_tslot(&(s)->secs, t)

adem_status adem_split_reset(adem_split *s, int nt)
{
    if (nt < 1) nt = 1;
    if (s->nt != nt) {
        double *c = realloc(s->cut, (size_t)(nt + 1) * sizeof *c);
        if (c) s->cut = c;
        double *v = realloc(s->speed, (size_t)nt * sizeof *v);
        if (v) s->speed = v;
        int t = adem_tslots_reserve(&s->secs, nt);
        if (!c || !v || t) {
            s->nt = 0;
            return ADEM_ERR_NOMEM;
        }
        for (int k = 0; k < nt; ++k) s->speed[k] = 0.0, *SECS(s, k) = 0.0;
        s->nt = nt;
    }
    for (int k = 0; k <= nt; ++k) s->cut[k] = (double)k / nt;
    s->work = 0;
    return ADEM_OK;
}

void adem_split_free(adem_split *s)
{
    free(s->cut), free(s->speed);
    adem_tslots_free(&s->secs);
    s->cut = s->speed = NULL;
    s->nt = 0;
}

void adem_split_update(adem_split *s)
{
    int nt = s->nt;
    if (nt >= 1) { /* the balance seen this step, for adem_world_timings */
        double sum = 0.0, mx = 0.0;
        for (int t = 0; t < nt; ++t) {
            double b = *SECS(s, t);
            sum += b, mx = b > mx ? b : mx;
        }
        s->busy += sum / nt, s->busy_max += mx;
    }
    if (s->frozen) { /* the times are still used once (the balance above reads them) */
        for (int t = 0; t < nt; ++t) *SECS(s, t) = 0.0;
        return;
    }
    /* too little work to time (clock resolution, the cost of waking a thread) */
    if (nt < 2 || s->work < 256 * (size_t)nt) {
        for (int t = 0; t < nt; ++t) *SECS(s, t) = 0.0;
        return;
    }
    /* a share is kept from shrinking below a quarter of an equal one: a thread that was
     * interrupted once must not be starved (and its speed must stay measurable) */
    const double smooth = 0.05, floor_share = 0.25 / nt;
    /* every thread must have timed its share this step (the times are used once) */
    int ok = 1;
    for (int t = 0; t < nt; ++t)
        ok &= *SECS(s, t) > 0.0 && (s->cut[t + 1] - s->cut[t]) * (double)s->work >= 1.0;
    if (!ok) {
        for (int t = 0; t < nt; ++t) *SECS(s, t) = 0.0;
        return;
    }
    double sum = 0.0;
    for (int t = 0; t < nt; ++t) {
        double v = (s->cut[t + 1] - s->cut[t]) * (double)s->work / *SECS(s, t);
        s->speed[t] = s->speed[t] > 0.0 ? (1.0 - smooth) * s->speed[t] + smooth * v : v;
        sum += s->speed[t];
        *SECS(s, t) = 0.0;
    }
    /* shares below the floor are raised to it, the others scaled to fill the rest */
    double low = 0.0, rest = 0.0;
    for (int t = 0; t < nt; ++t) {
        double sh = s->speed[t] / sum;
        if (sh < floor_share) low += floor_share;
        else rest += sh;
    }
    double scale = rest > 0.0 ? (1.0 - low) / rest : 0.0;
    double c = 0.0;
    s->cut[0] = 0.0;
    for (int t = 0; t < nt; ++t) {
        double sh = s->speed[t] / sum;
        c += sh < floor_share ? floor_share : sh * scale;
        s->cut[t + 1] = c;
    }
    s->cut[nt] = 1.0;
}
