#ifndef SYMBENCH_HAND_H
#define SYMBENCH_HAND_H
#ifdef __cplusplus
extern "C" {
#endif
int rhs_sp_hand(double t, const double *y, double *f, const double *p);
int rhs_sp_hand2(double t, const double *y, double *f, const double *p);
double energy_sp_hand(double t, const double *y, const double *p);
int rhs_lz_hand(double t, const double *y, double *f, const double *p);
#ifdef __cplusplus
}
#endif
#endif
