/* The fleet search's inner loop in C (app/solve/fleet_search.py builds its input and reads its answers).
 *
 * The Python search checked every insertion in Python and made about 130 ruin-and-recreate steps in 2 s on
 * 200 generated VROOM tasks with breaks; this loop makes tens of thousands in the same time, and adds the
 * local-search moves VROOM has (relocating chains, swapping tasks, 2-opt*, cross-exchange, SWAP*, and
 * intra-route Or-opt and 2-opt). The routes' rules are the verifier's (app/problem/timeline.py): a vehicle
 * leaves at its shift's start; a stop's service begins at arrival or at the start of its first window still
 * open; breaks are placed by the same dynamic programme as place_breaks (each break as early as its windows
 * allow, on some leg, the earliest time per (stop, breaks taken) kept); a route's deliveries are aboard at
 * its start; a shipment's pickup comes before its delivery on one vehicle; max_tasks counts stops; travel
 * and distance limits and skills hold. Every route in a solution here passes `feasible_seq`, which is the
 * whole truth; the O(1) checks before it (no-break earliest departures and latest arrivals, loads before
 * and after each step) only skip places that cannot pass it. Tolerances are half the verifier's, so what
 * passes here passes there; the portfolio still verifies every answer.
 *
 * new(arrays, seed) -> state (a capsule; `arrays` is the tuple fleet_search.native_arrays builds)
 * construct(state)                      every servable task inserted cheapest first in SISR's four orders
 *                                        (random, largest demand, farthest, closest), with and without the
 *                                        higher priorities first: the best of the eight
 * load(state, lens, stops) -> bool     current := those routes (int32 lengths per vehicle, stops flat);
 *                                        False when a route breaks a rule (the state keeps its current)
 * routes(state, best) -> (lens, stops) the current or the best routes, as bytes of int32
 * rank(state, best) -> (priority out, stops out, cost)
 * run(state, seconds, t0, t1[, steps]) -> (improved, iterations)
 *                                        simulated annealing over ruin and recreate (strings of nearby
 *                                        stops removed from several routes, put back cheapest first with
 *                                        blinks), temperature t0 falling geometrically to t1; a new best is
 *                                        polished by the local search (steps > 0: that many steps, the
 *                                        temperature falling by steps, so a seed repeats exactly). The GIL
 *                                        is released while it runs.
 * configure(state, avg_removed, max_string, blink, polish[, route_ruin, by_priority])
 *                                        SISR's average stops removed (10) and longest string (10), the
 *                                        blink rate (0.01), the moves polishing each new best (all), the
 *                                        chance a ruin empties a whole route instead (0), the chance a
 *                                        recreate puts higher priorities first while a task some vehicle
 *                                        could serve is out (0.5)
 * descend(state, moves) -> improvement  the local search alone on the current solution, with the moves
 *                                        of the bit mask `moves` (MOVE_* below), to a local optimum
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define INF HUGE_VAL
#define EPS 0.5e-9 /* half the verifier's relative tolerance (app/problem/constraints.py EPS) */

#define MOVE_RELOCATE 1   /* a chain of 1-3 stops (whole shipments) to its best place on another route */
#define MOVE_SWAP 2       /* two jobs of two routes exchanged in place */
#define MOVE_TWO_OPT_STAR 4 /* the tails of two routes exchanged */
#define MOVE_CROSS 8      /* chains of 1-3 stops of two routes exchanged in place */
#define MOVE_SWAP_STAR 16 /* two jobs of two routes exchanged, each to its best place on the other */
#define MOVE_OR_OPT 32    /* a chain of 1-3 stops moved within its route */
#define MOVE_TWO_OPT 64   /* a stretch of a route reversed */
#define MOVE_ALL 127

#define MAX_CHAIN 3

/* ------------------------------------------------------------------ the problem */

typedef struct {
    int n, N, V, D, T, K; /* locations, matrix size (n + 1: the open end's node n), vehicles, dims, tasks,
                             neighbours per task */
    double *travel, *cost, *dist; /* travel: kt matrices, cost: kc matrices, dist: one; each N x N */
    int *tkind, *ckind;
    int *start, *end, *max_tasks, *kind;
    double *shift0, *shift1, *cap, *max_travel, *max_dist, *fixed; /* cap: V x D, INF where unlimited */
    int *brk_first, *brk_count, *brk_wfirst, *brk_wcount;
    double *brk_dur, *brk_wa, *brk_wb;
    double *service, *win_a, *win_b, *change, *init; /* change, init: N x D */
    int *win_first, *win_count, *type, *partner, *task_of; /* type: 0 none, 1 job, 2 pickup, 3 delivery */
    int *tnode; /* T x 2, the second -1 for a job */
    double *prio, *far, *demand;
    unsigned char *allowed; /* T x V */
    int *near;              /* T x K, -1 pads */
    int max_breaks;
} Prob;

static inline const double *TM(const Prob *P, int v) { return P->travel + (size_t)P->tkind[v] * P->N * P->N; }
static inline const double *CM(const Prob *P, int v) { return P->cost + (size_t)P->ckind[v] * P->N * P->N; }

static inline int late(double value, double limit) {
    double m = fabs(limit);
    if (m < 1.0) m = 1.0;
    return value > limit + EPS * m;
}

/* When service begins at node x for a vehicle arriving at `arrival` (INF: every window has closed). */
static inline double begin_at(const Prob *P, int x, double arrival) {
    int c = P->win_count[x];
    if (!c) return arrival;
    const double *a = P->win_a + P->win_first[x], *b = P->win_b + P->win_first[x];
    for (int i = 0; i < c; i++)
        if (!late(arrival, b[i])) return arrival > a[i] ? arrival : a[i];
    return INF;
}

static inline double break_begin(const Prob *P, int k, double clock) {
    int c = P->brk_wcount[k];
    if (!c) return clock;
    const double *a = P->brk_wa + P->brk_wfirst[k], *b = P->brk_wb + P->brk_wfirst[k];
    for (int i = 0; i < c; i++)
        if (!late(clock, b[i])) return clock > a[i] ? clock : a[i];
    return INF;
}

/* ------------------------------------------------------------------ routes */

typedef struct {
    int v, len, cap, nb;
    int *s;
    double *fw;   /* [(cap + 2) * (nb + 1)] the breaks' done times at position k per breaks taken (exact) */
    double *dep;  /* [cap + 1] no-break departure from path position k (0: the start) */
    double *lat;  /* [cap + 2] latest arrival at position k (1..len + 1) keeping the rest on time, no breaks */
    double *load; /* [(cap + 1) * D] after position k */
    double *fmax, *bmax;
    double travel, dist, cost;
} Route;

typedef struct {
    Prob P;
    int V;
    Route *r;
    int *route_of; /* per task: its route, -1 when unassigned */
    double out_prio, out_count, cost;
    /* best */
    int *best_len, *best_stops;
    double best_prio, best_count, best_cost;
    int best_total;
    uint64_t rng;
    /* scratch */
    int *seq, *seq2, *stamp, gen, seqcap;
    double *suff;
    int *pool, *removed_mark, *route_mark, route_gen, *kind_mark, kind_gen;
    unsigned char *servable; /* per task: some vehicle has its skills */
    double *key;
    int *saved_route_of, *undo_route, *undo_off, *undo_len, undo_count, *undo_stops, *undo_mark, undo_gen;
    double saved_prio, saved_count;
    long iterations;
    /* settings (`configure`): SISR's average stops removed and longest string, the blink rate, the moves
     * that polish each new best */
    double avg_removed, max_string, blink, route_ruin;
    int polish;
    double by_priority; /* the chance a recreate puts higher priorities first while servable tasks are out */
    double unservable;  /* stops of the tasks no vehicle may serve (always out) */
} State;

static int grow(Route *R, int need, int D) {
    if (need <= R->cap) return 1;
    int cap = R->cap ? R->cap : 8;
    while (cap < need) cap *= 2;
    int *s = realloc(R->s, sizeof(int) * (size_t)cap);
    if (!s) return 0;
    R->s = s;
    double *p;
    if (!(p = realloc(R->dep, sizeof(double) * (size_t)(cap + 1)))) return 0;
    R->dep = p;
    if (!(p = realloc(R->lat, sizeof(double) * (size_t)(cap + 2)))) return 0;
    R->lat = p;
    size_t dd = (size_t)(D ? D : 1) * (size_t)(cap + 2);
    if (!(p = realloc(R->load, sizeof(double) * dd))) return 0;
    R->load = p;
    if (!(p = realloc(R->fmax, sizeof(double) * dd))) return 0;
    R->fmax = p;
    if (!(p = realloc(R->bmax, sizeof(double) * dd))) return 0;
    R->bmax = p;
    if (!(p = realloc(R->fw, sizeof(double) * (size_t)(cap + 2) * (size_t)(R->nb + 1)))) return 0;
    R->fw = p;
    R->cap = cap;
    return 1;
}

static inline int path_at(const Prob *P, const Route *R, int k) {
    if (k == 0) return P->start[R->v];
    if (k == R->len + 1) return P->end[R->v];
    return R->s[k - 1];
}

#define MAX_BREAKS 32

/* One leg of the breaks' dynamic programme (app/problem/timeline.py, place_breaks): from the done times
 * `in` at node `from` (one per number of breaks taken), drive to `to` taking more breaks on the way (each
 * as early as its windows allow: the vehicle drives until it begins, or arrives first and waits), and serve
 * `to` when `serve`; the done times into `out`. Returns 0 when none is finite. */
