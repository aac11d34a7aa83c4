/* umat_ (docs/umat.md) called from C as Abaqus calls it: DDSDDE and DDSDDT against finite
 * differences in Abaqus's conventions (column-major, engineering shear strains), plane strain
 * against the 3D call, TEMP in degC against kelvin, PNEWDT < 1 on a too-large step with
 * Abaqus's cut-back loop, and bad NPROPS/NTENS/NSTATV/PROPS rejected.
 * Usage: test_umat PROPS_FILE (kelvin PROPS of Table 2, from casmf_umat_props). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "umat_host_common.h"

static int failures = 0;
#define CHECK(cond, ...)                                                       \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ++failures;                                                              \
      fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                            \
      fprintf(stderr, "\n");                                                   \
    }                                                                          \
  } while (0)

static double props[34];
static const double Tf = 273.15;

/* A frozen point (-5 degC), initialised from PROPS by the first call (STATEV(1) = 0), loaded by
 * a first increment so that the state is plastic and anisotropic. */
static void frozen_point(double* stress, double* statev, int ntens) {
  double D[36], dT[6], pnewdt, stran[6] = {0}, dstran[6] = {0};
  memset(statev, 0, 14 * sizeof(double));
  for (int a = 0; a < ntens; ++a) stress[a] = a < 3 ? -3e5 : 0.0;
  call_umat(stress, statev, D, dT, stran, dstran, Tf, -5.0, ntens, 14, props, 34, &pnewdt, 1);
  dstran[2] = -2e-3;
  dstran[3] = 1e-3;
  call_umat(stress, statev, D, dT, stran, dstran, Tf - 5.0, 0.0, ntens, 14, props, 34, &pnewdt, 2);
}

static void test_tangent_fd(void) {
  double s0[6], v0[14];
  frozen_point(s0, v0, 6);
  const double dstran[6] = {2e-4, 1e-4, -8e-4, 3e-4, -1e-4, 2e-4}, stran[6] = {0};
  double s[6], v[14], D[36], dT[6], pnewdt;
  memcpy(s, s0, sizeof s);
  memcpy(v, v0, sizeof v);
  call_umat(s, v, D, dT, stran, dstran, Tf - 5.0, -0.1, 6, 14, props, 34, &pnewdt, 3);
  CHECK(v[10] == 1.0, "status %g (expected plastic)", v[10]);
  double big = 0.0, worst = 0.0, worst_T = 0.0, bigT = 0.0;
  for (int k = 0; k < 36; ++k) big = fmax(big, fabs(D[k]));
  const double h = 1e-8;
  for (int b = 0; b < 6; ++b) {
    double dp[6], dm[6], sp[6], sm[6], vp[14], vm[14], Dx[36], dTx[6], px;
    memcpy(dp, dstran, sizeof dp);
    memcpy(dm, dstran, sizeof dm);
    dp[b] += h;
    dm[b] -= h;
    memcpy(sp, s0, sizeof sp);
    memcpy(vp, v0, sizeof vp);
    memcpy(sm, s0, sizeof sm);
    memcpy(vm, v0, sizeof vm);
    call_umat(sp, vp, Dx, dTx, stran, dp, Tf - 5.0, -0.1, 6, 14, props, 34, &px, 3);
    call_umat(sm, vm, Dx, dTx, stran, dm, Tf - 5.0, -0.1, 6, 14, props, 34, &px, 3);
    for (int a = 0; a < 6; ++a)
      worst = fmax(worst, fabs((sp[a] - sm[a]) / (2 * h) - D[b * 6 + a]) / big);
  }
  { /* DDSDDT: d STRESS / d (TEMP + DTEMP) */
    double sp[6], sm[6], vp[14], vm[14], Dx[36], dTx[6], px;
    const double hT = 1e-5;
    memcpy(sp, s0, sizeof sp);
    memcpy(vp, v0, sizeof vp);
    memcpy(sm, s0, sizeof sm);
    memcpy(vm, v0, sizeof vm);
    call_umat(sp, vp, Dx, dTx, stran, dstran, Tf - 5.0, -0.1 + hT, 6, 14, props, 34, &px, 3);
    call_umat(sm, vm, Dx, dTx, stran, dstran, Tf - 5.0, -0.1 - hT, 6, 14, props, 34, &px, 3);
    for (int a = 0; a < 6; ++a) bigT = fmax(bigT, fabs(dT[a]));
    for (int a = 0; a < 6; ++a)
      worst_T = fmax(worst_T, fabs((sp[a] - sm[a]) / (2 * hT) - dT[a]) / bigT);
  }
  printf(
      "DDSDDE vs central differences in DSTRAN: %.2e of max |DDSDDE|; DDSDDT vs differences "
      "in DTEMP: %.2e of max |DDSDDT| (%.4g Pa/K)\n",
      worst, worst_T, bigT);
  CHECK(worst < 1e-6, "DDSDDE off by %.3g", worst);
  CHECK(bigT > 0.0 && worst_T < 1e-5, "DDSDDT off by %.3g", worst_T);
}

