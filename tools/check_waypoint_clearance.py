#!/usr/bin/env python3
# Clearance check of a waypoint file against the default dock: every leg, sampled every 5 cm,
# keeps the planner's collision box (the body at any yaw: half extents hypot(0.3, 0.3) across,
# 0.15 up, grown by planner.safety_margin from config/planner.yaml) inside planner.bounds and
# clear of the scene's boxes and cylinders (as boxes)
# and of the hull, whose shape is evaluated from the hull parameters of shipyard.yaml with
# the section formulas of src/sim/hull_builder.cpp (the mesh's chords lie inside that
# curve). The waypoint flight itself checks no collision.
#   tools/check_waypoint_clearance.py config/waypoints/shipyard_hull_survey.txt
import math, os, sys, yaml
scene = yaml.safe_load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", 'scenes', 'shipyard.yaml')))['scene']
boxes = []
for o in scene['objects']:
    if o['type'] == 'box':
        if 'min' in o:
            mn, mx = o['min'], o['max']
        else:  # rotated container: the axis-aligned box around the yawed one
            c, s = o['centre'], o['size']; a = math.radians(o.get('yaw_deg', 0.0))
            ex = abs(s[0]/2*math.cos(a)) + abs(s[1]/2*math.sin(a)); ey = abs(s[0]/2*math.sin(a)) + abs(s[1]/2*math.cos(a))
            mn = [c[0]-ex, c[1]-ey, c[2]-s[2]/2]; mx = [c[0]+ex, c[1]+ey, c[2]+s[2]/2]
        n = o.get('repeat', {}).get('count', 1); off = o.get('repeat', {}).get('offset', [0, 0, 0])
        for k in range(n):
            boxes.append((o['name'], [mn[i]+k*off[i] for i in range(3)], [mx[i]+k*off[i] for i in range(3)]))
    elif o['type'] == 'cylinder':
        b, r, h = o['base'], o['radius'], o['height']
        boxes.append((o['name'], [b[0]-r, b[1]-r, b[2]], [b[0]+r, b[1]+r, b[2]+h]))
boxes = [b for b in boxes if b[0] not in ('dock_floor', 'south_wall', 'north_wall', 'head_wall', 'dock_gate')]
HX, HZ = math.hypot(0.3, 0.3), 0.15  # box at any yaw
BMIN, BMAX = [0.5, 0.5, 1.0], [144.5, 29.5, 7.5]
def section(s):
    f = 1.0
    if s < 0.1: f = 0.88 + 0.12*math.sin(0.5*math.pi*s/0.1)
    if s > 0.65:
        t = (s-0.65)/0.35; f = max(0.01, 1-t*t)
    keel = 6.5*0.45*((s-0.8)/0.2)**2 if s > 0.8 else 0.0
    deck = 6.5 + 0.8*max(0.0, (s-0.6)/0.4)**2
    return 8.0*f, keel+1.2, deck+1.2
def in_hull(x, y, z, margin):
    s = (x-22.0)/100.0
    if s < -margin/100 or s > 1+margin/100: return False
    hb, keel, deck = section(min(max(s, 0), 1))
    hb += margin; keel -= margin; deck += margin
    if z < keel or z > deck: return False
    r = abs(y-15.0)
    if r > hb: return False
    return (r/hb)**6 + ((deck-z)/(deck-keel))**6 <= 1.0
MARGIN = yaml.safe_load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", 'planner.yaml')))['planner'].get('safety_margin', 0.0)
def clear(p, margin=MARGIN):
    x, y, z = p
    for i in range(3):
        if p[i] < BMIN[i]-1e-9 or p[i] > BMAX[i]+1e-9: return 'outside bounds'
    for name, mn, mx in boxes:
        if all(p[i]+(HX if i < 2 else HZ)+margin > mn[i] and p[i]-(HX if i < 2 else HZ)-margin < mx[i] for i in range(3)):
            return name
    for dx in (-HX, 0, HX):
        for dy in (-HX, 0, HX):
            for dz in (-HZ, 0, HZ):
                if in_hull(x+dx, y+dy, z+dz, margin): return 'hull'
    return None
def check(wps):
    bad = 0
    for i in range(len(wps)-1):
        a, b = wps[i][:3], wps[i+1][:3]
        L = math.dist(a, b); n = max(1, int(L/0.05))
        for k in range(n+1):
            p = [a[j]+(b[j]-a[j])*k/n for j in range(3)]
            c = clear(p)
            if c:
                print(f'leg {i+1}->{i+2} at {[round(v,2) for v in p]}: {c}'); bad += 1; break
    return bad
def read(f):
    out = []
    for line in open(f):
        line = line.split('#')[0].replace(',', ' ').split()
        if line: out.append([float(v) for v in line])
    return out
if __name__ == '__main__':
    w = read(sys.argv[1])
    L = sum(math.dist(w[i][:3], w[i+1][:3]) for i in range(len(w)-1))
    bad = check(w)
    print(len(w), 'waypoints, path', round(L, 1), 'm; legs that collide or leave the bounds:', bad)
    sys.exit(1 if bad else 0)
