/* The C interface (docs/c-api.md), compiled as C: closed forms through the interface, the tangent
 * against finite differences, file and flat-array materials agreeing, and bad input returning
 * the documented code and a message naming the key. Usage: test_c_api DATA_DIR SCRATCH_DIR. */
#include <casmf.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static const char* data_dir;
static const char* scratch_dir;
static char msg[512];

static double rel(double a, double b, double scale) {
  return fabs(a - b) / scale;
}

static casmf_material* load(const char* name) {
  char path[1024];
  casmf_material* m = NULL;
  snprintf(path, sizeof path, "%s/params/%s", data_dir, name);
  int rc = casmf_material_from_file(path, &m, msg, sizeof msg);
  CHECK(rc == CASMF_OK && m != NULL, "loading %s: %s", path, msg);
  return m;
}

static casmf_step step_at(double T) {
  casmf_step s;
  memset(&s, 0, sizeof s);
  s.T_n = s.T_np1 = T;
  return s;
}

/* Isotropic unloading of an unfrozen overconsolidated state: p = p_n exp(v eps_v / kappa). */
static void test_elastic_unloading(void) {
  casmf_material* m = load("table1.json");
  double props[CASMF_NPROPS];
  CHECK(casmf_material_params(m, props, CASMF_NPROPS) == CASMF_OK, "params");
  const double kappa = props[1], Tf = props[18];
  casmf_state* s = NULL;
  CHECK(casmf_state_new(&s) == CASMF_OK, "state_new");
  const double pn = 2e5, e = 1.21, sig[6] = {-pn, -pn, -pn, 0, 0, 0};
  CHECK(casmf_state_init(s, m, sig, 6.5e5, 1.2e6, e, 0.0, msg, sizeof msg) == CASMF_OK, "%s", msg);
  casmf_step st = step_at(Tf);
  const double d = 2e-4; /* extension of each normal component */
  st.deps[0] = st.deps[1] = st.deps[2] = d;
  casmf_result r;
  CHECK(casmf_integrate(m, s, s, &st, NULL, &r) == CASMF_OK, "%s", r.message);
  CHECK(r.status == CASMF_ELASTIC, "status %s", casmf_status_name(r.status));
  const double p_exact = pn * exp(-(1.0 + e) * 3.0 * d / kappa);
  for (int i = 0; i < 3; ++i)
    CHECK(rel(-r.stress[i], p_exact, pn) < 1e-13, "sig[%d] = %.17g, exact -%.17g", i, r.stress[i],
          p_exact);
  double v[CASMF_NSTATE];
  CHECK(casmf_state_get(s, v, CASMF_NSTATE) == CASMF_OK, "state_get");
  CHECK(v[0] == r.stress[0] && v[6] == 6.5e5, "state holds the step's stress and p0");
  casmf_state_free(s);
  casmf_material_free(m);
}

/* Shear inside the yield surface without subloading: sig_xy = 2 G eps_xy, G = 3 K (1 - 2 nu) /
 * (2 (1 + nu)), K = v p / kappa; p unchanged. The material comes from the flat array. */
