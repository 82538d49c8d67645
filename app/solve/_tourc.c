/* The TSP engine's inner loop in C: the same moves as app/solve/tsp/engine.py's TourSearch, about fifty
 * times faster, so the iterated local search makes fifty times as many kicks in the same time.
 *
 * improve(matrix, size, tour, best, pos, neigh, k, k2, kick_segment, depth, seed, seconds, slack, descend_first)
 *   matrix: float64[size*size], row-major; tour: int32[n], the current tour (in/out); best: int32[n] (out);
 *   pos: int32[size] (scratch); neigh: int32[size*k], each node's k nearest tour nodes, nearest first (-1 pads).
 * Descends from a queue of active nodes with Lin-Kernighan moves `depth` flips deep (breadth 5, 3, 1; depth 0:
 * 2-opt and sequential 3-opt with k2 second joins) and Or-opt (segments of 1-3 stops), then makes
 * double-bridge kicks (two adjacent segments of up to kick_segment stops swapped), keeping a kicked tour when
 * it is not longer than the current one or within `slack` (a fraction) of the best, until `seconds` pass.
 * Returns (best length, current length, kicks). The GIL is released while it runs.
 *
 * penalties(matrix, size, nodes, pi, upper, seconds) -> (bound, iterations)
 *   Held-Karp subgradient ascent on the 1-trees of the nodes (int32[n]; nodes[0] the special node), writing
 *   the best node penalties found into pi (float64[n]); `upper` (a tour's length) sizes the steps.
 *
 * alpha_nearest(matrix, size, nodes, pi, k, out)
 *   Each node's k alpha-nearest nodes under those penalties (LKH's candidates), written into out
 *   (int32[size*k]) at the rows of `nodes`: on pr1002 5 of them beat 8 nearest by d(i,j) + pi_i + pi_j.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#define EPS 1e-9
#define KICKS_PER_CHECK 20

typedef struct {
    const double *d;
    Py_ssize_t size;
    int n;
    int *tour;
    int *pos;
    const int *neigh;
    int k;
    int k2;
    char *active;
    int *queue;
    int qhead;
    int qcount;
    int qcap;
    double length;
    uint64_t rng;
    int *scratch;
    int *flips; /* (i, j) of each reversal since the move began, for undoing it */
    int nflips;
    int capflips;
    int recording;
    int depth;
} Search;

static inline double D(const Search *s, int a, int b) { return s->d[(Py_ssize_t)a * s->size + b]; }

static inline int wrap(int i, int n) { return i >= n ? i - n : (i < 0 ? i + n : i); }

static uint64_t next_random(Search *s) {
    uint64_t x = s->rng;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    s->rng = x;
    return x * 0x2545F4914F6CDD1DULL;
}

static int random_between(Search *s, int lo, int hi) { /* inclusive */
    return lo + (int)(next_random(s) % (uint64_t)(hi - lo + 1));
}

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void push(Search *s, int v) {
    if (s->active[v]) return;
    s->active[v] = 1;
    s->queue[(s->qhead + s->qcount) % s->qcap] = v;
    s->qcount++;
}

static int pop(Search *s) {
    int v = s->queue[s->qhead];
    s->qhead = (s->qhead + 1) % s->qcap;
    s->qcount--;
    s->active[v] = 0;
    return v;
}

/* Reverse tour positions i..j (cyclic), or the complement when that is shorter (the same cycle). */
static void reverse(Search *s, int i, int j) {
    int n = s->n;
    if (s->recording && s->nflips < s->capflips) {
        s->flips[2 * s->nflips] = i;
        s->flips[2 * s->nflips + 1] = j;
        s->nflips++;
    }
    int *tour = s->tour, *pos = s->pos;
    int inner = wrap(j - i, n) + 1;
    if (2 * inner > n) {
        int ni = wrap(j + 1, n), nj = wrap(i - 1, n);
        i = ni;
        j = nj;
        inner = n - inner;
    }
    for (int m = 0; m < inner / 2; m++) {
        int a = tour[i], b = tour[j];
        tour[i] = b;
        pos[b] = i;
        tour[j] = a;
        pos[a] = j;
        i = i + 1 < n ? i + 1 : 0;
        j = j > 0 ? j - 1 : n - 1;
    }
}

/* Replace edges {x1,x2}, {y1,y2} (x1->x2 and y1->y2 the same way round) by {x1,y1}, {x2,y2}. */
static void two_opt(Search *s, int x1, int x2, int y1, int y2) {
    if (s->tour[wrap(s->pos[x1] + 1, s->n)] == x2)
        reverse(s, s->pos[x2], s->pos[y1]);
    else
        reverse(s, s->pos[x1], s->pos[y2]);
}

