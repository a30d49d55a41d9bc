#!/usr/bin/env python3
# Tracking error against the simulator's truth (sim_truth.csv, 10 Hz, linearly
# interpolated to the flight log's rows): for docs/control.md.
# Usage: truth_error.py RUN_DIR   (e.g. build/test-runs/control-manoeuvres)
import csv,math,bisect,sys
d=sys.argv[1]
L=list(csv.DictReader(open(d+'/flight/flight_log.csv')))
T=list(csv.DictReader(open(d+'/sim/sim_truth.csv')))
tt=[float(r['t_s']) for r in T]
def truth(t):
    i=bisect.bisect_left(tt,t)
    if i==0 or i>=len(tt): return None
    a,b=T[i-1],T[i]; w=(t-tt[i-1])/(tt[i]-tt[i-1])
    return [float(a[k])*(1-w)+float(b[k])*w for k in ('x_m','y_m','z_m')]
e8=[];hv=[];st=[]
for r in L:
    tau=float(r['trajectory_time_s'])
    if tau<0: continue
    p=truth(float(r['t_s']))
    if p is None: continue
    ref=[float(r[k]) for k in ('ref_x_m','ref_y_m','ref_z_m')]
    e=math.dist(p,ref)
    if 30<=tau<=55: e8.append(e)
    if 5<=tau<10: hv.append(e)
    if 10<=tau<25: st.append(p[0]-ref[0])
print("truth: hover max %.3f m (%d rows), step overshoot %.3f m, eight RMS %.3f m max %.3f m (%d rows)"%(max(hv),len(hv),max(st),math.sqrt(sum(x*x for x in e8)/len(e8)),max(e8),len(e8)))
