/* Neighbour search and the sphere-sphere contact list.
 *
 * A uniform cell grid (cell >= 2 r_max + skin) finds every pair closer than r1 + r2 + skin;
 * where the sizes differ much (pebbles of several millimetres among 1 mm balls: a small sphere
 * would meet hundreds of others in its 27 cells) a finer grid finds the same pairs, each from
 * its larger sphere, and sorts them into the grid search's order (bp_search_mode). The list
 * is rebuilt only when some sphere has moved more than half the skin since the last build
 * (walls add their own travel). At each rebuild the spheres are reordered by cell (a
 * cache-friendly order; body ids do not change), the pairs are sorted into one bucket per
 * contact model, and each pair's history is carried over from the previous list by its key
 * (the two stable sphere ids and the periodic image). Within a bucket the pairs are sorted by
 * side 1, their owner (the sphere of lower stable id). Each thread computes the pairs whose
 * owners lie in its range of spheres (core/split); a kernel sums what a pair does to its owner
 * in pair order into the owner's row of `own`, and what it does to side 2 into the pair's
 * output row. The force on a sphere is then (side-2 rows of its pairs, summed in pair order)
 * + (its own row): with one thread the side-2 rows are summed as the pairs come, with several
 * they are gathered once the other threads' pairs are done, in the same order, so the result is bit-identical for
 * any thread count and any split. Positions are kept unwrapped across periodic boundaries;
 * the image of a pair is part of the pair.
 */
#ifndef ADEM_BROADPHASE_H
#define ADEM_BROADPHASE_H

#include "contact/law.h"
#include "core/pairmap.h"
#include "core/part.h"
#include "core/split.h"
#include "io/ckset.h"
#include "world/store.h"

typedef struct adem_broadphase adem_broadphase;

typedef struct bp_config {
    double skin;           /* m, > 0 */
    int periodic[3];
    double lo[3], hi[3];   /* periodic extent */
    int threads;           /* > 0: the pair search */
    int rebuild_threads;   /* the other parts of a rebuild that threads share (< 1: 1) */
    int32_t nmat;
    adem_contact_model *const *table; /* nmat x nmat models (NULL: no interaction) */
} bp_config;

adem_status bp_create(adem_broadphase **out);
void bp_destroy(adem_broadphase *bp);

/* Marks the list invalid (models or bodies changed): the next bp_update rebuilds. */
void bp_invalidate(adem_broadphase *bp);

/* Rebuilds the list if needed (or forced); `extra_travel` is the largest wall travel since
 * the last build, `bound2` an upper bound on the squared displacement of every sphere since
 * then (< 0: none). Where the bound does not rule a rebuild out it measures the displacements
 * from the reference positions and stores the largest square in *exact2 (else -1): the
 * rebuilds are those of the exact test. Sets *rebuilt to 1 if it did. */
adem_status bp_update(adem_broadphase *bp, adem_store *s, const bp_config *cfg,
                      double extra_travel, double bound2, int *rebuilt, double *exact2);

/* 1 if bp_update with these arguments (and this skin) surely has nothing to do: the list
 * is valid and the bound rules a rebuild out without measuring. */
int bp_holds(const adem_broadphase *bp, const adem_store *s, double skin,
             double extra_travel, double bound2);

/* Sphere positions at the last build (3 per sphere), or NULL if the list is invalid. */
const double *bp_reference(const adem_broadphase *bp, const adem_store *s);

/* Computes all pair forces and writes s->f, s->t (assigned, not added) and s->kstiff, on
 * `threads` threads; thread t takes its range of spheres in split (NULL: equal shares) and
 * adds its busy time to thread t's slot of the split (adem_split_add). */
void bp_forces(adem_broadphase *bp, adem_store *s, const contact_ctx *ctx, int threads,
               adem_split *split);

/* bp_forces in parts, for a caller that runs its own team of threads. Every thread of the
 * team (or one thread alone, outside a team) calls bp_forces_team: it runs the pairs owned
 * by its range of spheres, returns how many act, and sets *gather to the spheres of its
 * range whose sums need other threads' pairs (none on one thread). The force, torque and
 * stiffness of every other sphere of its range are then complete: the thread may go on
 * with them (walls, completion) while the others still run pairs, since no other thread
 * reads or writes anything of those spheres in this evaluation. Then each thread calls
 * bp_gather_team with its *gather: it waits until every thread has run its pairs (no
 * barrier: each thread says so when it has), then completes the listed spheres. After the
 * team, one thread calls bp_forces_end with the sum of the counts (after every evaluation
 * by a team: it numbers them; it also clears s->f_zero). The force and torque sums start
 * from zero, or from the zeros that the last completion left (s->f_zero). The team may
 * have at most as many threads as bp_reserve_threads made room for. */
size_t bp_forces_team(adem_broadphase *bp, adem_store *s, const contact_ctx *ctx,
                      adem_split *split, adem_part *gather);
void bp_gather_team(adem_broadphase *bp, adem_store *s, const contact_ctx *ctx,
                    adem_split *split, const adem_part *gather);
void bp_forces_end(adem_broadphase *bp, adem_store *s, size_t nact);

/* Makes room for a team of `threads` threads in bp_forces_team (before the team). */
adem_status bp_reserve_threads(adem_broadphase *bp, int threads);