static int dp_leg(const Prob *P, int v, const double *in, double *out, int from, int to, int serve) {
    const int nb = P->brk_count[v], first = P->brk_first[v];
    const double leg = TM(P, v)[(size_t)from * P->N + to];
    int any = 0;
    for (int b = 0; b <= nb; b++) out[b] = INF;
    for (int b = 0; b <= nb; b++) {
        double clock = in[b];
        if (clock == INF) continue;
        double left = leg;
        for (int j = 0; b + j <= nb; j++) {
            if (j > 0) {
                int k = first + b + j - 1;
                double begin = break_begin(P, k, clock);
                if (begin == INF) break;
                double driven = begin - clock;
                if (driven > left) driven = left;
                left -= driven;
                clock = begin + P->brk_dur[k];
            }
            double done = clock + left;
            if (serve) {
                double begin = begin_at(P, to, done);
                if (begin == INF) continue;
                done = begin + P->service[to];
            }
            if (done < out[b + j]) {
                out[b + j] = done;
                any = 1;
            }
        }
    }
    return any;
}

/* The whole truth for vehicle v driving seq[0..len): 1 when every rule holds; its cost (fixed included). */
static int feasible_seq(State *S, int v, const int *seq, int len, double *cost_out) {
    const Prob *P = &S->P;
    if (len == 0) {
        if (cost_out) *cost_out = 0.0;
        return 1;
    }
    if (len > P->max_tasks[v]) return 0;
    const int N = P->N, D = P->D;
    const double *T = TM(P, v), *C = CM(P, v), *DI = P->dist;
    double start[16], run[16], peak[16];
    for (int d = 0; d < D; d++) start[d] = run[d] = peak[d] = 0.0;
    int gen = ++S->gen;
    int open = 0;
    for (int i = 0; i < len; i++) {
        int x = seq[i];
        int t = P->type[x];
        if (t == 2) {
            S->stamp[x] = gen;
            open++;
        } else if (t == 3) {
            if (S->stamp[P->partner[x]] != gen) return 0;
            open--;
        }
        const double *ch = P->change + (size_t)x * D, *in = P->init + (size_t)x * D;
        for (int d = 0; d < D; d++) {
            start[d] += in[d];
            run[d] += ch[d];
            if (run[d] > peak[d]) peak[d] = run[d];
        }
    }
    if (open) return 0;
    if (D) {
        const double *cap = P->cap + (size_t)v * D;
        for (int d = 0; d < D; d++)
            if (late(start[d] + peak[d], cap[d])) return 0;
    }
    int prev = P->start[v], endn = P->end[v];
    double travel = 0.0, dist = 0.0, cost = P->fixed[v];
    for (int i = 0; i <= len; i++) {
        int x = i < len ? seq[i] : endn;
        travel += T[(size_t)prev * N + x];
        dist += DI[(size_t)prev * N + x];
        cost += C[(size_t)prev * N + x];
        prev = x;
    }
    if (late(travel, P->max_travel[v]) || late(dist, P->max_dist[v])) return 0;
    int nb = P->brk_count[v];
    double s1 = P->shift1[v];
    prev = P->start[v];
    if (!nb) {
        double clock = P->shift0[v];
        for (int i = 0; i < len; i++) {
            int x = seq[i];
            double begin = begin_at(P, x, clock + T[(size_t)prev * N + x]);
            if (begin == INF) return 0;
            clock = begin + P->service[x];
            prev = x;
        }
        if (late(clock + T[(size_t)prev * N + endn], s1)) return 0;
    } else {
        double times[MAX_BREAKS + 1], next[MAX_BREAKS + 1];
        for (int b = 0; b <= nb; b++) times[b] = INF;
        times[0] = P->shift0[v];
        for (int i = 0; i <= len; i++) {
            int x = i < len ? seq[i] : endn;
            if (!dp_leg(P, v, times, next, prev, x, i < len)) return 0;
            memcpy(times, next, sizeof(double) * (size_t)(nb + 1));
            prev = x;
        }
        if (late(times[nb], s1)) return 0;
    }
    if (cost_out) *cost_out = cost;
    return 1;
}

/* Re-read a route after a change: its O(1) checks and totals. */
static void refresh(const Prob *P, Route *R) {
    const int N = P->N, D = P->D, v = R->v, len = R->len;
    const double *T = TM(P, v), *C = CM(P, v), *DI = P->dist;
    double clock = P->shift0[v];
    R->dep[0] = clock;
    double travel = 0.0, dist = 0.0, cost = len ? P->fixed[v] : 0.0;
    int prev = P->start[v];
    for (int k = 1; k <= len + 1; k++) {
        int x = path_at(P, R, k);
        if (len) {
            travel += T[(size_t)prev * N + x];
            dist += DI[(size_t)prev * N + x];
            cost += C[(size_t)prev * N + x];
        }
        if (k <= len) {
            double arrival = clock + T[(size_t)prev * N + x];
            double begin = begin_at(P, x, arrival);
            if (begin == INF) begin = arrival;
            clock = begin + P->service[x];
            R->dep[k] = clock;
        }
        prev = x;
    }
    R->travel = travel;
    R->dist = dist;
    R->cost = cost;
    R->lat[len + 1] = P->shift1[v];
    for (int k = len; k >= 1; k--) {
        int x = R->s[k - 1], nx = path_at(P, R, k + 1);
        double limit = R->lat[k + 1] - T[(size_t)x * N + nx] - P->service[x];
        int c = P->win_count[x];
        double best;
        if (!c) {
            best = limit;
        } else {
            best = -INF;
            const double *a = P->win_a + P->win_first[x], *b = P->win_b + P->win_first[x];
            for (int i = 0; i < c; i++)
                if (!late(a[i], limit)) {
                    double m = b[i] < limit ? b[i] : limit;
                    if (m > best) best = m;
                }
        }
        R->lat[k] = best;
    }
    const int W = R->nb + 1;
    double *fw = R->fw;
    for (int b = 0; b < W; b++) fw[b] = INF;
    fw[0] = P->shift0[v];
    for (int k = 1; k <= len + 1; k++)
        dp_leg(P, v, fw + (size_t)(k - 1) * W, fw + (size_t)k * W, path_at(P, R, k - 1), path_at(P, R, k), k <= len);
    if (!D) return;
    double *L = R->load;
    for (int d = 0; d < D; d++) L[d] = 0.0;
    for (int i = 0; i < len; i++) {
        const double *in = P->init + (size_t)R->s[i] * D;
        for (int d = 0; d < D; d++) L[d] += in[d];
    }
    for (int k = 1; k <= len; k++) {
        const double *ch = P->change + (size_t)R->s[k - 1] * D;
        for (int d = 0; d < D; d++) L[k * D + d] = L[(k - 1) * D + d] + ch[d];
    }
    for (int d = 0; d < D; d++) R->fmax[d] = L[d];
    for (int k = 1; k <= len; k++)
        for (int d = 0; d < D; d++) {
            double a = R->fmax[(k - 1) * D + d], b = L[k * D + d];
            R->fmax[k * D + d] = a > b ? a : b;
        }
    for (int d = 0; d < D; d++) R->bmax[len * D + d] = L[len * D + d];
    for (int k = len - 1; k >= 0; k--)
        for (int d = 0; d < D; d++) {
            double a = R->bmax[(k + 1) * D + d], b = L[k * D + d];
            R->bmax[k * D + d] = a > b ? a : b;
        }
}

/* ------------------------------------------------------------------ random numbers */

static inline uint64_t rnd(State *S) {
    uint64_t x = S->rng;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    S->rng = x;
    return x * 2685821657736338717ULL;
}
static inline double unif(State *S) { return (double)(rnd(S) >> 11) * (1.0 / 9007199254740992.0); }
static inline int below(State *S, int n) { return n <= 1 ? 0 : (int)(rnd(S) % (uint64_t)n); }

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ------------------------------------------------------------------ insertion */

typedef struct {
    double delta;
    int r, k, m; /* route; the pickup (or job) after path position k; a delivery after position m >= k */
} Ins;

/* Route r's stops with task nodes inserted (k, m as in Ins) into S->seq; returns the length. */
static int with_inserted(State *S, const Route *R, int p, int d, int k, int m) {
    int *out = S->seq, n = 0;
    for (int i = 0; i < R->len; i++) {
        if (i == k) out[n++] = p;
        if (d >= 0 && i == m) out[n++] = d;
        out[n++] = R->s[i];
    }
    if (k == R->len) out[n++] = p;
    if (d >= 0 && m == R->len) out[n++] = d;
    return n;
}

/* Whether route R still keeps time (windows, breaks, shift) with p after path position k and, when d >= 0,
 * d after position m >= k: the breaks' programme from the stored states at k, stopping as soon as the new
 * done times are nowhere later than the route's own (the rest of the route held from those). Loads, limits
 * and skills are checked before; R must be a route that holds. */
static int time_ok(const Prob *P, const Route *R, int p, int k, int d, int m) {
    const int v = R->v, W = R->nb + 1, len = R->len;
    double a[MAX_BREAKS + 1], b[MAX_BREAKS + 1];
    memcpy(a, R->fw + (size_t)k * W, sizeof(double) * (size_t)W);
    int cur = path_at(P, R, k);
    if (!dp_leg(P, v, a, b, cur, p, 1)) return 0;
    cur = p;
    int pos = k + 1;
    if (d >= 0) {
        for (; pos <= m; pos++) {
            int x = R->s[pos - 1];
            if (!dp_leg(P, v, b, a, cur, x, 1)) return 0;
            memcpy(b, a, sizeof(double) * (size_t)W);
            cur = x;
        }
        if (!dp_leg(P, v, b, a, cur, d, 1)) return 0;
        memcpy(b, a, sizeof(double) * (size_t)W);
        cur = d;
    }
    for (; pos <= len + 1; pos++) {
        int x = path_at(P, R, pos);
        if (!dp_leg(P, v, b, a, cur, x, pos <= len)) return 0;
        if (len) {
            const double *old = R->fw + (size_t)pos * W;
            int later = 0;
            for (int q = 0; q < W && !later; q++) later = a[q] > old[q];
            if (!later) return 1;
        }
        memcpy(b, a, sizeof(double) * (size_t)W);
        cur = x;
    }
    return !late(b[W - 1], P->shift1[v]);
}

static inline int fits(const double *cap, const double *a, const double *extra, int D) {
    for (int d = 0; d < D; d++)
        if (late(a[d] + extra[d], cap[d])) return 0;
    return 1;
}

