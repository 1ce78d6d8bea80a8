/*
 * The detector's compiled inner loops: a cell grid over samples, the vote's
 * mirror-weight sum over the pairs it finds, the nearest-sample scan.
 *
 * chrepair.symmetry.kernels wraps these functions (it checks and allocates the
 * arrays; this module only reads and fills C-contiguous buffers) and documents
 * them.  The floating-point operations are those of the Python reference
 * loops, in their order, with no contraction into fused multiply-adds
 * (setup.py compiles with -ffp-contract=off): the nearest-sample distances are
 * scipy's cKDTree's bit for bit (tests/test_symmetry.py compares them).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Python's max(a, b) and min(a, b): the first argument unless the second is strictly beyond it.  SSE2's
 * MAXSD x, y and MINSD x, y are exactly `x > y ? x : y` and `x < y ? x : y` (ties and NaN give y), with no
 * branch to mispredict; GCC keeps a conditional branch for the plain expressions. */
#if defined(__SSE2__)
#include <emmintrin.h>
static inline double pmax(double a, double b) { return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(b), _mm_set_sd(a))); }
static inline double pmin(double a, double b) { return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(b), _mm_set_sd(a))); }
#else
static inline double pmax(double a, double b) { return b > a ? b : a; }
static inline double pmin(double a, double b) { return b < a ? b : a; }
#endif
static inline int64_t imax(int64_t a, int64_t b) { return b > a ? b : a; }
static inline int64_t imin(int64_t a, int64_t b) { return b < a ? b : a; }
/* floor(x) as an integer, for |x| < 2^63: without SSE4.1 a call of floor() cost a third of the scan */
static inline int64_t ifloor(double x)
{
    int64_t t = (int64_t)x;
    return t - (x < (double)t);
}

#ifdef __GNUC__
#define NOINLINE __attribute__((always_inline)) inline
#else
#define NOINLINE
#endif

enum kind { FLOAT64, INT64, BOOL };

