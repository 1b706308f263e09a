/* test_categories.c — which meshes train and label take as one category (tui/mesh_category.c): PSB ids read
 * only off a data/off/<id>.<ext> path, every category boundary of the benchmark's table, lists spanning
 * two PSB categories or two COSEG sets refused, --category all and --category NAME, on scratch trees. */
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../tui/command.h"
#include "../tui/mesh_category.h"
#include "../tui/psb_categories.h"
#include "testlib.h"

static void psb_ids(void)
{
    CHECK(mesh_psb_id("data/off/12.off") == 12);
    CHECK(mesh_psb_id("/x/psb/data/off/181.off") == 181);
    CHECK(mesh_psb_id("./data/off/7.ply") == 7);
    CHECK(mesh_psb_id("/x/mydata/off/12.off") == -1); /* not the component "data" */
    CHECK(mesh_psb_id("/x/data/offs/12.off") == -1);
    CHECK(mesh_psb_id("/x/data/off/a12.off") == -1);
    CHECK(mesh_psb_id("/x/data/off/-3.off") == -1);
    CHECK(mesh_psb_id("/x/data/off/0.off") == -1);
    CHECK(mesh_psb_id("/x/data/off/12") == -1); /* no extension after the number */
    CHECK(mesh_psb_id("/x/data/off/12x.off") == -1);
    CHECK(mesh_psb_id("12.off") == -1);
    CHECK(mesh_psb_id("/x/shapes/12.off") == -1);
}

static void id_ranges(void)
{
    /* every id of the table's categories maps to its own, and nothing else does */
    int seen[402] = {0};
    for (size_t i = 0; i < PSB_NCATEGORIES; i++)
        for (int id = psb_categories[i].first; id < psb_categories[i].first + 20; id++) {
            CHECK(psb_category_of_id(id) == &psb_categories[i]);
            seen[id]++;
        }
    for (int id = 0; id <= 401; id++)
        if (!seen[id])
            CHECK(psb_category_of_id(id) == NULL);
    CHECK(psb_category_of_id(261) == NULL && psb_category_of_id(280) == NULL); /* Spring, excluded */
    CHECK(psb_category_of_id(181) == psb_category_find("hand"));
}

static void touch(const char *path)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", f);
        fclose(f);
    }
}

static void trees(void)
{
    char root[] = "/tmp/peakseg-categories.XXXXXX";
    if (!mkdtemp(root)) {
        CHECK(0);
        return;
    }
    char p[4200], q[4200];
    snprintf(p, sizeof p, "%s/psb", root), mkdir(p, 0700);
    snprintf(p, sizeof p, "%s/psb/data", root), mkdir(p, 0700);
    snprintf(p, sizeof p, "%s/psb/data/off", root), mkdir(p, 0700);
    int ids[] = {1, 2, 21, 22, 400};
    for (size_t i = 0; i < sizeof ids / sizeof *ids; i++)
        snprintf(p, sizeof p, "%s/psb/data/off/%d.off", root, ids[i]), touch(p);
    snprintf(p, sizeof p, "%s/psb", root);
    char *args[2] = {p, q};
    mesh_list l;

    /* a tree of Human (1, 2), Cup (21, 22) and Fourleg (400): refused, nothing returned */
    CHECK(mesh_list_category(args, 1, NULL, "test", &l) == EXIT_USAGE && l.n == 0 && l.path == NULL);
    /* as one category by the user's word */
    CHECK(mesh_list_category(args, 1, "all", "test", &l) == EXIT_OK && l.n == 5);
    mesh_list_free(&l);
    /* one category of it, case-insensitive; a category with none there; an unknown name; two folders */
    CHECK(mesh_list_category(args, 1, "cup", "test", &l) == EXIT_OK && l.n == 2);
    CHECK(l.n == 2 && mesh_psb_id(l.path[0]) == 21 && mesh_psb_id(l.path[1]) == 22);
    mesh_list_free(&l);
    CHECK(mesh_list_category(args, 1, "Hand", "test", &l) == EXIT_INPUT && l.n == 0);
    CHECK(mesh_list_category(args, 1, "Spring", "test", &l) == EXIT_USAGE && l.n == 0);
    snprintf(q, sizeof q, "%s/psb", root);
    CHECK(mesh_list_category(args, 2, "Cup", "test", &l) == EXIT_USAGE && l.n == 0);
    /* files of one category named one by one pass; one more from another category does not */
    snprintf(p, sizeof p, "%s/psb/data/off/1.off", root);
    snprintf(q, sizeof q, "%s/psb/data/off/2.off", root);
    CHECK(mesh_list_category(args, 2, NULL, "test", &l) == EXIT_OK && l.n == 2);
    mesh_list_free(&l);
    snprintf(q, sizeof q, "%s/psb/data/off/22.off", root);
    CHECK(mesh_list_category(args, 2, NULL, "test", &l) == EXIT_USAGE && l.n == 0);

    /* COSEG: two sets refused, one set (named twice) passes, a plain folder says nothing */
    const char *sets[] = {"A", "A/shapes", "B", "B/shapes", "plain"};
    for (size_t i = 0; i < 5; i++)
        snprintf(p, sizeof p, "%s/%s", root, sets[i]), mkdir(p, 0700);
    snprintf(p, sizeof p, "%s/A/shapes/1.off", root), touch(p);
    snprintf(p, sizeof p, "%s/A/shapes/2.off", root), touch(p);
    snprintf(p, sizeof p, "%s/B/shapes/1.off", root), touch(p);
    snprintf(p, sizeof p, "%s/plain/21.off", root), touch(p);
    snprintf(p, sizeof p, "%s/plain/181.off", root), touch(p);
    snprintf(p, sizeof p, "%s/A", root);
    snprintf(q, sizeof q, "%s/B", root);
    CHECK(mesh_list_category(args, 2, NULL, "test", &l) == EXIT_USAGE && l.n == 0);
    CHECK(mesh_list_category(args, 2, "all", "test", &l) == EXIT_OK && l.n == 3);
    mesh_list_free(&l);
    snprintf(q, sizeof q, "%s/A/shapes/2.off", root);
    CHECK(mesh_list_category(args, 2, NULL, "test", &l) == EXIT_OK && l.n == 3);
    mesh_list_free(&l);
    snprintf(p, sizeof p, "%s/plain", root); /* numbers outside a PSB tree are only names */
    CHECK(mesh_list_category(args, 1, NULL, "test", &l) == EXIT_OK && l.n == 2);
    mesh_list_free(&l);
    CHECK(tl_remove_tree(root) == 0);
}

int main(void)
{
    RUN(psb_ids);
    RUN(id_ranges);
    RUN(trees);
    TEST_END();
}