static void best_insertion(State *S, int r, int t, Ins *best, double blink) {
    const Prob *P = &S->P;
    Route *R = &S->r[r];
    const int v = R->v, N = P->N, D = P->D, len = R->len;
    const int p = P->tnode[2 * t], d = P->tnode[2 * t + 1];
    if (!P->allowed[(size_t)t * P->V + v]) return;
    if (len + (d >= 0 ? 2 : 1) > P->max_tasks[v]) return;
    const double *T = TM(P, v), *C = CM(P, v), *DI = P->dist;
    const double fixed = len ? 0.0 : P->fixed[v];
    const double *cap = D ? P->cap + (size_t)v * D : NULL;
    if (d < 0) {
        const double *in = P->init + (size_t)p * D;
        double pick[16];
        int delivers = 0, changes = 0;
        for (int q = 0; q < D; q++) {
            pick[q] = in[q] + P->change[(size_t)p * D + q];
            if (in[q] != 0.0) delivers = 1;
            if (pick[q] != 0.0) changes = 1;
        }
        for (int k = 0; k <= len; k++) {
            int a = path_at(P, R, k), b = path_at(P, R, k + 1);
            double delta = C[(size_t)a * N + p] + C[(size_t)p * N + b] - C[(size_t)a * N + b] + fixed;
            if (best->r >= 0 && delta >= best->delta) continue;
            if (blink > 0.0 && unif(S) < blink) continue;
            double begin = begin_at(P, p, R->dep[k] + T[(size_t)a * N + p]);
            if (begin == INF || late(begin + P->service[p] + T[(size_t)p * N + b], R->lat[k + 1])) continue;
            if (late(R->travel + T[(size_t)a * N + p] + T[(size_t)p * N + b] - T[(size_t)a * N + b], P->max_travel[v]))
                continue;
            if (late(R->dist + DI[(size_t)a * N + p] + DI[(size_t)p * N + b] - DI[(size_t)a * N + b], P->max_dist[v]))
                continue;
            if (D) {
                if (delivers && !fits(cap, R->fmax + (size_t)k * D, in, D)) continue;
                if (!fits(cap, R->load + (size_t)k * D, pick, D)) continue;
                if (changes && k < len && !fits(cap, R->bmax + (size_t)(k + 1) * D, pick, D)) continue;
            }
            if (!time_ok(P, R, p, k, -1, -1)) continue;
            best->delta = delta;
            best->r = r;
            best->k = k;
            best->m = -1;
        }
        return;
    }
    const double *amount = P->change + (size_t)p * D;
    /* the delivery's own price after each position, and the least of them from each position on: a bound
     * that skips most pickup places of a long route at once */
    double *suff = S->suff;
    suff[len + 1] = INF;
    for (int m = len; m >= 0; m--) {
        int a = path_at(P, R, m), b = path_at(P, R, m + 1);
        double c = C[(size_t)a * N + d] + C[(size_t)d * N + b] - C[(size_t)a * N + b];
        suff[m] = c < suff[m + 1] ? c : suff[m + 1];
    }
    for (int k = 0; k <= len; k++) {
        int a = path_at(P, R, k), b = path_at(P, R, k + 1);
        double dp = C[(size_t)a * N + p] + C[(size_t)p * N + b] - C[(size_t)a * N + b] + fixed;
        double adjacent =
            C[(size_t)a * N + p] + C[(size_t)p * N + d] + C[(size_t)d * N + b] - C[(size_t)a * N + b] + fixed;
        if (best->r >= 0 && adjacent >= best->delta && dp + suff[k + 1] >= best->delta) continue;
        double begin_p = begin_at(P, p, R->dep[k] + T[(size_t)a * N + p]);
        if (begin_p == INF) continue;
        double dep_p = begin_p + P->service[p];
        if (D && !fits(cap, R->load + (size_t)k * D, amount, D)) continue;
        double tp = T[(size_t)a * N + p] + T[(size_t)p * N + b] - T[(size_t)a * N + b];
        double dpd = DI[(size_t)a * N + p] + DI[(size_t)p * N + b] - DI[(size_t)a * N + b];
        /* the delivery right after the pickup */
        double delta = adjacent;
        if ((best->r < 0 || delta < best->delta) && !(blink > 0.0 && unif(S) < blink)) {
            double begin_d = begin_at(P, d, dep_p + T[(size_t)p * N + d]);
            double extra_t = T[(size_t)a * N + p] + T[(size_t)p * N + d] + T[(size_t)d * N + b] - T[(size_t)a * N + b];
            double extra_d =
                DI[(size_t)a * N + p] + DI[(size_t)p * N + d] + DI[(size_t)d * N + b] - DI[(size_t)a * N + b];
            if (begin_d != INF && !late(begin_d + P->service[d] + T[(size_t)d * N + b], R->lat[k + 1]) &&
                !late(R->travel + extra_t, P->max_travel[v]) && !late(R->dist + extra_d, P->max_dist[v])) {
                if (time_ok(P, R, p, k, d, k)) {
                    best->delta = delta;
                    best->r = r;
                    best->k = k;
                    best->m = k;
                }
            }
        }
        /* the delivery later: walk the route with the pickup's delay */
        double clock = dep_p;
        int prev = p;
        for (int m = k + 1; m <= len; m++) {
            if (best->r >= 0 && dp + suff[m] >= best->delta) break;
            int node = R->s[m - 1];
            double arrival = clock + T[(size_t)prev * N + node];
            if (late(arrival, R->lat[m])) break;
            double begin = begin_at(P, node, arrival);
            if (begin == INF) break;
            clock = begin + P->service[node];
            if (D && !fits(cap, R->load + (size_t)m * D, amount, D)) break;
            prev = node;
            int nx = path_at(P, R, m + 1);
            double dl = dp + C[(size_t)node * N + d] + C[(size_t)d * N + nx] - C[(size_t)node * N + nx];
            if (best->r >= 0 && dl >= best->delta) continue;
            if (blink > 0.0 && unif(S) < blink) continue;
            double begin_d = begin_at(P, d, clock + T[(size_t)node * N + d]);
            if (begin_d == INF || late(begin_d + P->service[d] + T[(size_t)d * N + nx], R->lat[m + 1])) continue;
            if (late(R->travel + tp + T[(size_t)node * N + d] + T[(size_t)d * N + nx] - T[(size_t)node * N + nx],
                     P->max_travel[v]))
                continue;
            if (late(R->dist + dpd + DI[(size_t)node * N + d] + DI[(size_t)d * N + nx] - DI[(size_t)node * N + nx],
                     P->max_dist[v]))
                continue;
            if (!time_ok(P, R, p, k, d, m)) continue;
            best->delta = dl;
            best->r = r;
            best->k = k;
            best->m = m;
        }
    }
}

/* ------------------------------------------------------------------ solution bookkeeping */

static void save_route(State *S, int r) {
    if (S->undo_mark[r] == S->undo_gen) return;
    S->undo_mark[r] = S->undo_gen;
    int off = S->undo_count ? S->undo_off[S->undo_count - 1] + S->undo_len[S->undo_count - 1] : 0;
    S->undo_route[S->undo_count] = r;
    S->undo_off[S->undo_count] = off;
    S->undo_len[S->undo_count] = S->r[r].len;
    memcpy(S->undo_stops + off, S->r[r].s, sizeof(int) * (size_t)S->r[r].len);
    S->undo_count++;
}

static void begin_change(State *S) {
    S->undo_gen++;
    S->undo_count = 0;
    memcpy(S->saved_route_of, S->route_of, sizeof(int) * (size_t)S->P.T);
    S->saved_prio = S->out_prio;
    S->saved_count = S->out_count;
}

static void undo_change(State *S) {
    for (int i = 0; i < S->undo_count; i++) {
        Route *R = &S->r[S->undo_route[i]];
        R->len = S->undo_len[i];
        memcpy(R->s, S->undo_stops + S->undo_off[i], sizeof(int) * (size_t)R->len);
        refresh(&S->P, R);
    }
    memcpy(S->route_of, S->saved_route_of, sizeof(int) * (size_t)S->P.T);
    S->out_prio = S->saved_prio;
    S->out_count = S->saved_count;
}

static double total_cost(State *S) {
    double c = 0.0;
    for (int r = 0; r < S->V; r++) c += S->r[r].cost;
    return c;
}

static inline int task_size(const Prob *P, int t) { return P->tnode[2 * t + 1] >= 0 ? 2 : 1; }

static void do_insert(State *S, int t, const Ins *at) {
    const Prob *P = &S->P;
    Route *R = &S->r[at->r];
    save_route(S, at->r);
    int p = P->tnode[2 * t], d = P->tnode[2 * t + 1];
    grow(R, R->len + 2, P->D);
    int n = with_inserted(S, R, p, d, at->k, at->m);
    memcpy(R->s, S->seq, sizeof(int) * (size_t)n);
    R->len = n;
    refresh(P, R);
    S->route_of[t] = at->r;
    S->out_prio -= P->prio[t];
    S->out_count -= task_size(P, t);
}

/* Remove the nodes of the tasks marked in S->removed_mark (== gen) from route r. */
static void strip(State *S, int r, int gen) {
    const Prob *P = &S->P;
    Route *R = &S->r[r];
    save_route(S, r);
    int n = 0;
    for (int i = 0; i < R->len; i++) {
        int x = R->s[i];
        if (S->removed_mark[P->task_of[x]] != gen) R->s[n++] = x;
    }
    R->len = n;
    refresh(P, R);
}

static void save_best(State *S) {
    int off = 0;
    for (int r = 0; r < S->V; r++) {
        S->best_len[r] = S->r[r].len;
        memcpy(S->best_stops + off, S->r[r].s, sizeof(int) * (size_t)S->r[r].len);
        off += S->r[r].len;
    }
    S->best_total = off;
    S->best_prio = S->out_prio;
    S->best_count = S->out_count;
    S->best_cost = total_cost(S);
}

