/* How far apart two cores are: the time for one cache line to go from one core to the other and
 * back, measured by two threads (pinned to the first two CPUs this process may use) that hand an
 * atomic counter to each other. Two threads of one vtube run exchange a few hundred such lines
 * a step (docs/architecture.md), so this is what tells a `bench.sh threads` figure from another.
 * usage: bench_pingpong [ROUND_TRIPS]   (default 200000). Prints "round trip N ns"; exits 1 when
 * the machine lets this process use fewer than two CPUs or a thread cannot be started. */
#define _GNU_SOURCE
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct pingpong {
    _Alignas(64) atomic_long turn; /* odd: the other thread's turn, even: the main thread's */
    long trips;
    int cpu; /* the other thread's CPU */
} pingpong;

static int pin(int cpu)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

static void *other(void *arg)
{
    pingpong *p = arg;
    const int pinned = pin(p->cpu) == 0; /* the exchange runs anyway: the main thread waits */
    for (long i = 0; i < p->trips; i++) {
        while (atomic_load(&p->turn) != 2 * i + 1)
            ;
        atomic_store(&p->turn, 2 * i + 2);
    }
    return pinned ? NULL : arg;
}

/* The first two CPUs of the process's affinity mask, or −1. */
static int two_cpus(int cpu[2])
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) != 0)
        return -1;
    int found = 0;
    for (int c = 0; c < CPU_SETSIZE && found < 2; c++)
        if (CPU_ISSET(c, &set))
            cpu[found++] = c;
    return found == 2 ? 0 : -1;
}

int main(int argc, char **argv)
{
    long trips = 200000;
    char *end = NULL;
    if (argc == 2)
        trips = strtol(argv[1], &end, 10);
    if (argc > 2 || (argc == 2 && (*argv[1] == '\0' || *end != '\0' || trips < 1 ||
                                   trips > 100000000))) {
        fprintf(stderr, "usage: bench_pingpong [ROUND_TRIPS]   (1 .. 10^8, default 200000)\n");
        return 2;
    }
    int cpu[2];
    if (two_cpus(cpu) != 0) {
        fprintf(stderr, "bench_pingpong: this process may use fewer than two CPUs\n");
        return 1;
    }
    static pingpong p;
    atomic_init(&p.turn, 0);
    p.trips = trips;
    p.cpu = cpu[1];
    pthread_t t;
    int err = pthread_create(&t, NULL, other, &p);
    if (err != 0) {
        fprintf(stderr, "bench_pingpong: cannot start a thread: %s\n", strerror(err));
        return 1;
    }
    const int pin_err = pin(cpu[0]);
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long i = 0; i < trips; i++) {
        atomic_store(&p.turn, 2 * i + 1);
        while (atomic_load(&p.turn) != 2 * i + 2)
            ;
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    void *ret = NULL;
    pthread_join(t, &ret);
    if (pin_err != 0 || ret != NULL) {
        fprintf(stderr, "bench_pingpong: cannot pin a thread to CPU %d\n",
                pin_err != 0 ? cpu[0] : cpu[1]);
        return 1;
    }
    const double ns = (double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec);
    printf("round trip %.0f ns (CPUs %d and %d)\n", ns / (double)trips, cpu[0], cpu[1]);
    return 0;
}
