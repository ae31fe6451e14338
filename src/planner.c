/* The planner: creation in the caller's buffer, status strings, wiring of the steps. */
#include "skerry.h"
#include "skerry_port.h"
#include "arena.h"

static const char *const status_text[SKERRY_STATUS_COUNT] = {
    "success",
    "the memory pool given to skerry_create() ran out",
    "a capacity limit in skerry_limits was exceeded",
    "invalid argument (NULL pointer, bad setting or non-finite number)",
    "the map text could not be parsed",
    "the map is invalid",
    "the start is on land, outside the boundary or within the clearance of land",
    "the goal is on land, outside the boundary or within the clearance of land",
    "no route from start to goal in the roadmap",
    "no map has been loaded",
    "the NLP back end is missing or failed to set up",
    "an internal iteration cap or invariant failed",
    "warm start only: step 3 failed or ran out of budget, the trajectory is not dynamically optimised",
    "budget exhausted in step 3: the trajectory is the best verified iterate, not converged",
    "no trajectory passed verification",
};

const char *skerry_status_str(skerry_status s)
{
    if ((int)s < 0 || s >= SKERRY_STATUS_COUNT) return "unknown status";
    return status_text[s];
}
