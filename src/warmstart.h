/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 2b: the warm-start trajectory for the step-3 optimiser.
 *
 * Geometry: the refined polyline with a circle arc at every interior corner. The arc
 * radius starts at radius_max_m (default: the cruise speed over the vessel's yaw-rate
 * limit, R = U / r_max, the tightest turn the vessel can hold at that speed) and is
 * shrunk to fit both legs (tangent length <= half of an interior leg, <= the whole of
 * the first/last leg), then halved (up to 24 times, then the corner is left sharp,
 * i.e. radius 0) until every chord of the arc keeps clearance_m + its sagitta from all
 * map edges, so every point of the arc keeps clearance_m; after a halving, 6 bisection
 * steps between the clear radius and the one twice as large give the largest clear
 * radius within 1/64 (a tighter arc than needed would have to be driven slower). The
 * straight pieces are pieces of the (clear) polyline. A sharp corner becomes a "turn
 * piece" of length 0: the vessel stops there and turns on the spot (see timing).
 * Parametrised by arc length s in [0, L].
 *
 * Timing (boundary conditions: nu(0) given, nu(t_max) = 0):
 *   ramps = 1 (default): a speed profile u(s) that respects the vessel's limits by
 *     construction. Every piece gets a speed limit u_lim and an acceleration a and
 *     deceleration d (sk_ws_piece) such that the steady state at (u, kappa u) and the
 *     ramp inputs (steady + M [+-a, 0, kappa (+-a)]) stay within SK_WS_BOUND_FRAC of
 *     every state and input bound for every speed in [0, u_lim] (checked at 5 speeds):
 *     lines: u_lim = the fastest speed at which the vessel can still accelerate at
 *     a = accel_frac X_max / m11 (d = accel_frac |X_min| / m11; with X_min = 0 the
 *     vessel cannot brake by thrust and d uses |X_max| instead, the ramp-down inputs
 *     then fall below X_min and are counted in input_violations); arcs: u_lim <=
 *     SK_WS_BOUND_FRAC r_max / |kappa|, so an arc tighter than U / r_max (shrunk for
 *     clearance) is driven slower, and a, d halved until the yaw inertia kappa a m33
 *     fits the moment limit; turn pieces: u = 0, |r| = SK_WS_BOUND_FRAC r_max (halved
 *     until the steady moment fits) for |beta| / |r| seconds. The profile is the
 *     largest u(s) <= min(U, u_lim) that starts at u0_mps (braking at the line d if u0
 *     exceeds the limit), ends at rest and changes speed at most at each piece's a / d
 *     (forward and backward passes over the piece ends; u^2 is piecewise linear in s,
 *     so the time is piecewise constant-acceleration, stored as sk_ws_seg). The cruise
 *     speed U (the only free number) is found by a bracketing search (false position,
 *     Illinois; u_bisect: bisection) so that the profile takes
 *     t_max (the remaining ~1e-13 relative mismatch is absorbed by a time scale).
 *     The driving time slowed at tight arcs is made up by cruising faster elsewhere,
 *     at most at the line limit (Telemetron: about 6.6 m/s). If even that is too slow
 *     for t_max (a t_max set too short), U = the line limit and the whole profile is
 *     sped up by the factor needed (time scale > 1): limits_met = 0 and the bounds may
 *     be exceeded (counted in input_violations, not clamped).
 *     t_acc_s / t_dec_s report the time of the first / last constant-acceleration run.
 *   ramps = 0: constant speed U = L / t_max from t = 0 to t_max, no limits (nu(0) and
 *     nu(t_max) are not met: the NLP's bounds fix them; turn pieces take no time, the
 *     heading jumps).
 * States along the path: heading psi = tangent direction (continuous, unwrapped, on
 * the 2 pi branch nearest psi0_rad), r = kappa * u (kappa = +-1/R on arcs, 0 on legs;
 * positive = clockwise seen from above = to starboard, NED; on a turn piece u = 0 and
 * psi turns at the piece's rate), v and inputs (X, N) from
 * the steady-state inverse sk_vessel_steady_inputs(u, r); inside a ramp the inertial
 * term M [du/dt, 0, kappa du/dt] is added to (X, N) (the sway and Y components are
 * left to the model). On steady pieces nu_dot(x, XN) = 0 up to the Newton tolerance.
 * Note: psi is kept on the tangent although the steady sway v makes the course differ
 * from the heading on arcs (Telemetron at 5 m/s and r_max: |v| about 1.5 m/s, some 17
 * degrees): positions follow the path exactly, eta_dot = R(psi) nu holds only on legs.
 * Start and goal (psi0_set = 2): the grid's node 0 is the start state exactly
 * (path[0], psi0_rad as given, u0, v0, r0), and the pieces open with a manoeuvre the
 * vessel can fly from it onto the route (lead_kind): from rest or below
 * SK_WS_SLOW_MPS, brake straight ahead (u0^2 / 2d, d the line deceleration, a few
 * cm) and turn on the spot to the first leg; underway, an arc of radius R (the
 * smallest of 1.02 u0 / r_max * 1.25^k whose steady state at u0 keeps the limits)
 * turning to starboard or port from psi0 until tangent to the line to path[1], that
 * line replacing the first leg (the shorter of the two clear ones); if neither
 * keeps the clearance, braking to rest straight ahead, then a turn on the spot
 * towards path[1] (or back to path[0] when that leg is not clear). When even the
 * braking line does not keep clearance: SKERRY_E_START with the distance to the
 * clearance band ahead, the time to reach it and the stopping distance. Goal:
 * goal_psi_set adds a turn on the spot at the goal to the branch of goal_psi_rad
 * nearest the arrival heading (headings are angles: 450, -270 and 90 deg are one
 * goal); u_end_mps > 0 ends the profile at that speed, and with a goal heading
 * inserts a straight approach of max(50 m, 4 R(u_end)) along it before the goal.
 * Cost: F = K_e (|X u| + |N r|) + K_t (1 - exp(-r^2 / (2 sigma_r^2))) at the nodes,
 * accumulated by improved Euler (Heun, i.e. the trapezoid rule on node values):
 * J_{k+1} = J_k + h/2 (F_k + F_{k+1}).
 * Grid: N intervals, node k at t_k = k t_max / N (the step-3 shooting grid); use
 * sk_warmstart_sample for any other time (e.g. RK4 substep points).
 * Memory: all arrays in the arena. Nothing is printed.
 * Determinism: unlike sk_refine, this uses libm (sin, cos, tan, acos, atan2, exp), and
 * some of it decides things: acos gives the chord count of an arc, sin/cos its chord
 * ends, and the clearance check of those chords decides whether a radius is halved.
 * Bit-identical results therefore need the same libm: glibc 2.36 on x86-64 and on
 * aarch64 agree (docs/benchmarks.md, "Code notes"), but C does not require correctly rounded
 * transcendentals, and other libms (newlib on a Cortex-M, musl) or glibc's FMA and
 * non-FMA variants may differ in the last bit, which can flip a borderline arc
 * clearance check. */
#ifndef SK_WARMSTART_H
#define SK_WARMSTART_H
#include "edge_index.h"
#include "skerry_stage.h"

/* fraction of every state and input bound the speed profile (ramps = 1) keeps to */
#define SK_WS_BOUND_FRAC 0.99

typedef struct sk_ws_params {
    const skerry_vessel_params *vessel;  /* required (sk_vessel_prepare'd) */
    double clearance_m;     /* clearance the arcs must keep (>= 0) */
    double t_max_s;         /* > 0: fixed final time; <= 0: L / u_nom_mps */
    double u_nom_mps;       /* nominal speed (default 5) */
    int N;                  /* shooting intervals; <= 0: round(t_max / dt_nom_s), >= 1 */
    double dt_nom_s;        /* default interval length for N <= 0 (5 s) */
    double radius_max_m;    /* <= 0 (default): U / vessel r_max */
    double K_e, K_t_W, sigma_r_rad;      /* cost weights (1, 5000 W, 1.5 deg/s) */
    int ramps;              /* 1 (default) speed ramps at both ends; 0 constant speed */
    double accel_frac;      /* fraction of the thrust limits for the ramps (0.5) */
    double u0_mps;          /* start surge speed (default 0: at rest) */
    int psi0_set;           /* 1: unwrap the heading on the branch nearest psi0_rad;
                               2: psi0_rad IS the start heading: the warm start opens
                               with a manoeuvre from (psi0, u0) onto the route */
    double psi0_rad;
    double chord_sag_m;     /* sagitta bound of the arc chords checked (0.02 m) */
    int reference;          /* 1: reference mode (tests): no memo of piece limits and
                               steady states, everything solved afresh (same output) */
    int u_bisect;           /* 1: the cruise speed U by plain bisection over [0, u_line]
                               (reference of the root finder, tests); 0 (default):
                               false position (Illinois) to the same bracket width,
                               U may differ in the last bits */
    /* the start and goal states (see "Start and goal" above) */
    double v0_mps, r0_radps;  /* start sway and yaw rate (node 0 of the grid; 0) */
    int goal_psi_set;       /* 1: end at rest turned to goal_psi_rad (any 2 pi branch),
                               or, with u_end_mps > 0, arrive along it */
    double goal_psi_rad;
    double u_end_mps;       /* arrival surge speed at the goal (default 0: at rest) */
} sk_ws_params;

void sk_ws_params_default(sk_ws_params *p, const skerry_vessel_params *vessel,
                          double clearance_m);

/* One geometric piece: a line (kappa = 0) or a circle arc. */
typedef struct sk_ws_piece {
    double s0_m;        /* arc length at the piece start */
    double len_m;       /* length (may be 0 at a sharp corner) */
    double kappa;       /* signed curvature, 1/m (0: line) */
    sk_vec2 p0;         /* start point */
    double psi0_rad;    /* heading at the start (unwrapped) */
    double turn_rad;    /* turn piece (len 0, kappa 0, a sharp corner): heading change */
    double r_turn_radps;/* turn piece: signed yaw rate of the turn on the spot */
    double u_lim_mps;   /* speed limit on the piece (ramps = 1; 0 on a turn piece) */
    double a_mps2, d_mps2;  /* acceleration / deceleration allowed on the piece */
} sk_ws_piece;

/* One constant-acceleration (or dwell) run of the speed profile, in profile time. */
typedef struct sk_ws_seg {
    double t0_s, dur_s; /* start and duration (profile time, see tscale) */
    double s0_m;        /* arc length at the start */
    double u0_mps;      /* speed at the start */
    double a_mps2;      /* constant acceleration */
    int piece;          /* the piece it runs on (a dwell: the turn piece) */
} sk_ws_seg;

typedef struct sk_warmstart {
    /* geometry */
    int npieces; sk_ws_piece *piece;
    double L_m;             /* total length */
    int n_arcs;             /* corners with an arc */
    int n_shrunk;           /* arcs whose radius was reduced for clearance */
    int n_sharp;            /* corners left sharp (radius 0: a turn piece there) */
    double radius_max_m;    /* radius used before shrinking */
    /* timing */
    double t_max_s, U_mps, u0_mps, t_acc_s, t_dec_s;
    int ramps;
    int nseg; sk_ws_seg *seg;   /* the speed profile, in order of time */
    double tscale;          /* profile time = tscale * t (1 up to ~1e-13 unless limits_met
                               = 0) */
    double u_line_mps;      /* speed limit of the lines (ramps = 1) */
    int n_slowed;           /* arcs and turns whose speed limit is below U */
    int limits_met;         /* 1: the profile fits t_max within the limits (ramps = 1) */
    /* the grid */
    int N;                  /* intervals; nodes 0..N */
    double *t;              /* N+1 node times, s */
    double *x;              /* (N+1)*6: [north_m, east_m, psi_rad, u_mps, v_mps, r_radps] */
    double *XN;             /* (N+1)*2: [X_N, N_Nm] at the nodes; the NLP's piecewise-
                               constant input of interval k is row k (k < N) */
    double *J;              /* N+1: accumulated cost (Heun), J[0] = 0 */
    double cost;            /* J[N] */
    int input_violations;   /* nodes whose states or inputs exceed the vessel limits
                               (not clamped): u > u_max, |v| > v_max, |r| > r_max, X or N
                               outside their range */
    int steady_failures;    /* nodes where the steady-state inverse did not converge */
    /* copies for sk_warmstart_sample */
    const skerry_vessel_params *vessel;
    double K_e, K_t_W, sigma_r_rad;
    long memo_hits;         /* piece limits and steady states taken from the build's
                               memo (0 in reference mode) */
    int u_profiles;         /* speed profiles evaluated by the cruise speed searches */
    /* the start manoeuvre and the goal state */
    int lead_kind;          /* SK_WS_LEAD_*: how the warm start leaves the start state */
    int lead_pieces;        /* pieces 0..lead_pieces-1 are the start manoeuvre */
    double lead_len_m;      /* its length (arc or braking line), m */
    double lead_radius_m;   /* its arc radius (SK_WS_LEAD_ARC), m */
    double psi_start_rad;   /* heading at t = 0 (psi0_rad when psi0_set = 2) */
    double psi_end_rad;     /* heading at t_max, unwrapped (the goal heading's branch
                               when goal_psi_set) */
    double u_end_mps;       /* surge speed at t_max */
    double t_min_s;         /* the profile's duration at the fastest cruise speed the
                               limits allow: the shortest t_max the warm start can fly
                               within the limits (limits_met = 0 when t_max < t_min_s) */
    int t_max_raised;       /* 1: t_max = L / u_nom was too short and was raised to
                               SK_WS_TMIN_MARGIN t_min_s */
    char reason[256];       /* SKERRY_E_START / SKERRY_E_GOAL: why, in words and numbers */
} sk_warmstart;

/* lead_kind */
#define SK_WS_LEAD_NONE 0   /* heading free (psi0_set 0/1) or already along the route */
#define SK_WS_LEAD_TURN 1   /* at rest (or braked to rest): a turn on the spot */
#define SK_WS_LEAD_ARC 2    /* underway: an arc within the yaw-rate limit onto the route */
#define SK_WS_LEAD_BRAKE 3  /* underway: brake to rest straight ahead, turn on the spot */

/* underway below this surge speed counts as "slow": brake (a few cm) and turn on
   the spot instead of an arc of a metre or two */
#define SK_WS_SLOW_MPS 0.5
/* t_max derived from u_nom below the shortest feasible one is raised to this
   multiple of it */
#define SK_WS_TMIN_MARGIN 1.1

/* Builds the warm start from the refined path path[0..n-1] (n >= 2, clear with
   clearance_m, e.g. from sk_refine). Returns SKERRY_OK, SKERRY_E_ARG (NULL, n < 2,
   non-finite values, zero-length path, bad parameters, a vessel without yaw-rate
   limit when radius_max_m <= 0), SKERRY_E_START (psi0_set = 2: no manoeuvre from the
   start state keeps the clearance; out->reason says why), SKERRY_E_GOAL (an arrival
   speed along a goal heading whose straight approach does not keep the clearance;
   out->reason), or SKERRY_E_NOMEM. */
skerry_status sk_warmstart_build(const sk_vec2 *path, int n, sk_edge_index *ix,
                                 const sk_ws_params *prm, sk_arena *a, sk_warmstart *out);

/* Point, heading and curvature at arc length s (clamped to [0, L]). */
void sk_warmstart_at_s(const sk_warmstart *ws, double s_m, sk_vec2 *p, double *psi_rad,
                       double *kappa);
/* Arc length travelled at time t (clamped to [0, t_max]) and the surge speed and its
   rate there (u = 0 during a turn on the spot). */
double sk_warmstart_s_of_t(const sk_warmstart *ws, double t_s, double *u_mps,
                           double *udot_mps2);
/* State and inputs at any time t in [0, t_max] (clamped), as on the grid. Returns 0,
   or -1 when the steady-state inverse failed there (values still filled). */
int sk_warmstart_sample(const sk_warmstart *ws, double t_s, double x[6], double XN[2]);
/* The running cost F at a state and inputs, with the warm start's weights. */
double sk_warmstart_F(const sk_warmstart *ws, const double x[6], const double XN[2]);

#endif
