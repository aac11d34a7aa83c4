/* A C host calling umat_ the way Abaqus does (docs/umat.md): increment by increment, each
 * increment solved by Newton iterations with DDSDDE on the stress-controlled components, every
 * iteration restarting from the STRESS and STATEV of the start of the increment. The loading
 * comes from a plan file (the stages of a path file, format below); the rows it must reproduce
 * from `casmf path` (path.csv, 12 digits; the final state from summary.json, 17 digits).
 * Usage: umat_host PROPS_FILE PLAN_FILE PATH_CSV SUMMARY_JSON.
 *
 * Plan file (whitespace-separated): ntens T0 nstages / ntens initial STRESS values (sigma*, Pa,
 * Abaqus order) / per stage: increments T_end, ntens modes, ntens values. Temperatures in the
 * unit of PROPS(31). Mode 0: net stress held at its stage-start value; 2: net stress to the
 * value (Pa) linearly over the stage; 1: strain increment of the stage (engineering shear).
 * Net stress = STRESS + Sr si on the normal components (STATEV(9), STATEV(8)). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "umat_host_common.h"

#define NSTATV 14
#define MAXROWS 4000
#define NCOL 34

static double props[64];
static int ntens, nstages, n_inc[16], mode[16][6];
static double T0, T_end[16], value[16][6], stress0[6];
static double rows[MAXROWS][NCOL];
static int nrows;

static int read_inputs(const char* pf, const char* plan, const char* csv) {
  FILE* f = fopen(pf, "r");
  if (!f) return fprintf(stderr, "umat_host: cannot read %s\n", pf), 0;
  char line[4096];
  for (int i = 0; i < 34; ++i)
    if (!fgets(line, sizeof line, f) || sscanf(line, "%lf", &props[i]) != 1)
      return fprintf(stderr, "umat_host: %s: line %d: expected a number\n", pf, i + 1), 0;
  fclose(f);
  f = fopen(plan, "r");
  if (!f || fscanf(f, "%d %lf %d", &ntens, &T0, &nstages) != 3 || nstages > 16)
    return fprintf(stderr, "umat_host: %s: bad header\n", plan), 0;
  for (int a = 0; a < ntens; ++a)
    if (fscanf(f, "%lf", &stress0[a]) != 1) return fprintf(stderr, "bad stress in plan\n"), 0;
  for (int k = 0; k < nstages; ++k) {
    if (fscanf(f, "%d %lf", &n_inc[k], &T_end[k]) != 2) return fprintf(stderr, "bad stage\n"), 0;
    for (int a = 0; a < ntens; ++a)
      if (fscanf(f, "%d", &mode[k][a]) != 1) return fprintf(stderr, "bad mode\n"), 0;
    for (int a = 0; a < ntens; ++a)
      if (fscanf(f, "%lf", &value[k][a]) != 1) return fprintf(stderr, "bad value\n"), 0;
  }
  fclose(f);
  f = fopen(csv, "r");
  if (!f || !fgets(line, sizeof line, f)) return fprintf(stderr, "umat_host: %s\n", csv), 0;
  while (nrows < MAXROWS && fgets(line, sizeof line, f)) {
    char* p = line;
    for (int c = 0; c < NCOL; ++c) {
      char* end = strchr(p, ',');
      rows[nrows][c] = (end == p || *p == '\n') ? NAN : strtod(p, NULL);
      if (!end) break;
      p = end + 1;
    }
    ++nrows;
  }
  fclose(f);
  return 1;
}

/* Gaussian elimination with partial pivoting on the n x n system A x = b (A row-major); 0 if a
 * pivot is below 1e-12 of the largest entry. */
