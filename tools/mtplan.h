/* SPDX-License-Identifier: BSD-3-Clause */
/* Planners in threads: K planners (K buffers, one map loaded in each) in K threads,
 * each running a list of plans at the same time as the others, and a fingerprint of
 * every result to compare with the same plans run one at a time. Used by
 * tests/test_threads.c and tools/bench_threads.c (host only: POSIX threads). */
#ifndef SKERRY_TOOLS_MTPLAN_H
#define SKERRY_TOOLS_MTPLAN_H
#include "skerry.h"

typedef struct mt_case {
    skerry_pose start, goal;
} mt_case;

/* What one plan returned: status, the FNV-1a 64 hash of every byte of the trajectory
   samples, of the warm start and of the info numbers that do not measure time. */
typedef struct mt_result {
    skerry_status status;
    int n_trajectory, iterations, verified;
    double energy_J;
    unsigned long long traj_hash, warm_hash, info_hash;
    double total_ms;
    int outside;       /* 1: the trajectory leaves the vessel's bounds or does not start
                          at the requested start state (trajcheck.h) */
} mt_result;

/* The fingerprint of one plan's outputs. */
void mt_fingerprint(skerry_status st, const skerry_result *r, const skerry_info *in,
                    mt_result *o);

/* 1 if a and b are the same bits (times excluded). */
int mt_same(const mt_result *a, const mt_result *b);

/* Random start/goal pairs in water on the map, both kept clear by clearance_m plus
   margin_m, straight distance in [dmin_m, dmax_m]; deterministic for a seed. Returns
   the number found (<= n; fewer when 100000 draws are not enough). */
int mt_random_cases(const skerry_map_desc *map, double clearance_m, double margin_m,
                    double dmin_m, double dmax_m, unsigned seed, mt_case *out, int n);

/* Runs nthreads planners in nthreads threads; thread t plans per_thread cases,
   case index (t * per_thread + j) % ncases for its j-th plan, after all threads have
   loaded their maps (a barrier, so the plans overlap). out has nthreads * per_thread
   entries, thread-major. lim: the limits of every planner (NULL: defaults). Returns 0,
   or -1 (message in err) when a thread or a planner could not be set up. */
int mt_run(const skerry_map_desc *map, const skerry_limits *lim, const skerry_settings *s,
           const mt_case *cases, int ncases, int nthreads, int per_thread,
           mt_result *out, char *err, size_t errcap);

/* Plans every case once, one at a time, on one planner: the reference. */
int mt_serial(const skerry_map_desc *map, const skerry_limits *lim,
              const skerry_settings *s, const mt_case *cases, int ncases,
              mt_result *out, char *err, size_t errcap);

#endif
