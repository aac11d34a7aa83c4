/* casmf_umat_props MATERIAL.json [--celsius] [--abaqus] [--out FILE]: the UMAT's PROPS
 * (docs/umat.md) for a material file, one entry per line with its name and unit, or (--abaqus)
 * as *USER MATERIAL, CONSTANTS=34 with eight values to a line and *DEPVAR. --celsius sets
 * PROPS(31) = 1 (TEMP in degC). --out writes FILE (through a temporary name) instead of stdout.
 * Exit codes: 0 ok, 2 usage, 3 bad input. */
#include <casmf.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char** argv) {
  const char *file = NULL, *out = NULL;
  int celsius = 0, abaqus = 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc)
      out = argv[++i];
    else if (strcmp(argv[i], "--celsius") == 0)
      celsius = 1;
    else if (strcmp(argv[i], "--abaqus") == 0)
      abaqus = 1;
    else if (argv[i][0] != '-' && !file)
      file = argv[i];
    else {
      fprintf(stderr, "casmf_umat_props: unknown argument %s\n", argv[i]);
      file = NULL;
      break;
    }
  }
  if (!file) {
    fprintf(stderr, "usage: casmf_umat_props MATERIAL.json [--celsius] [--abaqus] [--out FILE]\n");
    return 2;
  }
  casmf_material* m = NULL;
  char msg[512];
  if (casmf_material_from_file(file, &m, msg, sizeof msg) != CASMF_OK) {
    fprintf(stderr, "casmf_umat_props: %s\n", msg);
    return 3;
  }
  double p[CASMF_NPROPS];
  casmf_material_params(m, p, CASMF_NPROPS);
  casmf_material_free(m);
  p[30] = celsius;
  char tmp[4096];
  FILE* f = stdout;
  if (out) {
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    f = fopen(tmp, "w");
    if (!f) {
      fprintf(stderr, "casmf_umat_props: cannot write %s\n", tmp);
      return 3;
    }
  }
  if (abaqus) {
    fprintf(f, "*USER MATERIAL, CONSTANTS=%d\n", CASMF_NPROPS);
    for (int i = 0; i < CASMF_NPROPS; ++i)
      fprintf(f, "%.17g%s", p[i], (i % 8 == 7 || i == CASMF_NPROPS - 1) ? "\n" : ", ");
    fprintf(f, "*DEPVAR\n14\n");
  } else {
    for (int i = 0; i < CASMF_NPROPS; ++i) fprintf(f, "%.17g  %s\n", p[i], casmf_param_name(i + 1));
  }
  if (out && (fclose(f) != 0 || rename(tmp, out) != 0)) {
    fprintf(stderr, "casmf_umat_props: cannot write %s\n", out);
    return 3;
  }
  return 0;
}
