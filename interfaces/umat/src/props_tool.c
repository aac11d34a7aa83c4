/* casmf_umat_props MATERIAL.json [--celsius] [--abaqus]: the UMAT's PROPS (docs/umat.md) for a
 * material file, one entry per line with its name and unit, or (--abaqus) as the data lines of
 * *USER MATERIAL, CONSTANTS=34, eight to a line. --celsius sets PROPS(31) = 1 (TEMP in degC).
 * Exit codes: 0 ok, 2 usage, 3 bad input. */
#include <casmf.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char** argv) {
  const char* file = NULL;
  int celsius = 0, abaqus = 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--celsius") == 0)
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
    fprintf(stderr, "usage: casmf_umat_props MATERIAL.json [--celsius] [--abaqus]\n");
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
  if (abaqus) {
    printf("*USER MATERIAL, CONSTANTS=%d\n", CASMF_NPROPS);
    for (int i = 0; i < CASMF_NPROPS; ++i)
      printf("%.17g%s", p[i], (i % 8 == 7 || i == CASMF_NPROPS - 1) ? "\n" : ", ");
    printf("*DEPVAR\n14\n");
    return 0;
  }
  for (int i = 0; i < CASMF_NPROPS; ++i) printf("%.17g  %s\n", p[i], casmf_param_name(i + 1));
  return 0;
}