static void test_elastic_shear_flat(void) {
  casmf_material* f = load("table1.json");
  double props[CASMF_NPROPS];
  casmf_material_params(f, props, CASMF_NPROPS);
  casmf_material_free(f);
  props[13] = 0.0; /* subloading off */
  casmf_material* m = NULL;
  CHECK(casmf_material_from_params(props, CASMF_NPROPS, &m, msg, sizeof msg) == CASMF_OK, "%s",
        msg);
  const double kappa = props[1], nu = props[4], Tf = props[18];
  const double pn = 1e5, e = 1.0, sig[6] = {-pn, -pn, -pn, 0, 0, 0};
  casmf_state* s = NULL;
  casmf_state_new(&s);
  CHECK(casmf_state_init(s, m, sig, 1e6, 1.2e6, e, 0.0, msg, sizeof msg) == CASMF_OK, "%s", msg);
  casmf_step st = step_at(Tf);
  st.deps[3] = 1e-5; /* tensor eps_xy */
  casmf_result r;
  CHECK(casmf_integrate(m, s, s, &st, NULL, &r) == CASMF_OK, "%s", r.message);
  CHECK(r.status == CASMF_ELASTIC, "status %s", casmf_status_name(r.status));
  const double K = (1.0 + e) * pn / kappa, G = 3.0 * K * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu));
  CHECK(rel(r.stress[3], 2.0 * G * 1e-5, 2.0 * G * 1e-5) < 1e-13, "sig_xy %.17g, exact %.17g",
        r.stress[3], 2.0 * G * 1e-5);
  for (int i = 0; i < 3; ++i)
    CHECK(rel(r.stress[i], -pn, pn) < 1e-14, "sig[%d] %.17g", i, r.stress[i]);
  CHECK(r.stress[4] == 0.0 && r.stress[5] == 0.0, "other shears zero");
  CHECK(rel(r.tangent[3 * 6 + 3], 2.0 * G, 2.0 * G) < 1e-12, "tangent(xy, xy) %.17g, 2G %.17g",
        r.tangent[21], 2.0 * G);
  casmf_state_free(s);
  casmf_material_free(m);
}

/* A plastic frozen step: the consistent tangent against central differences of the stress, and
 * the file and flat-array materials giving identical results. */
static void test_tangent_fd(void) {
  casmf_material* m = load("table2.json");
  double props[CASMF_NPROPS];
  casmf_material_params(m, props, CASMF_NPROPS);
  casmf_material* g = NULL;
  CHECK(casmf_material_from_params(props, CASMF_NPROPS, &g, msg, sizeof msg) == CASMF_OK, "%s",
        msg);
  const double T = props[18] - 5.0, si = casmf_suction(m, T);
  CHECK(rel(si, -props[19] * props[20] * log(T / props[18]), si) < 1e-14, "suction %.17g", si);
  const double sig[6] = {-2.0e6, -2.0e6, -3.5e6, 1e5, -5e4, 2e4};
  casmf_state *s = NULL, *w = NULL;
  casmf_state_new(&s);
  casmf_state_new(&w);
  CHECK(casmf_state_init(s, m, sig, 7.55e6, 11.33e6, 0.8, si, msg, sizeof msg) == CASMF_OK, "%s",
        msg);
  casmf_step st = step_at(T);
  const double d0[6] = {4e-4, 3e-4, -1.2e-3, 2e-4, 1e-4, -1.5e-4};
  memcpy(st.deps, d0, sizeof d0);
  casmf_result r, rg, rp, rm;
  CHECK(casmf_integrate(m, s, w, &st, NULL, &r) == CASMF_OK, "%s", r.message);
  CHECK(r.status == CASMF_PLASTIC, "status %s", casmf_status_name(r.status));
  CHECK(casmf_integrate(g, s, w, &st, NULL, &rg) == CASMF_OK, "%s", rg.message);
  CHECK(memcmp(r.stress, rg.stress, sizeof r.stress) == 0 &&
            memcmp(r.tangent, rg.tangent, sizeof r.tangent) == 0,
        "file and flat-array materials differ");
  double big = 0.0;
  for (int k = 0; k < 36; ++k) big = fmax(big, fabs(r.tangent[k]));
  double worst = 0.0;
  const double h = 1e-8;
  for (int j = 0; j < 6; ++j) {
    casmf_step a = st, b = st;
    a.deps[j] += h;
    b.deps[j] -= h;
    casmf_integrate(m, s, w, &a, NULL, &rp);
    casmf_integrate(m, s, w, &b, NULL, &rm);
    for (int i = 0; i < 6; ++i) {
      const double fd = (rp.stress[i] - rm.stress[i]) / (2.0 * h);
      worst = fmax(worst, fabs(fd - r.tangent[6 * i + j]) / big);
    }
  }
  printf("tangent vs central differences (h = 1e-8): max error / max |C| = %.2e\n", worst);
  CHECK(worst < 1e-6, "tangent off the finite differences by %.3g of its largest entry", worst);
  /* in place and into another handle agree; the state at n is untouched */
  double before[CASMF_NSTATE], after[CASMF_NSTATE], other[CASMF_NSTATE];
  casmf_state_get(s, before, CASMF_NSTATE);
  casmf_integrate(m, s, w, &st, NULL, &r);
  casmf_state_get(s, after, CASMF_NSTATE);
  CHECK(memcmp(before, after, sizeof before) == 0, "n changed by integrating into np1");
  casmf_state_get(w, other, CASMF_NSTATE);
  casmf_integrate(m, s, s, &st, NULL, &r);
  casmf_state_get(s, after, CASMF_NSTATE);
  CHECK(memcmp(other, after, sizeof other) == 0, "in place differs from np1");
  /* get/set round trip */
  casmf_state_set(w, before, CASMF_NSTATE, msg, sizeof msg);
  casmf_state_get(w, other, CASMF_NSTATE);
  CHECK(memcmp(other, before, sizeof before) == 0, "state set/get round trip");
  casmf_state_free(s);
  casmf_state_free(w);
  casmf_material_free(g);
  casmf_material_free(m);
}

