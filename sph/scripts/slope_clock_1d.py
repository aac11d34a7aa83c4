#!/usr/bin/python3
"""An independent 1D check of the slope's thermal clock (docs/slope-scenes.md, "The thermal clock").

Explicit finite volumes in the enthalpy form on a column of the Table 5 clay (porosity 0.4, the
van Genuchten freezing curve through the cryo-suction -Lf rho_i ln(T/Tf), geometric conductivity,
harmonic faces), initially at -5 degC, zero flux at the bottom, the top at 5 degC either held at
the ground surface (h None) or through a Robin resistance 1/h. Prints the first 0.05 K rise and
the 0 degC time at the probe depths (measured vertically, times cosf for the distance normal to
the 30.5 degree face: cosf = 0.862).

    /usr/bin/python3 sph/scripts/slope_clock_1d.py "{'F': 2000, 'tend': 25*3600, 'cosf': 0.862}"
"""
import numpy as np, sys
n=0.4; rs,cs,cl,ci,rl,ri=2650,837,4190,2095,1000,917; ls_,ll,li=4.8,0.6,2.22; Lf=3.34e5
ga,gn,gc,Simax=1.2e-5,2.15,0.5348,0.985
def Sr_of(TC):
    TK=TC+273.15
    s=np.where(TC<0,-Lf*ri*np.log(np.minimum(TK,273.15)/273.15),0.0)
    return (1-Simax)+Simax*(1+(ga*s)**gn)**(-gc)
# enthalpy table
Tt=np.linspace(-6,6,120001)
Sr=Sr_of(Tt); Si=1-Sr
C=cs*(1-n)*rs+cl*n*Sr*rl+ci*n*Si*ri
eps=n*rl*ri/(rl*Sr+ri*Si)
dSr=np.gradient(Sr,Tt)
Capp=C+eps*Lf*dSr
e=np.concatenate([[0],np.cumsum(0.5*(Capp[1:]+Capp[:-1])*np.diff(Tt))])
def T_of_e(ev): return np.interp(ev,e,Tt)
def lam(TC):
    S=Sr_of(TC); return ls_**(1-n)*ll**(n*S)*li**(n*(1-S))
def run(F=2000,h=None,L=14.4,dz=0.05,depths=(1.2,3.0,4.2),tend=200*3600,Tsurf=5.0,latfac=1.0,cosf=1.0):
    # depths measured normal (cosf multiplies)
    N=int(round(L/dz)); z=(np.arange(N)+0.5)*dz
    T=np.full(N,-5.0); E=np.interp(T,Tt,e)
    kmax=lam(np.array([-6.0,5.0])).max()*F; Cmin=C.min()
    dt=0.4*dz*dz*Cmin/kmax
    if h: dt=min(dt,0.4*dz*Cmin/h)
    t=0; rec={d:[None,None] for d in depths}; T0=-5
    idx={d:d*cosf/dz-0.5 for d in depths}
    nst=int(tend/dt)+1
    for k in range(nst):
        lm=lam(T)*F
        kf=2*lm[1:]*lm[:-1]/(lm[1:]+lm[:-1])
        q=kf*(T[1:]-T[:-1])/dz  # flux from i+1 to i positive...
        div=np.zeros(N); div[:-1]+=q; div[1:]-=q
        if h: qs=(Tsurf-T[0])/(1/h+dz/2/lm[0])
        else: qs=lm[0]*(Tsurf-T[0])/(dz/2)
        div[0]+=qs
        E=E+dt*div/dz; T=T_of_e(E); t+=dt
        if k%20==0:
            for d in depths:
                i=idx[d]; i0=int(np.floor(i)); w=i-i0
                v=T[i0]*(1-w)+T[i0+1]*w
                if rec[d][0] is None and v>T0+0.05: rec[d][0]=t/3600
                if rec[d][1] is None and v>=0: rec[d][1]=t/3600
            if all(r[1] is not None for r in rec.values()): break
    return rec
if __name__=="__main__":
    import ast
    kw=eval(sys.argv[1]) if len(sys.argv)>1 else {}
    r=run(**kw)
    print(kw, {d:(None if a is None else round(a,3), None if b is None else round(b,2)) for d,(a,b) in r.items()})