static int gauss(int n, double* A, double* b) {
  double amax = 0.0;
  for (int k = 0; k < n * n; ++k) amax = fmax(amax, fabs(A[k]));
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
    if (!(fabs(A[p * n + k]) > 1e-12 * amax)) return 0;
    for (int j = 0; j < n; ++j) {
      double t = A[k * n + j];
      A[k * n + j] = A[p * n + j];
      A[p * n + j] = t;
    }
    double t = b[k];
    b[k] = b[p];
    b[p] = t;
    for (int i = k + 1; i < n; ++i) {
      const double f = A[i * n + k] / A[k * n + k];
      for (int j = k; j < n; ++j) A[i * n + j] -= f * A[k * n + j];
      b[i] -= f * b[k];
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    for (int j = k + 1; j < n; ++j) b[k] -= A[k * n + j] * b[j];
    b[k] /= A[k * n + k];
  }
  return 1;
}

/* A x = b; where A is singular (at the vertex of the Rowe potential the tangent has no
 * deviatoric block), the near minimum-norm solution (A^T A + mu I) x = A^T b, as the driver's
 * minimum-norm Newton steps. */
static long singular_solves;
static int solve(int n, double* A, double* b) {
  double A0[36], b0[6], N[36], r[6], dmax = 0.0;
  memcpy(A0, A, sizeof(double) * n * n);
  memcpy(b0, b, sizeof(double) * n);
  if (gauss(n, A, b)) return 1;
  ++singular_solves;
  for (int i = 0; i < n; ++i) {
    r[i] = 0.0;
    for (int k = 0; k < n; ++k) r[i] += A0[k * n + i] * b0[k];
    for (int j = 0; j < n; ++j) {
      N[i * n + j] = 0.0;
      for (int k = 0; k < n; ++k) N[i * n + j] += A0[k * n + i] * A0[k * n + j];
    }
    dmax = fmax(dmax, N[i * n + i]);
  }
  for (int i = 0; i < n; ++i) N[i * n + i] += 1e-10 * dmax;
  memcpy(b, r, sizeof(double) * n);
  return gauss(n, N, b);
}

/* The point's state between increments. */
static double stress[6], statev[NSTATV], stran[6], T, srsi;
static long halvings, calls, cutbacks_asked;

/* One (sub-)increment to the stage fraction tt; on success the point's state is advanced. */
static int attempt(int k, double tt, const double* start_net, const double* start_eps,
                   double T_start, double* guess) {
  const double T_tt = T_start + tt * (T_end[k] - T_start);
  double dstran[6] = {0}, target[6];
  int S[6], ns = 0;
  for (int a = 0; a < ntens; ++a) {
    if (mode[k][a] == 1) {
      dstran[a] = (start_eps[a] + tt * value[k][a]) - stran[a];
    } else {
      S[ns++] = a;
      dstran[a] = guess[a];
      const double delta = mode[k][a] == 2 ? value[k][a] - start_net[a] : 0.0;
      target[a] = start_net[a] + tt * delta;
    }
  }
  double scale = props[16]; /* p_min, as the driver */
  for (int i = 0; i < ns; ++i) scale = fmax(scale, fabs(target[S[i]]));
  for (int it = 0; it <= 30; ++it) {
    double s[6], sv[NSTATV], D[36], dT[6], pnewdt;
    memcpy(s, stress, sizeof s);
    memcpy(sv, statev, sizeof sv);
    call_umat(s, sv, D, dT, stran, dstran, T, T_tt - T, ntens, NSTATV, props, 34, &pnewdt, 1);
    ++calls;
    if (pnewdt < 1.0) ++cutbacks_asked;
    if (sv[10] == 4.0) return 0; /* the UMAT failed: Abaqus would cut back */
    const double srsi_new = sv[8] * sv[7];
    double res[6], A[36], big = 0.0;
    for (int i = 0; i < ns; ++i) {
      const int a = S[i];
      res[i] = s[a] - (target[a] - (a < 3 ? srsi_new : 0.0));
      big = fmax(big, fabs(res[i]));
    }
    if (big <= 1e-13 * scale) {
      memcpy(stress, s, sizeof s);
      memcpy(statev, sv, sizeof sv);
      for (int a = 0; a < ntens; ++a) stran[a] += dstran[a];
      for (int i = 0; i < ns; ++i) guess[S[i]] = dstran[S[i]];
      T = T_tt;
      srsi = srsi_new;
      return 1;
    }
    for (int i = 0; i < ns; ++i)
      for (int j = 0; j < ns; ++j) A[i * ns + j] = D[S[j] * ntens + S[i]]; /* column-major */
    if (!solve(ns, A, res)) return 0;
    double step = 0.0; /* a correction above 2 % strain is a runaway: cut it, as the driver */
    for (int i = 0; i < ns; ++i) step = fmax(step, fabs(res[i]));
    const double cut = step > 0.02 ? 0.02 / step : 1.0;
    for (int i = 0; i < ns; ++i) dstran[S[i]] -= cut * res[i];
  }
  return 0;
}

