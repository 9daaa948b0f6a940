/* XDMF (version 3) text beside an HDF5 file, for the library's writers that ParaView opens
 * (lib/io snapshots, lib/specimen files): a growing text buffer, the XML of datasets,
 * attributes and grids, and the crash-safe replacement of the .xdmf file. */
#ifndef ADEM_IO_XDMF_H
#define ADEM_IO_XDMF_H

#include <stddef.h>

#include "core/core.h"

/* A growing text; `bad` once out of memory (the text is then lost). */
typedef struct io_text {
    char *s;
    size_t n, cap;
    int bad;
} io_text;

void io_text_printf(io_text *b, const char *fmt, ...) ADEM_PRINTF(2, 3);

/* The element types of the datasets an XDMF item refers to. */
typedef enum io_dtype { IO_F64, IO_I64, IO_I32 } io_dtype;

/* Where the items of a grid are: the HDF5 file's name as the XDMF refers to it (beside the
 * XDMF) and the group of its datasets. */
typedef struct io_xdmf {
    io_text *b;
    const char *file, *grp;
} io_xdmf;

/* <DataItem> of dataset grp/ds of rows x cols (cols 0: 1-D). */
void io_xdmf_item(const io_xdmf *x, const char *ds, io_dtype t, size_t rows, size_t cols);

/* <Attribute> `name` (type Scalar, Vector, Matrix; center Node or Cell) of dataset grp/ds. */
void io_xdmf_attr(const io_xdmf *x, const char *name, const char *type, const char *center,
                  const char *ds, io_dtype t, size_t rows, size_t cols);

/* The head of a uniform grid `name`: its topology of n elements of `nodes` nodes each,
 * connected by the int64 dataset `conn` (cols columns, 0: 1-D), and its points, the (np, 3)
 * float64 dataset `points`. The caller adds attributes and closes it with "</Grid>". */
void io_xdmf_grid_head(const io_xdmf *x, const char *name, const char *topo, size_t n, int nodes,
                       const char *conn, size_t cols, const char *points, size_t np);

/* Replaces the file at `path` (crash-safe, io/atomic.h) by an XDMF document of one
 * collection `collection` (Temporal or Spatial) holding `grids`. `fn` names the public
 * function in messages. */
adem_status io_xdmf_save(const char *path, const char *collection, const io_text *grids,
                         const char *fn);

/* path with its ".h5" ending replaced by `ext` (or `ext` appended); allocated, NULL when out
 * of memory. */
char *io_path_with(const char *path, const char *ext);

/* The part of path after its last '/'. */
const char *io_base_name(const char *path);

#endif
