# SPDX-License-Identifier: BSD-3-Clause
# Worst-case stack depth from GCC's -fcallgraph-info=su files (VCG text).
# Usage: awk -f ports/stackdepth.awk build/cortex-m/**/*.ci [ROOT=func]
# depth(f) = own frame of f + max depth of its callees, computed by relaxation over
# the (acyclic) call graph; a graph that does not settle means recursion and is
# reported. Indirect calls (function pointers) are counted and listed: their
# callees' depth must be added by hand (the stage plug-ins of skerry_stage.h).
/^node:/ {
    t = $0; sub(/.*title: "/, "", t); sub(/".*/, "", t)
    if (match($0, /[0-9]+ bytes/)) { s = substr($0, RSTART, RLENGTH); sub(/ bytes/, "", s); size[t] = s + 0 }
    else if (!(t in size)) size[t] = 0
    name[t] = 1
}
/^edge:/ {
    s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
    d = $0; sub(/.*targetname: "/, "", d); sub(/".*/, "", d)
    key = s SUBSEP d
    if (!(key in seen)) { seen[key] = 1; ne++; es[ne] = s; ed[ne] = d }
    if (d == "__indirect_call") indirect[s] = 1
}
END {
    for (t in name) depth[t] = size[t]
    changed = 1
    for (it = 0; changed && it < 10000; it++) {
        changed = 0
        for (i = 1; i <= ne; i++) {
            v = size[es[i]] + depth[ed[i]]
            if (v > depth[es[i]]) { depth[es[i]] = v; changed = 1 }
        }
    }
    if (changed) { print "stackdepth: call graph did not settle (recursion?)"; exit 1 }
    root = (ROOT != "" ? ROOT : "main")
    best = root
    if (!(root in depth)) { for (t in depth) if (depth[t] > depth[best] || !(best in depth)) best = t }
    printf "worst stack depth from %s: %d bytes\n", best, depth[best]
    # the chain
    cur = best; chain = cur
    for (k = 0; k < 200; k++) {
        nxt = ""; nv = -1
        for (i = 1; i <= ne; i++) if (es[i] == cur && depth[ed[i]] > nv) { nv = depth[ed[i]]; nxt = ed[i] }
        if (nxt == "" || nv <= 0) break
        chain = chain " > " nxt " (" size[nxt] ")"; cur = nxt
    }
    print "deepest chain: " chain
    n = 0; for (t in indirect) n++
    printf "functions making indirect calls (not followed): %d\n", n
}
