#!/usr/bin/env python3
"""Cross-checks Ipopt against Ceres on 30 random thin elliptic cones (seed 1).

Prints, per backend, the cases where it is more than 1e-8 relative above the
better of the two (feasible, converged runs only). Run from the repository root
after building; XC_BIN (default build/apps/bladepath) is the binary that
solves them.
"""
import json, math, os, random, subprocess, tempfile
XC_BIN = os.environ.get("XC_BIN", "build/apps/bladepath")
FILE = os.path.join(tempfile.mkdtemp(), "cone.json")
random.seed(1)
worse = {'ipopt':[], 'ceres':[]}
n=0
for k in range(30):
    a = random.uniform(0.3, 1.0); b = random.uniform(0.05, 0.3); H = random.uniform(4, 8)
    z0 = random.uniform(0.1, 1.0); z1 = random.uniform(2.0, 3.4)
    f0 = random.uniform(-math.pi, math.pi); f1 = f0 + random.uniform(0.5, 3.0)
    def pt(phi, z):
        s = 1 - z/H; return [a*s*math.cos(phi), b*s*math.sin(phi), z]
    p = {"name":f"cone{k}","solid":{"type":"elliptic_cone","semi_axis_a":a,"semi_axis_b":b,"apex_z":H,"z_min":0.0,"z_max":3.5},
         "start":pt(f0,z0),"goal":pt(f1,z1),"waypoints":random.choice([10,20,40]),"feasibility":"outside"}
    json.dump(p, open(FILE,'w'))
    e={}
    for s in ('ipopt','ceres'):
        r = json.loads(subprocess.run([XC_BIN,'solve',FILE,'--solver',s],capture_output=True,text=True).stdout)
        e[s] = r['energy'] if r['max_penetration'] <= 1e-9 and r['status']=='converged' else float('inf')
    best = min(e.values()); n+=1
    for s in e:
        if e[s] > best*(1+1e-8): worse[s].append((k, (e[s]-best)/best))
print(n, {s:len(v) for s,v in worse.items()}, worse)
