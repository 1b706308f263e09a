/* bend_angle.h — the flat-border merge's threshold across mesh resolutions. On a smooth surface an edge
 * turns by the curvature times its length, and edges shrink as the square root of the triangle count, so a
 * per-edge angle tuned on meshes of one resolution would read a gentler bend as flat on a finer mesh.
 * Invariant: within the resolutions a threshold was tuned at it is used as it is; beyond them it is read at
 * the nearer end, so a smooth surface's bends are judged alike at any resolution within a factor of 4. */
#ifndef PS_BEND_ANGLE_H
#define PS_BEND_ANGLE_H

#include <math.h>
#include <stddef.h>

/* The per-edge angle on a mesh of nt triangles that `angle`, tuned on meshes of lo..hi triangles, stands
 * for: angle itself when lo <= nt <= hi or the range is unknown (lo == 0), else angle * sqrt(end / nt) for
 * the nearer end, held within [angle / 2, 2 angle]. The hold: a mesh far coarser than any the threshold
 * was tuned at has most of its large turns at sharp creases, which turn by their full angle at any
 * resolution. Inside the range nothing changes, because the tuning already chose the angle there. */
static inline double ps_bend_angle(size_t nt, size_t lo, size_t hi, double angle)
{
    if (lo == 0 || nt == 0 || (nt >= lo && nt <= hi))
        return angle;
    double s = sqrt((double)(nt < lo ? lo : hi) / (double)nt);
    return angle * (s > 2 ? 2 : s < 0.5 ? 0.5 : s);
}

#endif