static int improve_3opt(Search *s, int t1) {
    int n = s->n, k = s->k, k2 = s->k2;
    const int *tour = s->tour, *pos = s->pos;
    int p1 = pos[t1];
    double best = -EPS;
    int mv[6] = {-1, -1, -1, -1, -1, -1};
    for (int si = 0; si < 2; si++) {
        int step = si == 0 ? 1 : -1;
        int t2 = tour[wrap(p1 + step, n)];
        int p2 = pos[t2];
        double g0 = D(s, t1, t2);
        const int *row2 = s->neigh + (Py_ssize_t)t2 * k;
        for (int a = 0; a < k; a++) {
            int t3 = row2[a];
            if (t3 < 0) break;
            double g1 = g0 - D(s, t2, t3);
            if (g1 <= EPS) break;
            if (t3 == t1) continue;
            int p3 = pos[t3];
            int t4 = tour[wrap(p3 - step, n)];
            if (t4 == t2) continue;
            double d34 = D(s, t3, t4);
            double delta = D(s, t4, t1) - g1 - d34;
            if (delta < best) {
                best = delta;
                mv[0] = t1; mv[1] = t2; mv[2] = t3; mv[3] = t4; mv[4] = -1; mv[5] = -1;
            }
            double g2 = g1 + d34;
            int span = ((pos[t4] - p2) * step % n + n) % n;
            const int *row4 = s->neigh + (Py_ssize_t)t4 * k;
            for (int b = 0; b < k2; b++) {
                int t5 = row4[b];
                if (t5 < 0) break;
                double g2b = g2 - D(s, t4, t5);
                if (g2b <= EPS) break;
                if (t5 == t1 || t5 == t3) continue;
                int p5 = pos[t5];
                int t6;
                if ((((p5 - p2) * step) % n + n) % n <= span) {
                    t6 = tour[wrap(p5 + step, n)];
                    if (t6 == t4) continue;
                } else {
                    t6 = tour[wrap(p5 - step, n)];
                }
                delta = D(s, t6, t1) - g2b - D(s, t5, t6);
                if (delta < best) {
                    best = delta;
                    mv[0] = t1; mv[1] = t2; mv[2] = t3; mv[3] = t4; mv[4] = t5; mv[5] = t6;
                }
            }
        }
    }
    if (mv[0] < 0) return 0;
    two_opt(s, mv[0], mv[1], mv[3], mv[2]);
    if (mv[4] >= 0) {
        two_opt(s, mv[0], mv[3], mv[5], mv[4]);
        push(s, mv[4]);
        push(s, mv[5]);
    }
    s->length += best;
    for (int q = 0; q < 4; q++) push(s, mv[q]);
    return 1;
}


#define MAX_DEPTH 16
static const int BREADTH[3] = {5, 3, 1};

/* Undo reversals back to `mark` (reversing the same positions again restores them). */
static void undo_to(Search *s, int mark) {
    s->recording = 0;
    while (s->nflips > mark) {
        s->nflips--;
        reverse(s, s->flips[2 * s->nflips], s->flips[2 * s->nflips + 1]);
    }
    s->recording = 1;
}

typedef struct {
    int t3, t4;
    double score;
} Choice;

/* The best `want` next steps from t2 (t1 fixed, g the gain so far): t3 near t2 with a positive partial gain,
 * t4 its tour neighbour such that flipping closes a tour, ranked by g - d(t2,t3) + d(t3,t4). */
static int choices(Search *s, int t1, int t2, double g, Choice *out, int want) {
    int n = s->n, k = s->k, step = s->tour[wrap(s->pos[t1] + 1, n)] == t2 ? 1 : -1;
    int m = 0;
    const int *row = s->neigh + (Py_ssize_t)t2 * k;
    for (int a = 0; a < k; a++) {
        int t3 = row[a];
        if (t3 < 0) break;
        double g1 = g - D(s, t2, t3);
        if (g1 <= EPS) break;
        if (t3 == t1) continue;
        int t4 = s->tour[wrap(s->pos[t3] - step, n)];
        if (t4 == t2 || t3 == s->tour[wrap(s->pos[t2] + step, n)]) continue;
        double score = g1 + D(s, t3, t4);
        int q = m < want ? m++ : want;
        if (q == want) {
            if (score <= out[want - 1].score) continue;
            q = want - 1;
        }
        while (q > 0 && out[q - 1].score < score) {
            out[q] = out[q - 1];
            q--;
        }
        out[q].t3 = t3;
        out[q].t4 = t4;
        out[q].score = score;
    }
    return m;
}

