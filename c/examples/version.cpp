// The header as a C++ program includes it, unchanged: prints the version and plans from
// TOML text.
#include <cstdio>

#include "craneplan.h"

int main() {
    const char *toml =
        "[crane]\nrope_length = 1.2\n[target]\nposition = 1.0\n"
        "[limits]\nswing_angle = 0.1\nvelocity = 2.0\nacceleration = 1.0\n"
        "[planner]\nsample_period = 0.02\n";
    CraneplanProblem *problem = nullptr;
    if (craneplan_problem_from_toml(toml, &problem, nullptr) != CRANEPLAN_RESULT_OK) return 2;
    CraneplanPlan *plan = nullptr;
    CraneplanResult result = craneplan_plan(problem, CRANEPLAN_METHOD_FAST, &plan, nullptr);
    std::printf("craneplan %s from C++: a 1 m move arrives at %.2f s\n", craneplan_version(),
                craneplan_plan_arrival_time(plan));
    craneplan_plan_free(plan);
    craneplan_problem_free(problem);
    return result == CRANEPLAN_RESULT_OK ? 0 : 1;
}
