/* Deterministic random numbers of the specimen module: xoshiro256** seeded by splitmix64.
 * Every independent decision (sizes, each aggregate's shape, placement, air voids) draws from
 * its own stream, so that the specimen does not depend on thread count or loop order. */
#ifndef ADEM_SPECIMEN_RNG_H
#define ADEM_SPECIMEN_RNG_H

#include <math.h>
#include <stdint.h>

typedef struct adem_spc_rng {
    uint64_t s[4];
} adem_spc_rng;

enum {
    ADEM_SPC_STREAM_SIZES = 1,
    ADEM_SPC_STREAM_PLACE = 2,
    ADEM_SPC_STREAM_VOIDS = 3,
    ADEM_SPC_STREAM_SHAPE = 1024
};

static inline uint64_t adem_spc_splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static inline void adem_spc_rng_seed(adem_spc_rng *r, uint64_t seed, uint64_t stream)
{
    uint64_t x = stream;
    uint64_t k = adem_spc_splitmix64(&x);
    x = seed ^ k;
    for (int i = 0; i < 4; ++i)
        r->s[i] = adem_spc_splitmix64(&x);
}

static inline uint64_t adem_spc_rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static inline uint64_t adem_spc_next(adem_spc_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = adem_spc_rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = adem_spc_rotl(s[3], 45);
    return result;
}

/* Uniform in [0, 1). */
static inline double adem_spc_uniform(adem_spc_rng *r)
{
    return (double)(adem_spc_next(r) >> 11) * 0x1.0p-53;
}

/* Uniform integer in [0, n), n > 0 (Lemire's rejection keeps it unbiased). */
static inline uint64_t adem_spc_below(adem_spc_rng *r, uint64_t n)
{
    uint64_t threshold = (0 - n) % n;
    for (;;) {
        uint64_t x = adem_spc_next(r);
        if (x >= threshold) return x % n;
    }
}

/* Standard normal (Marsaglia's polar method: sqrt and log only). */
static inline double adem_spc_normal(adem_spc_rng *r)
{
    for (;;) {
        double u = 2.0 * adem_spc_uniform(r) - 1.0, v = 2.0 * adem_spc_uniform(r) - 1.0;
        double s = u * u + v * v;
        if (s > 0.0 && s < 1.0) return u * sqrt(-2.0 * log(s) / s);
    }
}

/* Unit vector uniform on the sphere (rejection from the cube: no trigonometry). */
static inline void adem_spc_unit_vector(adem_spc_rng *r, double out[3])
{
    for (;;) {
        double x = 2.0 * adem_spc_uniform(r) - 1.0, y = 2.0 * adem_spc_uniform(r) - 1.0,
               z = 2.0 * adem_spc_uniform(r) - 1.0;
        double s = x * x + y * y + z * z;
        if (s > 1e-6 && s <= 1.0) {
            s = 1.0 / sqrt(s);
            out[0] = x * s, out[1] = y * s, out[2] = z * s;
            return;
        }
    }
}

/* Uniform random rotation as a row-major 3x3 matrix (Shoemake's quaternion method with the
 * normal deviates of four components, normalised). */
static inline void adem_spc_rotation(adem_spc_rng *r, double R[9])
{
    double q[4], n = 0.0;
    do {
        n = 0.0;
        for (int i = 0; i < 4; ++i) {
            q[i] = adem_spc_normal(r);
            n += q[i] * q[i];
        }
    } while (n < 1e-12);
    n = 1.0 / sqrt(n);
    double w = q[0] * n, x = q[1] * n, y = q[2] * n, z = q[3] * n;
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

#endif
