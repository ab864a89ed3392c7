import sympy as sp
x = sp.symbols('delta', positive=True)
def cross(r): return sp.Matrix([[0,-r[2],r[1]],[r[2],0,-r[0]],[-r[1],r[0],0]])
def linkm(t,a,n): return (t*t.T)*(a-n) + n*sp.eye(3)
def resist_series(head, tail, eta, N=8):
    # polynomial truncation: sin, cos series
    s = sp.series(sp.sin(x),x,0,N+1).removeO(); c = sp.series(sp.cos(x),x,0,N+1).removeO()
    t1=sp.Matrix([1,0,0]); t2=sp.Matrix([c,s,0])
    r2=t1/2+t2*eta/2; A=-cross(r2); dv=sp.Matrix([-s,c,0])*eta/2
    J1=sp.zeros(6,7); J2=sp.zeros(6,7)
    for i in range(6): J1[i,i]=1
    for i in range(3):
        J2[i,i]=1; J2[3+i,3+i]=1
        for j in range(3): J2[i,3+j]=A[i,j]
        J2[i,6]=dv[i]
    J2[5,6]=1
    def K(t,d):
        k=sp.zeros(6,6); k[0:3,0:3]=linkm(t,d[0],d[1]); k[3:6,3:6]=linkm(t,d[2],d[3]); return k
    R=(J1.T*K(t1,head)*J1 + J2.T*K(t2,tail)*J2).applyfunc(sp.expand)
    Rvv=R[0:3,0:3]; Rva=R[0:3,3:7]; Rav=R[3:7,0:3]; Raa=R[3:7,3:7]
    inv = Rvv.inv()
    Rp = (Raa - Rav*inv*Rva)
    return Rp.applyfunc(lambda e: sp.series(e, x, 0, N+1).removeO().expand())
if __name__=="__main__":
    R = sp.Rational
    Rp = resist_series((1,2,0,R(1,6)),(1,2,0,R(1,6)),1)
    for (i,j) in [(0,0),(0,1),(1,0),(1,1),(2,2),(2,3),(3,2),(3,3),(0,2)]:
        print((i,j), Rp[i,j])