/* (priority, count, cost) of a against b: -1 better, 0 equal within 1e-9, 1 worse. */
static int compare(double p1, double c1, double k1, double p2, double c2, double k2) {
    if (p1 != p2) return p1 < p2 ? -1 : 1;
    if (c1 != c2) return c1 < c2 ? -1 : 1;
    double tol = 1e-9 * (fabs(k2) > 1.0 ? fabs(k2) : 1.0);
    if (k1 < k2 - tol) return -1;
    if (k1 > k2 + tol) return 1;
    return 0;
}

/* ------------------------------------------------------------------ recreate */

typedef struct {
    double prio, key;
    int t;
} Item;

static int by_item(const void *a, const void *b) {
    const Item *x = a, *y = b;
    if (x->prio != y->prio) return x->prio > y->prio ? -1 : 1;
    if (x->key != y->key) return x->key < y->key ? -1 : 1;
    return x->t - y->t;
}

/* Insert the tasks of pool[0..count) one by one where each costs least (blinking past places at `blink`);
 * how: 0 random, 1 largest demand first, 2 farthest first, 3 closest first; `by_priority`: higher
 * priorities first, in that order within each (which only matters where not every task fits, and biases
 * the search for cost elsewhere: on 50 generated tasks always putting them first ended 0.3-1 % higher). */
static void recreate(State *S, int *pool, int count, int how, double blink, int by_priority) {
    const Prob *P = &S->P;
    Item *items = (Item *)S->key; /* room for T items (allocated as 2 T doubles + T ints) */
    for (int i = 0; i < count; i++) {
        int t = pool[i];
        double key;
        switch (how) {
        case 1: key = -P->demand[t]; break;
        case 2: key = -P->far[t]; break;
        case 3: key = P->far[t]; break;
        default: key = unif(S);
        }
        items[i].prio = by_priority ? P->prio[t] : 0.0;
        items[i].key = key;
        items[i].t = t;
    }
    qsort(items, (size_t)count, sizeof(Item), by_item);
    for (int i = 0; i < count; i++) {
        int t = items[i].t;
        Ins best = {INF, -1, 0, 0};
        S->kind_gen++;
        for (int r = 0; r < S->V; r++) {
            Route *R = &S->r[r];
            if (!P->allowed[(size_t)t * P->V + R->v]) continue;
            if (!R->len) {
                int k = P->kind[R->v];
                if (S->kind_mark[k] == S->kind_gen) continue;
                S->kind_mark[k] = S->kind_gen;
            }
            best_insertion(S, r, t, &best, blink);
        }
        if (best.r >= 0) do_insert(S, t, &best);
    }
}

/* ------------------------------------------------------------------ ruin */


static int position_of(const Route *R, int node) {
    for (int i = 0; i < R->len; i++)
        if (R->s[i] == node) return i;
    return -1;
}

/* SISR's ruin (Christiaens and Vanden Berghe 2020): strings of consecutive stops cut from the routes of a
 * random stop's nearest neighbours; a task's other end leaves with it. Returns how many tasks it removed
 * into S->pool. */
static int ruin(State *S, int gen) {
    const Prob *P = &S->P;
    int served = 0, used = 0;
    for (int r = 0; r < S->V; r++)
        if (S->r[r].len) {
            served += S->r[r].len;
            used++;
        }
    if (!served) return 0;
    int seed_task = -1;
    for (int tries = 0; tries < 64 && seed_task < 0; tries++) {
        int t = below(S, P->T);
        if (S->route_of[t] >= 0) seed_task = t;
    }
    if (seed_task < 0)
        for (int t = 0; t < P->T; t++)
            if (S->route_of[t] >= 0) {
                seed_task = t;
                break;
            }
    double avg = (double)served / used;
    double ls_max = avg < S->max_string ? avg : S->max_string;
    double ks_max = 4.0 * S->avg_removed / (1.0 + ls_max) - 1.0;
    int ks = (int)floor(unif(S) * ks_max) + 1;
    int removed = 0;
    S->route_gen++;
    int strings = 0;
    if (used > 1 && unif(S) < S->route_ruin) { /* a whole route: its vehicle may stay home */
        int r = S->route_of[seed_task];
        S->route_mark[r] = S->route_gen;
        Route *R = &S->r[r];
        for (int i = 0; i < R->len; i++) {
            int t = P->task_of[R->s[i]];
            if (S->removed_mark[t] != gen) {
                S->removed_mark[t] = gen;
                S->pool[removed++] = t;
            }
        }
        strings = ks;
    }
    for (int q = -1; q < P->K && strings < ks; q++) {
        int c = q < 0 ? seed_task : P->near[(size_t)seed_task * P->K + q];
        if (c < 0) break;
        int r = S->route_of[c];
        if (r < 0 || S->route_mark[r] == S->route_gen || S->removed_mark[c] == gen) continue;
        S->route_mark[r] = S->route_gen;
        strings++;
        Route *R = &S->r[r];
        int len = R->len;
        double lmax = len < ls_max ? len : ls_max;
        int l = (int)floor(unif(S) * lmax) + 1;
        if (l > len) l = len;
        int at = position_of(R, P->tnode[2 * c]);
        int keep = 0;
        if (l < len && unif(S) < 0.5) { /* a split string: `keep` stops inside it stay */
            keep = 1;
            while (l + keep < len && unif(S) > 0.5) keep++;
        }
        int span = l + keep;
        int lo = at - below(S, span);
        if (lo < 0) lo = 0;
        if (lo + span > len) lo = len - span;
        int kept_from = keep ? lo + below(S, l + 1) : -1;
        for (int i = lo; i < lo + span; i++) {
            if (keep && i >= kept_from && i < kept_from + keep) continue;
            int t = P->task_of[R->s[i]];
            if (S->removed_mark[t] != gen) {
                S->removed_mark[t] = gen;
                S->pool[removed++] = t;
            }
        }
    }
    /* a shipment's other end sits on the same route: the ruined routes are all that change */
    for (int r = 0; r < S->V; r++)
        if (S->route_mark[r] == S->route_gen) strip(S, r, gen);
    for (int i = 0; i < removed; i++) {
        int t = S->pool[i];
        S->route_of[t] = -1;
        S->out_prio += P->prio[t];
        S->out_count += task_size(P, t);
    }
    return removed;
}

/* ------------------------------------------------------------------ local search */

/* Each move below prices its change in O(1) (or O(chain) where a chain changes vehicle, whose legs the
 * other vehicle's costs price), and only a change that lowers the cost is laid out by feasible_seq. */

#define GAIN 1e-7

static inline int before_stop(const Prob *P, const Route *R, int i) { return i ? R->s[i - 1] : P->start[R->v]; }
static inline int after_stop(const Prob *P, const Route *R, int i) {
    return i + 1 < R->len ? R->s[i + 1] : P->end[R->v];
}
static inline double leg(const Prob *P, int v, int a, int b) { return CM(P, v)[(size_t)a * P->N + b]; }

/* The legs inside s[i..j) priced for vehicle v. */
static double inner(const Prob *P, int v, const int *s, int i, int j) {
    double c = 0.0;
    for (int q = i + 1; q < j; q++) c += leg(P, v, s[q - 1], s[q]);
    return c;
}

/* Whether the nodes s[i..j) form whole tasks (no shipment end without its partner). */
static int closed(State *S, const int *s, int i, int j) {
    const Prob *P = &S->P;
    int open = 0;
    int gen = ++S->gen;
    for (int q = i; q < j; q++) {
        int x = s[q];
        if (P->type[x] == 2) {
            S->stamp[x] = gen;
            open++;
        } else if (P->type[x] == 3) {
            if (S->stamp[P->partner[x]] != gen) return 0;
            open--;
        }
    }
    return open == 0;
}

static int all_allowed(const Prob *P, const int *s, int i, int j, int v) {
    for (int q = i; q < j; q++)
        if (!P->allowed[(size_t)P->task_of[s[q]] * P->V + v]) return 0;
    return 1;
}

/* Replace route r's stops with seq[0..len) (already known feasible). */
static void set_route(State *S, int r, const int *seq, int len) {
    Route *R = &S->r[r];
    save_route(S, r);
    grow(R, len + 1, S->P.D);
    memmove(R->s, seq, sizeof(int) * (size_t)len);
    R->len = len;
    refresh(&S->P, R);
    for (int i = 0; i < len; i++) S->route_of[S->P.task_of[seq[i]]] = r;
}

static inline int gains(double now, double then) { return now < then - GAIN * (fabs(then) > 1 ? fabs(then) : 1); }

/* Both new routes laid out; taken when both hold and their exact cost is lower (the O(1) prices that
 * chose them are only a filter: a slip in one can never make the search take a change for the worse, or
 * cycle). */
static int take_pair(State *S, int r1, const int *a, int la, int r2, const int *b, int lb) {
    double ca, cb;
    if (!feasible_seq(S, S->r[r1].v, a, la, &ca) || !feasible_seq(S, S->r[r2].v, b, lb, &cb)) return 0;
    if (!gains(ca + cb, S->r[r1].cost + S->r[r2].cost)) return 0;
    set_route(S, r1, a, la);
    set_route(S, r2, b, lb);
    return 1;
}

static int take_one(State *S, int r, const int *a, int la) {
    double c;
    if (!feasible_seq(S, S->r[r].v, a, la, &c) || !gains(c, S->r[r].cost)) return 0;
    set_route(S, r, a, la);
    return 1;
}

/* Route A with its stops [i, i + l) replaced by B's [j, j + m) (m = 0: removed), priced for A's vehicle. */
static double replaced(const Prob *P, const Route *A, int i, int l, const Route *B, int j, int m) {
    int va = A->v;
    int len = A->len - l + m;
    if (!len) return 0.0;
    int pa = before_stop(P, A, i), na = i + l < A->len ? A->s[i + l] : P->end[va];
    double c = A->len ? A->cost : P->fixed[va];
    if (l) {
        c -= leg(P, va, pa, A->s[i]) + inner(P, va, A->s, i, i + l) + leg(P, va, A->s[i + l - 1], na);
    } else if (A->len) {
        c -= leg(P, va, pa, na);
    }
    if (m) {
        c += leg(P, va, pa, B->s[j]) + inner(P, va, B->s, j, j + m) + leg(P, va, B->s[j + m - 1], na);
    } else {
        c += leg(P, va, pa, na);
    }
    return c;
}