/* One Lin-Kernighan step and everything deeper: flip, note the best closing gain, go on from t4. Returns the
 * best total gain found at or below this level (> EPS: the tour holds that improvement, else it is undone). */
static double lk_step(Search *s, int t1, int t2, double g, int level) {
    Choice opts[5];
    int width = level < 3 ? BREADTH[level] : 1;
    int m = choices(s, t1, t2, g, opts, width);
    for (int c = 0; c < m; c++) {
        int t3 = opts[c].t3, t4 = opts[c].t4;
        int mark = s->nflips;
        two_opt(s, t1, t2, t4, t3);
        double g2 = opts[c].score; /* g - d(t2,t3) + d(t3,t4) */
        double close = g2 - D(s, t4, t1);
        double deeper = level + 1 < s->depth ? lk_step(s, t1, t4, g2, level + 1) : -1.0;
        if (deeper > EPS && deeper >= close) return deeper;
        if (close > EPS) {
            undo_to(s, mark + 1); /* keep this flip only */
            return close;
        }
        undo_to(s, mark);
    }
    return 0.0;
}

/* Lin-Kernighan from t1, both ways round; the first improving move is kept. */
static int improve_lk(Search *s, int t1) {
    for (int si = 0; si < 2; si++) {
        int t2 = s->tour[wrap(s->pos[t1] + (si == 0 ? 1 : -1), s->n)];
        s->nflips = 0;
        s->recording = 1;
        double gain = lk_step(s, t1, t2, D(s, t1, t2), 0);
        s->recording = 0;
        if (gain > EPS) {
            s->length -= gain;
            for (int f = 0; f < s->nflips; f++) {
                int a = s->flips[2 * f], b = s->flips[2 * f + 1];
                push(s, s->tour[a]);
                push(s, s->tour[b]);
                push(s, s->tour[wrap(a - 1, s->n)]);
                push(s, s->tour[wrap(b + 1, s->n)]);
            }
            push(s, t1);
            return 1;
        }
    }
    return 0;
}

static const int SEG_LO[5] = {0, 0, -1, 0, -2};
static const int SEG_HI[5] = {0, 1, 0, 2, 0};

/* Move a segment of 1-3 stops that ends at `a` next to a neighbour of one of its ends. */
static int improve_oropt(Search *s, int a) {
    int n = s->n, k = s->k;
    const int *tour = s->tour, *pos = s->pos;
    int pa = pos[a];
    double best = -EPS;
    int mv[7] = {-1, -1, -1, -1, -1, -1, -1};
    if (n < 8) return 0;
    for (int q = 0; q < 5; q++) {
        int length = SEG_HI[q] - SEG_LO[q] + 1;
        int i = wrap(pa + SEG_LO[q], n), j = wrap(pa + SEG_HI[q], n);
        int s1 = tour[i], s2 = tour[j];
        int p = tour[wrap(i - 1, n)], nx = tour[wrap(j + 1, n)];
        double gain = D(s, p, s1) + D(s, s2, nx) - D(s, p, nx);
        if (gain <= EPS) continue;
        for (int e = 0; e < (length > 1 ? 2 : 1); e++) {
            int x = e == 0 ? s1 : s2, other = e == 0 ? s2 : s1;
            const int *row = s->neigh + (Py_ssize_t)x * k;
            for (int m = 0; m < k; m++) {
                int c = row[m];
                if (c < 0) break;
                double d_xc = D(s, x, c);
                if (d_xc >= gain) break;
                int pc = pos[c];
                if (wrap(pc - i, n) < length) continue;
                int c_succ = tour[wrap(pc + 1, n)];
                if (c != p && c != nx && c_succ != p) { /* c -> x ... other -> c_succ */
                    double delta = d_xc + D(s, other, c_succ) - D(s, c, c_succ) - gain;
                    if (delta < best) {
                        best = delta;
                        mv[0] = s1; mv[1] = s2; mv[2] = p; mv[3] = nx; mv[4] = c; mv[5] = c_succ; mv[6] = x;
                    }
                }
                int c_pred = tour[wrap(pc - 1, n)];
                if (c != nx && c != p && c_pred != nx) { /* c_pred -> other ... x -> c */
                    double delta = d_xc + D(s, other, c_pred) - D(s, c_pred, c) - gain;
                    if (delta < best) {
                        best = delta;
                        mv[0] = s1; mv[1] = s2; mv[2] = p; mv[3] = nx; mv[4] = c_pred; mv[5] = c; mv[6] = other;
                    }
                }
            }
        }
    }
    if (mv[0] < 0) return 0;
    int s1 = mv[0], s2 = mv[1], p = mv[2], nx = mv[3], c = mv[4], d = mv[5], first = mv[6];
    two_opt(s, p, s1, c, d);
    two_opt(s, p, c, nx, s2);
    if (first == s1 && s1 != s2) two_opt(s, c, s2, s1, d);
    s->length += best;
    push(s, s1); push(s, s2); push(s, p); push(s, nx); push(s, c); push(s, d);
    return 1;
}

