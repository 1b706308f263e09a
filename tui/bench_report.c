/* bench_report.c — the benchmark's table beside the paper's Table 2, row by row as categories finish, then
 * the mean and the same in JSON (each category's ids, scores, kept choices and seconds). */
#include "bench.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "../core/atomic_file.h"
#include "wrap.h"

/* The wide table's width; a terminal narrower than it gets the narrow one (bench_report_narrow). */
enum { WIDE_COLUMNS = 120 };

int bench_report_narrow(int width)
{
    return width > 0 && width < WIDE_COLUMNS;
}

/* One note under a row, wrapped to width (0: as it is) under its own indent. */
static void note(FILE *out, int width, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void note(FILE *out, int width, const char *fmt, ...)
{
    char line[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    wrap_row rows[16];
    size_t n = bench_report_narrow(width) ? wrap_rows(line, width, -1, rows, 16) : 0;
    if (!n || n > 16) {
        fprintf(out, "%s\n", line);
        return;
    }
    for (size_t i = 0; i < n; i++)
        fprintf(out, "%*s%.*s\n", rows[i].indent, "", rows[i].len, line + rows[i].start);
}

const char *const train_final_name[] = {"labels", "model", "review", "accepted", "best"};

/* JSON has no NaN or infinity */
static void json_num(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.6g", x);
    else
        fputs("null", f);
}

/* The CD as the other scores are written (%.6f), or null */
static void json_cd(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.6f", x);
    else
        fputs("null", f);
}

/* A table cell; a score that does not exist (no paper figure for a category of our own, no CD without
 * cuts) reads "-", not nan. */
static void cell(FILE *out, double x, int width, int prec)
{
    isfinite(x) ? fprintf(out, " %*.*f", width, prec, x) : fprintf(out, " %*s", width, "-");
}

void bench_report_header(FILE *out, int width)
{
    if (bench_report_narrow(width)) /* the counts and seconds go to each row's notes */
        fprintf(out, "%-9s %6s %6s %8s %8s %6s %6s %6s %6s %6s\n", "category", "train", "test", "paper-tr", "paper-te", "CD",
                "HD", "GCE", "acc", "segs");
    else
        fprintf(out, "%-10s %6s %6s %8s %8s %8s %8s %6s %6s %6s %6s %6s %6s %7s\n", "category", "train", "test",
                "paper-tr", "paper-te", "CD", "HD", "GCE", "acc", "segs", "labels", "moves", "prev", "seconds");
}

void bench_report_row(FILE *out, const result *r, const bench_opts *o, const double (*wlist)[PS_N_DESCRIPTORS],
                      const ps_patch_rep *wrep, size_t nw, int width)
{
    double tt = r->t_prep + r->t_user + r->t_train + r->t_seg;
    int narrow = bench_report_narrow(width), cw = narrow ? 6 : 8;
    fprintf(out, narrow ? "%-9s" : "%-10s", r->c->name);
    cell(out, r->tr.ri / r->tr.n, 6, 3), cell(out, r->te.ri / r->te.n, 6, 3), cell(out, r->c->paper_train, 8, 3);
    cell(out, r->c->paper_test, 8, 3), cell(out, r->te.ncd ? r->te.cd / r->te.ncd : NAN, cw, 3);
    cell(out, r->te.hd / r->te.n, cw, 3);
    cell(out, r->te.gce / r->te.n, 6, 3), cell(out, r->te.acc / r->te.n, 6, 3), cell(out, r->te.segs / r->te.n, 6, 1);
    if (!narrow) {
        fprintf(out, " %6zu %6d", r->labels, r->moves);
        cell(out, r->preview, 6, 3), cell(out, tt, 7, 1);
    }
    fputc('\n', out);
    if (narrow) {
        char pv[32] = "-";
        if (isfinite(r->preview))
            snprintf(pv, sizeof pv, "%.3f", r->preview);
        note(out, width, "%-10s %zu labels, %d box moves, preview %s, %.1f s", "", r->labels, r->moves, pv, tt);
    }
    if (nw > 1)
        note(out, width, "%-10s weights %g,%g,%g,%g,%g%s kept", "", wlist[r->variant][0], wlist[r->variant][1],
             wlist[r->variant][2], wlist[r->variant][3], wlist[r->variant][4],
             wrep[r->variant] == PS_REP_AREA_MEAN ? ":mean" : ":closest");
    if (o->nflat)
        note(out, width, "%-10s merge-flat %g degrees kept", "", r->merge_flat * 180 / M_PI);
    if (r->tuned)
        note(out, width, "%-10s clean-up: min-segment %g, merge-flat %g degrees, crease split %g degrees%s kept", "",
             r->min_segment, r->merge_flat * 180 / M_PI, r->split_crease * 180 / M_PI,
             o->tune_join ? (r->joined ? ", joins" : ", no join") : "");
    if (r->tuned && o->tune_smooth)
        note(out, width, "%-10s           face-level smoothness %g kept", "", r->face_gamma);
    if (r->tuned && o->tune_price)
        note(out, width, "%-10s           segment price %g kept", "", r->seg_price);
    if (r->tuned && o->tune_join && r->joined)
        note(out, width, "%-10s           %zu of %zu labels joined into others", "", r->joined, r->labels);
    if (o->nrates)
        note(out, width, "%-10s neighbour rate %g %% kept", "", r->rate * 100);
    if (o->train_final == TRAIN_FINAL_BEST)
        note(out, width, "%-10s %d of %d training shapes end as the model segments them, %d as the user accepted them, "
             "%d as trained with the model's clean-up", "", r->reviewed, r->ntrain, r->accepted, r->cleaned);
    else if (o->train_final != TRAIN_FINAL_LABELS)
        note(out, width, "%-10s %d of %d training shapes end as the model segments them, %d as the user accepted them",
             "", r->reviewed, r->ntrain, r->accepted);
    fflush(out);
}

int bench_report_mean(FILE *out, const result *res, size_t nres, const char *json, const bench_opts *o,
                      const ps_seg_params *base, const double (*wlist)[PS_N_DESCRIPTORS], const ps_patch_rep *wrep, size_t nw,
                      int width, ps_error *err)
{
    double mtr = 0, mte = 0, ptr = 0, pte = 0;
    for (size_t i = 0; i < nres; i++) {
        mtr += res[i].tr.ri / res[i].tr.n / nres, mte += res[i].te.ri / res[i].te.n / nres;
        ptr += res[i].c->paper_train / nres, pte += res[i].c->paper_test / nres;
    }
    int narrow = bench_report_narrow(width);
    fprintf(out, narrow ? "%-9s" : "%-10s", "mean");
    cell(out, mtr, 6, 3), cell(out, mte, 6, 3), cell(out, ptr, 8, 3), cell(out, pte, 8, 3);
    fprintf(out, narrow ? "\n%-9s (%zu categories; 1-RI, lower is better; test columns CD..acc)\n"
                        : "%s   (%zu categories; 1-RI, lower is better; test columns CD..acc)\n", "", nres);
    if (json) {
        fflush(out); /* the table before the JSON where both go to stdout */
        ps_afile af;
        if (ps_afile_open(&af, json, err))
            return err->code;
        fprintf(af.f,
                "{\"select\": \"%s\", \"intent\": \"%s\", \"nets\": %d, \"seed\": %llu, \"sdf_clip\": %g, \"gc_scale\": %g, "
                "\"categories\": [",
                o->oracle ? "oracle" : "auto", o->intent_first ? "first" : "typical", base->nets,
                (unsigned long long)base->mlp.seed, base->feat.sdf_clip, base->feat.gc_scale);
        for (size_t i = 0; i < nres; i++) {
            const result *r = &res[i];
            fprintf(af.f, "%s{\"name\": \"%s\", \"train_ids\": [", i ? ", " : "", r->c->name);
            for (int k = 0; k < r->ntrain; k++)
                fprintf(af.f, "%s%d", k ? ", " : "", r->ids[k]);
            fprintf(af.f, "], \"test_ids\": [");
            for (int k = r->ntrain; k < r->nids; k++)
                fprintf(af.f, "%s%d", k > r->ntrain ? ", " : "", r->ids[k]);
            /* a CD no shape has (no cuts anywhere) is null, not 0, which would read as perfect */
            for (int part = 0; part < 2; part++) {
                const tally *t = part ? &r->te : &r->tr;
                fprintf(af.f, "%s\"%s\": {\"rand_index\": %.6f, \"cut_discrepancy\": ", part ? ", " : "], ",
                        part ? "test" : "train", t->ri / t->n);
                json_cd(af.f, t->ncd ? t->cd / t->ncd : NAN);
                fprintf(af.f, ", \"hamming\": %.6f, \"gce\": %.6f, \"accuracy\": %.6f, \"segments\": %.2f}", t->hd / t->n,
                        t->gce / t->n, t->acc / t->n, t->segs / t->n);
            }
            if (o->nflat || r->tuned)
                fprintf(af.f, ", \"merge_flat_degrees\": %g", r->merge_flat * 180 / M_PI);
            if (r->tuned)
                fprintf(af.f, ", \"min_segment\": %g, \"split_crease_degrees\": %g", r->min_segment,
                        r->split_crease * 180 / M_PI);
            if (r->tuned && o->tune_join)
                fprintf(af.f, ", \"labels_joined\": %zu", r->joined);
            if (r->tuned && o->tune_smooth)
                fprintf(af.f, ", \"face_gamma\": %g", r->face_gamma);
            if (r->tuned && o->tune_price)
                fprintf(af.f, ", \"seg_price\": %g", r->seg_price);
            if (o->nrates)
                fprintf(af.f, ", \"neighbour_rate\": %g", r->rate);
            if (o->tune_folds) { /* null where nothing was tuned (--select auto) */
                fprintf(af.f, ", \"folds\": %d, \"fold_rand_index\": ", o->tune_folds);
                json_num(af.f, r->cv);
            }
            fprintf(af.f, ", \"model_nets\": %d", r->nets);
            if (o->train_final != TRAIN_FINAL_LABELS)
                fprintf(af.f, ", \"train_final\": \"%s\", \"train_from_model\": %d, \"train_from_accepted\": %d, "
                              "\"train_from_cleaned\": %d",
                        train_final_name[o->train_final], r->reviewed, r->accepted, r->cleaned);
            if (nw)
                fprintf(af.f, ", \"weights\": [%g, %g, %g, %g, %g], \"rep\": \"%s\"", wlist[r->variant][0],
                        wlist[r->variant][1], wlist[r->variant][2], wlist[r->variant][3], wlist[r->variant][4],
                        wrep[r->variant] == PS_REP_AREA_MEAN ? "mean" : "closest");
            if (nw > 1)
                fprintf(af.f, ", \"variants_trained\": %d", r->trained);
            fputs(", \"paper\": {\"train\": ", af.f);
            json_num(af.f, r->c->paper_train); /* null for a category of our own */
            fputs(", \"test\": ", af.f);
            json_num(af.f, r->c->paper_test);
            fprintf(af.f, "}, \"labels\": %zu, \"box_moves\": %d, \"preview_rand_index\": ", r->labels, r->moves);
            json_num(af.f, r->preview);
            fprintf(af.f, ", \"seconds\": {\"features\": %.2f, \"labeling\": %.2f, \"training\": %.2f, "
                          "\"segmentation\": %.2f}}",
                    r->t_prep, r->t_user, r->t_train, r->t_seg);
        }
        fprintf(af.f, "], \"mean\": {\"train\": %.6f, \"test\": %.6f, \"paper_train\": ", mtr, mte);
        json_num(af.f, ptr);
        fputs(", \"paper_test\": ", af.f);
        json_num(af.f, pte);
        fputs("}}\n", af.f);
        if (ps_afile_commit(&af, err))
            return err->code;
    }
    return PS_OK;
}
