/* Plans a move from a problem file and prints its arrival time, with the proof that it is
 * the minimum, and the trolley's position at every second.
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Ic/include c/examples/plan.c \
 *      -Ltarget/release -lcraneplan_c -o plan
 *   LD_LIBRARY_PATH=target/release ./plan examples/paper-simulation.toml
 *
 * Exits 0 with a plan, 1 without one, 2 when the problem cannot be read: the command line's
 * codes. */
#include <stdio.h>
#include <stdlib.h>

#include "craneplan.h"

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s PROBLEM.toml\n", argv[0]);
        return 2;
    }
    CraneplanProblem *problem = NULL;
    char *error = NULL;
    if (craneplan_problem_from_file(argv[1], &problem, &error) != CRANEPLAN_RESULT_OK) {
        fprintf(stderr, "craneplan: %s\n", error);
        craneplan_string_free(error);
        return 2;
    }
    CraneplanPlan *plan = NULL;
    CraneplanResult result = craneplan_plan(problem, CRANEPLAN_METHOD_FAST, &plan, &error);
    craneplan_problem_free(problem);
    if (result == CRANEPLAN_RESULT_INVALID_INPUT || result == CRANEPLAN_RESULT_INTERNAL_ERROR) {
        fprintf(stderr, "craneplan: %s\n", error);
        craneplan_string_free(error);
        return 2;
    }
    if (craneplan_plan_status(plan) != CRANEPLAN_STATUS_OPTIMAL) {
        char *json = craneplan_plan_json(plan);
        fprintf(stderr, "craneplan: no plan\n%s", json);
        craneplan_string_free(json);
        craneplan_plan_free(plan);
        return 1;
    }
    size_t n = craneplan_plan_column(plan, "t", NULL, 0);
    double *t = malloc(n * sizeof *t);
    double *x = malloc(n * sizeof *x);
    if (t == NULL || x == NULL) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    craneplan_plan_column(plan, "t", t, n);
    craneplan_plan_column(plan, "x", x, n);
    printf("craneplan %s: arrives at %.4f s (%zu samples of %g s); one sample less %s\n",
           craneplan_version(), craneplan_plan_arrival_time(plan), craneplan_plan_samples(plan),
           craneplan_plan_sample_period(plan),
           craneplan_plan_certified(plan) ? "is proven infeasible" : "is not proven infeasible");
    double next = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (t[k] >= next - 1e-9 || k + 1 == n) {
            printf("  t = %6.3f s   x = %8.4f m\n", t[k], x[k]);
            next += 1.0;
        }
    }
    free(t);
    free(x);
    craneplan_plan_free(plan);
    return 0;
}
