#!/usr/bin/env python3
"""The matplotlib tick values and labels that src/draw/ticks.rs is tested against (run once,
by hand: python3 tools/mpl_ticks.py; needs matplotlib). armsim does not need Python."""
import numpy as np
import matplotlib
matplotlib.use("Agg")
from matplotlib.ticker import MaxNLocator, ScalarFormatter
import matplotlib.pyplot as plt
def loc(lo,hi,n):
    t=MaxNLocator(nbins=n, steps=[1,2,2.5,5,10]).tick_values(lo,hi)
    return [float(x) for x in t if lo-1e-10*(hi-lo)<=x<=hi+1e-10*(hi-lo)]
for a in [(0,20,9),(-2,30,9),(-4,7,6),(0,600,5),(-1.1,1.1,4),(-24.52500003,-24.52499997,5)]:
    print(a, loc(*a))
fig,ax=plt.subplots()
def fmt(lo,hi,ticks):
    ax.set_ylim(lo,hi)
    f=ScalarFormatter(); f.set_axis(ax.yaxis); f.axis=ax.yaxis
    ax.yaxis.set_major_formatter(f)
    ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
    labels=f.format_ticks(ticks)
    return labels, f.get_offset()
print(fmt(0,600,[0,200,400,600]))
print(fmt(0,10,[0,2.5,5,7.5,10]))
print(fmt(-1.1,1.1,[-1,-0.5,0,0.5,1]))
print(fmt(-0.1,1.1,[-2e-17,1.0]))
lo,hi=-24.52500003,-24.52499997
print(fmt(lo,hi,loc(lo,hi,5)))
print(fmt(99999.5,100002.5,[100000,100001,100002]))

# Power limits (-4, 4), as armsim sets them (ticks.rs's POWER_LIMITS).
def fmt4(lo,hi,ticks):
    ax.set_ylim(lo,hi)
    f=ScalarFormatter(useMathText=True); f.set_powerlimits((-4, 4))
    ax.yaxis.set_major_formatter(f)
    ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
    return f.format_ticks(ticks), f.get_offset()
print(fmt4(0,52000,[0,10000,20000,30000,40000,50000]))
print(fmt4(0,9000,[0,2000,4000,6000,8000]))
print(fmt4(0,0.0005,[0,0.0001,0.0002,0.0003,0.0004,0.0005]))
print(fmt4(0,0.005,[0,0.001,0.002,0.003,0.004,0.005]))
