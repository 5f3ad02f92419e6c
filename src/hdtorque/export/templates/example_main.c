/* example_main.c: a 10 kHz loop skeleton (not part of the library).
 *
 * On a target, hdt_step runs in the timer interrupt of the sample period HDT_DT; here the
 * "hardware" is three stubs. Build: make example (or cmake).
 */
#include <stdio.h>

#include "hdtorque_controller.h"

static hdt_controller ctrl; /* static size: a global or on the stack */

static hdt_real read_torque_sensor(void) { return (hdt_real)0; }
static hdt_real read_motor_angle(void) { return (hdt_real)0; }
static void write_motor_command(hdt_real u) { (void)u; }

/* the timer interrupt, every HDT_DT seconds */
static void control_isr(hdt_real r)
{
    hdt_real y = read_torque_sensor();
    hdt_real q = read_motor_angle();
    write_motor_command(hdt_step(&ctrl, r, y, q));
}

int main(void)
{
    hdt_counters_t k;
    long i;
    hdt_init(&ctrl);
    for (i = 0; i < 10000; ++i) {
        control_isr((hdt_real)1);
    }
    hdt_counters(&ctrl, &k);
    printf("%lu samples, status %u, learned blob %lu values\n", (unsigned long)k.samples,
           hdt_status(&ctrl), (unsigned long)hdt_learned_size());
    return 0;
}