static void descend(Search *s) {
    while (s->qcount > 0) {
        int a = pop(s);
        if ((s->depth > 0 ? improve_lk(s, a) : improve_3opt(s, a)) || improve_oropt(s, a)) push(s, a);
    }
}

/* A double bridge: swap two adjacent segments of up to `segment` stops at a random place; 0 when a cut would
 * remove the fixed (negative) edge. */
static int kick(Search *s, int segment) {
    int n = s->n;
    int *tour = s->tour, *pos = s->pos;
    int top = (n - 2) / 3;
    if (top > segment) top = segment;
    if (top < 1) top = 1;
    int l1 = random_between(s, 1, top), l2 = random_between(s, 1, top);
    if (n - l1 - l2 <= 0) return 0;
    int i = random_between(s, 0, n - l1 - l2 - 1);
    int j = i + l1, kk = i + l1 + l2;
    int after = tour[wrap(kk + 1, n)];
    int a = tour[i], b0 = tour[i + 1], b1 = tour[j], c0 = tour[j + 1], c1 = tour[kk];
    double removed = D(s, a, b0) + D(s, b1, c0) + D(s, c1, after);
    if (removed < 0) return 0;
    int m = 0;
    for (int q = j + 1; q <= kk; q++) s->scratch[m++] = tour[q];
    for (int q = i + 1; q <= j; q++) s->scratch[m++] = tour[q];
    for (int q = 0; q < m; q++) {
        tour[i + 1 + q] = s->scratch[q];
        pos[s->scratch[q]] = i + 1 + q;
    }
    s->length += D(s, a, c0) + D(s, c1, b0) + D(s, b1, after) - removed;
    push(s, a); push(s, b0); push(s, b1); push(s, c0); push(s, c1); push(s, after);
    return 1;
}

static double tour_length(const Search *s) {
    double total = 0.0;
    for (int i = 0; i < s->n; i++) total += D(s, s->tour[i], s->tour[wrap(i + 1, s->n)]);
    return total;
}

