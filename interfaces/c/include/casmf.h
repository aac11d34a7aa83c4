/* casmf.h: the C interface of the CASM-F constitutive library (docs/c-api.md).
 *
 * Opaque handles for a material (parameters, shared read-only between threads) and a state (one
 * material point). Nothing of C++ crosses this boundary: every function returns a casmf_code,
 * never throws, and writes its message into a buffer the caller owns or into the result struct.
 *
 * Conventions (those of the library, docs/casmf-model.md): SI units (Pa, K), tension-positive
 * tensors stored as 6 components in the order xx, yy, zz, xy, yz, zx with TENSOR shear
 * components (eps_xy, not the engineering gamma_xy = 2 eps_xy). Stresses are the solid-phase
 * stresses sigma* of the model. The Abaqus order and engineering shears are the UMAT's business
 * (docs/umat.md). */
#ifndef CASMF_H
#define CASMF_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Return codes, the same numbers as the exit codes of the casmf command. */
typedef enum casmf_code {
  CASMF_OK = 0,
  CASMF_NUMERICAL_FAILURE = 1, /* the step could not be integrated (state left unchanged) */
  CASMF_USAGE = 2,             /* a null pointer or an array of the wrong length */
  CASMF_BAD_INPUT = 3,         /* a material file, parameter or state value breaks a rule */
  CASMF_INTERNAL = 4           /* out of memory or an unexpected error inside the library */
} casmf_code;

/* Status of an integrated step (the library's casmf::Status). */
typedef enum casmf_status {
  CASMF_ELASTIC = 0,
  CASMF_PLASTIC = 1,
  CASMF_SUBSTEPPED = 2, /* integrated in 2^k equal sub-steps; tangent of the last one */
  CASMF_APEX = 3,       /* return to the apex of the yield surface */
  CASMF_FAILED = 4
} casmf_status;

/* Length of the flat parameter array (the UMAT's PROPS, docs/c-api.md has the table). */
#define CASMF_NPROPS 34
/* Length of the flat state array: sigma*(6), p0*, s0, R, e, ev_p, eq_p, ev_sp. */
#define CASMF_NSTATE 13
/* Size of the message buffer in casmf_result; messages longer than a buffer are cut. */
#define CASMF_MESSAGE_SIZE 256

typedef struct casmf_material casmf_material;
typedef struct casmf_state casmf_state;

/* The loading of one step. */
typedef struct casmf_step {
  double deps[6];         /* total strain increment, tensor components, tension-positive */
  double T_n, T_np1;      /* temperature at the start and the end of the step, K */
  int prescribed_suction; /* 0: suction from the temperature (Clausius-Clapeyron); 1: si_n/si_np1 */
  double si_n, si_np1;    /* suction at the start and the end of the step, Pa */
} casmf_step;

/* Options; casmf_options_default() gives the library's defaults. */
typedef struct casmf_options {
  double tolerance;      /* Newton tolerance on the scaled residual (1e-10) */
  int max_iterations;    /* per Newton solve (30) */
  int max_substep_level; /* up to 2^level sub-steps before failing (8) */
  int tangent;           /* 1: compute the consistent tangent (1) */
  int elastic_only;      /* 1: elasticity only, no yield mechanism (0) */
} casmf_options;

/* What a step returns besides the new state. */
typedef struct casmf_result {
  double stress[6];   /* sigma* at n+1, Pa (also in the state) */
  double tangent[36]; /* d sigma*_i / d eps_j, row-major (i*6 + j), tensor components, Pa */
  double dsig_dT[6];  /* d sigma*_{n+1} / d T_{n+1} at fixed total strain, Pa/K */
  double dsig_dsi[6]; /* d sigma*_{n+1} / d si_{n+1}, Pa/Pa */
  double si, Sr, pc;  /* suction (Pa), liquid saturation (-), pc(si) (Pa) at n+1 */
  int status;         /* a casmf_status */
  int iterations;     /* Newton iterations over all sub-steps */
  int substeps;       /* sub-steps used (1 unless CASMF_SUBSTEPPED) */
  double step_factor; /* proposed factor on the next step size (< 1 after sub-steps/failure) */
  char message[CASMF_MESSAGE_SIZE]; /* empty on success */
} casmf_result;

/* ---- materials ---- */
/* A material from a material file (docs/material-files.md). On failure *out is NULL and msg
 * (when not NULL) holds the message naming the file, the key and what was expected. */
int casmf_material_from_file(const char* path, casmf_material** out, char* msg, size_t msg_len);
/* A material from the flat parameter array (CASMF_NPROPS entries). */
int casmf_material_from_params(const double* props, int nprops, casmf_material** out, char* msg,
                               size_t msg_len);
/* The flat parameter array of a material (nprops must be CASMF_NPROPS). A material file's
 * initial_state p0, s0, e0 go into entries 32..34 (0 where absent; OCR has no entry). */
int casmf_material_params(const casmf_material* m, double* props, int nprops);
void casmf_material_free(casmf_material* m);

/* ---- states ---- */
/* A state with the library's defaults (zero stress, p0* 1e5 Pa, s0 1e6 Pa, R 1, e 1). */
int casmf_state_new(casmf_state** out);
/* An initial state from a solid-phase stress (6, xx..zx, Pa), p0* (Pa), s0 (Pa), void ratio e
 * and the suction si (Pa): R is that of the subloading surface through the stress. Fails with
 * CASMF_BAD_INPUT (message in msg) if the stress is outside the reference surface. */
int casmf_state_init(casmf_state* s, const casmf_material* m, const double sig[6], double p0,
                     double s0, double e, double si, char* msg, size_t msg_len);
/* Flat arrays of CASMF_NSTATE entries: sig xx yy zz xy yz zx, p0, s0, R, e, ev_p, eq_p, ev_sp. */
int casmf_state_get(const casmf_state* s, double* values, int n);
/* Sets a state; fails with CASMF_BAD_INPUT (state unchanged) on a non-finite value, p0 <= 0,
 * s0 < 0, R outside (0, 1] or e <= 0, the message in msg. */
int casmf_state_set(casmf_state* s, const double* values, int n, char* msg, size_t msg_len);
int casmf_state_copy(const casmf_state* from, casmf_state* to);
void casmf_state_free(casmf_state* s);

/* ---- integration ---- */
casmf_options casmf_options_default(void);
/* Integrates one step from the state `n` to `np1` (np1 may be n: updated in place). opt may be
 * NULL (defaults). Returns CASMF_OK, or CASMF_NUMERICAL_FAILURE with np1 = n, status
 * CASMF_FAILED, step_factor 0.25 and a message in result->message. Thread-safe for distinct
 * states and results, with one material shared between threads. */
int casmf_integrate(const casmf_material* m, const casmf_state* n, casmf_state* np1,
                    const casmf_step* step, const casmf_options* opt, casmf_result* result);

/* ---- helpers ---- */
double casmf_suction(const casmf_material* m, double T); /* Pa, from T in K; NaN if m is NULL */
const char* casmf_status_name(int status);               /* "elastic", ..., "failed" */
const char* casmf_code_name(int code);                   /* "ok", "numerical failure", ... */
/* Name and unit of entry i (1-based) of the flat parameter array, e.g. "PROPS(2) kappa (-)";
 * NULL outside 1..CASMF_NPROPS. */
const char* casmf_param_name(int i);

#ifdef __cplusplus
}
#endif
#endif /* CASMF_H */
