/* C peers for benches/peers/run.py: the same 1 M states as the script and
 * examples/peer_timing.rs, timed per sample.
 *
 *  - thesis_c: the thesis's one-element force (Eq. 3-1, 3-4 to 3-8) with
 *    glibc's pow/exp/cos, compiled by the script with -O3 (and once more with
 *    -ffast-math);
 *  - mujoco_c: MuJoCo's mju_muscleGain * act + mju_muscleBias, called from C
 *    against the libmujoco of the pip wheel.
 *
 * Prints "name ns_per_sample" lines, and the sum of each result series
 * ("sum_thesis", "sum_mujoco") so the script can check the work is the same. Built and run by run.py only; no part of
 * the crate. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <mujoco/mujoco.h>

#define N 1000000
#define L0 0.055

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double wave(int i, double k) { return sin(i * k) * 0.5 + 0.5; }

static double thesis(double l, double v, double b, double a) {
    double x = l / L0, vh = v / L0;
    double fa = exp(-pow(fabs((pow(x, 0.6) - 1.0) / 0.3), 2.3));
    double fp = 0.0;
    if (x > 1.0) {
        fp = 2.64 * x * x - 5.30 * x + 2.66;
        if (fp < 0.0) fp = 0.0;
    }
    double r = -vh / 7.5, fv;
    if (vh <= 0.0) {
        fv = (1.0 - r) / (1.0 + r / 0.235);
        if (fv < 0.0) fv = 0.0;
    } else {
        fv = 1.5 - 0.5 * (1.0 - r) / (1.0 - 7.56 * r / 0.235);
    }
    return 1179.0 * (a * fa * fv + fp) * cos(b);
}

int main(void) {
    double *l = malloc(N * sizeof *l), *v = malloc(N * sizeof *v), *b = malloc(N * sizeof *b),
           *a = malloc(N * sizeof *a), *out = malloc(N * sizeof *out);
    for (int i = 0; i < N; i++) {
        l[i] = L0 * (0.6 + 0.9 * wave(i, 0.001));
        v[i] = L0 * (-5.0 + 7.0 * wave(i, 0.0013));
        b[i] = 0.2 + 0.3 * wave(i, 0.0007);
        a[i] = wave(i, 0.0011);
    }
    double best = 1e30, check = 0.0;
    for (int rep = 0; rep < 5; rep++) {
        double t = now();
        for (int i = 0; i < N; i++) out[i] = thesis(l[i], v[i], b[i], a[i]);
        t = now() - t;
        if (t < best) best = t;
        check += out[N / 2];
    }
    double sum = 0.0;
    for (int i = 0; i < N; i++) sum += out[i];
    printf("thesis_c %.3f\n", best / N * 1e9);
    printf("sum_thesis %.17g\n", sum);

    /* MuJoCo's default muscle on a transmission whose length spans l0 (0.6-1.5) l0. */
    mjtNum prm[9] = {0.75, 1.05, -1.0, 200.0, 0.5, 1.6, 1.5, 1.3, 1.2};
    mjtNum lengthrange[2] = {0.6 * L0, 1.5 * L0};
    best = 1e30;
    for (int rep = 0; rep < 5; rep++) {
        double t = now();
        for (int i = 0; i < N; i++)
            out[i] = mju_muscleGain(l[i], v[i], lengthrange, 1.0, prm) * a[i] + mju_muscleBias(l[i], lengthrange, 1.0, prm);
        t = now() - t;
        if (t < best) best = t;
        check += out[N / 2];
    }
    sum = 0.0;
    for (int i = 0; i < N; i++) sum += out[i];
    printf("mujoco_c %.3f\n", best / N * 1e9);
    printf("sum_mujoco %.17g\n", sum);
    printf("checksum %.6f\n", check);
    return 0;
}
