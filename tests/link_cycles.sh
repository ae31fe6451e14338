#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# No link cycle among the library's objects: object A depends on B when A uses a
# symbol B defines; the dependency graph must be acyclic (tsort reports a loop).
# usage: tests/link_cycles.sh OBJ...
[ $# -gt 0 ] || { echo "usage: $0 OBJ..." >&2; exit 2; }
tmp=${TMPDIR:-/tmp}/link_cycles.$$
trap 'rm -f "$tmp".*' EXIT
for o in "$@"; do
  nm -g --defined-only "$o" | awk -v o="$o" 'NF >= 3 { print "D", o, $3 }'
  nm -u "$o" | awk -v o="$o" '{ print "U", o, $NF }'
done > "$tmp.sym"
# pairs "user definer" for every undefined symbol another object defines
awk '$1 == "D" { def[$3] = $2 } $1 == "U" { use[++n] = $2 " " $3 }
     END { for (i = 1; i <= n; i++) { split(use[i], f, " ");
             if ((f[2] in def) && def[f[2]] != f[1]) print f[1], def[f[2]] } }' "$tmp.sym" |
  sort -u > "$tmp.pairs"
if ! tsort "$tmp.pairs" > /dev/null 2> "$tmp.err"; then
  echo "link cycle among the objects:" >&2
  grep -v 'input contains a loop' "$tmp.err" | sed 's/^tsort: /  /' >&2
  exit 1
fi
echo "link-cycle check: $# objects, $(wc -l < "$tmp.pairs") dependencies, no cycle"