static int splice(int *out, const Route *A, int i, int l, const Route *B, int j, int m) {
    int n = 0;
    for (int q = 0; q < i; q++) out[n++] = A->s[q];
    for (int q = 0; q < m; q++) out[n++] = B->s[j + q];
    for (int q = i + l; q < A->len; q++) out[n++] = A->s[q];
    return n;
}

/* RELOCATE: a chain of 1..MAX_CHAIN stops holding whole tasks from route r1 to its cheapest feasible place
 * on route r2, when the two routes cost less. */
static int move_relocate(State *S, int r1, int r2) {
    const Prob *P = &S->P;
    Route *A = &S->r[r1], *B = &S->r[r2];
    if (B->len + 1 > P->max_tasks[B->v]) return 0;
    for (int l = 1; l <= MAX_CHAIN; l++)
        for (int i = 0; i + l <= A->len; i++) {
            if (B->len + l > P->max_tasks[B->v]) return 0;
            if (!closed(S, A->s, i, i + l) || !all_allowed(P, A->s, i, i + l, B->v)) continue;
            double old = A->cost + B->cost;
            double ca = replaced(P, A, i, l, B, 0, 0);
            for (int j = 0; j <= B->len; j++) {
                /* B with A's chain before B's stop j: B's [j, j) replaced by A's chain */
                double cb = replaced(P, B, j, 0, A, i, l);
                if (!gains(ca + cb, old)) continue;
                int la = splice(S->seq, A, i, l, B, 0, 0), lb = splice(S->seq2, B, j, 0, A, i, l);
                if (take_pair(S, r1, S->seq, la, r2, S->seq2, lb)) return 1;
            }
        }
    return 0;
}

/* SWAP (most 1) and CROSS-exchange (most MAX_CHAIN): chains of whole tasks of two routes exchanged in
 * place. */
static int move_cross(State *S, int r1, int r2, int most) {
    const Prob *P = &S->P;
    Route *A = &S->r[r1], *B = &S->r[r2];
    for (int l1 = 1; l1 <= most; l1++)
        for (int l2 = 1; l2 <= most; l2++) {
            if (most > 1 && l1 == 1 && l2 == 1) continue; /* SWAP's */
            if (A->len - l1 + l2 > P->max_tasks[A->v] || B->len - l2 + l1 > P->max_tasks[B->v]) continue;
            for (int i = 0; i + l1 <= A->len; i++) {
                if (!closed(S, A->s, i, i + l1) || !all_allowed(P, A->s, i, i + l1, B->v)) continue;
                for (int j = 0; j + l2 <= B->len; j++) {
                    if (!closed(S, B->s, j, j + l2) || !all_allowed(P, B->s, j, j + l2, A->v)) continue;
                    double c = replaced(P, A, i, l1, B, j, l2) + replaced(P, B, j, l2, A, i, l1);
                    if (!gains(c, A->cost + B->cost)) continue;
                    int la = splice(S->seq, A, i, l1, B, j, l2), lb = splice(S->seq2, B, j, l2, A, i, l1);
                    if (take_pair(S, r1, S->seq, la, r2, S->seq2, lb)) return 1;
                }
            }
        }
    return 0;
}

/* The cost of vehicle v on A's stops [0, i) then B's [j, len): 2-opt*'s new route. */
static double joined(const Prob *P, int v, const Route *A, int i, const Route *B, int j) {
    if (!i && j == B->len) return 0.0;
    double c = P->fixed[v];
    int prev = P->start[v];
    if (i) {
        c += leg(P, v, prev, A->s[0]) + inner(P, v, A->s, 0, i); /* A's head, priced for v (A's own vehicle) */
        prev = A->s[i - 1];
    }
    for (int q = j; q < B->len; q++) {
        c += leg(P, v, prev, B->s[q]);
        prev = B->s[q];
    }
    return c + leg(P, v, prev, P->end[v]);
}

/* 2-OPT*: route r1's stops up to i then r2's from j on, and r2's up to j then r1's from i on (the cut never
 * parts a shipment); the first vehicle keeps its head. */
static int move_two_opt_star(State *S, int r1, int r2) {
    const Prob *P = &S->P;
    Route *A = &S->r[r1], *B = &S->r[r2];
    int va = A->v, vb = B->v;
    for (int i = 0; i <= A->len; i++) {
        if (!closed(S, A->s, 0, i) || !all_allowed(P, A->s, i, A->len, vb)) continue;
        for (int j = 0; j <= B->len; j++) {
            if (i == A->len && j == B->len) continue;
            if (i + B->len - j > P->max_tasks[va] || j + A->len - i > P->max_tasks[vb]) continue;
            if (!closed(S, B->s, 0, j) || !all_allowed(P, B->s, j, B->len, va)) continue;
            double c = joined(P, va, A, i, B, j) + joined(P, vb, B, j, A, i);
            if (!gains(c, A->cost + B->cost)) continue;
            int la = 0, lb = 0;
            for (int q = 0; q < i; q++) S->seq[la++] = A->s[q];
            for (int q = j; q < B->len; q++) S->seq[la++] = B->s[q];
            for (int q = 0; q < j; q++) S->seq2[lb++] = B->s[q];
            for (int q = i; q < A->len; q++) S->seq2[lb++] = A->s[q];
            if (take_pair(S, r1, S->seq, la, r2, S->seq2, lb)) return 1;
        }
    }
    return 0;
}

/* The cheapest feasible place for job node x in seq[0..len) (a route of vehicle v without one of its jobs,
 * costing `base`): the new route in out, its cost returned (INF: no place holds). */
static double best_place(State *S, int v, const int *seq, int len, double base, int x, int *out) {
    const Prob *P = &S->P;
    double best = INF;
    int at = -1;
    for (int k = 0; k <= len; k++) {
        int a = k ? seq[k - 1] : P->start[v], b = k < len ? seq[k] : P->end[v];
        double c = (len ? base - leg(P, v, a, b) : P->fixed[v]) + leg(P, v, a, x) + leg(P, v, x, b);
        if (c >= best) continue;
        int n = 0;
        for (int q = 0; q < k; q++) out[n++] = seq[q];
        out[n++] = x;
        for (int q = k; q < len; q++) out[n++] = seq[q];
        if (!feasible_seq(S, v, out, n, NULL)) continue;
        best = c;
        at = k;
    }
    if (at < 0) return INF;
    int n = 0;
    for (int q = 0; q < at; q++) out[n++] = seq[q];
    out[n++] = x;
    for (int q = at; q < len; q++) out[n++] = seq[q];
    return best;
}

/* SWAP* (Vidal 2022): job u of route r1 and a nearby job w of route r2 exchanged, each put at its cheapest
 * feasible place in the other route (not necessarily where the other was). */
static int move_swap_star(State *S, int r1, int r2) {
    const Prob *P = &S->P;
    Route *A = &S->r[r1], *B = &S->r[r2];
    int *rest = S->pool; /* free outside a ruin-and-recreate step */
    int K = P->K < 10 ? P->K : 10;
    for (int i = 0; i < A->len; i++) {
        int u = A->s[i], tu = P->task_of[u];
        if (P->type[u] != 1 || !P->allowed[(size_t)tu * P->V + B->v]) continue;
        for (int q = 0; q < K; q++) {
            int tw = P->near[(size_t)tu * P->K + q];
            if (tw < 0 || S->route_of[tw] != r2) continue;
            int w = P->tnode[2 * tw];
            if (P->type[w] != 1 || !P->allowed[(size_t)tw * P->V + A->v]) continue;
            int j = 0;
            while (j < B->len && B->s[j] != w) j++;
            if (j == B->len) continue;
            double old = A->cost + B->cost;
            /* the cheapest either could do: each route without its job, plus the other's cheapest leg pair */
            double base_a = replaced(P, A, i, 1, B, 0, 0), base_b = replaced(P, B, j, 1, A, 0, 0);
            int n = 0;
            for (int c = 0; c < A->len; c++)
                if (c != i) rest[n++] = A->s[c];
            double ca = best_place(S, A->v, rest, n, base_a, w, S->seq);
            if (ca == INF || !gains(ca + base_b, old)) continue;
            n = 0;
            for (int c = 0; c < B->len; c++)
                if (c != j) rest[n++] = B->s[c];
            double cb = best_place(S, B->v, rest, n, base_b, u, S->seq2);
            if (cb == INF || !gains(ca + cb, old)) continue;
            if (take_pair(S, r1, S->seq, A->len, r2, S->seq2, B->len)) return 1;
        }
    }
    return 0;
}

/* OR-OPT: a chain of 1..MAX_CHAIN stops moved elsewhere in its own route (kept in order). */
static int move_or_opt(State *S, int r) {
    const Prob *P = &S->P;
    Route *A = &S->r[r];
    int v = A->v;
    int *rest = S->seq2;
    for (int l = 1; l <= MAX_CHAIN && l < A->len; l++)
        for (int i = 0; i + l <= A->len; i++) {
            double base = replaced(P, A, i, l, A, 0, 0);
            int n = 0;
            for (int q = 0; q < A->len; q++)
                if (q < i || q >= i + l) rest[n++] = A->s[q];
            int f = A->s[i], g = A->s[i + l - 1];
            double in = inner(P, v, A->s, i, i + l);
            for (int j = 0; j <= n; j++) {
                if (j == i) continue;
                int a = j ? rest[j - 1] : P->start[v], b = j < n ? rest[j] : P->end[v];
                double c = base - leg(P, v, a, b) + leg(P, v, a, f) + in + leg(P, v, g, b);
                if (!gains(c, A->cost)) continue;
                int m = 0;
                for (int q = 0; q < j; q++) S->seq[m++] = rest[q];
                for (int q = 0; q < l; q++) S->seq[m++] = A->s[i + q];
                for (int q = j; q < n; q++) S->seq[m++] = rest[q];
                if (take_one(S, r, S->seq, m)) return 1;
            }
        }
    return 0;
}

