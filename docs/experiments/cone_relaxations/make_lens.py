"""Usage: make_lens.py PROBLEM.json OUT.json [DELTA]

Writes PROBLEM with its elliptic cone (semi-axes a, b at z = 0, section scale
k(z) = 1 - z/apex) replaced by an inscribed solid: two oblique circular cones of
radius R k(z), centred on the y axis, whose section arcs pass through (0, +-b k),
cut off at height |y| = y_e k, y_e = b sin(DELTA), by four planes through the apex
(the chords from the arcs' ends to the vertices (+-a k, 0)), and the two caps.
DELTA = 0 (the default) is the lens of two arcs through the vertices.

Containment. On the upper arc x^2 = (b k - y)(2 R k - b k + y); on the ellipse
x^2 = (a^2/b^2)(b k - y)(b k + y). For y in [y_e k, b k] the first is at most the
second when (2 R - b + t) <= (a^2/b^2)(b + t) at t = y_e and t = b (it is linear
in t): R <= ((a^2/b^2)(b + y_e) + b - y_e) / 2, taken here times 0.999. So the arcs
lie inside the ellipse above |y| = y_e k; below, the solid lies within the chords,
whose ends are inside or on the ellipse, hence inside it by convexity. The
coefficients are rounded to doubles without an allowance: an experiment, not a
proof. Needs sympy.
"""
import json
import math
import sys

import sympy as sp

p = json.load(open(sys.argv[1]))
delta = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
a,b,ap=p['solid']['semi_axis_a'],p['solid']['semi_axis_b'],p['solid']['apex_z']
zmin,zmax=p['solid']['z_min'],p['solid']['z_max']
ye=b*math.sin(delta)
R=((a*a/(b*b))*(b+ye)+b-ye)/2*0.999
x1=math.sqrt((b-ye)*(2*R-b+ye))   # arc end at height ye (inside the ellipse)
x,y,z=sp.symbols('x y z'); k=1-z/ap
def face(name,F):
    poly=sp.Poly(sp.expand(F),x,y,z); co=lambda m: float(poly.coeff_monomial(m))
    A=[[co(x**2), co(x*y)/2, co(x*z)/2],[co(x*y)/2, co(y**2), co(y*z)/2],[co(x*z)/2, co(y*z)/2, co(z**2)]]
    return {"name":name,"A":A,"b":[co(x),co(y),co(z)],"c":co(1)}
faces=[face("upper",R**2*k**2 - x**2 - (y-(b-R)*k)**2), face("lower",R**2*k**2 - x**2 - (y+(b-R)*k)**2)]
# chords (x1, +-ye) -> (+-a, 0): inside side contains the origin
for sx in ((1,-1) if delta > 0 else ()):
  for sy in (1,-1):
    P1=(sx*x1, sy*ye); P2=(sx*a, 0.0)
    nx, ny = P2[1]-P1[1], -(P2[0]-P1[0])   # normal to the chord
    c = nx*P1[0]+ny*P1[1]
    if c < 0: nx,ny,c = -nx,-ny,-c         # origin side: n.(x,y) <= c k
    faces.append(face("chord%d%d"%(sx,sy), c*k - nx*x - ny*y))
faces += [face("bottom", z-zmin), face("top", zmax-z)]
q=dict(p); q['solid']={"type":"quadrics","faces":faces}
json.dump(q,open(sys.argv[2],'w'))
print("R %.4g x1 %.4g ye %.4g"%(R,x1,ye), file=sys.stderr)
