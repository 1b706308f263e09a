/* psb_categories.c — see psb_categories.h. */
#include "psb_categories.h"

#include <strings.h>

const psb_category psb_categories[PSB_NCATEGORIES] = {
    {"Human", 1, 0.120, 0.128},    {"Cup", 21, 0.097, 0.112},      {"Glasses", 41, 0.154, 0.165},
    {"Airplane", 61, 0.084, 0.123}, {"Ant", 81, 0.017, 0.019},      {"Chair", 101, 0.062, 0.103},
    {"Octopus", 121, 0.018, 0.031}, {"Table", 141, 0.062, 0.096},   {"Teddy", 161, 0.036, 0.045},
    {"Hand", 181, 0.096, 0.111},    {"Plier", 201, 0.084, 0.106},   {"Fish", 221, 0.160, 0.166},
    {"Bird", 241, 0.077, 0.079},    {"Armadillo", 281, 0.098, 0.106}, {"Bust", 301, 0.223, 0.233},
    {"Mech", 321, 0.110, 0.116},    {"Bearing", 341, 0.070, 0.103}, {"Vase", 361, 0.141, 0.163},
    {"Fourleg", 381, 0.148, 0.154},
};

const psb_category *psb_category_find(const char *name)
{
    for (size_t i = 0; i < PSB_NCATEGORIES; i++)
        if (strcasecmp(psb_categories[i].name, name) == 0)
            return &psb_categories[i];
    return NULL;
}

const psb_category *psb_category_of_id(int id)
{
    for (size_t i = 0; i < PSB_NCATEGORIES; i++)
        if (id >= psb_categories[i].first && id < psb_categories[i].first + 20)
            return &psb_categories[i];
    return NULL;
}