/* A prescribed suction equal to that of the temperatures gives the temperature-driven step; a
 * different one does not. */
static void test_prescribed_suction(void) {
  casmf_material* m = load("table1.json");
  const double Tn = 273.15 - 3.0, Tn1 = 273.15 - 3.5;
  const double sig[6] = {-4e5, -4e5, -5e5, 0, 0, 0};
  casmf_state *s = NULL, *w = NULL;
  casmf_state_new(&s);
  casmf_state_new(&w);
  CHECK(casmf_state_init(s, m, sig, 6.5e5, 4e6, 1.21, casmf_suction(m, Tn), msg, sizeof msg) ==
            CASMF_OK,
        "%s", msg);
  casmf_step a = step_at(Tn);
  a.T_np1 = Tn1;
  a.deps[2] = -5e-4;
  casmf_step b = a;
  b.prescribed_suction = 1;
  b.si_n = casmf_suction(m, Tn);
  b.si_np1 = casmf_suction(m, Tn1);
  casmf_result ra, rb;
  CHECK(casmf_integrate(m, s, w, &a, NULL, &ra) == CASMF_OK, "%s", ra.message);
  CHECK(casmf_integrate(m, s, w, &b, NULL, &rb) == CASMF_OK, "%s", rb.message);
  CHECK(memcmp(ra.stress, rb.stress, sizeof ra.stress) == 0 && ra.si == rb.si && ra.Sr == rb.Sr,
        "prescribed suction of the temperatures differs: %.17g vs %.17g", ra.stress[2],
        rb.stress[2]);
  b.si_np1 *= 1.5;
  CHECK(casmf_integrate(m, s, w, &b, NULL, &rb) == CASMF_OK, "%s", rb.message);
  CHECK(rb.si == b.si_np1 && fabs(rb.stress[0] - ra.stress[0]) > 1.0,
        "a larger prescribed suction changed nothing");
  casmf_state_free(s);
  casmf_state_free(w);
  casmf_material_free(m);
}

static void expect(int rc, int code, const char* text, const char* where) {
  CHECK(rc == code, "%s: code %d (%s), expected %d (%s); message: %s", where, rc,
        casmf_code_name(rc), code, casmf_code_name(code), msg);
  CHECK(text == NULL || strstr(msg, text) != NULL, "%s: message \"%s\" does not name \"%s\"", where,
        msg, text);
}