/* Plane strain (NTENS 4) against the 3D call with zero 13, 23 strains. */
static void test_plane_strain(void) {
  double s6[6], v6[14], s4[6], v4[14], D6[36], D4[16], dT[6], p6, p4;
  frozen_point(s6, v6, 6);
  frozen_point(s4, v4, 4);
  const double stran[6] = {0}, d6[6] = {2e-4, -6e-4, 0, 5e-4, 0, 0}, d4[4] = {2e-4, -6e-4, 0, 5e-4};
  call_umat(s6, v6, D6, dT, stran, d6, Tf - 5.0, 0.0, 6, 14, props, 34, &p6, 3);
  call_umat(s4, v4, D4, dT, stran, d4, Tf - 5.0, 0.0, 4, 14, props, 34, &p4, 3);
  double ds = 0.0, dd = 0.0, big = 0.0;
  for (int a = 0; a < 4; ++a) {
    ds = fmax(ds, fabs(s6[a] - s4[a]) / fabs(s6[2]));
    for (int b = 0; b < 4; ++b) {
      dd = fmax(dd, fabs(D6[b * 6 + a] - D4[b * 4 + a]));
      big = fmax(big, fabs(D6[b * 6 + a]));
    }
  }
  CHECK(ds < 1e-14 && dd <= 1e-14 * big && p4 == p6,
        "plane strain differs: stress %.3g, "
        "DDSDDE %.3g",
        ds, dd / big);
  CHECK(fabs(s6[4]) < 1e-9 * fabs(s6[2]) && fabs(s6[5]) < 1e-9 * fabs(s6[2]), "13, 23 stress");
}

/* TEMP in degC (PROPS(31) = 1) against kelvin. */
static void test_celsius(void) {
  double s[6], v[14], sc[6], vc[14], D[36], dT[6], pn, pc[34];
  frozen_point(s, v, 6);
  memcpy(sc, s, sizeof sc);
  memcpy(vc, v, sizeof vc);
  memcpy(pc, props, sizeof pc);
  pc[30] = 1.0;
  const double stran[6] = {0}, d[6] = {1e-4, 1e-4, -5e-4, 0, 0, 0};
  call_umat(s, v, D, dT, stran, d, Tf - 5.0, 0.5, 6, 14, props, 34, &pn, 3);
  call_umat(sc, vc, D, dT, stran, d, -5.0, 0.5, 6, 14, pc, 34, &pn, 3);
  double diff = 0.0;
  for (int a = 0; a < 6; ++a) diff = fmax(diff, fabs(s[a] - sc[a]) / fabs(s[2]));
  CHECK(diff < 1e-12 && fabs(v[7] - vc[7]) < 1e-12 * v[7], "degC vs K: %.3g", diff);
}

/* A too-large step: PNEWDT < 1; then the loading as Abaqus applies it, cutting the time
 * increment by PNEWDT until accepted and growing it by PNEWDT (at most the rest). */
