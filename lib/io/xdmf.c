/* XDMF text for the library's HDF5 writers (xdmf.h). */
#include "io/xdmf.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "io/atomic.h"

void io_text_printf(io_text *b, const char *fmt, ...)
{
    if (b->bad) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = b->cap - b->n;
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? room : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->bad = 1;
            return;
        }
        if (b->s && (size_t)k < room) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = 2 * b->cap + (size_t)k + 4096;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->bad = 1;
            return;
        }
        b->s = s, b->cap = cap;
    }
}

static void xml_escaped(io_text *b, const char *t)
{
    for (; *t; ++t) {
        switch (*t) {
        case '&':
            io_text_printf(b, "&amp;");
            break;
        case '<':
            io_text_printf(b, "&lt;");
            break;
        case '>':
            io_text_printf(b, "&gt;");
            break;
        case '"':
            io_text_printf(b, "&quot;");
            break;
        default:
            io_text_printf(b, "%c", *t);
        }
    }
}

void io_xdmf_item(const io_xdmf *x, const char *ds, io_dtype t, size_t rows, size_t cols)
{
    io_text *b = x->b;
    io_text_printf(b, "<DataItem Dimensions=\"%zu", rows);
    if (cols) io_text_printf(b, " %zu", cols);
    io_text_printf(b, "\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">",
                   t == IO_F64 ? "Float" : "Int", t == IO_I32 ? 4 : 8);
    xml_escaped(b, x->file);
    io_text_printf(b, ":/%s/%s</DataItem>", x->grp, ds);
}

void io_xdmf_attr(const io_xdmf *x, const char *name, const char *type, const char *center,
                  const char *ds, io_dtype t, size_t rows, size_t cols)
{
    io_text_printf(x->b,
                   "          <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"%s\">\n"
                   "            ",
                   name, type, center);
    io_xdmf_item(x, ds, t, rows, cols);
    io_text_printf(x->b, "\n          </Attribute>\n");
}

void io_xdmf_grid_head(const io_xdmf *x, const char *name, const char *topo, size_t n, int nodes,
                       const char *conn, size_t cols, const char *points, size_t np)
{
    io_text_printf(x->b,
                   "        <Grid Name=\"%s\" GridType=\"Uniform\">\n"
                   "          <Topology TopologyType=\"%s\" NumberOfElements=\"%zu\" "
                   "NodesPerElement=\"%d\">\n            ",
                   name, topo, n, nodes);
    io_xdmf_item(x, conn, IO_I64, n, cols);
    io_text_printf(x->b, "\n          </Topology>\n"
                         "          <Geometry GeometryType=\"XYZ\">\n            ");
    io_xdmf_item(x, points, IO_F64, np, 3);
    io_text_printf(x->b, "\n          </Geometry>\n");
}

adem_status io_xdmf_save(const char *path, const char *collection, const io_text *grids,
                         const char *fn)
{
    if (grids->bad) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for the XDMF", fn);
    io_text head = {0};
    io_text_printf(&head,
                   "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
                   "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
                   "  <Domain>\n"
                   "    <Grid Name=\"asphaltdem\" GridType=\"Collection\" "
                   "CollectionType=\"%s\">\n",
                   collection);
    static const char tail[] = "    </Grid>\n  </Domain>\n</Xdmf>\n";
    if (head.bad) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for the XDMF", fn);
    io_atomic a;
    adem_status st = io_atomic_begin(&a, path, fn);
    if (st) {
        free(head.s);
        return st;
    }
    FILE *f = fopen(a.tmp, "wb");
    int bad = !f;
    if (f) {
        bad = fwrite(head.s, 1, head.n, f) != head.n ||
              (grids->n && fwrite(grids->s, 1, grids->n, f) != grids->n) ||
              fwrite(tail, 1, sizeof tail - 1, f) != sizeof tail - 1;
        if (fclose(f) != 0) bad = 1;
    }
    free(head.s);
    if (bad) {
        st = adem_fail(ADEM_ERR_IO, "%s: cannot write '%s'", fn, a.tmp);
        io_atomic_abort(&a);
        return st;
    }
    return io_atomic_commit(&a, fn);
}

char *io_path_with(const char *path, const char *ext)
{
    size_t n = strlen(path);
    if (n > 3 && !strcmp(path + n - 3, ".h5")) n -= 3;
    char *p = malloc(n + strlen(ext) + 1);
    if (!p) return NULL;
    memcpy(p, path, n);
    strcpy(p + n, ext);
    return p;
}

const char *io_base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}