/* 2-OPT: the stops [i, j) of a route reversed (priced by walking them: the costs need not be symmetric). */
static int move_two_opt(State *S, int r) {
    const Prob *P = &S->P;
    Route *A = &S->r[r];
    int v = A->v;
    for (int i = 0; i + 2 <= A->len; i++)
        for (int j = i + 2; j <= A->len; j++) {
            int a = before_stop(P, A, i), b = j < A->len ? A->s[j] : P->end[v];
            double was = leg(P, v, a, A->s[i]) + inner(P, v, A->s, i, j) + leg(P, v, A->s[j - 1], b);
            double now = leg(P, v, a, A->s[j - 1]) + leg(P, v, A->s[i], b);
            for (int q = j - 1; q > i; q--) now += leg(P, v, A->s[q], A->s[q - 1]);
            if (!gains(A->cost - was + now, A->cost)) continue;
            for (int q = 0; q < A->len; q++) S->seq[q] = A->s[q];
            for (int lo = i, hi = j - 1; lo < hi; lo++, hi--) {
                int x = S->seq[lo];
                S->seq[lo] = S->seq[hi];
                S->seq[hi] = x;
            }
            if (take_one(S, r, S->seq, A->len)) return 1;
        }
    return 0;
}

/* Whether routes r1 and r2 come near each other (a stop of one among the ten nearest of a stop of the
 * other), or one of them is empty: the pairs the moves between routes try. */
static int near_routes(State *S, int r1, int r2) {
    const Prob *P = &S->P;
    Route *A = &S->r[r1];
    if (!A->len || !S->r[r2].len) return 1;
    int K = P->K < 10 ? P->K : 10;
    for (int i = 0; i < A->len; i++) {
        int t = P->task_of[A->s[i]];
        for (int q = 0; q < K; q++) {
            int u = P->near[(size_t)t * P->K + q];
            if (u >= 0 && S->route_of[u] == r2) return 1;
        }
    }
    return 0;
}

/* First-improvement descent with the moves of `mask` until none improves (or `until`, if set, passes);
 * an empty route is tried once per kind of vehicle. Returns the cost it saved. */
static double descend(State *S, int mask, double until) {
    const Prob *P = &S->P;
    double before = total_cost(S);
    int V = S->V;
    int improved = 1;
    while (improved) {
        improved = 0;
        for (int r1 = 0; r1 < V; r1++) {
            if (until > 0 && now_s() > until) goto out;
            if (!S->r[r1].len) continue;
            if ((mask & MOVE_OR_OPT) && move_or_opt(S, r1)) improved = 1;
            if ((mask & MOVE_TWO_OPT) && move_two_opt(S, r1)) improved = 1;
            S->kind_gen++;
            for (int r2 = 0; r2 < V && S->r[r1].len; r2++) {
                if (r2 == r1) continue;
                if (!S->r[r2].len) {
                    int k = P->kind[S->r[r2].v];
                    if (S->kind_mark[k] == S->kind_gen) continue;
                    S->kind_mark[k] = S->kind_gen;
                } else if (!near_routes(S, r1, r2)) {
                    continue;
                }
                if ((mask & MOVE_RELOCATE) && move_relocate(S, r1, r2)) improved = 1;
                if ((mask & MOVE_TWO_OPT_STAR) && S->r[r1].len && move_two_opt_star(S, r1, r2)) improved = 1;
                if (!S->r[r1].len || !S->r[r2].len) continue;
                if ((mask & MOVE_SWAP) && move_cross(S, r1, r2, 1)) improved = 1;
                if ((mask & MOVE_CROSS) && move_cross(S, r1, r2, MAX_CHAIN)) improved = 1;
                if ((mask & MOVE_SWAP_STAR) && move_swap_star(S, r1, r2)) improved = 1;
            }
        }
    }
out:
    S->cost = total_cost(S);
    return before - S->cost;
}

/* ------------------------------------------------------------------ the annealing */

static void all_pool(State *S, int *count) {
    int n = 0;
    for (int t = 0; t < S->P.T; t++)
        if (S->route_of[t] < 0 && S->servable[t]) S->pool[n++] = t;
    *count = n;
}

/* The unassigned tasks some vehicle may serve join the `count` removed ones (marked `gen`) in pool. */
static void refill(State *S, int gen, int *pool, int *count) {
    int n = *count;
    for (int t = 0; t < S->P.T; t++)
        if (S->route_of[t] < 0 && S->removed_mark[t] != gen && S->servable[t]) pool[n++] = t;
    *count = n;
}

static int pick_order(State *S) {
    int w = below(S, 11); /* SISR's weights: random 4, demand 4, far 2, close 1 */
    return w < 4 ? 0 : w < 8 ? 1 : w < 10 ? 2 : 3;
}

static void construct(State *S) {
    int count;
    all_pool(S, &count);
    int *pool = malloc(sizeof(int) * (size_t)(count + 1));
    memcpy(pool, S->pool, sizeof(int) * (size_t)count);
    int best_set = 0;
    double bp = 0, bc = 0, bk = 0;
    int *keep_len = malloc(sizeof(int) * (size_t)S->V), *keep = malloc(sizeof(int) * (size_t)(S->P.N + 1));
    for (int how = 0; how < 8; how++) {
        for (int r = 0; r < S->V; r++) {
            S->r[r].len = 0;
            refresh(&S->P, &S->r[r]);
        }
        for (int t = 0; t < S->P.T; t++) S->route_of[t] = -1;
        S->out_prio = 0;
        S->out_count = 0;
        for (int t = 0; t < S->P.T; t++) {
            S->out_prio += S->P.prio[t];
            S->out_count += task_size(&S->P, t);
        }
        memcpy(S->pool, pool, sizeof(int) * (size_t)count);
        begin_change(S);
        recreate(S, S->pool, count, how & 3, 0.0, how >= 4);
        double cost = total_cost(S);
        if (!best_set || compare(S->out_prio, S->out_count, cost, bp, bc, bk) < 0) {
            best_set = 1;
            bp = S->out_prio;
            bc = S->out_count;
            bk = cost;
            int off = 0;
            for (int r = 0; r < S->V; r++) {
                keep_len[r] = S->r[r].len;
                memcpy(keep + off, S->r[r].s, sizeof(int) * (size_t)S->r[r].len);
                off += S->r[r].len;
            }
        }
    }
    int off = 0;
    for (int t = 0; t < S->P.T; t++) S->route_of[t] = -1;
    for (int r = 0; r < S->V; r++) {
        Route *R = &S->r[r];
        R->len = keep_len[r];
        memcpy(R->s, keep + off, sizeof(int) * (size_t)R->len);
        off += R->len;
        refresh(&S->P, R);
        for (int i = 0; i < R->len; i++) S->route_of[S->P.task_of[R->s[i]]] = r;
    }
    S->out_prio = bp;
    S->out_count = bc;
    S->cost = bk;
    free(pool);
    free(keep_len);
    free(keep);
}

/* One ruin-and-recreate step; accepted by the annealing's rule, else undone. Returns 1 when accepted. */
static int step(State *S, double temperature) {
    int gen = (int)(++S->iterations & 0x3fffffff) + 1;
    begin_change(S);
    double p0 = S->out_prio, c0 = S->out_count, k0 = S->cost;
    int count = ruin(S, gen);
    int *pool = S->pool;
    refill(S, gen, pool, &count);
    int first = S->out_count > S->unservable && unif(S) < S->by_priority;
    recreate(S, pool, count, pick_order(S), S->blink, first);
    /* a route that lost stops may break a rule where the matrices break the triangle inequality */
    for (int i = 0; i < S->undo_count; i++) {
        Route *R = &S->r[S->undo_route[i]];
        if (R->len && !feasible_seq(S, R->v, R->s, R->len, NULL)) {
            undo_change(S);
            return 0;
        }
    }
    double cost = total_cost(S);
    int cmp = compare(S->out_prio, S->out_count, cost, p0, c0, k0);
    int accept;
    if (S->out_prio != p0 || S->out_count != c0)
        accept = cmp < 0;
    else
        accept = cost < k0 - temperature * log(unif(S) + 1e-300);
    if (!accept) {
        undo_change(S);
        return 0;
    }
    S->cost = cost;
    return 1;
}

/* Anneal for `seconds`, or for `steps` steps when steps > 0 (then the temperature falls by steps taken,
 * so a run repeats exactly for a seed). */
static void run_loop(State *S, double seconds, long steps, double t0, double t1, int *improved) {
    double begin = now_s(), end = begin + seconds;
    double ratio = t1 > 0 && t0 > 0 ? t1 / t0 : 1.0;
    *improved = 0;
    for (long done = 0;; done++) {
        double now = now_s();
        if (steps > 0 ? done >= steps : now >= end) break;
        double frac = steps > 0 ? (double)done / (double)steps : (now - begin) / seconds;
        double temperature = t0 > 0 ? t0 * pow(ratio, frac) : 0.0;
        if (!step(S, temperature)) continue;
        if (compare(S->out_prio, S->out_count, S->cost, S->best_prio, S->best_count, S->best_cost) < 0) {
            if (S->polish) {
                begin_change(S);
                descend(S, S->polish, steps > 0 ? 0.0 : end);
            }
            save_best(S);
            *improved = 1;
        }
    }
}

/* ------------------------------------------------------------------ Python */