static void test_bad_input(void) {
  casmf_material* m = (casmf_material*)1;
  char path[1024];
  snprintf(path, sizeof path, "%s/params/no_such_file.json", data_dir);
  expect(casmf_material_from_file(path, &m, msg, sizeof msg), CASMF_BAD_INPUT, "no_such_file.json",
         "missing file");
  CHECK(m == NULL, "out is NULL after a failure");
  snprintf(path, sizeof path, "%s/bad_kappa.json", scratch_dir);
  FILE* f = fopen(path, "w");
  CHECK(f != NULL, "cannot write %s", path);
  if (f) {
    fputs(
        "{\"model\": \"casm-f\", \"lambda0\": 0.25, \"kappa\": -0.05, \"kappa_s\": 0.001,"
        " \"Ki\": 30e6, \"nu\": 0.33, \"M\": 0.75, \"kt\": 0.1, \"r\": 0.9, \"beta\": 0.825e-6,"
        " \"Pr\": 5e3, \"rc\": 1.75, \"nc\": 2.0, \"R0\": 100, \"subloading\": true,"
        " \"flow_rule\": \"rowe\", \"Tf_C\": 0.0, \"Lf\": 3.34e5, \"rho_i\": 917,"
        " \"alpha_T\": 0.0, \"sfcc\": {\"type\": \"fixed\", \"Sr\": 1.0}}\n",
        f);
    fclose(f);
  }
  expect(casmf_material_from_file(path, &m, msg, sizeof msg), CASMF_BAD_INPUT, "kappa",
         "negative kappa in a file");
  CHECK(strstr(msg, "bad_kappa.json") != NULL, "message names the file: %s", msg);
  expect(casmf_material_from_file(NULL, &m, msg, sizeof msg), CASMF_USAGE, NULL, "NULL path");

  casmf_material* good = load("table1.json");
  double props[CASMF_NPROPS], p2[CASMF_NPROPS];
  casmf_material_params(good, props, CASMF_NPROPS);
  expect(casmf_material_from_params(props, CASMF_NPROPS - 1, &m, msg, sizeof msg), CASMF_USAGE,
         "nprops", "short array");
  memcpy(p2, props, sizeof p2);
  p2[1] = 0.3; /* kappa > lambda0 */
  expect(casmf_material_from_params(p2, CASMF_NPROPS, &m, msg, sizeof msg), CASMF_BAD_INPUT,
         "PROPS(1) lambda0", "kappa > lambda0");
  memcpy(p2, props, sizeof p2);
  p2[13] = 0.5;
  expect(casmf_material_from_params(p2, CASMF_NPROPS, &m, msg, sizeof msg), CASMF_BAD_INPUT,
         "PROPS(14) subloading", "subloading 0.5");
  memcpy(p2, props, sizeof p2);
  p2[18] = -1.0;
  expect(casmf_material_from_params(p2, CASMF_NPROPS, &m, msg, sizeof msg), CASMF_BAD_INPUT,
         "PROPS(19) Tf", "negative Tf");
  memcpy(p2, props, sizeof p2);
  p2[25] = NAN;
  expect(casmf_material_from_params(p2, CASMF_NPROPS, &m, msg, sizeof msg), CASMF_BAD_INPUT,
         "PROPS(26) sfcc.Simax", "NaN Simax");

  casmf_state* s = NULL;
  casmf_state_new(&s);
  double v[CASMF_NSTATE], w[CASMF_NSTATE];
  casmf_state_get(s, v, CASMF_NSTATE);
  memcpy(w, v, sizeof w);
  w[8] = 1.5;
  expect(casmf_state_set(s, w, CASMF_NSTATE, msg, sizeof msg), CASMF_BAD_INPUT, "R", "R = 1.5");
  casmf_state_get(s, w, CASMF_NSTATE);
  CHECK(memcmp(v, w, sizeof v) == 0, "state changed by a rejected set");
  const double outside[6] = {-5e6, -5e6, -5e6, 0, 0, 0};
  expect(casmf_state_init(s, good, outside, 6.5e5, 1.2e6, 1.0, 0.0, msg, sizeof msg),
         CASMF_BAD_INPUT, "outside the reference yield surface", "stress outside the surface");

  const double sig[6] = {-1e5, -1e5, -1e5, 0, 0, 0};
  casmf_state_init(s, good, sig, 6.5e5, 1.2e6, 1.21, 0.0, msg, sizeof msg);
  casmf_step st = step_at(props[18]);
  st.T_np1 = NAN;
  casmf_result r;
  int rc = casmf_integrate(good, s, s, &st, NULL, &r);
  snprintf(msg, sizeof msg, "%s", r.message);
  expect(rc, CASMF_BAD_INPUT, "temperatures", "NaN temperature");
  expect(casmf_integrate(good, NULL, s, &st, NULL, &r), CASMF_USAGE, NULL, "NULL state");

  /* a step far too large: 60 % axial compression in one step of a soft unfrozen sample with
   * no sub-steps allowed fails, returns the state at n and asks for a quarter step */
  casmf_options o = casmf_options_default();
  o.max_substep_level = 0;
  o.max_iterations = 3;
  st = step_at(props[18]);
  st.deps[2] = -0.6;
  casmf_state_get(s, v, CASMF_NSTATE);
  rc = casmf_integrate(good, s, s, &st, &o, &r);
  snprintf(msg, sizeof msg, "%s", r.message);
  expect(rc, CASMF_NUMERICAL_FAILURE, "smaller step", "too large a step");
  CHECK(r.status == CASMF_FAILED && r.step_factor < 1.0, "status %s, step factor %g",
        casmf_status_name(r.status), r.step_factor);
  casmf_state_get(s, w, CASMF_NSTATE);
  CHECK(memcmp(v, w, sizeof v) == 0, "state changed by a failed step");
  casmf_state_free(s);
  casmf_material_free(good);
}