/* Largest differences to the driver's rows, each relative to the size named in docs/umat.md. */
enum { E_SIG, E_EPS, E_P0, E_S0, E_R, E_E, E_EQP, E_SI, E_SR, E_N };
static const char* err_name[E_N] = {"stress", "strain", "p0", "s0", "R", "e", "eq_p", "si", "Sr"};
static double err[E_N];

static void compare(long step) {
  const double* w = rows[step];
  static const int col[6] = {20, 21, 22, 23, 25, 24}; /* Abaqus 11 22 33 12 13 23 in path.csv */
  double smax = 0.0, emax = 0.0;
  for (int c = 0; c < 6; ++c) {
    smax = fmax(smax, fabs(w[20 + c]));
    emax = fmax(emax, fabs(w[26 + c]));
  }
  for (int a = 0; a < ntens; ++a) {
    err[E_SIG] = fmax(err[E_SIG], fabs(stress[a] - w[col[a]]) / smax);
    const double eps = a < 3 ? stran[a] : 0.5 * stran[a];
    err[E_EPS] = fmax(err[E_EPS], fabs(eps - w[col[a] + 6]) / emax);
  }
  const double pairs[][3] = {{E_P0, statev[0], w[15]},  {E_S0, statev[1], w[17]},
                             {E_R, statev[2], w[18]},   {E_E, statev[3], w[5]},
                             {E_EQP, statev[5], w[14]}, {E_SI, statev[7], w[3]},
                             {E_SR, statev[8], w[4]}};
  for (int i = 0; i < 7; ++i) {
    const double floor = pairs[i][0] == E_EQP ? 1e-3 : (pairs[i][0] == E_SI ? 1e3 : 1e-300);
    const double d = fabs(pairs[i][1] - pairs[i][2]) / fmax(fabs(pairs[i][2]), floor);
    err[(int)pairs[i][0]] = fmax(err[(int)pairs[i][0]], d);
  }
}

/* The number after "key": in the "final" object of summary.json (full precision). */
static double final_value(const char* json, const char* key) {
  const char* f = strstr(json, "\"final\"");
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  const char* k = f ? strstr(f, pat) : NULL;
  return k ? strtod(k + strlen(pat), NULL) : NAN;
}