static void free_state(PyObject *capsule) {
    State *S = PyCapsule_GetPointer(capsule, "fleetc.state");
    if (!S) return;
    Prob *P = &S->P;
    void *ptrs[] = {P->travel, P->cost, P->dist, P->tkind, P->ckind, P->start, P->end, P->max_tasks, P->kind,
                    P->shift0, P->shift1, P->cap, P->max_travel, P->max_dist, P->fixed, P->brk_first,
                    P->brk_count, P->brk_wfirst, P->brk_wcount, P->brk_dur, P->brk_wa, P->brk_wb, P->service,
                    P->win_a, P->win_b, P->change, P->init, P->win_first, P->win_count, P->type, P->partner,
                    P->task_of, P->tnode, P->prio, P->far, P->demand, P->allowed, P->near, S->route_of,
                    S->best_len, S->best_stops, S->seq, S->seq2, S->stamp, S->pool, S->removed_mark,
                    S->route_mark, S->kind_mark, S->key, S->saved_route_of, S->undo_route, S->undo_off,
                    S->undo_len, S->undo_stops, S->undo_mark, S->servable, S->suff};
    for (size_t i = 0; i < sizeof(ptrs) / sizeof(ptrs[0]); i++) free(ptrs[i]);
    if (S->r) {
        for (int r = 0; r < S->V; r++) {
            free(S->r[r].s);
            free(S->r[r].dep);
            free(S->r[r].lat);
            free(S->r[r].load);
            free(S->r[r].fmax);
            free(S->r[r].bmax);
            free(S->r[r].fw);
        }
        free(S->r);
    }
    free(S);
}

/* Copy item i of the tuple (a buffer of `count` items of `size` bytes) into fresh memory. */
static void *take(PyObject *tuple, Py_ssize_t i, size_t size, Py_ssize_t count) {
    PyObject *item = PyTuple_GetItem(tuple, i);
    if (!item) return NULL;
    Py_buffer b;
    if (PyObject_GetBuffer(item, &b, PyBUF_SIMPLE) < 0) return NULL;
    if (b.len != (Py_ssize_t)size * count) {
        PyErr_Format(PyExc_ValueError, "array %zd: %zd bytes, expected %zd", i, b.len, (Py_ssize_t)size * count);
        PyBuffer_Release(&b);
        return NULL;
    }
    void *out = malloc(b.len ? (size_t)b.len : 1);
    if (out) memcpy(out, b.buf, (size_t)b.len);
    PyBuffer_Release(&b);
    if (!out) PyErr_NoMemory();
    return out;
}

static Py_ssize_t buf_len(PyObject *tuple, Py_ssize_t i, size_t size) {
    PyObject *item = PyTuple_GetItem(tuple, i);
    if (!item) return -1;
    Py_buffer b;
    if (PyObject_GetBuffer(item, &b, PyBUF_SIMPLE) < 0) return -1;
    Py_ssize_t n = b.len / (Py_ssize_t)size;
    PyBuffer_Release(&b);
    return n;
}

/* The tuple's layout (fleet_search.native_arrays): (n, V, D, T, K, kt, kc, travel, cost, dist, tkind, ckind,
 * start, end, max_tasks, kind, shift0, shift1, cap, max_travel, max_dist, fixed, brk_first, brk_count,
 * brk_dur, brk_wfirst, brk_wcount, brk_wa, brk_wb, service, win_first, win_count, win_a, win_b, change, init,
 * type, partner, task_of, tnode, prio, far, demand, allowed, near) */
static PyObject *py_new(PyObject *self, PyObject *args) {
    PyObject *t;
    unsigned long long seed;
    if (!PyArg_ParseTuple(args, "O!K", &PyTuple_Type, &t, &seed)) return NULL;
    if (PyTuple_Size(t) != 45) return PyErr_Format(PyExc_ValueError, "expected 45 items");
    State *S = calloc(1, sizeof(State));
    if (!S) return PyErr_NoMemory();
    PyObject *capsule = PyCapsule_New(S, "fleetc.state", free_state);
    if (!capsule) {
        free(S);
        return NULL;
    }
    Prob *P = &S->P;
    long ints[7];
    for (int i = 0; i < 7; i++) {
        ints[i] = PyLong_AsLong(PyTuple_GetItem(t, i));
        if (ints[i] < 0 || PyErr_Occurred()) {
            PyErr_SetString(PyExc_ValueError, "bad sizes");
            Py_DECREF(capsule);
            return NULL;
        }
    }
    P->n = (int)ints[0];
    P->N = P->n + 1;
    P->V = S->V = (int)ints[1];
    P->D = (int)ints[2];
    P->T = (int)ints[3];
    P->K = (int)ints[4];
    if (P->D > 16) {
        PyErr_SetString(PyExc_ValueError, "more than 16 capacity dimensions");
        Py_DECREF(capsule);
        return NULL;
    }
    Py_ssize_t NN = (Py_ssize_t)P->N * P->N, V = P->V, D = P->D, N = P->N, T = P->T;
    Py_ssize_t nb = buf_len(t, 24, sizeof(double)), nbw = buf_len(t, 27, sizeof(double)),
               nw = buf_len(t, 32, sizeof(double));
    if (nb < 0 || nbw < 0 || nw < 0) {
        Py_DECREF(capsule);
        return NULL;
    }
#define TAKE(field, i, type, count)                                                                             \
    if (!(P->field = take(t, i, sizeof(type), count))) {                                                        \
        Py_DECREF(capsule);                                                                                     \
        return NULL;                                                                                            \
    }
    TAKE(travel, 7, double, ints[5] * NN);
    TAKE(cost, 8, double, ints[6] * NN);
    TAKE(dist, 9, double, NN);
    TAKE(tkind, 10, int, V);
    TAKE(ckind, 11, int, V);
    TAKE(start, 12, int, V);
    TAKE(end, 13, int, V);
    TAKE(max_tasks, 14, int, V);
    TAKE(kind, 15, int, V);
    TAKE(shift0, 16, double, V);
    TAKE(shift1, 17, double, V);
    TAKE(cap, 18, double, V * D);
    TAKE(max_travel, 19, double, V);
    TAKE(max_dist, 20, double, V);
    TAKE(fixed, 21, double, V);
    TAKE(brk_first, 22, int, V);
    TAKE(brk_count, 23, int, V);
    TAKE(brk_dur, 24, double, nb);
    TAKE(brk_wfirst, 25, int, nb);
    TAKE(brk_wcount, 26, int, nb);
    TAKE(brk_wa, 27, double, nbw);
    TAKE(brk_wb, 28, double, nbw);
    TAKE(service, 29, double, N);
    TAKE(win_first, 30, int, N);
    TAKE(win_count, 31, int, N);
    TAKE(win_a, 32, double, nw);
    TAKE(win_b, 33, double, nw);
    TAKE(change, 34, double, N * D);
    TAKE(init, 35, double, N * D);
    TAKE(type, 36, int, N);
    TAKE(partner, 37, int, N);
    TAKE(task_of, 38, int, N);
    TAKE(tnode, 39, int, 2 * T);
    TAKE(prio, 40, double, T);
    TAKE(far, 41, double, T);
    TAKE(demand, 42, double, T);
    TAKE(allowed, 43, unsigned char, T * V);
    TAKE(near, 44, int, T * P->K);
#undef TAKE
    for (int v = 0; v < P->V; v++) {
        if (P->brk_count[v] > 32) {
            PyErr_SetString(PyExc_ValueError, "more than 32 breaks on a vehicle");
            Py_DECREF(capsule);
            return NULL;
        }
        if (P->tkind[v] < 0 || P->tkind[v] >= ints[5] || P->ckind[v] < 0 || P->ckind[v] >= ints[6] ||
            P->start[v] < 0 || P->start[v] >= P->N || P->end[v] < 0 || P->end[v] >= P->N || P->kind[v] < 0 ||
            P->kind[v] >= P->V) {
            PyErr_SetString(PyExc_ValueError, "vehicle indices out of range");
            Py_DECREF(capsule);
            return NULL;
        }
    }
    S->avg_removed = 10.0;
    S->max_string = 10.0;
    S->blink = 0.01;
    S->polish = MOVE_ALL;
    S->by_priority = 0.5;
    S->rng = seed * 0x9E3779B97F4A7C15ULL + 0x2545F4914F6CDD1DULL;
    if (!S->rng) S->rng = 88172645463325252ULL;
    size_t cap = (size_t)N + 8;
    S->r = calloc((size_t)V, sizeof(Route));
    S->route_of = malloc(sizeof(int) * (size_t)(T + 1));
    S->best_len = calloc((size_t)V, sizeof(int));
    S->best_stops = malloc(sizeof(int) * cap);
    S->seq = malloc(sizeof(int) * cap);
    S->seq2 = malloc(sizeof(int) * cap);
    S->stamp = calloc(cap, sizeof(int));
    S->pool = malloc(sizeof(int) * (size_t)(T + cap));
    S->removed_mark = calloc((size_t)T + 1, sizeof(int));
    S->route_mark = calloc((size_t)V + 1, sizeof(int));
    S->kind_mark = calloc((size_t)V + 1, sizeof(int));
    S->key = malloc(sizeof(Item) * (size_t)(T + 1));
    S->saved_route_of = malloc(sizeof(int) * (size_t)(T + 1));
    S->undo_route = malloc(sizeof(int) * (size_t)(V + 1));
    S->undo_off = malloc(sizeof(int) * (size_t)(V + 1));
    S->undo_len = malloc(sizeof(int) * (size_t)(V + 1));
    S->undo_stops = malloc(sizeof(int) * cap);
    S->undo_mark = calloc((size_t)V + 1, sizeof(int));
    S->servable = calloc((size_t)T + 1, 1);
    S->suff = malloc(sizeof(double) * (cap + 2));
    if (!S->r || !S->route_of || !S->best_stops || !S->seq || !S->seq2 || !S->stamp || !S->pool ||
        !S->removed_mark || !S->route_mark || !S->kind_mark || !S->key || !S->saved_route_of || !S->undo_route ||
        !S->undo_off || !S->undo_len || !S->undo_stops || !S->undo_mark || !S->best_len || !S->servable || !S->suff) {
        Py_DECREF(capsule);
        return PyErr_NoMemory();
    }
    for (int v = 0; v < P->V; v++) {
        S->r[v].v = v;
        S->r[v].nb = P->brk_count[v];
        if (!grow(&S->r[v], 8, P->D)) {
            Py_DECREF(capsule);
            return PyErr_NoMemory();
        }
        refresh(P, &S->r[v]);
    }
    for (int q = 0; q < P->T; q++) {
        for (int v = 0; v < P->V && !S->servable[q]; v++) S->servable[q] = P->allowed[(size_t)q * P->V + v];
        if (!S->servable[q]) S->unservable += task_size(P, q);
    }
    S->out_prio = S->out_count = 0;
    for (int q = 0; q < P->T; q++) {
        S->route_of[q] = -1;
        S->out_prio += P->prio[q];
        S->out_count += task_size(P, q);
    }
    S->cost = 0;
    save_best(S);
    return capsule;
}

