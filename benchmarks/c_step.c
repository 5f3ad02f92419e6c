/* c_step.c: time hdt_step of an exported controller in C (no Python in the timed loop).
 *
 * Build with an export's hdtorque_controller.c and hdtorque_params.c (see c_step.py):
 *   cc -std=c99 -O2 -I EXPORT c_step.c EXPORT/hdtorque_controller.c EXPORT/hdtorque_params.c -lm
 * Usage: c_step [calls]  (default 1000000). The motor turns at -71.6 rad/s (11.4 rps) with a
 * torque ripple, so revolution-boundary learning updates are among the timed calls.
 * Prints one JSON line: median, p99.9 and max ns per call, and the clock's own overhead.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hdtorque_controller.h"

static long long now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long long)ts.tv_sec * 1000000000LL + (long long)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 1000000L;
    long i, events = 0;
    long long *ev_ns = (long long *)malloc((size_t)n * sizeof(long long));
    long long *dt_ns = (long long *)malloc((size_t)n * sizeof(long long));
    long long *clock_ns = (long long *)malloc((size_t)n * sizeof(long long));
    double *r = (double *)malloc((size_t)n * sizeof(double));
    double *y = (double *)malloc((size_t)n * sizeof(double));
    double *q = (double *)malloc((size_t)n * sizeof(double));
    volatile double sink = 0.0;
    hdt_controller c;
    if (!ev_ns || !dt_ns || !clock_ns || !r || !y || !q) {
        return 1;
    }
    for (i = 0; i < n; ++i) {
        double t = (double)i * HDT_DT;
        double qm = -71.6 * t;
        q[i] = qm;
        r[i] = -35.4 * sin(qm / 50.0);
        y[i] = r[i] + 0.5 * cos(2.0 * qm) + 0.01 * sin(1234.5 * t);
    }
#if HDT_WRAPPED_ANGLE
    for (i = 0; i < n; ++i) {
        q[i] -= 6.283185307179586 * floor(q[i] / 6.283185307179586);
    }
#endif
    hdt_init(&c);
    for (i = 0; i < n; ++i) {
        long long t0 = now_ns();
        double u = (double)hdt_step(&c, (hdt_real)r[i], (hdt_real)y[i], (hdt_real)q[i]);
        long long t1 = now_ns();
        dt_ns[i] = t1 - t0;
        sink += u;
        if (hdt_work(&c, HDT_W_EVENT) > 0) { /* a revolution-boundary learning update */
            ev_ns[events++] = t1 - t0;
        }
    }
    for (i = 0; i < n; ++i) {
        long long t0 = now_ns();
        long long t1 = now_ns();
        clock_ns[i] = t1 - t0;
    }
    qsort(dt_ns, (size_t)n, sizeof(long long), cmp);
    qsort(clock_ns, (size_t)n, sizeof(long long), cmp);
    qsort(ev_ns, (size_t)events, sizeof(long long), cmp);
    printf("{\"calls\": %ld, \"revolution_updates\": %ld, \"median_ns\": %lld, "
           "\"p999_ns\": %lld, \"max_ns\": %lld, \"update_median_ns\": %lld, "
           "\"update_max_ns\": %lld, \"clock_median_ns\": %lld, \"sink\": %g}\n",
           n, events, dt_ns[n / 2], dt_ns[(long)((double)n * 0.999)], dt_ns[n - 1],
           events > 0 ? ev_ns[events / 2] : 0LL, events > 0 ? ev_ns[events - 1] : 0LL, clock_ns[n / 2], (double)sink);
    free(ev_ns);
    free(dt_ns);
    free(clock_ns);
    free(r);
    free(y);
    free(q);
    return 0;
}
