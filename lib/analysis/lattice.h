/* Closed-form moduli of the mastic's contact lattices (private to lib/analysis): the factor
 * between a lattice's modulus and k_n / d for contacts k_n, k_s = b k_n between balls of
 * diameter d, every bond straining affinely with the lattice.
 * - the hexagonal monolayer (the plane section), in-plane modulus per unit length:
 *   E_2D / k_n = 2 sqrt(3) (1 + b) / (3 + b) (checked against the DEM by
 *   test_hex_lattice_modulus);
 * - the unbounded FCC lattice (3-D), Young's modulus along a cube axis:
 *   E d / k_n = 2 sqrt(2) (1 + 3b) / (3 + b) (checked on the lattice by test_fcc_bulk_modulus;
 *   0.564 = its inverse at b = 1 / 2.7). */
#ifndef ADEM_ANALYSIS_LATTICE_H
#define ADEM_ANALYSIS_LATTICE_H

#include <math.h>

static inline double adem_hex_modulus_factor(double b)
{
    return 2.0 * sqrt(3.0) * (1.0 + b) / (3.0 + b);
}

static inline double adem_fcc_modulus_factor(double b)
{
    return 2.0 * sqrt(2.0) * (1.0 + 3.0 * b) / (3.0 + b);
}

#endif
