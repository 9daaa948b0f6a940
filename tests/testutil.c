#include "testutil.h"

#include <string.h>

int adem_test_contains(const char *hay, const char *needle)
{
    return hay && needle && strstr(hay, needle) != NULL;
}
