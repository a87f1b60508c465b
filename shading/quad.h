/* shading/quad.h: Gauss-Legendre nodes on [0,1], computed per use (no global state). */
#ifndef LT_SHADING_QUAD_H
#define LT_SHADING_QUAD_H

#define LT_GL_MAX 32

typedef struct lt_gl {
    int n;
    double x[LT_GL_MAX], w[LT_GL_MAX]; /* nodes in (0,1), weights summing to 1 */
} lt_gl;

/* n in 1..LT_GL_MAX (clamped). Newton on P_n, accurate to machine precision. */
void lt_gl_init(lt_gl *gl, int n);

#endif
