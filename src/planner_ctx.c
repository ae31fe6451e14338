/* The plan context's helpers, shared by the steps: the prepared vessel, the name of
   the limit that ran out, public samples. */
#include "planner_steps.h"
#include "vessel.h"
#include <math.h>

double sk_plan_hull_radius(const skerry_vessel_params *v)
{
    return 0.5 * sqrt(v->length_m * v->length_m + v->beam_m * v->beam_m);
}

skerry_status sk_plan_vessel(sk_plan_ctx *c, skerry_vessel_params **out)
{
    skerry_vessel_params *v = SK_NEW(&c->p->arena, skerry_vessel_params, 1);
    if (!v) return SKERRY_E_NOMEM;
    if (c->s->vessel) *v = *c->s->vessel->params;
    else skerry_vessel_telemetron(v);
    if (sk_vessel_prepare(v) != 0) return SKERRY_E_ARG;
    if (!(v->length_m >= 0.0) || !(v->beam_m >= 0.0) || !(v->u_max_mps > 0.0) ||
        !(v->r_max_radps > 0.0) || !(v->X_max_N > 0.0))
        return SKERRY_E_ARG;
    *out = v;
    return SKERRY_OK;
}

void sk_plan_set_limit(skerry_info *info, const char *name)
{
    size_t k = 0;
    while (name[k] && k + 1 < sizeof info->capacity_limit) {
        info->capacity_limit[k] = name[k];
        k++;
    }
    info->capacity_limit[k] = '\0';
}

void sk_plan_fill_sample(skerry_sample *o, double t, const double x[6], const double XN[2])
{
    o->t_s = t;
    o->north_m = x[0]; o->east_m = x[1]; o->psi_rad = x[2];
    o->u_mps = x[3]; o->v_mps = x[4]; o->r_radps = x[5];
    o->X_N = XN[0]; o->N_Nm = XN[1];
}
