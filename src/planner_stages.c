/* SPDX-License-Identifier: BSD-3-Clause */
/* The built-in stages the planner uses when the settings name none: the one place
   where host and bare-metal builds differ in the planner.

                 host                        bare metal (SKERRY_NO_HOST)
   back end      Ipopt                       the native interior-point back end
   projection    Gauss-Newton with LDL       none (the solver starts from the guess)
   verification  hull footprint + libccd     disc bound (src/verify_disc.c) */
#include "planner_steps.h"

const struct skerry_nlp_backend *sk_plan_backend(const skerry_settings *s)
{
    if (s->backend) return s->backend;
#ifndef SKERRY_NO_HOST
    return skerry_nlp_backend_ipopt();
#else
    return skerry_nlp_backend_native();   /* step 3 on bare metal */
#endif
}

const char *sk_plan_backend_name(const struct skerry_nlp_backend *be)
{
    if (be == skerry_nlp_backend_native()) return "native";
#ifndef SKERRY_NO_HOST
    if (be == skerry_nlp_backend_ipopt()) return "ipopt";
#endif
    return "plug-in";
}

const sk_projector *sk_plan_projector(void)
{
#ifndef SKERRY_NO_HOST
    return sk_projector_ldl();
#else
    return NULL;
#endif
}

const sk_verifier *sk_plan_verifier(void)
{
#ifndef SKERRY_NO_HOST
    return sk_verifier_footprint();
#else
    return sk_verifier_disc();
#endif
}