/* A C-contiguous buffer of `kind` with `ndim` dimensions (`writable` for outputs), or an exception. */
static int
get_array(PyObject *obj, Py_buffer *view, enum kind kind, int ndim, int writable, const char *name)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, view, flags) != 0) {
        PyErr_Format(PyExc_TypeError, "_scan: %s must be a C-contiguous%s array", name, writable ? " writable" : "");
        return -1;
    }
    const char *format = view->format ? view->format : "B";
    char code = format[strlen(format) - 1];
    int ok;
    switch (kind) {
    case FLOAT64: ok = view->itemsize == 8 && code == 'd'; break;
    case INT64: ok = view->itemsize == 8 && (code == 'l' || code == 'q'); break;
    default: ok = view->itemsize == 1 && code == '?'; break;
    }
    if (!ok || view->ndim != ndim) {
        PyErr_Format(PyExc_TypeError, "_scan: %s must be a %d-d %s array, got format '%s' with %d dimension(s)", name, ndim,
                     kind == FLOAT64 ? "float64" : (kind == INT64 ? "int64" : "bool"), format, view->ndim);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

static void
release_all(Py_buffer *views, int count)
{
    for (int i = 0; i < count; i++)
        PyBuffer_Release(&views[i]);
}

/* One argument array a function reads or fills. */
struct wanted {
    PyObject *obj;
    enum kind kind;
    int ndim, writable;
    const char *name;
};

/* Every wanted array's buffer into views, or none of them and an exception. */
static int
get_arrays(const struct wanted *want, int count, Py_buffer *views)
{
    for (int i = 0; i < count; i++) {
        if (get_array(want[i].obj, &views[i], want[i].kind, want[i].ndim, want[i].writable, want[i].name) != 0) {
            release_all(views, i);
            return -1;
        }
    }
    return 0;
}

/* Whether `start` (cells + 1 entries) indexes k points in cell order: from 0 to k and, with `every`,
 * never decreasing (a vote's grid may have 64 cells per sample: there only its ends are checked). */
static int
valid_starts(const int64_t *start, Py_ssize_t cells, Py_ssize_t k, int every)
{
    if (start[0] != 0 || start[cells] != k)
        return 0;
    for (Py_ssize_t c = 0; every && c < cells; c++)
        if (start[c + 1] < start[c])
            return 0;
    return 1;
}

/* cell_grid_fill(X, cell, origin, dims, order, start): sort the points into cells (a stable counting sort). */
static PyObject *
cell_grid_fill(PyObject *self, PyObject *args)
{
    PyObject *oX, *oorigin, *odims, *oorder, *ostart;
    double cell;
    if (!PyArg_ParseTuple(args, "OdOOOO", &oX, &cell, &oorigin, &odims, &oorder, &ostart))
        return NULL;
    const struct wanted want[] = {{oX, FLOAT64, 2, 0, "X"}, {oorigin, FLOAT64, 1, 0, "origin"}, {odims, INT64, 1, 0, "dims"},
        {oorder, INT64, 1, 1, "order"}, {ostart, INT64, 1, 1, "start"}};
    enum { n = 5 };
    Py_buffer v[n];
    if (get_arrays(want, n, v) != 0)
        return NULL;
    const double *X = v[0].buf, *origin = v[1].buf;
    const int64_t *dims = v[2].buf;
    int64_t *order = v[3].buf, *start = v[4].buf;
    Py_ssize_t k = v[0].shape[0];
    Py_ssize_t cells = v[4].shape[0] - 1;
    if (v[0].shape[1] != 3 || v[1].shape[0] != 3 || v[2].shape[0] != 3 || v[3].shape[0] != k || cells != dims[0] * dims[1] * dims[2]) {
        release_all(v, n);
        PyErr_SetString(PyExc_ValueError, "cell_grid_fill: X must be (k, 3), origin and dims (3,), order (k,), start (prod(dims) + 1,)");
        return NULL;
    }
    int64_t *key = malloc(sizeof(int64_t) * (k > 0 ? k : 1));
    int64_t *next = malloc(sizeof(int64_t) * (cells > 0 ? cells : 1));
    if (!key || !next) {
        free(key);
        free(next);
        release_all(v, n);
        return PyErr_NoMemory();
    }
    int bad = 0;
    Py_BEGIN_ALLOW_THREADS
    memset(start, 0, sizeof(int64_t) * (cells + 1));
    for (Py_ssize_t i = 0; i < k; i++) {
        int64_t cx = (int64_t)((X[3 * i] - origin[0]) / cell);
        int64_t cy = (int64_t)((X[3 * i + 1] - origin[1]) / cell);
        int64_t cz = (int64_t)((X[3 * i + 2] - origin[2]) / cell);
        key[i] = (cx * dims[1] + cy) * dims[2] + cz;
        if (cx < 0 || cy < 0 || cz < 0 || cx >= dims[0] || cy >= dims[1] || cz >= dims[2]) {
            bad = 1;
            break;
        }
        start[key[i] + 1] += 1;
    }
    if (!bad) {
        for (Py_ssize_t c = 0; c < cells; c++)
            start[c + 1] += start[c];
        memcpy(next, start, sizeof(int64_t) * cells);
        /* points of a cell in the order of their index: np.argsort(key, kind="stable") */
        for (Py_ssize_t i = 0; i < k; i++)
            order[next[key[i]]++] = i;
    }
    Py_END_ALLOW_THREADS
    free(key);
    free(next);
    release_all(v, n);
    if (bad) {
        PyErr_SetString(PyExc_ValueError, "cell_grid_fill: a point lies outside the grid (not finite, or origin and dims not from its points)");
        return NULL;
    }
    Py_RETURN_NONE;
}

/* mirror_vote_sum(X, side, H, dist, inside, pos, n, radius, origin, dims, order, start, cell, rho, theta, cos_min, max_sq, sigma) */
static PyObject *
mirror_vote_sum(PyObject *self, PyObject *args)
{
    PyObject *oX, *oside, *oH, *odist, *oinside, *opos, *on, *oorigin, *odims, *oorder, *ostart;
    double radius, cell, rho, theta, cos_min, max_sq, sigma;
    if (!PyArg_ParseTuple(args, "OOOOOOOdOOOOdddddd", &oX, &oside, &oH, &odist, &oinside, &opos, &on, &radius, &oorigin, &odims,
                          &oorder, &ostart, &cell, &rho, &theta, &cos_min, &max_sq, &sigma))
        return NULL;
    const struct wanted want[] = {{oX, FLOAT64, 2, 0, "X"}, {oside, FLOAT64, 1, 0, "side"}, {oH, FLOAT64, 1, 0, "H"},
        {odist, FLOAT64, 1, 0, "dist"}, {oinside, BOOL, 1, 0, "inside"}, {opos, INT64, 1, 0, "pos"}, {on, FLOAT64, 1, 0, "n"},
        {oorigin, FLOAT64, 1, 0, "origin"}, {odims, INT64, 1, 0, "dims"}, {oorder, INT64, 1, 0, "order"},
        {ostart, INT64, 1, 0, "start"}};
    enum { n = 11 };
    Py_buffer v[n];
    if (get_arrays(want, n, v) != 0)
        return NULL;
    const double *X = v[0].buf, *side = v[1].buf, *H = v[2].buf, *dist = v[3].buf, *nn = v[6].buf, *origin = v[7].buf;
    const char *inside = v[4].buf;
    const int64_t *pos = v[5].buf, *dims = v[8].buf, *order = v[9].buf, *start = v[10].buf;
    Py_ssize_t k = v[0].shape[0], np_ = v[5].shape[0];
    if (v[0].shape[1] != 3 || v[1].shape[0] != k || v[2].shape[0] != k || v[3].shape[0] != k || v[4].shape[0] != k || v[6].shape[0] != 3 ||
        v[7].shape[0] != 3 || v[8].shape[0] != 3 || v[9].shape[0] != k || v[10].shape[0] != dims[0] * dims[1] * dims[2] + 1) {
        release_all(v, n);
        PyErr_SetString(PyExc_ValueError, "mirror_vote_sum: the sample arrays must have k rows and the grid must be cell_grid's");
        return NULL;
    }
    int in_range = valid_starts(start, v[10].shape[0] - 1, k, 0);
    for (Py_ssize_t t = 0; t < np_ && in_range; t++)
        in_range = pos[t] >= 0 && pos[t] < k;
    for (Py_ssize_t j = 0; j < k && in_range; j++)
        in_range = order[j] >= 0 && order[j] < k;
    if (!in_range) {
        release_all(v, n);
        PyErr_SetString(PyExc_IndexError, "mirror_vote_sum: pos, order or the grid's starts index outside the samples");
        return NULL;
    }
    double *Xs = malloc(sizeof(double) * 3 * (k > 0 ? k : 1));
    double *ds = malloc(sizeof(double) * (k > 0 ? k : 1));
    double *Hs = malloc(sizeof(double) * (k > 0 ? k : 1));
    double *ss = malloc(sizeof(double) * (k > 0 ? k : 1));
    char *below = malloc(k > 0 ? k : 1);
    if (!Xs || !ds || !Hs || !ss || !below) {
        free(Xs); free(ds); free(Hs); free(ss); free(below);
        release_all(v, n);
        return PyErr_NoMemory();
    }
    double total = 0.0;
    Py_BEGIN_ALLOW_THREADS
    /* the samples in cell order: the scan reads them contiguously */
    for (Py_ssize_t j = 0; j < k; j++) {
        int64_t r = order[j];
        Xs[3 * j] = X[3 * r];
        Xs[3 * j + 1] = X[3 * r + 1];
        Xs[3 * j + 2] = X[3 * r + 2];
        ds[j] = dist[r];
        Hs[j] = H[r];
        ss[j] = side[r];
        below[j] = inside[r] && dist[r] < 0.0;
    }
    int64_t reach = (int64_t)ceil(radius / cell);
    double r2 = radius * radius;
    double inv_s2 = 1.0 / (sigma * sigma);
    for (Py_ssize_t t = 0; t < np_; t++) {
        int64_t q = pos[t];
        double a = dist[q];
        double hq = H[q];
        double sq = side[q];
        double px = X[3 * q] - 2.0 * a * nn[0];
        double py = X[3 * q + 1] - 2.0 * a * nn[1];
        double pz = X[3 * q + 2] - 2.0 * a * nn[2];
        int64_t cx = ifloor((px - origin[0]) / cell);
        int64_t cy = ifloor((py - origin[1]) / cell);
        int64_t cz = ifloor((pz - origin[2]) / cell);
        int64_t z0 = imax(cz - reach, 0);
        int64_t z1 = imin(cz + reach + 1, dims[2]);
        if (z0 >= z1)
            continue;
        int64_t ix1 = imin(cx + reach + 1, dims[0]), iy1 = imin(cy + reach + 1, dims[1]);
        for (int64_t ix = imax(cx - reach, 0); ix < ix1; ix++) {
            for (int64_t iy = imax(cy - reach, 0); iy < iy1; iy++) {
                int64_t base = (ix * dims[1] + iy) * dims[2];
                for (int64_t j = start[base + z0]; j < start[base + z1]; j++) {
                    double ex = Xs[3 * j] - px;
                    double ey = Xs[3 * j + 1] - py;
                    double ez = Xs[3 * j + 2] - pz;
                    double gap_sq = ex * ex + ey * ey + ez * ez;
                    if (gap_sq > r2 || !below[j] || ss[j] == sq)
                        continue;
                    double b = ds[j];
                    double dH = hq - Hs[j];
                    double dd = a + b;
                    if (fabs(dH) > rho || fabs(dd) > theta)
                        continue;
                    double lateral_sq = pmax(gap_sq - dd * dd, 0.0);
                    double along = a - b;
                    if (along / pmax(sqrt(along * along + lateral_sq), 1e-300) < cos_min)
                        continue;
                    double e = dd * dd + lateral_sq;
                    if (e > max_sq)
                        continue;
                    total += exp(-e * inv_s2 - dH * dH);
                }
            }
        }
    }
    Py_END_ALLOW_THREADS
    free(Xs); free(ds); free(Hs); free(ss); free(below);
    release_all(v, n);
    return PyFloat_FromDouble(total);
}

/* The samples j0 <= j < j1 against the best so far: a nearer one replaces it, an equally near one is a tie. */
static NOINLINE void
scan_run(const double *Xs, int64_t j0, int64_t j1, double qx, double qy, double qz, int64_t k, double *best_sq_io, int64_t *best_io,
         int *tie_io)
{
    double best_sq = *best_sq_io;
    int64_t best = *best_io;
    int tie = *tie_io;
    for (int64_t j = j0; j < j1; j++) {
        double ex = qx - Xs[3 * j];
        double ey = qy - Xs[3 * j + 1];
        double ez = qz - Xs[3 * j + 2];
        double sq = ex * ex + ey * ey + ez * ez;
        if (sq < best_sq) {
            best_sq = sq;
            best = j;
            tie = 0;
        } else if (sq == best_sq && best < k) {
            tie = 1;
        }
    }
    *best_sq_io = best_sq;
    *best_io = best;
    *tie_io = tie;
}

/* nearest_within(Q, Xs, bound, origin, dims, start, cell, empty, dist, pos, tied) */
static PyObject *
nearest_within(PyObject *self, PyObject *args)
{
    PyObject *oQ, *oXs, *oorigin, *odims, *ostart, *oempty, *odist, *opos, *otied;
    double bound, cell;
    if (!PyArg_ParseTuple(args, "OOdOOOdOOOO", &oQ, &oXs, &bound, &oorigin, &odims, &ostart, &cell, &oempty, &odist, &opos, &otied))
        return NULL;
    const struct wanted want[] = {{oQ, FLOAT64, 2, 0, "Q"}, {oXs, FLOAT64, 2, 0, "Xs"}, {oorigin, FLOAT64, 1, 0, "origin"},
        {odims, INT64, 1, 0, "dims"}, {ostart, INT64, 1, 0, "start"}, {oempty, FLOAT64, 3, 0, "empty"},
        {odist, FLOAT64, 1, 1, "dist"}, {opos, INT64, 1, 1, "pos"}, {otied, BOOL, 1, 1, "tied"}};
    enum { n = 9 };
    Py_buffer v[n];
    if (get_arrays(want, n, v) != 0)
        return NULL;
    const double *Q = v[0].buf, *Xs = v[1].buf, *origin = v[2].buf, *empty = v[5].buf;
    const int64_t *dims = v[3].buf, *start = v[4].buf;
    double *dist = v[6].buf;
    int64_t *pos = v[7].buf;
    char *tied = v[8].buf;
    Py_ssize_t nq = v[0].shape[0], k = v[1].shape[0];
    if (v[0].shape[1] != 3 || v[1].shape[1] != 3 || v[2].shape[0] != 3 || v[3].shape[0] != 3 ||
        v[4].shape[0] != dims[0] * dims[1] * dims[2] + 1 || v[5].shape[0] != dims[0] || v[5].shape[1] != dims[1] ||
        v[5].shape[2] != dims[2] || v[6].shape[0] != nq || v[7].shape[0] != nq || v[8].shape[0] != nq) {
        release_all(v, n);
        PyErr_SetString(PyExc_ValueError, "nearest_within: Q and Xs must be (q, 3) and (k, 3), the grid cell_grid's, the outputs (q,)");
        return NULL;
    }
    if (!valid_starts(start, v[4].shape[0] - 1, k, 1)) {
        release_all(v, n);
        PyErr_SetString(PyExc_IndexError, "nearest_within: the grid's starts do not index the k samples");
        return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    /* the grid in locals: the outputs are written through pointers the compiler cannot tell apart from it */
    const double O0 = origin[0], O1 = origin[1], O2 = origin[2];
    const int64_t D0 = dims[0], D1 = dims[1], D2 = dims[2];
    double diag = sqrt(3.0) * cell;
    for (Py_ssize_t t = 0; t < nq; t++) {
        double qx = Q[3 * t], qy = Q[3 * t + 1], qz = Q[3 * t + 2];
        double fx = pmin(pmax((qx - O0) / cell, -1e9), 1e9);
        double fy = pmin(pmax((qy - O1) / cell, -1e9), 1e9);
        double fz = pmin(pmax((qz - O2) / cell, -1e9), 1e9);
        int64_t cx = ifloor(fx), cy = ifloor(fy), cz = ifloor(fz);
        /* distance from the query to the grid's box, and the cell nearest it */
        double ox = pmax(pmax(O0 - qx, 0.0), qx - (O0 + D0 * cell));
        double oy = pmax(pmax(O1 - qy, 0.0), qy - (O1 + D1 * cell));
        double oz = pmax(pmax(O2 - qz, 0.0), qz - (O2 + D2 * cell));
        double outside = sqrt(ox * ox + oy * oy + oz * oz);
        int64_t ex_ = imin(imax(cx, 0), D0 - 1), ey_ = imin(imax(cy, 0), D1 - 1), ez_ = imin(imax(cz, 0), D2 - 1);
        double gap = empty[(ex_ * D1 + ey_) * D2 + ez_] * cell;
        double lower = pmax(outside, gap - diag);
        dist[t] = INFINITY;
        pos[t] = k;
        tied[t] = 0;
        if (lower >= bound)
            continue;
        /* some sample lies within `reach` (an occupied cell's centre is `gap` from this one's): the ball to scan */
        double reach = outside + gap + diag;
        double best_sq = bound <= reach ? bound * bound : reach * reach * (1.0 + 1e-9);
        int64_t best = k;
        int tie = 0;
        /* rings nearer than the grid's columns hold no cells: start at the first that reaches them */
        int64_t rho = imax(imax(imax(imax(-cx, cx - (D0 - 1)), -cy), cy - (D1 - 1)), 0);
        for (;;) {
            double near = (double)(rho - 1) * cell;
            if (rho > 0 && near > 0.0 && near * near >= best_sq)
                break;
            int64_t x0 = cx - rho, x1 = cx + rho;
            int64_t ixe = imin(x1, D0 - 1);
            for (int64_t ix = imax(x0, 0); ix <= ixe; ix++) {
                int edge_x = ix == x0 || ix == x1;
                double gx = pmax(pmax(O0 + ix * cell - qx, 0.0), qx - (O0 + (ix + 1) * cell));
                int64_t y0 = cy - rho, y1 = cy + rho;
                int64_t step = edge_x ? 1 : 2 * rho;
                int64_t iy = y0;
                while (iy <= y1) {
                    if (0 <= iy && iy < D1) {
                        double gy = pmax(pmax(O1 + iy * cell - qy, 0.0), qy - (O1 + (iy + 1) * cell));
                        double g_sq = gx * gx + gy * gy;
                        if (g_sq < best_sq) {
                            double half = sqrt(best_sq - g_sq);
                            int64_t z0 = imax(ifloor(pmin(pmax((qz - half - O2) / cell, -1e9), 1e9)), 0);
                            int64_t z1 = imin(ifloor(pmin(pmax((qz + half - O2) / cell, -1e9), 1e9)), D2 - 1);
                            if (z0 <= z1) {
                                int64_t base = (ix * D1 + iy) * D2;
                                scan_run(Xs, start[base + z0], start[base + z1 + 1], qx, qy, qz, k, &best_sq, &best, &tie);
                            }
                        }
                    }
                    if (step == 0)
                        break;
                    iy += step;
                }
            }
            rho += 1;
        }
        if (best < k) {
            dist[t] = sqrt(best_sq);
            pos[t] = best;
            tied[t] = (char)tie;
        }
    }
    Py_END_ALLOW_THREADS
    release_all(v, n);
    Py_RETURN_NONE;
}

/* A row's dot product as numpy's einsum("ij,ij->i") sums three products: (p0 + p2) + p1 (its two-lane loop). */
static inline double
dot3(double a0, double a1, double a2, double b0, double b1, double b2)
{
    return (a0 * b0 + a2 * b2) + a1 * b1;
}

/* pair_planes(X, N, H, i, j, beta, min_distance, cos_min, m, d) -> count: the bisector planes of the
 * pairs (i[t], j[t]) with |H_i - H_j| <= beta, |X_i - X_j| > min_distance and normals mirrored across
 * the bisector (cosine > cos_min), in pair order; each quantity summed as numpy sums it (a norm in order,
 * einsum's dot products as dot3). */
static PyObject *
pair_planes(PyObject *self, PyObject *args)
{
    PyObject *oX, *oN, *oH, *oi, *oj, *om, *od;
    double beta, min_distance, cos_min;
    if (!PyArg_ParseTuple(args, "OOOOOdddOO", &oX, &oN, &oH, &oi, &oj, &beta, &min_distance, &cos_min, &om, &od))
        return NULL;
    const struct wanted want[] = {{oX, FLOAT64, 2, 0, "X"}, {oN, FLOAT64, 2, 0, "N"}, {oH, FLOAT64, 1, 0, "H"},
        {oi, INT64, 1, 0, "i"}, {oj, INT64, 1, 0, "j"}, {om, FLOAT64, 2, 1, "m"}, {od, FLOAT64, 1, 1, "d"}};
    enum { n = 7 };
    Py_buffer v[n];
    if (get_arrays(want, n, v) != 0)
        return NULL;
    const double *X = v[0].buf, *N = v[1].buf, *H = v[2].buf;
    const int64_t *I = v[3].buf, *J = v[4].buf;
    double *M = v[5].buf, *D = v[6].buf;
    Py_ssize_t k = v[0].shape[0], np_ = v[3].shape[0];
    if (v[0].shape[1] != 3 || v[1].shape[0] != k || v[1].shape[1] != 3 || v[2].shape[0] != k || v[4].shape[0] != np_ ||
        v[5].shape[0] != np_ || v[5].shape[1] != 3 || v[6].shape[0] != np_) {
        release_all(v, n);
        PyErr_SetString(PyExc_ValueError, "pair_planes: X and N must be (k, 3), H (k,), i and j (p,), m (p, 3) and d (p,)");
        return NULL;
    }
    for (Py_ssize_t t = 0; t < np_; t++) {
        if (I[t] < 0 || I[t] >= k || J[t] < 0 || J[t] >= k) {
            release_all(v, n);
            PyErr_SetString(PyExc_IndexError, "pair_planes: a pair holds an index outside the samples");
            return NULL;
        }
    }
    Py_ssize_t count = 0;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t t = 0; t < np_; t++) {
        const double *a = X + 3 * I[t], *b = X + 3 * J[t];
        if (!(fabs(H[I[t]] - H[J[t]]) <= beta))
            continue;
        double e0 = a[0] - b[0], e1 = a[1] - b[1], e2 = a[2] - b[2];
        double length = sqrt(e0 * e0 + e1 * e1 + e2 * e2);
        if (!(length > min_distance))
            continue;
        /* the bisector: n from b to a, d = -n . (a + b) / 2 */
        double n0 = e0 / length, n1 = e1 / length, n2 = e2 / length;
        double offset = -dot3(n0, n1, n2, 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
        const double *na = N + 3 * I[t], *nb = N + 3 * J[t];
        double twice = 2.0 * dot3(na[0], na[1], na[2], n0, n1, n2);
        double r0 = na[0] - twice * n0, r1 = na[1] - twice * n1, r2 = na[2] - twice * n2;
        if (!(dot3(r0, r1, r2, nb[0], nb[1], nb[2]) > cos_min))
            continue;
        M[3 * count] = n0;
        M[3 * count + 1] = n1;
        M[3 * count + 2] = n2;
        D[count] = offset;
        count++;
    }
    Py_END_ALLOW_THREADS
    release_all(v, n);
    return PyLong_FromSsize_t(count);
}

static PyMethodDef methods[] = {
    {"cell_grid_fill", cell_grid_fill, METH_VARARGS, "cell_grid_fill(X, cell, origin, dims, order, start): see chrepair.symmetry.kernels.cell_grid"},
    {"mirror_vote_sum", mirror_vote_sum, METH_VARARGS, "see chrepair.symmetry.kernels.mirror_vote_sum"},
    {"pair_planes", pair_planes, METH_VARARGS, "pair_planes(X, N, H, i, j, beta, min_distance, cos_min, m, d): see chrepair.symmetry.kernels.pair_planes"},
    {"nearest_within", nearest_within, METH_VARARGS, "nearest_within(..., dist, pos, tied): see chrepair.symmetry.kernels.nearest_within"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_scan", "The detector's compiled inner loops (see chrepair.symmetry.kernels).", -1, methods};

PyMODINIT_FUNC
PyInit__scan(void)
{
    return PyModule_Create(&module);
}
