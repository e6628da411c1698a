/* Plain C reference pipeline for benchmarks/run.py (not part of the package).
 *
 * The same job as `quartercar sweep --model nonlinear --road B --speed 30`:
 * one ISO 8608 road (band-limited, tyre-filtered PSD, random phases, inverse
 * FFT, periodic), then 26 fixed-step RK4 simulations of the paper-case
 * non-linear quarter-car (degree-5 spring, degree-3 tyre with lift-off,
 * tanh friction, linear damper) with the statistics accumulated in the loop.
 * The road is synthesised on a grid of spacing v dt / 2, so every RK4 stage
 * reads a grid value (no spline); zeta' comes from the spectral derivative.
 *
 * Build: cc -O3 -o baseline baseline.c -lm      Run: ./baseline
 * Other cases: ./baseline SPEED_KMH SD0 FRICTION (default 30 4e-6 150: road B,
 * 30 km/h, F_T = 150 N), as in each case of `quartercar paper`.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void fft(double *re, double *im, long n, int inverse) {
    for (long i = 1, j = 0; i < n; i++) {
        long bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double t = re[i]; re[i] = re[j]; re[j] = t;
            t = im[i]; im[i] = im[j]; im[j] = t;
        }
    }
    for (long len = 2; len <= n; len <<= 1) {
        double ang = 2 * M_PI / len * (inverse ? 1 : -1);
        double wr = cos(ang), wi = sin(ang);
        for (long i = 0; i < n; i += len) {
            double cr = 1, ci = 0;
            for (long k = 0; k < len / 2; k++) {
                long a = i + k, b = a + len / 2;
                double xr = re[b] * cr - im[b] * ci, xi = re[b] * ci + im[b] * cr;
                re[b] = re[a] - xr; im[b] = im[a] - xi;
                re[a] += xr; im[a] += xi;
                double t = cr * wr - ci * wi; ci = cr * wi + ci * wr; cr = t;
            }
        }
    }
}

static double m1 = 578, m2 = 69.5, k1 = 40000, c2 = 150, g = 9.81;
static double a3 = 1e6, a5 = 4e8, b1, b2, b3 = 1e6, d0 = 0.035, ft = 150, veps = 0.01;

static void rhs(const double *x, double zeta, double zdot, double c1, double *dx,
                double *fz_out) {
    double s = x[1] - x[0], v = x[3] - x[2];
    double susp = s * (k1 + s * s * (a3 + s * s * a5)) + c1 * v + ft * tanh(v / veps);
    double d = d0 + zeta - x[1];
    double fz = 0;
    if (d > 0) {
        fz = d * (b1 + d * (b2 + d * b3)) + c2 * (zdot - x[3]);
        if (fz < 0) fz = 0;
    }
    dx[0] = x[2]; dx[1] = x[3];
    dx[2] = susp / m1;
    dx[3] = (fz - (m1 + m2) * g - susp) / m2;
    *fz_out = fz;
}

int main(int argc, char **argv) {
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    double load = (m1 + m2) * g, k2 = 200000;
    b2 = (k2 * d0 - load - 2 * b3 * d0 * d0 * d0) / (d0 * d0);
    b1 = k2 - 2 * b2 * d0 - 3 * b3 * d0 * d0;
    double v = (argc > 1 ? atof(argv[1]) : 30) / 3.6, sd0 = argc > 2 ? atof(argv[2]) : 4e-6;
    if (argc > 3) ft = atof(argv[3]);
    double dt = 0.002, lop = 0.1, length = 2000, settle = 10;
    double dx = v * dt / 2;
    long n = 1;
    while (n * dx < length) n <<= 1;
    double L = n * dx, dOm = 2 * M_PI / L;
    double om_lo = 2 * M_PI / 100, om_hi = fmin(2 * M_PI / 0.1, 2 * M_PI * 80 / v);
    double *re = calloc(n, sizeof(double)), *im = calloc(n, sizeof(double));
    double *dre = calloc(n, sizeof(double)), *dim = calloc(n, sizeof(double));
    unsigned long long st = 88172645463325252ULL;
    for (long k = 1; k < n / 2; k++) {
        st ^= st << 13; st ^= st >> 7; st ^= st << 17;
        double om = k * dOm;
        if (om < om_lo || om > om_hi) continue;
        double sinc = sin(om * lop) / (om * lop);
        double amp = sqrt(2 * sd0 * pow(om, -2) * sinc * sinc * dOm);
        double ph = 2 * M_PI * (double)(st >> 11) / 9007199254740992.0;
        re[k] = 0.5 * amp * cos(ph); im[k] = 0.5 * amp * sin(ph);
        re[n - k] = re[k]; im[n - k] = -im[k];
        dre[k] = -om * im[k] * v; dim[k] = om * re[k] * v;       /* d/dt = v d/dx */
        dre[n - k] = dre[k]; dim[n - k] = -dim[k];
    }
    fft(re, im, n, 1);
    fft(dre, dim, n, 1);
    long steps_settle = lround(settle / dt), steps_count = lround(length / (v * dt));
    long steps = steps_settle + steps_count;
    double c1kr = 8763.891179850198;
    for (int j = 0; j < 26; j++) {
        double c1 = (0.10 + 0.02 * j) * c1kr;
        double x[4] = {0, 0, 0, 0}, k[4][4], xt[4], fz;
        double sa = 0, saa = 0, sf = 0, sff = 0, su = 0, suu = 0;
        for (long i = 0; i < steps; i++) {
            long ix = (2 * (i - steps_settle)) % n;
            if (ix < 0) ix += n;
            long ih = (ix + 1) % n, ie = (ix + 2) % n;
            rhs(x, re[ix], dre[ix], c1, k[0], &fz);
            if (i >= steps_settle) {
                double a = k[0][2], f = fz - (m1 + m2) * g, u = x[0] - x[1];
                sa += a; saa += a * a; sf += f; sff += f * f; su += u; suu += u * u;
            }
            for (int q = 0; q < 4; q++) xt[q] = x[q] + 0.5 * dt * k[0][q];
            rhs(xt, re[ih], dre[ih], c1, k[1], &fz);
            for (int q = 0; q < 4; q++) xt[q] = x[q] + 0.5 * dt * k[1][q];
            rhs(xt, re[ih], dre[ih], c1, k[2], &fz);
            for (int q = 0; q < 4; q++) xt[q] = x[q] + dt * k[2][q];
            rhs(xt, re[ie], dre[ie], c1, k[3], &fz);
            for (int q = 0; q < 4; q++)
                x[q] += dt / 6 * (k[0][q] + 2 * k[1][q] + 2 * k[2][q] + k[3][q]);
        }
        double nn = (double)steps_count;
        printf("%.2f %.6g %.6g %.6g\n", 0.10 + 0.02 * j, sqrt(saa / nn - sa * sa / nn / nn),
               sqrt(sff / nn - sf * sf / nn / nn), sqrt(suu / nn - su * su / nn / nn));
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double secs = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    fprintf(stderr, "steps %ld x 26, %.3f s, %.2f M steps/s\n", steps, secs,
            26.0 * steps / secs / 1e6);
    return 0;
}