static void test_pnewdt(void) {
  double s0[6], v0[14], s[6], v[14], D[36], dT[6], pnewdt;
  frozen_point(s0, v0, 6);
  const double stran[6] = {0}, total[6] = {0, 0, -0.25, 0.1, 0, 0};
  memcpy(s, s0, sizeof s);
  memcpy(v, v0, sizeof v);
  call_umat(s, v, D, dT, stran, total, Tf - 5.0, 0.0, 6, 14, props, 34, &pnewdt, 3);
  printf("one step of 25 %% axial strain: status %g, %g sub-steps, PNEWDT %g\n", v[10], v[12],
         pnewdt);
  CHECK(pnewdt < 1.0, "PNEWDT %g after a too-large step", pnewdt);
  CHECK(v[10] == 2.0 && v[12] > 1.0 && pnewdt == 1.0 / v[12], "status %g, substeps %g", v[10],
        v[12]);
  { /* a NaN strain increment (a diverging global iteration) is a failure: nothing updated */
    const double nan_d[6] = {0, 0, NAN, 0, 0, 0};
    memcpy(s, s0, sizeof s);
    memcpy(v, v0, sizeof v);
    call_umat(s, v, D, dT, stran, nan_d, Tf - 5.0, 0.0, 6, 14, props, 34, &pnewdt, 3);
    CHECK(v[10] == 4.0 && pnewdt == 0.25, "status %g, PNEWDT %g", v[10], pnewdt);
    CHECK(memcmp(s, s0, sizeof s) == 0 && memcmp(v, v0, 7 * sizeof(double)) == 0,
          "a failed step changed STRESS or STATEV(1..7)");
    int finite = 1;
    for (int k = 0; k < 36; ++k) finite = finite && isfinite(D[k]);
    CHECK(finite && D[0] > 0.0, "DDSDDE after a failure: the elastic tangent, finite");
  }
  /* Abaqus's loop over the step (time 0..1, strain proportional to time) */
  double t = 0.0, dt = 1.0, eps[6] = {0};
  int accepted = 0, cut = 0;
  memcpy(s, s0, sizeof s);
  memcpy(v, v0, sizeof v);
  while (t < 1.0 && accepted + cut < 10000) {
    double st[6], sv[14], d[6];
    memcpy(st, s, sizeof st);
    memcpy(sv, v, sizeof sv);
    for (int a = 0; a < 6; ++a) d[a] = total[a] * dt;
    call_umat(st, sv, D, dT, eps, d, Tf - 5.0, 0.0, 6, 14, props, 34, &pnewdt, accepted + 1);
    if (pnewdt < 1.0) {
      dt *= pnewdt;
      ++cut;
      continue;
    }
    memcpy(s, st, sizeof s);
    memcpy(v, sv, sizeof v);
    for (int a = 0; a < 6; ++a) eps[a] += d[a];
    t += dt;
    ++accepted;
    dt = fmin(dt * pnewdt, 1.0 - t);
  }
  printf("Abaqus-style loop: %d increments accepted, %d cut back; axial stress %.6g Pa\n", accepted,
         cut, s[2]);
  CHECK(t >= 1.0 && cut >= 1 && accepted >= 2, "loop: t %g, %d cut backs", t, cut);
  CHECK(fabs(eps[2] + 0.25) < 1e-12 && s[2] < s0[2] && isfinite(s[2]), "final strain %.17g",
        eps[2]);
}

/* Bad input: STRESS and STATEV(1..7) unchanged, DDSDDE zero, STATEV(11) = -3, PNEWDT 0.25, and
 * the message on stderr naming what is wrong (`text`). */
static void expect_rejected(const char* what, int ntens, int nstatv, const double* p, int nprops,
                            const char* text) {
  double s[6] = {-3e5, -3e5, -3e5, 0, 0, 0}, v[14] = {0}, D[36], dT[6], pnewdt;
  const double stran[6] = {0}, d[6] = {0, 0, -1e-4, 0, 0, 0};
  for (int k = 0; k < 36; ++k) D[k] = 1.0;
  fflush(stderr); /* catch stderr in a temporary file */
  const int saved = dup(2);
  FILE* t = tmpfile();
  dup2(fileno(t), 2);
  call_umat(s, v, D, dT, stran, d, Tf, 0.0, ntens, nstatv, p, nprops, &pnewdt, 1);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  char buf[1024] = {0};
  rewind(t);
  const size_t n = fread(buf, 1, sizeof buf - 1, t);
  buf[n] = '\0';
  fclose(t);
  CHECK(strstr(buf, text) != NULL, "%s: message \"%s\" does not name \"%s\"", what, buf, text);
  int zero = 1;
  for (int k = 0; k < ntens * ntens && ntens <= 6; ++k) zero = zero && D[k] == 0.0;
  CHECK(pnewdt == 0.25 && s[2] == -3e5 && v[0] == 0.0 && zero, "%s: PNEWDT %g", what, pnewdt);
  if (nstatv >= 11) CHECK(v[10] == -3.0, "%s: STATEV(11) = %g", what, v[10]);
}