/* The final state against summary.json: p*, q, p0, s0, R, e, ev, ea, relative differences. */
static double compare_final(const char* file) {
  static char json[1 << 20];
  FILE* f = fopen(file, "r");
  if (!f) return NAN;
  const size_t n = fread(json, 1, sizeof json - 1, f);
  json[n] = '\0';
  fclose(f);
  double s[6] = {0}, e[6] = {0};
  for (int a = 0; a < ntens; ++a) {
    s[a] = stress[a];
    e[a] = stran[a];
  }
  const double p = -(s[0] + s[1] + s[2]) / 3.0;
  const double q = sqrt(0.5 * ((s[0] - s[1]) * (s[0] - s[1]) + (s[1] - s[2]) * (s[1] - s[2]) +
                               (s[2] - s[0]) * (s[2] - s[0])) +
                        3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
  const double mine[8] = {
      p, q, statev[0], statev[1], statev[2], statev[3], -(e[0] + e[1] + e[2]), -e[2]};
  static const char* keys[8] = {"p_star", "q", "p0", "s0", "R", "e", "ev", "ea"};
  double worst = 0.0;
  for (int i = 0; i < 8; ++i) {
    const double ref = final_value(json, keys[i]);
    const double d = fabs(mine[i] - ref) / fmax(fabs(ref), i >= 6 ? 1e-3 : 1e-300);
    printf("  final %-6s %.17g  driver %.17g  relative difference %.2e\n", keys[i], mine[i], ref,
           d);
    worst = (d > worst || d != d) ? d : worst;
  }
  return worst;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: umat_host PROPS_FILE PLAN_FILE PATH_CSV SUMMARY_JSON\n");
    return 2;
  }
  if (!read_inputs(argv[1], argv[2], argv[3])) return 3;
  memcpy(stress, stress0, sizeof stress);
  T = T0;
  long step = 0;
  for (int k = 0; k < nstages; ++k) {
    double start_net[6], start_eps[6], guess[6] = {0};
    for (int a = 0; a < ntens; ++a) start_net[a] = stress[a] + (a < 3 ? srsi : 0.0);
    memcpy(start_eps, stran, sizeof start_eps);
    const double T_start = T;
    double t = 0.0;
    for (int inc = 0; inc < n_inc[k]; ++inc) {
      const double t_b = (double)(inc + 1) / n_inc[k];
      double dt = t_b - t;
      const double dt_min = dt * ldexp(1.0, -12);
      while (t < t_b) { /* equal sub-increments over what is left, as the driver */
        const double left = t_b - t, m = ceil(left / dt * (1.0 - 1e-12));
        const double tt = m <= 1.0 ? t_b : t + left / m, used = tt - t;
        if (attempt(k, tt, start_net, start_eps, T_start, guess)) {
          t = tt;
        } else {
          dt = 0.5 * used;
          ++halvings;
          if (getenv("UMAT_HOST_VERBOSE"))
            printf("halving at stage %d increment %d, t %.6g\n", k + 1, inc + 1, t);
          if (dt < dt_min) {
            fprintf(stderr, "umat_host: stage %d increment %d cannot be integrated\n", k + 1,
                    inc + 1);
            return 1;
          }
        }
      }
      ++step;
      if (step >= nrows || rows[step][1] != (double)step) {
        fprintf(stderr, "umat_host: path.csv has no row for step %ld\n", step);
        return 1;
      }
      compare(step);
      if (getenv("UMAT_HOST_VERBOSE"))
        printf("step %ld: stress %.3e R %.3e: %.12g %.12g e %.12g %.12g eqp %.12g %.12g st %g\n",
               step, err[E_SIG], err[E_R], statev[2], rows[step][18], statev[3], rows[step][5],
               statev[5], rows[step][14], statev[10]);
    }
  }
  int bad = step != nrows - 1;
  if (bad) fprintf(stderr, "umat_host: %ld increments, path.csv has %d rows\n", step, nrows - 1);
  printf(
      "umat_host: %ld increments (%ld halvings), %ld umat_ calls (%ld with PNEWDT < 1), %ld "
      "singular DDSDDE blocks\n",
      step, halvings, calls, cutbacks_asked, singular_solves);
  for (int i = 0; i < E_N; ++i) {
    printf("  max relative difference %-6s %.3e\n", err_name[i], err[i]);
    if (!(err[i] <= 1e-10)) bad = 1; /* a NaN fails */
  }
  const double fin = compare_final(argv[4]);
  if (!(fin <= 1e-10)) bad = 1;
  if (bad) fprintf(stderr, "umat_host: differences above 1e-10\n");
  return bad ? 1 : 0;
}
