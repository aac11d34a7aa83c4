/* The Abaqus UMAT interface as seen from C (docs/umat.md): every argument by reference, the
 * hidden length of CMNAME last. Shared by the C host and the PNEWDT test. */
#ifndef CASMF_UMAT_HOST_COMMON_H
#define CASMF_UMAT_HOST_COMMON_H
#include <stddef.h>
#include <string.h>

void umat_(double* stress, double* statev, double* ddsdde, double* sse, double* spd, double* scd,
           double* rpl, double* ddsddt, double* drplde, double* drpldt, const double* stran,
           const double* dstran, const double* time, const double* dtime, const double* temp,
           const double* dtemp, const double* predef, const double* dpred, const char* cmname,
           const int* ndi, const int* nshr, const int* ntens, const int* nstatv,
           const double* props, const int* nprops, const double* coords, const double* drot,
           double* pnewdt, const double* celent, const double* dfgrd0, const double* dfgrd1,
           const int* noel, const int* npt, const int* layer, const int* kspt, const int* jstep,
           const int* kinc, size_t cmname_len);

/* One call as Abaqus makes it for a point: the arrays the routine does not read are dummies. */
static inline void call_umat(double* stress, double* statev, double* ddsdde, double* ddsddt,
                             const double* stran, const double* dstran, double temp, double dtemp,
                             int ntens, int nstatv, const double* props, int nprops, double* pnewdt,
                             int kinc) {
  double sse = 0, spd = 0, scd = 0, rpl = 0, drplde[6] = {0}, drpldt = 0, time[2] = {0, 0};
  double dtime = 1.0, predef[1] = {0}, dpred[1] = {0}, coords[3] = {0}, celent = 1.0;
  double drot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, dfgrd[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const int ndi = 3, nshr = ntens - 3, noel = 1, npt = 1, layer = 1, kspt = 1;
  const int jstep[4] = {1, 1, 0, 0};
  char cmname[80];
  memset(cmname, ' ', sizeof cmname);
  memcpy(cmname, "CASMF", 5);
  *pnewdt = 1e30; /* Abaqus sets a large value before each call */
  umat_(stress, statev, ddsdde, &sse, &spd, &scd, &rpl, ddsddt, drplde, &drpldt, stran, dstran,
        time, &dtime, &temp, &dtemp, predef, dpred, cmname, &ndi, &nshr, &ntens, &nstatv, props,
        &nprops, coords, drot, pnewdt, &celent, dfgrd, dfgrd, &noel, &npt, &layer, &kspt, jstep,
        &kinc, 80);
}
#endif
