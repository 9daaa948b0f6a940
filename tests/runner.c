/* One runner for every Check suite: `adem-tests NAME...` runs the named suites,
 * `adem-tests` runs them all, `adem-tests --list` lists them. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "suites.h"

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--list") == 0) {
        for (const adem_suite_entry *e = adem_suites; e->name; ++e) puts(e->name);
        return 0;
    }
    SRunner *sr = NULL;
    int matched = 0;
    for (const adem_suite_entry *e = adem_suites; e->name; ++e) {
        int want = argc <= 1;
        for (int a = 1; a < argc; ++a) want |= strcmp(argv[a], e->name) == 0;
        if (!want) continue;
        ++matched;
        if (!sr) sr = srunner_create(e->make());
        else srunner_add_suite(sr, e->make());
    }
    if (!matched) {
        fprintf(stderr, "adem-tests: no suite named '%s' (try --list)\n", argc > 1 ? argv[1] : "");
        return 2;
    }
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