static PyObject *improve(PyObject *self, PyObject *args) {
    (void)self;
    Py_buffer mbuf, tbuf, bbuf, pbuf, nbuf;
    Py_ssize_t size;
    int k, k2, segment, depth, descend_first;
    unsigned long long seed;
    double seconds, slack;
    if (!PyArg_ParseTuple(args, "y*nw*w*w*y*iiiiKddp", &mbuf, &size, &tbuf, &bbuf, &pbuf, &nbuf, &k, &k2, &segment,
                          &depth, &seed, &seconds, &slack, &descend_first))
        return NULL;
    PyObject *result = NULL;
    int n = (int)(tbuf.len / (Py_ssize_t)sizeof(int));
    int *saved_tour = NULL;
    Search s;
    memset(&s, 0, sizeof s);
    if (mbuf.len != size * size * (Py_ssize_t)sizeof(double) || pbuf.len != size * (Py_ssize_t)sizeof(int) ||
        bbuf.len != tbuf.len || nbuf.len != size * k * (Py_ssize_t)sizeof(int) || n < 4 || n > size || k < 1 ||
        k2 < 0 || k2 > k || depth < 0 || depth > MAX_DEPTH) {
        PyErr_SetString(PyExc_ValueError, "improve: buffer sizes or parameters do not match");
        goto done;
    }
    s.d = (const double *)mbuf.buf;
    s.size = size;
    s.n = n;
    s.tour = (int *)tbuf.buf;
    s.pos = (int *)pbuf.buf;
    s.neigh = (const int *)nbuf.buf;
    s.k = k;
    s.k2 = k2;
    s.depth = depth;
    s.qcap = (int)size;
    s.capflips = 4 * MAX_DEPTH;
    s.rng = seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL;
    if (s.rng == 0) s.rng = 1;
    s.active = PyMem_RawCalloc((size_t)size, 1);
    s.queue = PyMem_RawMalloc(sizeof(int) * (size_t)size);
    s.scratch = PyMem_RawMalloc(sizeof(int) * (size_t)n);
    s.flips = PyMem_RawMalloc(sizeof(int) * 2 * (size_t)s.capflips);
    saved_tour = PyMem_RawMalloc(sizeof(int) * (size_t)n);
    if (!s.active || !s.queue || !s.scratch || !s.flips || !saved_tour) {
        PyErr_NoMemory();
        goto done;
    }
    for (int i = 0; i < n; i++) {
        int v = s.tour[i];
        if (v < 0 || v >= size) {
            PyErr_SetString(PyExc_ValueError, "improve: tour node out of range");
            goto done;
        }
        s.pos[v] = i;
    }
    long long kicks = 0;
    double best, current;
    int *best_tour = (int *)bbuf.buf;
    Py_BEGIN_ALLOW_THREADS
    double deadline = now_s() + seconds;
    s.length = tour_length(&s);
    if (descend_first) {
        for (int i = 0; i < n; i++) push(&s, s.tour[i]);
        descend(&s);
    }
    memcpy(saved_tour, s.tour, sizeof(int) * (size_t)n);
    memcpy(best_tour, s.tour, sizeof(int) * (size_t)n);
    best = current = s.length;
    while (now_s() < deadline) {
        for (int r = 0; r < KICKS_PER_CHECK; r++) {
            kicks++;
            if (!kick(&s, segment)) continue;
            descend(&s);
            if (s.length <= current + EPS || s.length < best + slack * best) {
                current = s.length;
                memcpy(saved_tour, s.tour, sizeof(int) * (size_t)n);
                if (current < best - EPS) {
                    best = current;
                    memcpy(best_tour, s.tour, sizeof(int) * (size_t)n);
                }
            } else {
                memcpy(s.tour, saved_tour, sizeof(int) * (size_t)n);
                for (int i = 0; i < n; i++) s.pos[s.tour[i]] = i;
                s.length = current;
            }
        }
    }
    Py_END_ALLOW_THREADS
    result = Py_BuildValue("ddL", best, current, kicks);
done:
    PyMem_RawFree(s.active);
    PyMem_RawFree(s.queue);
    PyMem_RawFree(s.scratch);
    PyMem_RawFree(s.flips);
    PyMem_RawFree(saved_tour);
    PyBuffer_Release(&mbuf);
    PyBuffer_Release(&tbuf);
    PyBuffer_Release(&bbuf);
    PyBuffer_Release(&pbuf);
    PyBuffer_Release(&nbuf);
    return result;
}

/* Prim's minimum spanning tree on node positions 1..n-1 under d(i,j) + pi_i + pi_j (dense): each node's tree
 * parent, the cost of its edge to it in `up`, and the order nodes joined in `order` (order[0] = 1, the root;
 * a parent always joins before its child). Returns the tree's weight. */
static double spanning_tree(const double *d, Py_ssize_t size, const int *nodes, int n, const double *pi,
                            double *key, int *parent, double *up, int *order, char *done) {
    for (int v = 0; v < n; v++) {
        key[v] = 1e300;
        parent[v] = -1;
        done[v] = 0;
    }
    double weight = 0.0;
    int u = 1;
    done[1] = 1;
    order[0] = 1;
    for (int added = 1; added < n - 1; added++) {
        const double *row = d + (Py_ssize_t)nodes[u] * size;
        int next = -1;
        double low = 1e300;
        for (int v = 2; v < n; v++) {
            if (done[v]) continue;
            double c = row[nodes[v]] + pi[u] + pi[v];
            if (parent[v] < 0 || c < key[v]) { /* the first edge counts whatever its cost: no -1 parent */
                key[v] = c;
                parent[v] = u;
            }
            if (next < 0 || key[v] < low) { /* a node is always chosen, even among NaN or infinite keys */
                low = key[v];
                next = v;
            }
        }
        done[next] = 1;
        up[next] = low;
        order[added] = next;
        weight += low;
        u = next;
    }
    return weight;
}

/* Node 0's two cheapest penalised edges, the 1-tree's: positions *a, *b at costs *ca <= *cb. */
static void two_cheapest(const double *d, Py_ssize_t size, const int *nodes, int n, const double *pi, int *a, int *b,
                         double *ca, double *cb) {
    const double *row0 = d + (Py_ssize_t)nodes[0] * size;
    *a = *b = -1;
    *ca = *cb = 1e300;
    for (int v = 1; v < n; v++) {
        double c = row0[nodes[v]] + pi[0] + pi[v];
        if (*a < 0 || c < *ca) { /* as in spanning_tree: both ends found whatever the costs */
            *cb = *ca; *b = *a; *ca = c; *a = v;
        } else if (*b < 0 || c < *cb) {
            *cb = c; *b = v;
        }
    }
}

