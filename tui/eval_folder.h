/* eval_folder.h — `peakseg eval PRED_DIR ROOT`: every prediction of a folder (PRED_DIR/<id>.seg, or one
 * folder deeper, as bench --out writes them) scored against its humans in a PSB tree or a COSEG set, per
 * mesh exactly as `eval PRED GT... --mesh MESH` scores it, then per PSB category and over all. On a COSEG
 * set, a <id>.labels beside the prediction (segment --labels, bench --out) is what accuracy compares. */
#ifndef PS_EVAL_FOLDER_H
#define PS_EVAL_FOLDER_H

#include "command.h"

/* Prints the table (or JSON) to g->out; returns an exit code, the message printed. */
int eval_folder(const char *pred_dir, const char *root, int json, const ps_globals *g);

#endif