static void test_bad_input(void) {
  double p[34];
  memcpy(p, props, sizeof p);
  expect_rejected("NPROPS 33", 6, 14, p, 33, "expected NPROPS = 34");
  expect_rejected("NTENS 3 (plane stress)", 3, 14, p, 34, "got NDI = 3, NSHR = 0, NTENS = 3");
  expect_rejected("NSTATV 5", 6, 5, p, 34, "expected NSTATV >= 7");
  p[1] = 0.5; /* kappa > lambda0 */
  expect_rejected("kappa > lambda0", 6, 14, p, 34, "PROPS(1) lambda0: expected lambda0 > kappa");
  memcpy(p, props, sizeof p);
  p[13] = 2.0;
  expect_rejected("subloading 2", 6, 14, p, 34, "PROPS(14) subloading");
  memcpy(p, props, sizeof p);
  p[31] = 0.0; /* no initial p0 with STATEV(1) = 0 */
  expect_rejected("STATEV not initialised", 6, 14, p, 34, "STATEV(1): is 0 (not initialised)");
  memcpy(p, props, sizeof p);
  expect_rejected("NTENS 3 again", 3, 14, p, 34, "NTENS = 3"); /* printed again after others */
}

/* Threads calling umat_ with two PROPS sets in turn (each thread keeps the model of the last
 * PROPS it saw): the same bits as one thread. */
typedef struct {
  int which;
  double out[12];
} job;

static void* run_job(void* arg) {
  job* j = (job*)arg;
  double pa[34], pb[34];
  memcpy(pa, props, sizeof pa);
  memcpy(pb, props, sizeof pb);
  pb[5] = 1.0 + 0.1 * j->which; /* M, not the 1.5 of Table 2 */
  double sa[6], va[14], sb[6], vb[14], D[36], dT[6], pn;
  const double stran[6] = {0}, d[6] = {1e-4, 1e-4, -4e-4, 1e-4 * j->which, 0, 0};
  for (int a = 0; a < 6; ++a) sa[a] = sb[a] = a < 3 ? -3e5 : 0.0;
  memset(va, 0, sizeof va);
  memset(vb, 0, sizeof vb);
  for (int k = 0; k < 100; ++k) {
    call_umat(sa, va, D, dT, stran, d, Tf - 3.0, 0.0, 6, 14, pa, 34, &pn, k + 1);
    call_umat(sb, vb, D, dT, stran, d, Tf - 3.0, 0.0, 6, 14, pb, 34, &pn, k + 1);
  }
  memcpy(j->out, sa, sizeof sa);
  memcpy(j->out + 6, sb, sizeof sb);
  return NULL;
}

static void test_threads(void) {
  job serial[4], par[4];
  pthread_t th[4];
  for (int i = 0; i < 4; ++i) {
    serial[i].which = par[i].which = i;
    run_job(&serial[i]);
  }
  for (int i = 0; i < 4; ++i) pthread_create(&th[i], NULL, run_job, &par[i]);
  for (int i = 0; i < 4; ++i) pthread_join(th[i], NULL);
  for (int i = 0; i < 4; ++i)
    CHECK(memcmp(serial[i].out, par[i].out, sizeof par[i].out) == 0 &&
              serial[i].out[2] != serial[i].out[8],
          "thread %d differs from the serial run (or the two PROPS sets agree)", i);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: test_umat PROPS_FILE\n");
    return 2;
  }
  FILE* f = fopen(argv[1], "r");
  char line[512];
  for (int i = 0; i < 34; ++i)
    if (!f || !fgets(line, sizeof line, f) || sscanf(line, "%lf", &props[i]) != 1) {
      fprintf(stderr, "test_umat: %s: expected 34 lines of PROPS\n", argv[1]);
      return 3;
    }
  fclose(f);
  test_tangent_fd();
  test_plane_strain();
  test_celsius();
  test_pnewdt();
  test_bad_input();
  test_threads();
  if (failures) {
    fprintf(stderr, "test_umat: %d check(s) failed\n", failures);
    return 1;
  }
  printf("test_umat: all checks passed\n");
  return 0;
}
