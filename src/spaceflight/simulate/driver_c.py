"""C source of the compiled integration loop (the driver), appended to the CasADi-generated
code of a model by :mod:`spaceflight.simulate.cloop`.

The driver runs a whole integration in one call: step attempts with accept/reject (the
step Function decides), event detection by sign change with directions and arming,
event location by the Illinois method along the integrator's own step, the event
actions, failure checks, and the running maximum of every output with golden-section
refinement of selected ones. Its semantics are those of the Python loop in
:mod:`spaceflight.simulate.pyloop`, which runs the same Functions where no C compiler
exists; the two are line-by-line transcriptions of each other.

The generated functions it calls are ``sfl_step``, ``sfl_step_y`` (the step with the
outputs, when they are tracked), ``sfl_carry`` (when the method carries
state), ``sfl_events``, ``sfl_single``, ``sfl_outputs`` and ``sfl_sample`` (a sampled-data
system's zero-order hold, when it has one).
"""

from __future__ import annotations

#: status codes shared with :mod:`spaceflight.simulate.cloop` and ``pyloop``
RUNNING, DONE, PAUSED = 0, 1, 2
#: end codes
END_TIME, END_EVENT, END_FAILURE = 0, 1, 2
#: failure codes
(
    FAIL_NONE,
    FAIL_INITIAL,
    FAIL_EVENT,
    FAIL_NONFINITE,
    FAIL_COLLAPSE,
    FAIL_MINSTEP,
    FAIL_BUDGET,
) = range(7)
#: action codes
ACTIONS = {"stop": 0, "record": 1, "failure": 2, "flip": 3, "goto": 4}
#: consecutive accepted steps below ``min_step`` that make a failure
MIN_STEP_STREAK = 64
#: smallest step before a rejected step counts as a collapse, [s]
COLLAPSE_STEP = 1e-10

