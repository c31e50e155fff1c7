// The header as a C++ program includes it, unchanged: prints the version, then plans a move
// made from fields and one made from TOML text.
#include <cstdio>

#include "craneplan.h"

static double arrival(CraneplanProblem *problem) {
    CraneplanPlan *plan = nullptr;
    craneplan_plan(problem, CRANEPLAN_METHOD_FAST, &plan, nullptr);
    double t = craneplan_plan_arrival_time(plan);
    craneplan_plan_free(plan);
    craneplan_problem_free(problem);
    return t;
}

int main() {
    CraneplanFields fields = craneplan_fields_default();
    fields.crane_rope_length = 1.2;
    fields.target_position = 1.0;
    fields.limits_swing_angle = 0.1;
    fields.limits_velocity = 2.0;
    fields.limits_acceleration = 1.0;
    fields.planner_sample_period = 0.02;
    CraneplanProblem *from_fields = nullptr;
    if (craneplan_problem_from_fields(&fields, &from_fields, nullptr) != CRANEPLAN_RESULT_OK) {
        return 2;
    }
    const char *toml =
        "[crane]\nrope_length = 1.2\n[target]\nposition = 1.0\n"
        "[limits]\nswing_angle = 0.1\nvelocity = 2.0\nacceleration = 1.0\n"
        "[planner]\nsample_period = 0.02\n";
    CraneplanProblem *from_text = nullptr;
    if (craneplan_problem_from_toml(toml, &from_text, nullptr) != CRANEPLAN_RESULT_OK) return 2;
    double a = arrival(from_fields), b = arrival(from_text);
    std::printf("craneplan %s from C++: a 1 m move arrives at %.2f s (fields) and %.2f s (TOML)\n",
                craneplan_version(), a, b);
    return a == b ? 0 : 1;
}
