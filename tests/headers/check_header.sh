#!/bin/sh
# Compiles one public header alone, as a user's translation unit would include it (twice, to
# check the include guard), with -std=c11 -pedantic -Werror.
#   check_header.sh SRC_INCLUDE BUILD_INCLUDE HEADER CC [CC_ARGS...]
# and checks that every header of SRC_INCLUDE/asphaltdem is in the meson list:
#   check_header.sh --listed SRC_INCLUDE HEADER...
# or writes the public functions (every ADEM_API declaration) of those headers as C string
# literals, one per line with the header's name, for the table-driven bad-input test:
#   check_header.sh --functions SRC_INCLUDE OUT_FILE
set -eu
if [ "$1" = "--functions" ]; then
    dir=$2/asphaltdem
    out=$3
    : >"$out.tmp"
    for f in "$dir"/*.h; do
        mod=$(basename "$f" .h)
        grep -h '^ADEM_API' "$f" | grep -o 'adem_[a-z0-9_]*(' | tr -d '(' |
            while read -r fn; do printf '{"%s", "%s"},\n' "$fn" "$mod"; done >>"$out.tmp"
    done
    mv "$out.tmp" "$out"
    exit 0
fi
if [ "$1" = "--listed" ]; then
    dir=$2/asphaltdem
    shift 2
    status=0
    for f in "$dir"/*.h; do
        name=$(basename "$f")
        found=0
        for h in "$@"; do [ "$h" = "$name" ] && found=1; done
        if [ $found = 0 ]; then
            echo "include/asphaltdem/$name is not in public_headers" \
                "(include/asphaltdem/meson.build)"
            status=1
        fi
    done
    exit $status
fi
src=$1
bld=$2
hdr=$3
shift 3
printf '#include <asphaltdem/%s>\n#include <asphaltdem/%s>\n' "$hdr" "$hdr" |
    "$@" -std=c11 -pedantic -Werror -Wall -Wextra -fsyntax-only -I"$src" -I"$bld" -x c -
echo "asphaltdem/$hdr compiles alone with -std=c11 -pedantic -Werror"