/* The minimum 1-tree on d(i,j) + pi_i + pi_j over node positions 0..n-1 (the spanning tree on 1..n-1, then
 * node 0's two cheapest edges): its weight, and each node's degree in `degree`. */
static double one_tree(const double *d, Py_ssize_t size, const int *nodes, int n, const double *pi, int *degree,
                       double *key, int *parent, double *up, int *order, char *done) {
    double weight = spanning_tree(d, size, nodes, n, pi, key, parent, up, order, done);
    for (int v = 0; v < n; v++) degree[v] = 0;
    for (int v = 2; v < n; v++) {
        degree[v]++;
        degree[parent[v]]++;
    }
    int a, b;
    double ca, cb;
    two_cheapest(d, size, nodes, n, pi, &a, &b, &ca, &cb);
    degree[0] = 2;
    degree[a]++;
    degree[b]++;
    return weight + ca + cb;
}

/* Every node a row of the matrix; else a ValueError with `message` and 0. */
static int nodes_in_range(const int *nodes, int n, Py_ssize_t size, const char *message) {
    for (int v = 0; v < n; v++) {
        if (nodes[v] < 0 || nodes[v] >= size) {
            PyErr_SetString(PyExc_ValueError, message);
            return 0;
        }
    }
    return 1;
}

/* Every distance among the nodes finite; else a ValueError with `message` and 0. The spec bounds every distance,
 * so this is the second line: a future gap fails the one solve with a reason instead of the process. */
static int distances_finite(const double *d, Py_ssize_t size, const int *nodes, int n, const char *message) {
    for (int i = 0; i < n; i++) {
        const double *row = d + (Py_ssize_t)nodes[i] * size;
        for (int j = 0; j < n; j++) {
            if (!isfinite(row[nodes[j]])) {
                PyErr_SetString(PyExc_ValueError, message);
                return 0;
            }
        }
    }
    return 1;
}

static PyObject *penalties(PyObject *self, PyObject *args) {
    (void)self;
    Py_buffer mbuf, nbuf, pbuf;
    Py_ssize_t size;
    double upper, seconds;
    if (!PyArg_ParseTuple(args, "y*ny*w*dd", &mbuf, &size, &nbuf, &pbuf, &upper, &seconds)) return NULL;
    PyObject *result = NULL;
    int n = (int)(nbuf.len / (Py_ssize_t)sizeof(int));
    const int *nodes = (const int *)nbuf.buf;
    double *pi = (double *)pbuf.buf;
    double *work = NULL;
    int *ints = NULL;
    char *done = NULL;
    if (mbuf.len != size * size * (Py_ssize_t)sizeof(double) || pbuf.len != n * (Py_ssize_t)sizeof(double) ||
        n < 4 || n > size) {
        PyErr_SetString(PyExc_ValueError, "penalties: buffer sizes do not match");
        goto done;
    }
    if (!nodes_in_range(nodes, n, size, "penalties: node out of range")) goto done;
    if (!distances_finite((const double *)mbuf.buf, size, nodes, n, "penalties: a distance is not finite")) goto done;
    work = PyMem_RawMalloc(sizeof(double) * 5 * (size_t)n); /* pi now, key, previous direction, direction, up */
    ints = PyMem_RawMalloc(sizeof(int) * 3 * (size_t)n);    /* degree, parent, order */
    done = PyMem_RawMalloc((size_t)n);
    if (!work || !ints || !done) {
        PyErr_NoMemory();
        goto done;
    }
    double best = -1e300;
    long iterations = 0;
    Py_BEGIN_ALLOW_THREADS
    const double *d = (const double *)mbuf.buf;
    double *now = work, *key = work + n, *previous = work + 2 * n, *direction = work + 3 * n, *up = work + 4 * n;
    int *degree = ints, *parent = ints + n, *order = ints + 2 * n;
    for (int v = 0; v < n; v++) now[v] = previous[v] = pi[v] = 0.0;
    /* the step rule of app/solve/bounds.py's subgradient: halve after `patience` steps without a better bound */
    double scale = 1.0;
    int patience = n / 4 < 10 ? 10 : (n / 4 > 20 ? 20 : n / 4), stale = 0;
    double deadline = now_s() + seconds;
    while (scale >= 1e-5) {
        iterations++;
        double value = one_tree(d, size, nodes, n, now, degree, key, parent, up, order, done);
        double total = 0.0;
        for (int v = 0; v < n; v++) total += now[v];
        value -= 2.0 * total;
        if (!isfinite(value)) break; /* a step overflowed: keep the last finite penalties and their bound */
        if (value > best + 1e-12 * (best > 1.0 ? best : 1.0)) {
            best = value;
            stale = 0;
            memcpy(pi, now, sizeof(double) * (size_t)n);
        } else if (++stale >= patience) {
            scale /= 2;
            stale = 0;
        }
        double norm = 0.0;
        int tour = 1;
        for (int v = 1; v < n; v++) {
            double g = degree[v] - 2;
            if (g != 0) tour = 0;
            direction[v] = 0.7 * g + 0.3 * previous[v];
            norm += direction[v] * direction[v];
        }
        if (tour || norm == 0.0 || now_s() >= deadline) break;
        double gap = upper - value;
        double floor_gap = 1e-9 * (upper > 1.0 ? upper : 1.0);
        double t = scale * (gap > floor_gap ? gap : floor_gap) / norm;
        for (int v = 1; v < n; v++) {
            now[v] += t * direction[v];
            previous[v] = direction[v];
        }
    }
    Py_END_ALLOW_THREADS
    result = Py_BuildValue("dl", best, iterations);
done:
    PyMem_RawFree(work);
    PyMem_RawFree(ints);
    PyMem_RawFree(done);
    PyBuffer_Release(&mbuf);
    PyBuffer_Release(&nbuf);
    PyBuffer_Release(&pbuf);
    return result;
}

