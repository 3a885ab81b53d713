/* How a team chooses between its threads and its parts in turn on one thread (vt_step.c), fed
 * with made-up step times: the probe alternates blocks of VT_SIM_PROBE_BLOCK steps, keeps the
 * threads only when they are faster by VT_SIM_TEAM_GAIN, leaves out the steps that woke a
 * sleeping thread, probes again after VT_SIM_CHOICE_STEPS steps, and at once when thread 0
 * waits at the barriers more than half as long as it works. */
#include "check.h"
#include "vt_engine.h"

/* Steps of the choice with every step on the threads taking t_threads µs and every step in turn
 * t_serial (thread 0 waiting `wait` of each step on the threads, the first step of each block on
 * the threads waking a sleeper and taking `wake` µs when wake > 0); returns the steps in turn. */
static long run_steps(vt_sim_team_choice *c, long steps, double t_threads, double t_serial,
                      double wait, double wake)
{
    long serial_steps = 0;
    for (long k = 0; k < steps; k++) {
        const int serial = vt_sim_team_serial_next(c);
        const int woke = !serial && wake > 0 && c->mode == VT_SIM_TEAM_PROBE &&
                         c->left == VT_SIM_PROBE_BLOCK;
        const double us = serial ? t_serial : (woke ? wake : t_threads);
        vt_sim_team_account(c, serial, us, woke, serial ? 0 : wait);
        serial_steps += serial;
    }
    return serial_steps;
}

static const char *mode_name(int mode)
{
    return mode == VT_SIM_TEAM_PROBE ? "probe" : mode == VT_SIM_TEAM_THREADS ? "threads" : "serial";
}

/* A fresh probe with the given times ends in `want`, half of its steps in turn. */
static void probe_ends(double t_threads, double t_serial, double wake, int want)
{
    vt_sim_team_choice c;
    vt_sim_team_probe_start(&c);
    CHECK(vt_sim_team_serial_next(&c) == 0, "the probe does not start on the threads");
    const long probe = (long)VT_SIM_PROBE_BLOCKS * VT_SIM_PROBE_BLOCK;
    const long in_turn = run_steps(&c, probe, t_threads, t_serial, 0, wake);
    CHECK(in_turn == probe / 2, "probe: %ld of %ld steps in turn, expected half", in_turn, probe);
    CHECK(c.mode == want, "threads %g µs, in turn %g µs (wake-ups %g µs): chose %s, expected %s",
          t_threads, t_serial, wake, mode_name(c.mode), mode_name(want));
}

int main(void)
{
    probe_ends(80, 100, 0, VT_SIM_TEAM_THREADS);
    probe_ends(96, 100, 0, VT_SIM_TEAM_THREADS);  /* faster by more than 3 % */
    probe_ends(99, 100, 0, VT_SIM_TEAM_SERIAL);   /* a tie runs on one core */
    probe_ends(130, 100, 0, VT_SIM_TEAM_SERIAL);
    probe_ends(80, 100, 1e5, VT_SIM_TEAM_THREADS); /* wake-ups of 0.1 s are not timed */

    /* The choice lasts VT_SIM_CHOICE_STEPS steps, then a new probe. */
    vt_sim_team_choice c;
    vt_sim_team_probe_start(&c);
    const long probe = (long)VT_SIM_PROBE_BLOCKS * VT_SIM_PROBE_BLOCK;
    run_steps(&c, probe, 130, 100, 0, 0);
    CHECK(c.mode == VT_SIM_TEAM_SERIAL, "chose %s, expected serial", mode_name(c.mode));
    const long in_turn = run_steps(&c, VT_SIM_CHOICE_STEPS - 1, 130, 100, 0, 0);
    CHECK(in_turn == VT_SIM_CHOICE_STEPS - 1 && c.mode == VT_SIM_TEAM_SERIAL,
          "serial choice: %ld steps in turn, mode %s", in_turn, mode_name(c.mode));
    run_steps(&c, 1, 130, 100, 0, 0);
    CHECK(c.mode == VT_SIM_TEAM_PROBE, "after the choice: %s, expected a new probe",
          mode_name(c.mode));

    /* On the threads, waits of 60 % of each step (work 40 %): a new probe within one window of
     * VT_SIM_TEAM_WINDOW_US; waits of 20 %: none. */
    vt_sim_team_probe_start(&c);
    run_steps(&c, probe, 80, 100, 0, 0);
    const long window = (long)(VT_SIM_TEAM_WINDOW_US / 80) + 1;
    run_steps(&c, window, 80, 100, 0.2 * 80, 0);
    CHECK(c.mode == VT_SIM_TEAM_THREADS, "waits of 20 %%: %s, expected threads",
          mode_name(c.mode));
    run_steps(&c, window, 80, 100, 0.6 * 80, 0);
    CHECK(c.mode == VT_SIM_TEAM_PROBE, "waits of 60 %%: %s, expected a new probe",
          mode_name(c.mode));
    return check_done("test_team");
}