/* Which pair search a rebuild uses. Both give the same list to the bit (the same pairs,
 * tags and order); AUTO takes the fine one where the grid's cells (sized by the largest
 * sphere) are at least twice the width that the median sphere needs. The others are for the
 * tests that compare the two. */
typedef enum bp_search_mode {
    BP_SEARCH_AUTO = 0,
    BP_SEARCH_GRID = 1, /* each sphere against the 27 cells of the grid around it */
    BP_SEARCH_FINE = 2  /* a finer grid, each pair from its larger sphere */
} bp_search_mode;

/* Sets the search of the following rebuilds (and invalidates the list). */
void bp_set_search(adem_broadphase *bp, bp_search_mode mode);

/* Bonds the sphere pairs given by stable ids (sid_pairs[2q] < sid_pairs[2q + 1]) and image
 * tags (bp_tag_pack; 0 images without periodicity) at their present distance, pairs already
 * bonded (or broken) left alone. The list must be valid. Pairs in the list are bonded at
 * once (*bonded counts them); the others (farther apart than the skin) wait for the next
 * rebuild, which lists them as bonds (*waiting counts them; the list is invalidated;
 * bp_bonds_added then tells how many that rebuild made). */
adem_status bp_bond_pairs(adem_broadphase *bp, const adem_store *s, const int64_t *sid_pairs,
                          const int64_t *tags, size_t n, int64_t *bonded, size_t *waiting);
int64_t bp_bonds_added(const adem_broadphase *bp);
/* Queues the pairs (as bp_bond_pairs takes them) for the next rebuild, which bonds them:
 * those its search finds where they are, the others added to the list (invalidates it). */
adem_status bp_queue_bonds(adem_broadphase *bp, const int64_t *sid_pairs, const int64_t *tags,
                           size_t n);
/* 1 if the list is valid (built, and no body, model or state change since). */
int bp_valid(const adem_broadphase *bp);
/* The tag of the periodic image (T0, T1, T2) (periods added to side 2's position). */
int64_t bp_tag_pack(const int T[3]);
/* Its inverse. */
void bp_tag_unpack(int64_t tag, int T[3]);
/* Periods of an image that a tag can hold: [-BP_TAG_MAX - 1, BP_TAG_MAX]. */
#define BP_TAG_MAX 1023

/* The search of the last rebuild (GRID or FINE; AUTO before the first). */
bp_search_mode bp_search_used(const adem_broadphase *bp);

/* A hash of the list: bucket, the two stable sphere ids and the tag of every pair, in list
 * order (for the tests that compare the two searches). */
uint64_t bp_list_hash(const adem_broadphase *bp, const adem_store *s);

/* Counters. */
int64_t bp_rebuilds(const adem_broadphase *bp);
size_t bp_pairs(const adem_broadphase *bp);
size_t bp_active(const adem_broadphase *bp);
double bp_elastic_energy(const adem_broadphase *bp, const adem_store *s);

/* Visits the active contacts in list order. */
typedef void (*bp_visit_fn)(void *user, size_t i, size_t j, const double *force,
                            double overlap, const double *shift, int bond);
void bp_visit(const adem_broadphase *bp, bp_visit_fn fn, void *user);

/* Marks the listed pairs of materials (ma, mb) with gap <= `gap` as bonds. */
adem_status bp_bond(adem_broadphase *bp, const adem_store *s, int32_t ma, int32_t mb,
                    double gap, int64_t *count);
void bp_bond_counts(const adem_broadphase *bp, int64_t *intact, int64_t *broken);

/* The history of pair c of the list (c < bp_pairs): its key (the two stable sphere ids, the
 * lower first, and the image tag) in *key, its law in *ops, and a pointer to its state
 * (ops->state_size doubles; NULL for a law without history). A caller that writes the state
 * calls bp_pair_state_changed(c) afterwards. */
double *bp_pair_state(const adem_broadphase *bp, const adem_store *s, size_t c, pair_key *key,
                      const law_ops **ops);
/* Makes the next evaluation and rebuild see a state written through bp_pair_state: a pair
 * that did not act (kst 0, "state zero") is marked as one with history (kst -1). */
void bp_pair_state_changed(adem_broadphase *bp, size_t c);

/* Checkpoints (io/ckset.h, group "bp/"): the list in its order, each pair's history and its
 * last outputs, the reference positions and the counters; the buckets are named by the
 * material pair (a * nmat + b, the first table entry of their model). _check validates a set
 * for ns spheres and this table; _reserve makes room (the list stays as it was); _apply
 * installs it (it cannot fail). */
adem_status bp_ckpt_save(const adem_broadphase *bp, const adem_store *s,
                         adem_contact_model *const *table, int32_t nmat, int32_t capmat,
                         ck_set *out);
adem_status bp_ckpt_check(const ck_set *in, size_t ns, adem_contact_model *const *table,
                          int32_t nmat, int32_t capmat);
adem_status bp_ckpt_reserve(adem_broadphase *bp, adem_store *s, const ck_set *in);
void bp_ckpt_apply(adem_broadphase *bp, adem_store *s, const ck_set *in,
                   adem_contact_model *const *table, int32_t nmat, int32_t capmat);

#endif