SOURCE = r"""
/* ---- spaceflight integration driver (spaceflight/simulate/driver_c.py) ---- */
#include <stdlib.h>
#include <string.h>
#include <math.h>

typedef int (*sfl_fn)(const casadi_real**, casadi_real**, casadi_int*, casadi_real*, int);

enum { A_STOP = 0, A_RECORD = 1, A_FAILURE = 2, A_FLIP = 3, A_GOTO = 4 };
enum { S_RUNNING = 0, S_DONE = 1, S_PAUSED = 2 };
enum { E_TIME = 0, E_EVENT = 1, E_FAILURE = 2 };
enum { F_NONE = 0, F_INITIAL, F_EVENT, F_NONFINITE, F_COLLAPSE, F_MINSTEP, F_BUDGET };

/* configuration: integers ci[], doubles cd[] (layout in cloop.py) */
typedef struct {
  int nx, np, ne, ny, ns, nref, streak_max;
  long long max_steps;
  const long long *dir, *act, *flip, *ref;
  double rtol, atol, min_step, t_max, time_tol, peak_xtol, collapse, h0;
  double sample_T; /* zero-order-hold period (0: continuous) */
  const double *arm; /* NaN: armed from the start */
  /* work */
  const casadi_real **arg; casadi_real **res; casadi_int *iw; casadi_real *w;
  double *z, *zn, *rec, *en, *xb, *eb, *xe, *yb, *yn, *xl, *tol;
} ctx_t;

/* the loop state: one flat array so that a paused run resumes where it stopped */
typedef struct {
  double *t, *h, *x, *s, *p, *e, *armed, *cnt, *ymax, *tmax, *ref, *last;
} st_t;
/* cnt: attempts, rejected, streak, status, started, end, fail, fail_event, fail_t,
         fail_h, n_seg */
enum { C_ATT = 0, C_REJ, C_STREAK, C_STATUS, C_STARTED, C_END, C_FAIL, C_FEV, C_FT, C_FH,
       C_NSEG, C_N };

static long long st_size(int nx, int np, int ne, int ny, int ns, int nref) {
  long long pt = 1 + nx + np; /* one point: t, x, p */
  return 2 + nx + ns + np + 2 * ne + C_N + 2 * ny + nref * (2 + 3 * pt) + pt;
}

static void st_map(const ctx_t* c, double* b, st_t* s) {
  int pt = 1 + c->nx + c->np;
  s->t = b; s->h = b + 1; s->x = b + 2; s->s = s->x + c->nx; s->p = s->s + c->ns;
  s->e = s->p + c->np; s->armed = s->e + c->ne; s->cnt = s->armed + c->ne;
  s->ymax = s->cnt + C_N; s->tmax = s->ymax + c->ny; s->ref = s->tmax + c->ny;
  s->last = s->ref + c->nref * (2 + 3 * pt);
}

/* output buffers of one call */
typedef struct {
  long long cap_hist, n_hist; double *ht, *hx; long long *hseg;
  long long cap_seg, n_seg; double *sp;
  long long cap_ev, n_ev; long long *eidx; double *et;
  long long pause_every;
} out_t;

static void call4(ctx_t* c, sfl_fn f, const double* a0, const double* a1, const double* a2,
                  const double* a3, double* r0, double* r1, double* r2) {
  c->arg[0] = a0; c->arg[1] = a1; c->arg[2] = a2; c->arg[3] = a3;
  c->res[0] = r0; c->res[1] = r1; c->res[2] = r2;
  f(c->arg, c->res, c->iw, c->w, 0);
}

static void ev_at(ctx_t* c, double t, const double* x, const double* p, double* e) {
  call4(c, sfl_events, &t, x, p, 0, e, 0, 0);
}

static void out_at(ctx_t* c, double t, const double* x, const double* p, double* y) {
  call4(c, sfl_outputs, &t, x, p, 0, y, 0, 0);
}

static void single(ctx_t* c, double t, const double* x, const double* p, double h, double* xo) {
  call4(c, sfl_single, &t, x, p, &h, xo, 0, 0);
}

static void carry(ctx_t* c, double t, const double* x, const double* p, double* s) {
#ifdef SFL_HAS_CARRY
  call4(c, sfl_carry, &t, x, p, 0, s, 0, 0);
#endif
}

/* zero-order hold: the next sample instant k T after t (instants within 1e-9 T of t count
   as reached), and the sampled state at (t, x) in place */
static double next_sample(const ctx_t* c, double t) {
  return (floor(t / c->sample_T + 1e-9) + 1.0) * c->sample_T;
}

static void sample_state(ctx_t* c, double t, double* x, const double* p) {
#ifdef SFL_HAS_SAMPLE
  call4(c, sfl_sample, &t, x, p, 0, c->xb, 0, 0);
  memcpy(x, c->xb, sizeof(double) * c->nx);
#endif
}

static int finite_all(const double* v, int n) {
  for (int i = 0; i < n; ++i) if (!isfinite(v[i])) return 0;
  return 1;
}

/* event j along the single step of size h from (t_a, x_a): events.locate's value() */
static double ev_value(ctx_t* c, int j, double t_a, const double* x_a, const double* p, double h) {
  single(c, t_a, x_a, p, h, c->xb);
  ev_at(c, t_a + h, c->xb, p, c->eb);
  return c->eb[j];
}

/* spaceflight._numerics.bracketed_root (Illinois), transcribed */
static double illinois(ctx_t* c, int j, double t_a, const double* x_a, const double* p,
                       double a, double b, double fa, double fb, double xtol) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  int side = 0;
  double w1 = fabs(b - a), w2 = w1, w3 = w1; /* widths[-1], [-2], [-3] */
  for (int it = 0; it < 200; ++it) {
    double width = fabs(b - a);
    if (width <= xtol) break;
    double cc = (a * fb - b * fa) / (fb - fa);
    double lo = a < b ? a : b, hi = a < b ? b : a;
    if (!(lo < cc && cc < hi) || width > 0.5 * w3) cc = 0.5 * (a + b);
    w3 = w2; w2 = w1; w1 = width;
    double fc = ev_value(c, j, t_a, x_a, p, cc);
    if (fc == 0.0) return cc;
    if (copysign(1.0, fc) == copysign(1.0, fb)) {
      b = cc; fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = cc; fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

static double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : (v == 0 ? 0.0 : NAN)); }

/* spaceflight.simulate.events.locate, transcribed: returns h, state in c->xe */
static double locate(ctx_t* c, int j, double t_a, const double* x_a, const double* p,
                     double h_max) {
  double f_b = ev_value(c, j, t_a, x_a, p, h_max);
  double f_a = ev_value(c, j, t_a, x_a, p, 0.0);
  double h;
  if (f_a == 0.0) h = 0.0;
  else if (sgn(f_a) == sgn(f_b)) h = h_max;
  else h = illinois(c, j, t_a, x_a, p, 0.0, h_max, f_a, f_b, c->time_tol);
  single(c, t_a, x_a, p, h, c->xe);
  return h;
}

/* refinement record r: has, has_next, then points k-1, k, k+1 (t, x, p each) */
static double* ref_pt(const ctx_t* c, const st_t* s, int r, int which) {
  int pt = 1 + c->nx + c->np;
  return s->ref + r * (2 + 3 * pt) + 2 + which * pt;
}

static void pt_set(const ctx_t* c, double* dst, double t, const double* x, const double* p) {
  dst[0] = t; memcpy(dst + 1, x, sizeof(double) * c->nx);
  memcpy(dst + 1 + c->nx, p, sizeof(double) * c->np);
}

/* a point of the accepted history: stored, and its outputs enter the peaks */
static void add_point(ctx_t* c, st_t* s, out_t* o, double t, const double* x, const double* p,
                      const double* y) {
  if (o->cap_hist > 0) {
    o->ht[o->n_hist] = t;
    memcpy(o->hx + o->n_hist * c->nx, x, sizeof(double) * c->nx);
    o->hseg[o->n_hist] = (long long)s->cnt[C_NSEG] - 1;
    o->n_hist++;
  }
  if (c->ny == 0) return;
  if (y) memcpy(c->yb, y, sizeof(double) * c->ny);
  else out_at(c, t, x, p, c->yb);
  int first = s->cnt[C_STARTED] < 1.5; /* the initial point */
  int pt = 1 + c->nx + c->np;
  for (int r = 0; r < c->nref; ++r) {
    double* rr = s->ref + r * (2 + 3 * pt);
    int i = (int)c->ref[r];
    if (first || c->yb[i] > s->ymax[i]) {
      if (first) pt_set(c, ref_pt(c, s, r, 0), t, x, p);
      else memcpy(ref_pt(c, s, r, 0), s->last, sizeof(double) * pt);
      pt_set(c, ref_pt(c, s, r, 1), t, x, p);
      rr[0] = 1.0; rr[1] = 0.0;
    } else if (rr[1] < 0.5) {
      pt_set(c, ref_pt(c, s, r, 2), t, x, p);
      rr[1] = 1.0;
    }
  }
  for (int i = 0; i < c->ny; ++i) {
    if (first || c->yb[i] > s->ymax[i]) { s->ymax[i] = c->yb[i]; s->tmax[i] = t; }
  }
  pt_set(c, s->last, t, x, p);
  if (first) s->cnt[C_STARTED] = 2.0;
}

static void add_event(out_t* o, long long j, double t) {
  o->eidx[o->n_ev] = j; o->et[o->n_ev] = t; o->n_ev++;
}

static void add_segment(ctx_t* c, st_t* s, out_t* o) {
  if (o->cap_seg > 0) {
    memcpy(o->sp + o->n_seg * c->np, s->p, sizeof(double) * c->np);
    o->n_seg++;
  }
  s->cnt[C_NSEG] += 1.0;
}

static void fail(st_t* s, int code, double t, double h, long long j) {
  s->cnt[C_STATUS] = S_DONE; s->cnt[C_END] = E_FAILURE; s->cnt[C_FAIL] = code;
  s->cnt[C_FT] = t; s->cnt[C_FH] = h; s->cnt[C_FEV] = (double)j;
}

static void start(ctx_t* c, st_t* s, out_t* o) {
  s->cnt[C_STARTED] = 1.0;
  add_segment(c, s, o);
  if (c->sample_T > 0.0) sample_state(c, *s->t, s->x, s->p);
  if (c->ns > 0) carry(c, *s->t, s->x, s->p, s->s);
  ev_at(c, *s->t, s->x, s->p, s->e);
  for (int j = 0; j < c->ne; ++j) s->armed[j] = isnan(c->arm[j]) ? 1.0 : 0.0;
  add_point(c, s, o, *s->t, s->x, s->p, 0);
  if (!finite_all(s->x, c->nx)) { fail(s, F_INITIAL, *s->t, 0.0, -1); return; }
  for (int j = 0; j < c->ne; ++j) {
    if (c->act[j] == A_FAILURE && !(s->e[j] > 0.0)) {
      add_event(o, j, *s->t);
      fail(s, F_EVENT, *s->t, 0.0, j);
      return;
    }
  }
}

/* one integration until it ends or a buffer is (nearly) full */
static void advance(ctx_t* c, st_t* s, out_t* o) {
  int nx = c->nx, ne = c->ne, ns = c->ns;
  long long calls = 0;
  if (s->cnt[C_STARTED] < 0.5) start(c, s, o);
  while (s->cnt[C_STATUS] == S_RUNNING) {
    if ((o->cap_hist > 0 && o->n_hist + 3 > o->cap_hist) || o->n_ev + 2 > o->cap_ev
        || (o->cap_seg > 0 && o->n_seg + 1 > o->cap_seg)
        || (o->pause_every > 0 && calls >= o->pause_every)) {
      s->cnt[C_STATUS] = S_PAUSED;
      return;
    }
    double t = *s->t;
    if (s->cnt[C_ATT] >= (double)c->max_steps) { fail(s, F_BUDGET, t, 0.0, -1); break; }
    /* steps end at t_max, or at the next sample instant of a sampled-data system */
    double t_stop = c->t_max;
    int sampling = 0;
    if (c->sample_T > 0.0) {
      double t_k = next_sample(c, t);
      if (t_k <= t_stop) { t_stop = t_k; sampling = 1; }
    }
    c->z[0] = t; c->z[1] = *s->h;
    memcpy(c->z + 2, s->x, sizeof(double) * nx);
    if (ns > 0) memcpy(c->z + 2 + nx, s->s, sizeof(double) * ns);
    /* a step that reaches the sample instant is recorded after the sampling, with the
       outputs there: its end point's outputs are not needed */
    int with_y = c->ny > 0 && !(sampling && t + *s->h >= t_stop);
    if (with_y) { /* the step with the outputs at its end point */
      c->arg[0] = c->z; c->arg[1] = s->p; c->arg[2] = &t_stop; c->arg[3] = c->tol;
      c->res[0] = c->zn; c->res[1] = c->rec; c->res[2] = c->en; c->res[3] = c->yn;
      sfl_step_y(c->arg, c->res, c->iw, c->w, 0);
    } else {
      call4(c, sfl_step, c->z, s->p, &t_stop, c->tol, c->zn, c->rec, c->en);
    }
    s->cnt[C_ATT] += 1.0; ++calls;
    int acc = c->rec[1 + nx] > 0.5;
    double h_taken = c->rec[2 + nx];
    if (!acc) {
      s->cnt[C_REJ] += 1.0;
      *s->h = c->zn[1];
      if (ns > 0) memcpy(s->s, c->zn + 2 + nx, sizeof(double) * ns);
      if (!(*s->h >= c->collapse)) { fail(s, F_COLLAPSE, t, *s->h, -1); break; }
      continue;
    }
    double t_new = c->rec[0];
    const double* x_new = c->rec + 1;
    if (!finite_all(x_new, nx)) { fail(s, F_NONFINITE, t, 0.0, -1); break; }
    /* c->en: the events at (t_new, x_new), the step's third output */
    int hit_j = -1; double hit_h = 0.0;
    for (int j = 0; j < ne; ++j) {
      if (s->armed[j] > 0.5) {
        double a = s->e[j], b = c->en[j];
        int down = a > 0.0 && b <= 0.0 && c->dir[j] <= 0;
        int up = a < 0.0 && b >= 0.0 && c->dir[j] >= 0;
        if (down || up) {
          /* several events may cross inside one step: the earliest one is handled */
          double hj = locate(c, j, t, s->x, s->p, h_taken);
          if (hit_j < 0 || t + hj < t + hit_h) {
            hit_j = j; hit_h = hj; memcpy(c->xl, c->xe, sizeof(double) * nx);
          }
        }
      } else if (c->en[j] < -c->arm[j]) {
        s->armed[j] = 1.0;
      }
    }
    if (hit_j >= 0) {
      int j = hit_j;
      double t_e = t + hit_h;
      add_point(c, s, o, t_e, c->xl, s->p, 0);
      add_event(o, j, t_e);
      *s->t = t_e; memcpy(s->x, c->xl, sizeof(double) * nx);
      if (c->act[j] == A_STOP || c->act[j] == A_GOTO) {
        s->cnt[C_STATUS] = S_DONE; s->cnt[C_END] = E_EVENT; s->cnt[C_FEV] = j;
        break;
      }
      if (c->act[j] == A_FAILURE) { fail(s, F_EVENT, t_e, 0.0, j); break; }
      if (c->act[j] == A_FLIP) {
        s->p[c->flip[j]] = -s->p[c->flip[j]];
        add_segment(c, s, o);
        add_point(c, s, o, t_e, s->x, s->p, 0); /* the flipped point starts the new segment */
      }
      *s->h = h_taken > 1e-6 ? h_taken : 1e-6;
      if (sampling && t_e >= t_stop - 1e-9 * c->sample_T) { /* the event is on an instant */
        *s->t = t_e = t_stop;
        sample_state(c, t_e, s->x, s->p);
        add_point(c, s, o, t_e, s->x, s->p, 0);
      }
      if (ns > 0) carry(c, t_e, s->x, s->p, s->s);
      ev_at(c, t_e, s->x, s->p, s->e);
      /* the located crossing must not trigger again from its own root; after a flip the
         event function has jumped away from zero and keeps its true value */
      if (c->act[j] != A_FLIP) s->e[j] = 0.0;
      s->cnt[C_STREAK] = 0.0;
      continue;
    }
    *s->t = t_new; memcpy(s->x, x_new, sizeof(double) * nx);
    *s->h = c->zn[1];
    if (ns > 0) memcpy(s->s, c->zn + 2 + nx, sizeof(double) * ns);
    memcpy(s->e, c->en, sizeof(double) * ne);
    if (sampling && t_new >= t_stop - 1e-9 * c->sample_T) { /* landed on a sample instant */
      *s->t = t_new = t_stop;
      sample_state(c, t_new, s->x, s->p);
      if (ns > 0) carry(c, t_new, s->x, s->p, s->s);
#ifndef SFL_SAMPLE_KEEPS_EVENTS /* else the events do not depend on what sampling sets */
      ev_at(c, t_new, s->x, s->p, s->e);
#endif
      add_point(c, s, o, t_new, s->x, s->p, 0);
    } else {
      add_point(c, s, o, t_new, x_new, s->p, with_y ? c->yn : 0);
    }
    s->cnt[C_STREAK] = h_taken < c->min_step ? s->cnt[C_STREAK] + 1.0 : 0.0;
    if (s->cnt[C_STREAK] >= c->streak_max) { fail(s, F_MINSTEP, t_new, 0.0, -1); break; }
    if (t_new >= c->t_max - 1e-12) {
      add_event(o, -1, t_new);
      s->cnt[C_STATUS] = S_DONE; s->cnt[C_END] = E_TIME;
      break;
    }
  }
}

/* the output along the integrator's step from the last history point at or before t
   (engine.peak's at()) */
static double peak_at(ctx_t* c, st_t* s, int r, double t) {
  int i = (int)c->ref[r];
  double* rr = s->ref + r * (2 + 3 * (1 + c->nx + c->np));
  double* b = ref_pt(c, s, r, 0);
  if (rr[1] > 0.5 && t >= ref_pt(c, s, r, 2)[0]) b = ref_pt(c, s, r, 2);
  else if (t >= ref_pt(c, s, r, 1)[0]) b = ref_pt(c, s, r, 1);
  single(c, b[0], b + 1, b + 1 + c->nx, t - b[0], c->xb);
  out_at(c, t, c->xb, b + 1 + c->nx, c->yb);
  return c->yb[i];
}

/* golden-section refinement (spaceflight._numerics.bracketed_maximum, transcribed) */
static void refine(ctx_t* c, st_t* s, double* peaks) {
  const double ratio = (sqrt(5.0) - 1.0) / 2.0;
  for (int r = 0; r < c->nref; ++r) {
    int i = (int)c->ref[r];
    double best_v = s->ymax[i], best_t = s->tmax[i];
    double* rr = s->ref + r * (2 + 3 * (1 + c->nx + c->np));
    if (rr[0] > 0.5) {
      double a = ref_pt(c, s, r, 0)[0];
      double b = rr[1] > 0.5 ? ref_pt(c, s, r, 2)[0] : ref_pt(c, s, r, 1)[0];
      if (b > a) {
        double fa = peak_at(c, s, r, a), fb = peak_at(c, s, r, b);
        double gx = fb > fa ? b : a, gv = fb > fa ? fb : fa;
        double cc = b - ratio * (b - a), d = a + ratio * (b - a);
        double fc = peak_at(c, s, r, cc), fd = peak_at(c, s, r, d);
        for (int it = 0; it < 200; ++it) {
          if (fabs(b - a) <= c->peak_xtol) break;
          if (fc >= fd) {
            b = d; d = cc; fd = fc;
            cc = b - ratio * (b - a); fc = peak_at(c, s, r, cc);
          } else {
            a = cc; cc = d; fc = fd;
            d = a + ratio * (b - a); fd = peak_at(c, s, r, d);
          }
        }
        if (fc > gv) { gx = cc; gv = fc; }
        if (fd > gv) { gx = d; gv = fd; }
        if (gv > best_v) { best_v = gv; best_t = gx; }
      }
    }
    peaks[2 * r] = best_v; peaks[2 * r + 1] = best_t;
  }
}

static int ctx_init(ctx_t* c, const long long* ci, const double* cd) {
  c->nx = (int)ci[0]; c->np = (int)ci[1]; c->ne = (int)ci[2]; c->ny = (int)ci[3];
  c->ns = (int)ci[4]; c->nref = (int)ci[5]; c->max_steps = ci[6]; c->streak_max = (int)ci[7];
  c->dir = ci + 8; c->act = c->dir + c->ne; c->flip = c->act + c->ne; c->ref = c->flip + c->ne;
  c->rtol = cd[0]; c->atol = cd[1]; c->min_step = cd[2]; c->t_max = cd[3];
  c->time_tol = cd[4]; c->peak_xtol = cd[5]; c->collapse = cd[6]; c->h0 = cd[7];
  c->sample_T = cd[8]; c->arm = cd + 9;
  casadi_int na = 0, nr = 0, niw = 0, nw = 0, a, r, i, w;
#define SFL_WORK(f) f(&a, &r, &i, &w); \
  if (a > na) na = a; if (r > nr) nr = r; if (i > niw) niw = i; if (w > nw) nw = w;
  SFL_WORK(sfl_step_work)
  SFL_WORK(sfl_step_y_work)
  SFL_WORK(sfl_events_work)
  SFL_WORK(sfl_single_work)
  SFL_WORK(sfl_outputs_work)
#ifdef SFL_HAS_CARRY
  SFL_WORK(sfl_carry_work)
#endif
#ifdef SFL_HAS_SAMPLE
  SFL_WORK(sfl_sample_work)
#endif
  if (na < 4) na = 4;
  if (nr < 4) nr = 4;
  int nx = c->nx, ne = c->ne > 0 ? c->ne : 1, ny = c->ny > 0 ? c->ny : 1;
  c->arg = (const casadi_real**)malloc(sizeof(void*) * na);
  c->res = (casadi_real**)malloc(sizeof(void*) * nr);
  c->iw = (casadi_int*)malloc(sizeof(casadi_int) * (niw + 1));
  long long nd = nw + 1 + 2 * (2 + nx + c->ns) + (3 + nx) + 2 * ne + 4 * nx + 2 * ny + 2;
  c->w = (casadi_real*)malloc(sizeof(double) * nd);
  if (!c->arg || !c->res || !c->iw || !c->w) return -1;
  double* q = c->w + nw + 1;
  c->z = q; q += 2 + nx + c->ns; c->zn = q; q += 2 + nx + c->ns; c->rec = q; q += 3 + nx;
  c->en = q; q += ne; c->eb = q; q += ne; c->xb = q; q += nx; c->xe = q; q += nx;
  c->xl = q; q += nx; q += nx; c->yb = q; q += ny; c->yn = q; q += ny; c->tol = q;
  c->tol[0] = c->rtol; c->tol[1] = c->atol;
  return 0;
}

static void ctx_free(ctx_t* c) { free(c->arg); free(c->res); free(c->iw); free(c->w); }

SFL_EXPORT long long sfl_state_size(const long long* ci) {
  return st_size((int)ci[0], (int)ci[1], (int)ci[2], (int)ci[3], (int)ci[4], (int)ci[5]);
}

/* One run, resumable. st: the loop state (zeros, then t, h, x, p set by the caller);
   buffers: history (t, x, segment), segment parameters, events; counts returned in
   counts[0..2]. Returns the status (done or paused); peaks (2 * nref) when done. */
SFL_EXPORT int sfl_run(const long long* ci, const double* cd, double* st,
                       long long cap_hist, double* ht, double* hx, long long* hseg,
                       long long cap_seg, double* sp, long long cap_ev, long long* eidx,
                       double* et, long long pause_every, long long* counts, double* peaks) {
  ctx_t c; st_t s;
  if (ctx_init(&c, ci, cd)) return -1;
  st_map(&c, st, &s);
  out_t o = {cap_hist, 0, ht, hx, hseg, cap_seg, 0, sp, cap_ev, 0, eidx, et, pause_every};
  if (s.cnt[C_STATUS] == S_PAUSED) s.cnt[C_STATUS] = S_RUNNING;
  advance(&c, &s, &o);
  if (s.cnt[C_STATUS] == S_DONE) refine(&c, &s, peaks);
  counts[0] = o.n_hist; counts[1] = o.n_seg; counts[2] = o.n_ev;
  int status = (int)s.cnt[C_STATUS];
  ctx_free(&c);
  return status;
}

/* Runs i0..i1-1 of a batch, no history. x0 (M, nx), p0 (M, np); per run: the final state
   sts (M, state size), events (M, cap_ev) with their count n_ev (M), peaks (M, 2 nref),
   end outputs yend (M, ny). A run whose events overflow cap_ev is left paused (status 2)
   for the caller to repeat as a single run. */
SFL_EXPORT int sfl_batch(const long long* ci, const double* cd, long long i0, long long i1,
                         const double* x0, const double* p0, double* sts, long long cap_ev,
                         long long* eidx, double* et, long long* n_ev, double* peaks,
                         double* yend) {
  ctx_t c; st_t s;
  if (ctx_init(&c, ci, cd)) return -1;
  long long ss = st_size(c.nx, c.np, c.ne, c.ny, c.ns, c.nref);
  for (long long m = i0; m < i1; ++m) {
    double* b = sts + m * ss;
    memset(b, 0, sizeof(double) * ss);
    st_map(&c, b, &s);
    *s.t = 0.0; *s.h = c.h0;
    memcpy(s.x, x0 + m * c.nx, sizeof(double) * c.nx);
    memcpy(s.p, p0 + m * c.np, sizeof(double) * c.np);
    out_t o = {0, 0, 0, 0, 0, 0, 0, 0, cap_ev, 0, eidx + m * cap_ev, et + m * cap_ev, 0};
    advance(&c, &s, &o);
    n_ev[m] = o.n_ev;
    if (s.cnt[C_STATUS] == S_DONE) {
      refine(&c, &s, peaks + m * 2 * c.nref);
      if (c.ny > 0) out_at(&c, *s.t, s.x, s.p, yend + m * c.ny);
    }
  }
  ctx_free(&c);
  return 0;
}
"""
