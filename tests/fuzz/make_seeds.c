/* Writes the seed corpora of the fuzz targets under DIR (tests/fuzz/README.md):
 *   DIR/csv/             creep CSV files (2 bytes of reader settings, then the file)
 *   DIR/specimen/        a box with mastic, an axis-aligned section and a plane section
 *   DIR/checkpoint/      a checkpoint of the fuzz world (fuzz_common.c)
 *   DIR/specimen_edit/   edit scripts for the structure-aware specimen target
 *   DIR/checkpoint_edit/ edit scripts for the structure-aware checkpoint target
 *   make_seeds DIR */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_common.h"

static void put(const char *dir, const char *sub, const char *name, const void *data, size_t n)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, sub);
    mkdir(p, 0755);
    snprintf(p, sizeof p, "%s/%s/%s", dir, sub, name);
    fz_write_file(p, data, n);
}

static void csv(const char *dir, const char *name, unsigned char b0, unsigned char b1,
                const char *text, size_t n)
{
    unsigned char buf[4096];
    buf[0] = b0, buf[1] = b1;
    memcpy(buf + 2, text, n);
    put(dir, "csv", name, buf, n + 2);
}
#define CSV(name, b0, b1, lit) csv(dir, name, b0, b1, lit, sizeof lit - 1)

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: make_seeds DIR\n");
        return 2;
    }
    const char *dir = argv[1];
    mkdir(dir, 0755);
    /* b0: delimiter (% 5: detect , ; blank tab), bit 3 deformation in mm, (b0 >> 5) % 3 unit;
     * b1: column order (% 6), bit 4 a stress column */
    CSV("plain.csv", 0, 0, "0,0\n1,1e-3\n2.5,2.5e-3\n");
    CSV("header.csv", 1, 0x10, "time,strain,stress\n# comment\n0,0,0\n1,1e-3,7e4\n2,2e-3,7e4\n");
    CSV("semicolon.csv", 2, 0x10 | 2, "t;s;e\n0;0;0\n0.5;7e4;1e-4 # note\n1;7e4;2e-4\n");
    CSV("blanks.csv", 3, 0, "  t   e\n\n0   0\n1\t1e-3\n  2  2e-3  \n");
    CSV("mm.csv", 8 | (2 << 5), 0x10, "0,0,0\n1,0.15,0.07\n2,0.3,0.07\n");
    CSV("bom.csv", 0, 0, "\xEF\xBB\xBFtime,strain\n0,0\n1,1e-3\n");
    CSV("crlf.csv", 1, 1, "strain,time\r\n0,0\r\n1e-3,1\r\n");
    CSV("tab.csv", 4, 0x10 | 5, "7e4\t1e-3\t1\n7e4\t2e-3\t2\n");
    {
        char big[3000];
        size_t n = 0;
        n += (size_t)snprintf(big + n, sizeof big - n, "t,strain\n");
        for (int i = 0; i < 100; ++i)
            n += (size_t)snprintf(big + n, sizeof big - n, "%g,%g\n", 0.1 * i, 1e-4 * i);
        csv(dir, "long.csv", 1, 0, big, n);
    }
    /* the HDF5 files themselves */
    char p[512];
    snprintf(p, sizeof p, "%s/specimen", dir);
    mkdir(p, 0755);
    const char *names[3] = {"box.h5", "section.h5", "plane.h5"};
    for (int k = 0; k < 3; ++k) {
        snprintf(p, sizeof p, "%s/specimen/%s", dir, names[k]);
        fz_make_specimen(p, k);
    }
    snprintf(p, sizeof p, "%s/checkpoint", dir);
    mkdir(p, 0755);
    snprintf(p, sizeof p, "%s/checkpoint/world.h5", dir);
    fz_make_checkpoint(p);
    /* edit scripts: none (the good file), and one edit of each kind on the first objects */
    for (int kind = 0; kind < 3; ++kind) {
        unsigned char s0[1] = {(unsigned char)kind};
        char nm[32];
        snprintf(nm, sizeof nm, "none%d", kind);
        put(dir, "specimen_edit", nm, s0, 1);
        for (int op = 0; op < 14; ++op) {
            unsigned char s[12] = {(unsigned char)kind, (unsigned char)op, (unsigned char)(3 * op + 1), 4, 2, 1, 0, 7, 9, 3, 5, 11};
            snprintf(nm, sizeof nm, "op%d_%d", kind, op);
            put(dir, "specimen_edit", nm, s, sizeof s);
        }
    }
    for (int op = 0; op < 14; ++op) {
        unsigned char s[11] = {(unsigned char)op, (unsigned char)(5 * op + 2), 4, 2, 1, 0, 7, 9, 3, 5, 11};
        char nm[32];
        snprintf(nm, sizeof nm, "op%d", op);
        put(dir, "checkpoint_edit", nm, s, sizeof s);
    }
    put(dir, "checkpoint_edit", "none", "", 0);
    return 0;
}