static State *state_of(PyObject *capsule) { return PyCapsule_GetPointer(capsule, "fleetc.state"); }

static PyObject *py_construct(PyObject *self, PyObject *args) {
    PyObject *c;
    if (!PyArg_ParseTuple(args, "O", &c)) return NULL;
    State *S = state_of(c);
    if (!S) return NULL;
    Py_BEGIN_ALLOW_THREADS construct(S);
    if (compare(S->out_prio, S->out_count, S->cost, S->best_prio, S->best_count, S->best_cost) < 0) save_best(S);
    Py_END_ALLOW_THREADS Py_RETURN_NONE;
}

static PyObject *py_load(PyObject *self, PyObject *args) {
    PyObject *c;
    Py_buffer lb, sb;
    if (!PyArg_ParseTuple(args, "Oy*y*", &c, &lb, &sb)) return NULL;
    State *S = state_of(c);
    PyObject *result = NULL;
    if (!S) goto done;
    const Prob *P = &S->P;
    if (lb.len != (Py_ssize_t)sizeof(int) * S->V) {
        PyErr_SetString(PyExc_ValueError, "one length per vehicle");
        goto done;
    }
    const int *lens = lb.buf, *stops = sb.buf;
    Py_ssize_t total = 0;
    for (int r = 0; r < S->V; r++) {
        if (lens[r] < 0) {
            PyErr_SetString(PyExc_ValueError, "negative length");
            goto done;
        }
        total += lens[r];
    }
    if (total * (Py_ssize_t)sizeof(int) != sb.len) {
        PyErr_SetString(PyExc_ValueError, "lengths do not add up to the stops");
        goto done;
    }
    int *seen = calloc((size_t)P->N, sizeof(int));
    int ok = 1, off = 0;
    for (Py_ssize_t i = 0; i < total && ok; i++) {
        int x = stops[i];
        if (x < 0 || x >= P->N || P->task_of[x] < 0 || seen[x]) ok = 0;
        else seen[x] = 1;
    }
    for (int r = 0; r < S->V && ok; r++) {
        for (int i = 0; i < lens[r] && ok; i++)
            ok = P->allowed[(size_t)P->task_of[stops[off + i]] * P->V + r];
        if (ok) ok = feasible_seq(S, r, stops + off, lens[r], NULL);
        off += lens[r];
    }
    free(seen);
    if (!ok) {
        result = Py_False;
        Py_INCREF(result);
        goto done;
    }
    off = 0;
    for (int q = 0; q < P->T; q++) S->route_of[q] = -1;
    S->out_prio = S->out_count = 0;
    for (int r = 0; r < S->V; r++) {
        Route *R = &S->r[r];
        grow(R, lens[r] + 1, P->D);
        R->len = lens[r];
        memcpy(R->s, stops + off, sizeof(int) * (size_t)lens[r]);
        off += lens[r];
        refresh(P, R);
        for (int i = 0; i < R->len; i++) S->route_of[P->task_of[R->s[i]]] = r;
    }
    for (int q = 0; q < P->T; q++)
        if (S->route_of[q] < 0) {
            S->out_prio += P->prio[q];
            S->out_count += task_size(P, q);
        }
    S->cost = total_cost(S);
    if (compare(S->out_prio, S->out_count, S->cost, S->best_prio, S->best_count, S->best_cost) < 0) save_best(S);
    result = Py_True;
    Py_INCREF(result);
done:
    PyBuffer_Release(&lb);
    PyBuffer_Release(&sb);
    return result;
}

static PyObject *py_routes(PyObject *self, PyObject *args) {
    PyObject *c;
    int best;
    if (!PyArg_ParseTuple(args, "Op", &c, &best)) return NULL;
    State *S = state_of(c);
    if (!S) return NULL;
    PyObject *lens = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)sizeof(int) * S->V);
    if (!lens) return NULL;
    int *l = (int *)PyBytes_AS_STRING(lens);
    int total = 0;
    for (int r = 0; r < S->V; r++) {
        l[r] = best ? S->best_len[r] : S->r[r].len;
        total += l[r];
    }
    PyObject *stops = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)sizeof(int) * total);
    if (!stops) {
        Py_DECREF(lens);
        return NULL;
    }
    int *s = (int *)PyBytes_AS_STRING(stops);
    if (best) {
        memcpy(s, S->best_stops, sizeof(int) * (size_t)total);
    } else {
        int off = 0;
        for (int r = 0; r < S->V; r++) {
            memcpy(s + off, S->r[r].s, sizeof(int) * (size_t)S->r[r].len);
            off += S->r[r].len;
        }
    }
    return Py_BuildValue("NN", lens, stops);
}

static PyObject *py_rank(PyObject *self, PyObject *args) {
    PyObject *c;
    int best;
    if (!PyArg_ParseTuple(args, "Op", &c, &best)) return NULL;
    State *S = state_of(c);
    if (!S) return NULL;
    if (best) return Py_BuildValue("ddd", S->best_prio, S->best_count, S->best_cost);
    return Py_BuildValue("ddd", S->out_prio, S->out_count, S->cost);
}

static PyObject *py_run(PyObject *self, PyObject *args) {
    PyObject *c;
    double seconds, t0, t1;
    long steps = 0;
    if (!PyArg_ParseTuple(args, "Oddd|l", &c, &seconds, &t0, &t1, &steps)) return NULL;
    State *S = state_of(c);
    if (!S) return NULL;
    int improved = 0;
    long before = S->iterations;
    if (seconds > 0 || steps > 0) {
        Py_BEGIN_ALLOW_THREADS run_loop(S, seconds, steps, t0, t1, &improved);
        Py_END_ALLOW_THREADS
    }
    return Py_BuildValue("Nl", PyBool_FromLong(improved), S->iterations - before);
}

static PyObject *py_configure(PyObject *self, PyObject *args) {
    PyObject *c;
    State *S;
    double avg_removed, max_string, blink, route_ruin = 0.0;
    int polish;
    double by_priority = 0.5;
    if (!PyArg_ParseTuple(args, "Odddi|dd", &c, &avg_removed, &max_string, &blink, &polish, &route_ruin, &by_priority))
        return NULL;
    if (!(S = state_of(c))) return NULL;
    if (avg_removed < 1 || max_string < 1 || blink < 0 || blink >= 1 || polish < 0 || polish > MOVE_ALL ||
        route_ruin < 0 || route_ruin > 1 || by_priority < 0 || by_priority > 1) {
        PyErr_SetString(PyExc_ValueError,
                        "avg_removed, max_string >= 1; 0 <= blink < 1; polish a mask of moves; route_ruin, by_priority in [0, 1]");
        return NULL;
    }
    S->avg_removed = avg_removed;
    S->max_string = max_string;
    S->blink = blink;
    S->polish = polish;
    S->route_ruin = route_ruin;
    S->by_priority = by_priority;
    Py_RETURN_NONE;
}

static PyObject *py_descend(PyObject *self, PyObject *args) {
    PyObject *c;
    int mask;
    if (!PyArg_ParseTuple(args, "Oi", &c, &mask)) return NULL;
    State *S = state_of(c);
    if (!S) return NULL;
    double gain;
    Py_BEGIN_ALLOW_THREADS begin_change(S);
    gain = descend(S, mask, 0.0);
    if (compare(S->out_prio, S->out_count, S->cost, S->best_prio, S->best_count, S->best_cost) < 0) save_best(S);
    Py_END_ALLOW_THREADS return PyFloat_FromDouble(gain);
}

static PyMethodDef methods[] = {
    {"new", py_new, METH_VARARGS, "A search state over a fleet problem's arrays."},
    {"construct", py_construct, METH_VARARGS, "Insert every task, cheapest first, in several orders."},
    {"load", py_load, METH_VARARGS, "Make given routes the current solution (False: a route breaks a rule)."},
    {"routes", py_routes, METH_VARARGS, "The current or best routes as (lengths, stops) bytes of int32."},
    {"rank", py_rank, METH_VARARGS, "The current or best (priority out, stops out, cost)."},
    {"run", py_run, METH_VARARGS, "Anneal over ruin and recreate for some seconds (or steps)."},
    {"configure", py_configure, METH_VARARGS, "Set the ruin's sizes, the blink rate and the polishing moves."},
    {"descend", py_descend, METH_VARARGS, "Local search with the given moves to a local optimum."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_fleetc", "The fleet search's compiled inner loop.",
                                    -1, methods};

PyMODINIT_FUNC PyInit__fleetc(void) {
    PyObject *m = PyModule_Create(&module);
    if (!m) return NULL;
    PyModule_AddIntConstant(m, "MOVE_RELOCATE", MOVE_RELOCATE);
    PyModule_AddIntConstant(m, "MOVE_SWAP", MOVE_SWAP);
    PyModule_AddIntConstant(m, "MOVE_TWO_OPT_STAR", MOVE_TWO_OPT_STAR);
    PyModule_AddIntConstant(m, "MOVE_CROSS", MOVE_CROSS);
    PyModule_AddIntConstant(m, "MOVE_SWAP_STAR", MOVE_SWAP_STAR);
    PyModule_AddIntConstant(m, "MOVE_OR_OPT", MOVE_OR_OPT);
    PyModule_AddIntConstant(m, "MOVE_TWO_OPT", MOVE_TWO_OPT);
    PyModule_AddIntConstant(m, "MOVE_ALL", MOVE_ALL);
    return m;
}
