/* seg_output.h — writing one shape's result as the commands do: DIR/<stem>.seg with connected segments
 * (PSB format) and, when asked, DIR/<stem>.labels with the semantic labels, both atomically. */
#ifndef PS_SEG_OUTPUT_H
#define PS_SEG_OUTPUT_H

#include "../core/segmenter.h"
#include "../core/shape.h"

/* labels: one per file face, as ps_finish_labels leaves them (a crease-split piece has an id of its own);
 * semantic: each face's label, what .labels holds (NULL: labels). *nseg (may be NULL) gets the segment count. */
int seg_output_write(const ps_shape *s, const uint32_t *labels, const uint32_t *semantic, const char *dir,
                     const char *stem, int with_labels, size_t *nseg, ps_error *err);

/* DIR/label-names.txt, atomically: "ID<Tab>NAME" for each label m's segmentations can hold (those the
 * clean-up's joins keep), named as in the model ("label<ID>" where nobody named it): the legend of .labels. */
int seg_output_names(const ps_model *m, const char *dir, ps_error *err);

#endif
