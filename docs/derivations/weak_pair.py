"""Weak-pair expansion of helical branch 1 at large omega (docs/branches.md,
"The weak pair at large omega"), by exact power-series arithmetic.

Usage: python3 weak_pair.py N fp|pp COEFFS.json [m0]
  N      truncation order in delta (4 gives mu_2, 5 gives mu_3)
  fp|pp  first principles (kappa given in the json) or printed (run with
         KAPS0=1: s_0 = kappa^2, kappa a symbol)
  COEFFS Taylor coefficients of R'(delta) (X2 ... U4) and of s(delta)
         (s0 s2 s4) as rationals; missing names stay symbols.
         eta1_first_principles.json, eta1_printed.json; other eta:
         coefficients_at_eta.py ETA OUT.json (uses resistance_series.py).
Steps: the closed-form equilibrium as series in delta; D = det(delta (lambda R' - M))
with lambda = i kappa omega + mu; the lowest non-zero order d_k0(mu); the
root mu = 0 continued order by order (mu_k from the coefficient of delta^(k0+k)).
"""
import sys, time, pickle
from sympy import QQ_I, field, ring
from sympy.polys.domains import QQ
from sympy import Matrix
N = int(sys.argv[1]); PRINTED = len(sys.argv)>2 and sys.argv[2]=='pp'
import json
vals = json.loads(open(sys.argv[3]).read()) if len(sys.argv)>3 else {}
allnames = 'alpha X2 X4 X6 Y1 Y3 Y5 W0 W2 W4 Z0 Z2 Z4 V0 V2 V4 U0 U2 U4 s0 s2 s4 kap'.split()
symn = [n for n in allnames if n not in vals]
F = field(' '.join(symn), QQ_I)
K_ = F[0]; syms = dict(zip(symn, F[1:]))
for n,v in vals.items(): syms[n] = K_(QQ(*v) if isinstance(v, list) else QQ(v))
globals().update(syms)
import os
if os.environ.get("KAPS0"): s0 = kap*kap
R_, e, mu = ring('e,mu', K_)
I = K_(QQ_I(0,1))
def tr(p, n=N):
    return R_({m: c for m, c in p.terms() if m[0] <= n})
def mul(a, b, n=N): return tr(a*b, n)
def const_e(p):  # e^0 part
    return R_({m: c for m, c in p.terms() if m[0] == 0})
def inv(p, n=N):
    p0 = const_e(p); assert p0.degree(mu) <= 0
    c0 = K_(p0.LC) if p0 != 0 else None
    q = tr(p*(1/c0) - 1, n)
    out = R_.one; term = R_.one
    for k in range(1, n+1):
        term = mul(term, -q, n); out += term
    return tr(out*(1/c0), n)
def sqrt1(p, n=N):  # sqrt(p), p = 1 + O(e)
    q = tr(p - 1, n)
    out = R_.one; term = R_.one; coef = QQ(1)
    for k in range(1, n+1):
        coef = coef*(QQ(1,2) - (k-1))/k
        term = mul(term, q, n); out += term*K_(coef)
    return tr(out, n)
def ser(c, p0): return sum((ci*e**(p0+2*k) for k, ci in enumerate(c)), R_.zero)
t0 = time.time()
M2 = N + 4
rxx = ser([X2,X4,X6],2); rxy = ser([Y1,Y3,Y5],1); ryy = ser([W0,W2,W4],0)
rzz = ser([Z0,Z2,Z4],0); rzd = ser([V0,V2,V4],0); rdd = ser([U0,U2,U4],0); sc = ser([s0,s2,s4],0)
# t = rxx/(-rxy) = e*(X2 + X4 e^2..)/(-(Y1 + Y3 e^2..))
t = mul(ser([X2,X4,X6],1), inv(-ser([Y1,Y3,Y5],0), M2), M2)
isq = inv(sqrt1(1 + mul(t,t,M2), M2), M2)
Sp = isq; Cp = mul(t, isq, M2)
P1 = mul(ser([Y1,Y3,Y5],0), Sp, M2) + mul(ryy, mul(ser([X2,X4,X6],0), inv(-ser([Y1,Y3,Y5],0), M2), M2), M2)*0  # placeholder
# P = rxy Sp + ryy Cp = e * Pe
Pe = mul(ser([Y1,Y3,Y5],0), Sp, M2) + mul(ryy, mul(mul(ser([X2,X4,X6],0), inv(-ser([Y1,Y3,Y5],0), M2), M2), isq, M2), M2)
u = mul(-alpha*e, inv(mul(sc, rzd, M2), M2), M2)
Kc = mul(mul(-u, sc*rzz - mul(Pe*e, Cp, M2), M2), inv(Sp, M2), M2)
Om = mul(sqrt1(1 - mul(Kc,Kc,M2), M2), inv(Pe, M2), M2)   # omega = Om/e
iOm = inv(Om, M2)
Ct = mul(mul(u, iOm, M2), e, M2+1)   # u/omega = u e / Om
St = sqrt1(1 - mul(Ct,Ct,M2), M2)
SbE = -mul(Om, Pe, M2)*e   # Sb = -omega P = -(Om/e)(e Pe) = -Om Pe ; times e? no
Sb = -mul(Om, Pe, M2)
Cb = Kc
print('Om0', Om.coeff(e**0) if False else [c for m,c in Om.terms() if m[0]==0], time.time()-t0, flush=True)
n0 = [mul(St,Sp,M2), mul(St,Cp,M2), Ct]
b0 = [mul(Cp,Cb,M2) - mul(mul(Sp,Sb,M2),Ct,M2), -mul(Sp,Cb,M2) - mul(mul(Cp,Sb,M2),Ct,M2), mul(Sb,St,M2)]
def cross(r): return [[R_.zero,-r[2],r[1]],[r[2],R_.zero,-r[0]],[-r[1],r[0],R_.zero]]
def mm(A, B, n=M2):
    return [[tr(sum((A[i][k]*B[k][j] for k in range(len(B))), R_.zero), n) for j in range(len(B[0]))] for i in range(len(A))]
