/* psb_categories.h — the Princeton Segmentation Benchmark's 19 categories: names, id ranges (20 meshes each,
 * Spring 261-280 excluded) and the paper's Table 2 scores, for `bench psb` and `--category` (train, label). */
#ifndef PS_PSB_CATEGORIES_H
#define PS_PSB_CATEGORIES_H

#include <stddef.h>

typedef struct psb_category {
    const char *name;
    int first;                      /* ids first .. first + 19 */
    double paper_train, paper_test; /* the paper's Table 2, 1 - Rand index */
} psb_category;

#define PSB_NCATEGORIES 19
extern const psb_category psb_categories[PSB_NCATEGORIES];

/* The category of that name (case-insensitive), or NULL. */
const psb_category *psb_category_find(const char *name);
/* The category whose ids hold id, or NULL (Spring's 261-280 and ids past 400 have none here). */
const psb_category *psb_category_of_id(int id);

#endif
