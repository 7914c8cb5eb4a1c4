# Hostile input (issue 8): nested aliases that expand to 10^9 nodes (billion laughs)
name: arm
gravity: [0, 0, -9.81]
links:
  - {joint: revolute, a: 0.5, alpha: 0, d: 0, theta: 0, mass: 1, com: [0, 0, 0], inertia: [0, 0, 0]}
description: &a [x, x, x, x, x, x, x, x, x, x]
xb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
xc: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
xd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
xe: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
xf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
xg: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
xh: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
xi: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
xj: &j [*i, *i, *i, *i, *i, *i, *i, *i, *i, *i]