Z = R_.zero
Rp = [[rxx,rxy,Z,Z],[rxy,ryy,Z,Z],[Z,Z,rzz,rzd],[Z,Z,rzd,rdd]]
Rr = [[rxx,rxy,Z],[rxy,ryy,Z],[Z,Z,mul(sc,rzz,M2)],[Z,Z,mul(sc,rzd,M2)]]
def de(p): return R_({(m[0]-1, m[1]): c*m[0] for m, c in p.terms() if m[0] > 0})
dRr = [[de(x) for x in row] for row in Rr]
ex = [R_.one, Z, Z]
Fu = mm(cross(ex), cross(b0))
# eps*M: eps*Fu - Om * Rr [n0]x ; column d: -eps*alpha e4 - Om dRr n0
Gu = mm(Rr, cross(n0))
eM = [[R_.zero]*4 for _ in range(4)]
for i in range(4):
    for j in range(3):
        eM[i][j] = (e*Fu[i][j] if i < 3 else Z) - mul(Om, Gu[i][j])
dn = [tr(sum((dRr[i][k]*n0[k] for k in range(3)), Z)) for i in range(4)]
for i in range(4):
    eM[i][3] = -mul(Om, dn[i]) - (e*alpha if i == 3 else Z)
# equilibrium residual: g = (0,-b_z,b_y,-alpha e) - Rr n0 Om/e  -> e*g
rn = [tr(sum((Rr[i][k]*n0[k] for k in range(3)), Z)) for i in range(4)]
eg = [e*0 - mul(Om, rn[0]), -e*b0[2] - mul(Om, rn[1]), e*b0[1] - mul(Om, rn[2]), -alpha*e*e - mul(Om, rn[3])]
pass #print('residual', [tr(x, N+1) for x in eg], time.time()-t0, flush=True)
lamE = I*kap*Om + e*mu      # eps * lambda, lambda = i kap omega + mu
A = [[tr(mul(lamE, Rp[i][j]) - eM[i][j], N+2) for j in range(4)] for i in range(4)]
def det(A):
    n = len(A)
    if n == 1: return A[0][0]
    s = Z
    for j in range(n):
        if A[0][j] == 0: continue
        minor = [row[:j]+row[j+1:] for row in A[1:]]
        s += (-1)**j * tr(A[0][j]*det(minor), N+2)
    return s
D = det(A)
print('det', time.time()-t0, flush=True)

def order(p, k): return {m[1]: c for m, c in p.terms() if m[0] == k}
k0 = next(k for k in range(N+3) if order(D, k))
print('k0', k0, 'd_k0(mu) =', order(D, k0), flush=True)
print('d_k0+1 =', order(D, k0+1), flush=True)
import sympy
m0 = K_(QQ(0)) if len(sys.argv) < 5 else K_(QQ(int(sys.argv[4])))
def subst(p, ms):  # p(e, mu) with mu = ms(e)
    out = R_.zero
    pw = R_.one
    degmu = max(mon[1] for mon, _ in p.terms())
    coeffs = {}
    for m, c in p.terms(): coeffs.setdefault(m[1], R_.zero); coeffs[m[1]] += c*e**m[0]
    for d in range(degmu+1):
        if d in coeffs: out += tr(coeffs[d]*pw, N+2)
        pw = tr(pw*ms, N+2)
    return out
dk0 = order(D, k0)
dprime = sum((c*d*(m0**(d-1) if d > 1 else K_.one) for d, c in dk0.items() if d >= 1), K_.zero)
print("d'(m0) =", dprime)
ms = R_(m0)
for j in range(1, N+2-k0+1):
    Dsub = subst(D, ms)
    r = order(Dsub, k0+j).get(0, K_.zero)
    c = -r/dprime
    ms = ms + c*e**j
    print('mu_%d =' % j, c, flush=True)