/* Each node's k alpha-nearest nodes (LKH's candidates): alpha(i,j) is how much the minimum 1-tree on
 * d(i,j) + pi_i + pi_j grows when it must hold edge (i,j): 0 for its own edges, else the edge's cost less the
 * costliest tree edge on the path it closes (for node 0, less the dearer of its two tree edges). Ranked by
 * alpha, then by the penalised cost. Per node one sweep of the tree in the order Prim built it (LKH's way):
 * O(n^2) time, O(n) space. */
typedef struct {
    double alpha, cost;
    int node;
} Ranked;

static void keep_smallest(Ranked *best, int *count, int k, double alpha, double cost, int node) {
    int q = *count;
    if (q == k) {
        Ranked *last = &best[k - 1];
        if (alpha > last->alpha || (alpha == last->alpha && cost >= last->cost)) return;
        q = k - 1;
    } else {
        (*count)++;
    }
    while (q > 0 && (best[q - 1].alpha > alpha || (best[q - 1].alpha == alpha && best[q - 1].cost > cost))) {
        best[q] = best[q - 1];
        q--;
    }
    best[q].alpha = alpha;
    best[q].cost = cost;
    best[q].node = node;
}

static PyObject *alpha_nearest(PyObject *self, PyObject *args) {
    (void)self;
    Py_buffer mbuf, nbuf, pbuf, obuf;
    Py_ssize_t size;
    int k;
    if (!PyArg_ParseTuple(args, "y*ny*y*iw*", &mbuf, &size, &nbuf, &pbuf, &k, &obuf)) return NULL;
    PyObject *result = NULL;
    int n = (int)(nbuf.len / (Py_ssize_t)sizeof(int));
    const int *nodes = (const int *)nbuf.buf;
    const double *pi = (const double *)pbuf.buf;
    int *out = (int *)obuf.buf;
    double *work = NULL;
    int *ints = NULL;
    char *done = NULL;
    Ranked *best = NULL;
    if (mbuf.len != size * size * (Py_ssize_t)sizeof(double) || pbuf.len != n * (Py_ssize_t)sizeof(double) ||
        obuf.len != size * k * (Py_ssize_t)sizeof(int) || n < 4 || n > size || k < 1 || k > n - 1) {
        PyErr_SetString(PyExc_ValueError, "alpha_nearest: buffer sizes do not match");
        goto done;
    }
    if (!nodes_in_range(nodes, n, size, "alpha_nearest: node out of range")) goto done;
    if (!distances_finite((const double *)mbuf.buf, size, nodes, n, "alpha_nearest: a distance is not finite"))
        goto done;
    for (int v = 0; v < n; v++) {
        if (!isfinite(pi[v])) {
            PyErr_SetString(PyExc_ValueError, "alpha_nearest: a penalty is not finite");
            goto done;
        }
    }
    work = PyMem_RawMalloc(sizeof(double) * 5 * (size_t)n);
    ints = PyMem_RawMalloc(sizeof(int) * 6 * (size_t)n);
    done = PyMem_RawMalloc((size_t)n);
    best = PyMem_RawMalloc(sizeof(Ranked) * (size_t)k);
    if (!work || !ints || !done || !best) {
        PyErr_NoMemory();
        goto done;
    }
    Py_BEGIN_ALLOW_THREADS
    const double *d = (const double *)mbuf.buf;
    /* by position: key, edge to the tree parent; by rank (the order Prim added the node): beta, edge, pi */
    double *key = work, *up = work + n, *beta = work + 2 * n, *up_r = work + 3 * n, *pi_r = work + 4 * n;
    int *parent = ints, *order = ints + n, *rank = ints + 2 * n, *parent_r = ints + 3 * n, *node_r = ints + 4 * n;
    int *mark = ints + 5 * n;
    int m = n - 1; /* tree nodes: positions 1..n-1, ranks 0..m-1 */
    spanning_tree(d, size, nodes, n, pi, key, parent, up, order, done);
    for (int t = 0; t < m; t++) rank[order[t]] = t;
    for (int t = 0; t < m; t++) {
        int v = order[t];
        parent_r[t] = t == 0 ? -1 : rank[parent[v]]; /* a parent joined before its child */
        up_r[t] = t == 0 ? 0.0 : up[v];
        node_r[t] = nodes[v];
        pi_r[t] = pi[v];
        mark[t] = -1;
    }
    int a, b;
    double ca, cb;
    two_cheapest(d, size, nodes, n, pi, &a, &b, &ca, &cb);
    for (int i = 0; i < n; i++) {
        const double *row = d + (Py_ssize_t)nodes[i] * size;
        int count = 0;
        if (i == 0) {
            for (int t = 0; t < m; t++) {
                int j = order[t];
                double cost = row[node_r[t]] + pi[0] + pi_r[t];
                keep_smallest(best, &count, k, (j == a || j == b) ? 0.0 : cost - cb, cost, j);
            }
        } else {
            /* beta[t]: the costliest tree edge on the path from i to rank t. Up from i to the root first;
             * then every other node in join order takes its parent's value and its own edge (LKH's sweep). */
            int ti = rank[i];
            beta[ti] = -1e300;
            mark[ti] = i;
            for (int v = ti; v > 0;) {
                int p = parent_r[v];
                beta[p] = beta[v] > up_r[v] ? beta[v] : up_r[v];
                mark[p] = i;
                v = p;
            }
            for (int t = 1; t < m; t++) {
                if (mark[t] == i) continue;
                double above = beta[parent_r[t]];
                beta[t] = above > up_r[t] ? above : up_r[t];
            }
            double cost0 = row[nodes[0]] + pi[i] + pi[0];
            keep_smallest(best, &count, k, (i == a || i == b) ? 0.0 : cost0 - cb, cost0, 0);
            /* by position, not by rank: the row is read in the nodes' order (sorted, a sequential read of
             * the matrix; by rank every read was a cache miss: 1.9 s against 0.4 s at 5,000 nodes) */
            for (int v = 1; v < n; v++) {
                if (v == i) continue;
                double cost = row[nodes[v]] + pi[i] + pi[v];
                double alpha = cost - beta[rank[v]];
                keep_smallest(best, &count, k, alpha > 0 ? alpha : 0.0, cost, v);
            }
        }
        int *dst = out + (Py_ssize_t)nodes[i] * k;
        for (int q = 0; q < k; q++) dst[q] = q < count ? nodes[best[q].node] : -1;
    }
    Py_END_ALLOW_THREADS
    Py_INCREF(Py_None);
    result = Py_None;
done:
    PyMem_RawFree(work);
    PyMem_RawFree(ints);
    PyMem_RawFree(done);
    PyMem_RawFree(best);
    PyBuffer_Release(&mbuf);
    PyBuffer_Release(&nbuf);
    PyBuffer_Release(&pbuf);
    PyBuffer_Release(&obuf);
    return result;
}

static PyMethodDef methods[] = {
    {"improve", improve, METH_VARARGS, "Iterated 2-opt/3-opt/Or-opt local search on a tour, in place."},
    {"penalties", penalties, METH_VARARGS, "Held-Karp node penalties by subgradient ascent on 1-trees."},
    {"alpha_nearest", alpha_nearest, METH_VARARGS, "Each node's k alpha-nearest nodes under given penalties."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_tourc", "The TSP engine's compiled inner loop.", -1,
                                    methods};

PyMODINIT_FUNC PyInit__tourc(void) { return PyModule_Create(&module); }