/* One material shared by threads, each integrating its own path into its own state and result:
 * the same bits as the same paths run one after the other. */
typedef struct {
  const casmf_material* m;
  int which;
  double out[CASMF_NSTATE];
  int rc;
} job;

static void* run_job(void* arg) {
  job* j = (job*)arg;
  casmf_state* s = NULL;
  casmf_state_new(&s);
  const double sig[6] = {-2e6, -2e6, -2e6, 0, 0, 0};
  const double T = 273.15 - 1.0 - j->which;
  char buf[256];
  j->rc =
      casmf_state_init(s, j->m, sig, 7.55e6, 11.33e6, 0.8, casmf_suction(j->m, T), buf, sizeof buf);
  casmf_step st = step_at(T);
  st.deps[0] = st.deps[1] = 1e-4 * (1 + j->which);
  st.deps[2] = -3e-4;
  st.deps[3] = 5e-5 * j->which;
  casmf_result r;
  for (int k = 0; k < 200 && j->rc == CASMF_OK; ++k)
    j->rc = casmf_integrate(j->m, s, s, &st, NULL, &r);
  casmf_state_get(s, j->out, CASMF_NSTATE);
  casmf_state_free(s);
  return NULL;
}

static void test_threads(void) {
  casmf_material* m = load("table2.json");
  job serial[4], par[4];
  pthread_t th[4];
  for (int i = 0; i < 4; ++i) {
    serial[i].m = par[i].m = m;
    serial[i].which = par[i].which = i;
    run_job(&serial[i]);
  }
  for (int i = 0; i < 4; ++i) pthread_create(&th[i], NULL, run_job, &par[i]);
  for (int i = 0; i < 4; ++i) pthread_join(th[i], NULL);
  for (int i = 0; i < 4; ++i)
    CHECK(serial[i].rc == CASMF_OK && par[i].rc == CASMF_OK &&
              memcmp(serial[i].out, par[i].out, sizeof par[i].out) == 0,
          "thread %d differs from the serial run", i);
  casmf_material_free(m);
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: test_c_api DATA_DIR SCRATCH_DIR\n");
    return 2;
  }
  data_dir = argv[1];
  scratch_dir = argv[2];
  test_elastic_unloading();
  test_elastic_shear_flat();
  test_tangent_fd();
  test_prescribed_suction();
  test_bad_input();
  test_threads();
  if (failures) {
    fprintf(stderr, "test_c_api: %d check(s) failed\n", failures);
    return 1;
  }
  printf("test_c_api: all checks passed\n");
  return 0;
}
