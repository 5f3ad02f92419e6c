/* example_main.c: a 10 kHz loop skeleton (not part of the library).
 *
 * On a target, hdt_step runs in the timer interrupt of the sample period HDT_DT; here the
 * "hardware" is three stubs around a crude joint (the torque follows the command with a lag,
 * the motor turns slowly): a sensor that never changes while the command does would be
 * refused by the safe runtime (status bits 1 and 2). Build: make example (or cmake).
 */
#include <stdio.h>

#include "hdtorque_controller.h"

static hdt_controller ctrl; /* static size: a global or on the stack */

static hdt_real joint_torque; /* the stubs' "hardware" */
static hdt_real joint_angle;

static hdt_real read_torque_sensor(void) { return joint_torque; }
static hdt_real read_motor_angle(void) { return joint_angle; }
static void write_motor_command(hdt_real u)
{
    joint_torque += (hdt_real)0.05 * (u - joint_torque);
    joint_angle += (hdt_real)0.001;
}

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
